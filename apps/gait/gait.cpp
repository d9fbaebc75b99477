// gait: tibiofemoral and patellofemoral cartilage contact over a walking cycle, quasi-static
// (prescribed flexion, static-optimization knee mechanics like OpenSim JAM's COMAK; not CMC).
// See apps/gait/README.md.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>

#include <CLI/CLI.hpp>
#include <raycontact_support/command_line.hpp>

#include <raycontact/core/version.hpp>
#include <raycontact/mesh/diagnostics.hpp>

#include <raycontact_support/plot_script.hpp>
#include "output.hpp"
#include "synthetic_model.hpp"
#ifdef RAYCONTACT_GAIT_OSIM
#include "real_knee.hpp"
#ifdef RAYCONTACT_HAVE_HDF5
#include <raycontact/opensim/jam_h5.hpp>
#endif
#endif
#ifdef RAYCONTACT_GAIT_STUDY
#include "study/cli.hpp"
#endif

namespace {

struct Options {
  std::string out = "results";
  int frames = 101;
  double density = 2.6;
  bool vtp = true, plots = true, quiet = false;
  bool fd_stiffness = false;
  bool compare_stiffness = false;
  bool paper_contact = false;
  std::string real_knee;  // data folder; empty: the built-in knee
  std::string comak_settings;  // real knee: a COMAKTool settings file; empty: DIR/comak/comak_settings.xml
  std::string comak_file;      // `comak FILE`: the settings name the model, trial and results folder
};

}  // namespace

int main(int argc, char** argv) {
  Options o;
  CLI::App app{"raycontact-gait: tibiofemoral and patellofemoral cartilage contact over a walking "
               "cycle (quasi-static knee mechanics). Walks the built-in synthetic knee through one "
               "gait cycle and writes DIR/gait.csv, DIR/summary.md, plots (PNG, via python3 + "
               "matplotlib) and ParaView files (DIR/vtp/*.vtp, DIR/knee.pvd).",
               "raycontact-gait"};
  app.set_version_flag("--version", RAYCONTACT_VERSION);
  app.add_option("--out", o.out, "output folder (default results)")->type_name("DIR");
  app.add_option("--frames", o.frames, "frames of the cycle (default 101)")
      ->check(CLI::Range(2, 100000))->type_name("N");
  app.add_option("--density", o.density,
                 "cartilage mesh density, triangles/mm^2 (default 2.6, the paper's)")
      ->check(CLI::PositiveNumber)->type_name("D");
  app.add_option("--real-knee", o.real_knee,
                 "the Lenhart 2015 knee and its measured walking (meshes, lenhart2015.osim, "
                 "walking/); DATA defaults to the shipped data/lenhart2015")
      ->expected(0, 1)->type_name("[DATA]");
  app.add_option("--comak-settings", o.comak_settings,
                 "real knee: OpenSim JAM's COMAKTool settings file whose problem to solve (primary "
                 "coordinates, secondary damping, muscle weights); default DATA/comak/comak_settings.xml "
                 "(JAM's walking example), 'none' for each frame's own equilibrium")
      ->type_name("FILE");
  app.add_flag("--fd-stiffness", o.fd_stiffness,
               "contact Jacobian by finite differences instead of the analytic stiffness");
  app.add_flag("--compare-stiffness", o.compare_stiffness,
               "run the cycle with both and report the speed-up");
  app.add_flag("--paper-contact", o.paper_contact,
               "real knee: the paper's contact settings (log law, 5 MPa, thickness from bone "
               "rays) instead of the model's Smith2018 definitions");
  bool no_vtp = false, no_plots = false;
  app.add_flag("--no-vtp", no_vtp, "no ParaView files");
  app.add_flag("--no-plots", no_plots, "no plots");
  app.add_flag("--quiet", o.quiet, "no progress");
  std::string jm_sides = "casting";
  app.add_option("--joint-mechanics", jm_sides,
                 "a model from a file: joint_mechanics.sto/.csv along the solution for the casting "
                 "meshes (tibia, patella: default, 0.3 s for the walking trial), both sides (the "
                 "femur's too, as JAM's JointMechanicsTool: 1.2 s) or none")
      ->check(CLI::IsMember({"casting", "both", "none"}))->type_name("casting|both|none");
  bool h5 = false;
  app.add_flag("--h5", h5,
               "a model from a file: also joint_mechanics.h5, JAM JointMechanicsTool's layout "
               "with a /comak group (time, converged, iterations, max_residual_N; needs HDF5)");
  CLI::App* comak = app.add_subcommand(
      "comak",
      "OpenSim JAM's COMAK on the settings file's model and trial: reads the COMAKTool settings "
      "(model_file, coordinates_file processed as COMAK does: time_step, 6 Hz-style "
      "lowpass_filter_frequency, spline speeds and accelerations; external_loads_file; "
      "start_time/stop_time; primary coordinates, secondary damping, cost weights) and writes "
      "COMAK's PREFIX_values.sto, PREFIX_activation.sto, PREFIX_force.sto with the gait outputs "
      "into --out (default: the settings' results_directory). The model must be a Lenhart-type "
      "knee (knee_S, pf_S, femur_distal_S, tibia_proximal_S, patella_S; S = r or l); a file "
      "solving both knees writes COMAK's tables for both and each knee's gait outputs in "
      "DIR/knee_r and DIR/knee_l; what the settings ask that the solver does not model is "
      "refused by name.");
  comak->fallthrough();  // the program's own flags (--no-vtp, --quiet, ...) after the file too
  comak->add_option("settings", o.comak_file, "COMAKTool settings file (.xml)")
      ->required()->check(CLI::ExistingFile)->type_name("SETTINGS.xml");
  std::string comak_out;
  comak->add_option("--out", comak_out, "output folder (default: the settings' results_directory)")
      ->type_name("DIR");
  // The settings' inputs from the command line (a cohort script's trial on one settings file):
  // each replaces the file's value; paths as given (relative to the working folder).
  struct ComakOverrides {
    std::string model, coordinates, external_loads, prefix;
    double start = -1, stop = -1, step = -1, lowpass = -1;
  } ov;
  comak->add_option("--model", ov.model, "replaces model_file")->check(CLI::ExistingFile)->type_name("FILE.osim");
  comak->add_option("--coordinates", ov.coordinates, "replaces coordinates_file (IK .mot/.sto)")
      ->check(CLI::ExistingFile)->type_name("FILE");
  comak->add_option("--external-loads", ov.external_loads, "replaces external_loads_file (ExternalLoads .xml)")
      ->check(CLI::ExistingFile)->type_name("FILE.xml");
  comak->add_option("--start", ov.start, "replaces start_time (s)")->check(CLI::NonNegativeNumber)->type_name("T");
  comak->add_option("--stop", ov.stop, "replaces stop_time (s)")->check(CLI::NonNegativeNumber)->type_name("T");
  comak->add_option("--time-step", ov.step, "replaces time_step (s)")->check(CLI::PositiveNumber)->type_name("DT");
  comak->add_option("--lowpass", ov.lowpass, "replaces lowpass_filter_frequency (Hz; 0: none)")
      ->check(CLI::NonNegativeNumber)->type_name("HZ");
  comak->add_option("--results-prefix", ov.prefix, "replaces results_prefix (COMAK's file names)")->type_name("NAME");
#ifdef RAYCONTACT_GAIT_STUDY
  gait::study::StudyCommand study_command;
  CLI::App* study = gait::study::declare_study(app, study_command);
#else
  CLI::App* study = app.add_subcommand("study", "studies (this build has none: it needs toml++)");
  study->allow_extras();
#endif
  if (const int status = raycontact::support::parse_command_line(app, argc, argv); status >= 0)
    return status;
  if (app.count("--real-knee") && o.real_knee.empty()) o.real_knee = RAYCONTACT_KNEE_DIR;
  const bool frames_given = app.count("--frames") > 0;
  const bool real = !o.real_knee.empty() || comak->parsed();  // a model from a file, not the synthetic knee
  o.vtp = !no_vtp, o.plots = !no_plots;
#ifdef RAYCONTACT_GAIT_STUDY
  if (study->parsed()) {
    std::error_code ec;  // the scripts plan writes name this executable by its absolute path
    const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
    return gait::study::study_main(study_command, ec ? std::string(argv[0]) : self.string());
  }
#else
  if (study->parsed()) {
    std::fprintf(stderr,
                 "raycontact-gait study: this build has no studies: it needs toml++ (apt-get "
                 "install libtomlplusplus-dev, then re-run cmake)\n");
    return 1;
  }
#endif
  try {
#ifndef RAYCONTACT_HAVE_HDF5
    if (h5)
      throw raycontact::Error("--h5: this raycontact-gait was built without HDF5 (apt-get install "
                              "libhdf5-dev, reconfigure)");
#endif
    using clock = std::chrono::steady_clock;
    const auto t_build = clock::now();
#ifdef RAYCONTACT_GAIT_OSIM
    // A model from a file is the library's COMAK problem (raycontact/opensim/comak.hpp); a
    // both-knees settings file is one problem per knee (make_problems).
    std::vector<gait::Problem> problems;
    const auto def = o.paper_contact ? gait::ContactDefinition::paper : gait::ContactDefinition::model;
    if (comak->parsed()) {
      if (!o.real_knee.empty() || app.count("--comak-settings"))
        throw raycontact::Error("comak: the settings file names the model and trial (no --real-knee, --comak-settings)");
      raycontact::opensim::ComakSettings cs = raycontact::opensim::read_comak_settings(o.comak_file);
      if (!ov.model.empty()) cs.model_file = ov.model;
      if (!ov.coordinates.empty()) cs.coordinates_file = ov.coordinates;
      if (!ov.external_loads.empty()) cs.external_loads_file = ov.external_loads;
      if (!ov.prefix.empty()) cs.results_prefix = ov.prefix;
      if (comak->count("--start")) cs.start_time = ov.start;
      if (comak->count("--stop")) cs.stop_time = ov.stop;
      if (comak->count("--time-step")) cs.time_step = ov.step;
      if (comak->count("--lowpass")) cs.lowpass_filter_frequency = ov.lowpass > 0 ? ov.lowpass : -1;
      problems = gait::make_problems(cs, def);
      if (!comak_out.empty()) o.out = comak_out;  // comak FILE --out DIR
      else if (!app.count("--out") && !problems[0].results_directory.empty()) o.out = problems[0].results_directory;
    } else if (!o.real_knee.empty()) {
      // The settings' problem and trial; with --comak-settings none, the shipped settings' trial.
      const auto solve = gait::comak_settings_for(o.real_knee, o.comak_settings);
      problems.push_back(gait::make_problem(o.real_knee + "/lenhart2015.osim", solve,
                                            solve ? *solve : raycontact::opensim::read_comak_settings(
                                                                 gait::shipped_comak_settings(o.real_knee)),
                                            def));
    } else if (!o.comak_settings.empty() && o.comak_settings != "none") {
      throw raycontact::Error("--comak-settings: only with --real-knee");
    }
#else
    if (real || o.paper_contact)
      throw raycontact::Error(
          "--real-knee, comak: this gait was built without pugixml (apt-get install libpugixml-dev)");
#endif
    const double problems_build_s = std::chrono::duration<double>(clock::now() - t_build).count();
    // One knee's cycle and its gait outputs (gait.csv, summary.md, plots, ParaView files) in
    // `dir`: the synthetic knee (problem null) or a problem's.
    auto run_knee = [&](const void* problem_ptr, const std::string& dir) -> gait::CycleResult {
      gait::CycleSettings settings;
      std::string mass_note;  // where the body mass and the stance phase come from (summary)
      int frames = o.frames;
#ifdef RAYCONTACT_GAIT_OSIM
      const auto* problem = static_cast<const gait::Problem*>(problem_ptr);
      std::shared_ptr<const gait::Model> model_ptr =
          problem ? problem->model : std::make_shared<const gait::Model>(gait::make_synthetic_model(o.density));
      const gait::Model& model = *model_ptr;
      gait::SolverOptions sopt = problem ? problem->options : gait::SolverOptions{};
      for (const raycontact::Warning& w : model.warnings)  // also in summary.md, counted
        std::fprintf(stderr, "raycontact-gait: warning [%s]: %s\n", w.code.c_str(), w.message.c_str());
      if (problem) {
        frames = problem->cycle.frames;
        settings = problem->cycle;
        const gait::MeasuredGait& measured = *problem->trial;
        char note[320];
        std::snprintf(note, sizeof note,
                      "trial %.3f-%.3f s of %s (%d frames of the processed kinematics); mass %.2f kg "
                      "(the model's bodies; the ground reaction implies %.2f kg); toe-off at %.1f %%",
                      measured.t0(), measured.t1(), measured.settings_path.c_str(), measured.frames(),
                      measured.mass, measured.grf_mass, measured.toe_off);
        mass_note = note;
      } else {
        settings = gait::normative_cycle(model);
      }
#else
      (void)problem_ptr;
      const gait::Model model = gait::make_synthetic_model(o.density);
      gait::SolverOptions sopt;
      settings = gait::normative_cycle(model);
#endif
      // The model's build time: the problems' (read before any knee is solved), else the
      // synthetic knee's, built just above.
      const double build_s = problem_ptr ? problems_build_s
                                         : std::chrono::duration<double>(clock::now() - t_build).count();
      const double density =
          raycontact::diagnose(model.tf_pair.casting).density_per_mm2;  // reached, triangles/mm^2
      std::filesystem::create_directories(dir);
      if (!o.quiet)
        std::printf(
            "raycontact-gait: %s at %.2f triangles/mm^2 (tibia %zu, patella %zu, femur %zu faces; built in %.2f "
            "s), %d frames\n",
            model.name.c_str(), density, model.tf_pair.casting.face_count(),
            model.pf_pair.casting.face_count(), model.tf_pair.target.face_count(), build_s, frames);

      settings.frames = frames;
      if (!real) settings.frame_dt = gait::use_synthetic_damping(sopt, frames);
      settings.progress = !o.quiet;
      settings.vtp_dir = o.vtp ? dir + "/vtp" : "";
      sopt.analytic_stiffness = !o.fd_stiffness;
      gait::CycleResult cycle = gait::run_cycle(model, sopt, settings);
      gait::write_csv(dir + "/gait.csv", model, cycle);
      if (real) gait::write_coordinates_sto(dir + "/coordinates.sto", model, cycle);
      gait::write_outline(dir + "/plateau_outline.csv", model);
      if (o.vtp) gait::write_pvd(dir + "/knee.pvd", cycle);

      std::string compare;
      if (o.compare_stiffness) {
        gait::SolverOptions fd = sopt;
        fd.analytic_stiffness = !sopt.analytic_stiffness;
        gait::CycleSettings quiet = settings;
        quiet.progress = false;
        quiet.vtp_dir.clear();
        if (!o.quiet)
          std::printf("raycontact-gait: the same cycle with the %s contact Jacobian...\n",
                      fd.analytic_stiffness ? "analytic" : "finite-difference");
        const gait::CycleResult other = gait::run_cycle(model, fd, quiet);
        const gait::CycleResult& an = sopt.analytic_stiffness ? cycle : other;
        const gait::CycleResult& fdr = sopt.analytic_stiffness ? other : cycle;
        std::ostringstream s;
        s << "| contact Jacobian | cycle (s) | contact evaluations | iterations | frames converged "
             "|\n|---|---|---|---|---|\n";
        for (const auto* r : {&an, &fdr})
          s << "| " << (r == &an ? "analytic stiffness" : "forward differences") << " | "
            << r->seconds << " | " << r->evaluations << " | " << r->iterations << " | "
            << r->converged << " / " << r->frames.size() << " |\n";
        s << "\nSpeed-up of the analytic stiffness: " << fdr.seconds / an.seconds
          << "x on the cycle time.\n";
        compare = s.str();
        if (!o.quiet) std::printf("%s", compare.c_str());
      }
      gait::write_summary(dir + "/summary.md", model, cycle, density, build_s, compare, mass_note);
      if (!o.quiet) {
        std::ifstream in(dir + "/summary.md");
        std::cout << in.rdbuf();
      }
      if (o.plots) {
        const std::string plot_problem = raycontact::support::run_plot_script(
            std::string(RAYCONTACT_GAIT_SOURCE_DIR) + "/plot_gait.py", dir);
        if (!plot_problem.empty()) std::fprintf(stderr, "raycontact-gait: %s\n", plot_problem.c_str());
      }
      return cycle;
    };

    std::vector<gait::CycleResult> cycles;
    bool all_converged = true;
#ifdef RAYCONTACT_GAIT_OSIM
    if (problems.empty()) {
      cycles.push_back(run_knee(nullptr, o.out));
    } else {
      // Both knees: each knee's gait outputs in DIR/knee_S, COMAK's tables (both knees' columns)
      // and the joint mechanics (every contact of the model) in DIR.
      for (gait::Problem& p : problems) {
        if (frames_given) gait::set_frames(p, o.frames);
        cycles.push_back(run_knee(&p, problems.size() > 1 ? o.out + "/knee_" + p.leg->side : o.out));
      }
      gait::write_comak_outputs(o.out, problems, cycles);
      // The contacts along the solution, as JAM's JointMechanicsTool reports them after COMAK.
      if (jm_sides != "none") {
        raycontact::opensim::JointMechanicsOptions jo;
        jo.target_side = jm_sides == "both";
        const raycontact::opensim::JointMechanics jm = gait::solution_joint_mechanics(problems, cycles, jo);
        raycontact::opensim::write_table(o.out + "/joint_mechanics.sto", jm, false);
        raycontact::opensim::write_table(o.out + "/joint_mechanics.csv", jm, true);
        if (h5) {
#ifdef RAYCONTACT_HAVE_HDF5  // (refused before the run without HDF5)
          // COMAK's convergence per frame, as JAM's files carry it (both knees: a frame converged
          // where both did, the larger residual, the iterations summed); the residual is ours (the
          // largest generalized-force imbalance in N, moments over the solver's 5 cm lever), not
          // COMAK's udot error.
          raycontact::opensim::ComakConvergence cc;
          for (std::size_t f = 0; f < cycles[0].frames.size(); ++f) {
            bool converged = true;
            double iterations = 0, residual = 0;
            for (const gait::CycleResult& c : cycles) {
              converged = converged && c.frames[f].diag.converged;
              iterations += double(c.frames[f].diag.iterations);
              residual = std::max(residual, c.frames[f].diag.residual);
            }
            cc.time.push_back(cycles[0].frames[f].input.time_s);
            cc.converged.push_back(converged ? 1.0 : 0.0);
            cc.iterations.push_back(iterations);
            cc.max_residual.push_back(residual);
          }
          raycontact::opensim::write_jam_h5(o.out + "/joint_mechanics.h5", jm, {}, &cc);
#endif
        }
        for (const raycontact::Warning& w : jm.warnings)
          std::fprintf(stderr, "raycontact-gait: joint mechanics: warning [%s] (%zu): %s\n", w.code.c_str(),
                       w.count, w.message.c_str());
      }
      for (std::size_t k = 0; k < problems.size(); ++k)
        for (const std::string& f : gait::unconverged_frames(cycles[k]))
          std::fprintf(stderr, "raycontact-gait: %s%s\n",
                       problems.size() > 1 ? ("knee " + problems[k].leg->side + ": ").c_str() : "", f.c_str());
    }
#else
    (void)frames_given, (void)jm_sides, (void)h5;
    cycles.push_back(run_knee(nullptr, o.out));
#endif
    for (const gait::CycleResult& c : cycles) all_converged = all_converged && c.converged == int(c.frames.size());
    return all_converged ? 0 : 3;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "raycontact-gait: %s\n", e.what());
    return 1;
  }
}
