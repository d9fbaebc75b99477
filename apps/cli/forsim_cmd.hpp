#pragma once
// `raycontact forsim SETTINGS.xml`: OpenSim JAM's ForsimTool settings run on Simbody
// (raycontact/simbody/forsim.hpp), writing ForsimTool's states file and the ForceReporter columns
// of what was applied.
#include <cstdio>
#include <filesystem>
#include <string>

#include <raycontact/opensim/model.hpp>
#include <raycontact/simbody/forsim.hpp>

namespace cli_forsim {

/// Runs the settings' simulation (to `stop` if > 0) and writes DIR/BASENAME_states.sto and
/// DIR/BASENAME_ForceReporter_forces.sto (DIR: `out`, else the settings' results_directory).
inline int run(const std::string& settings, const std::string& out, double stop, bool quiet, bool contact_cache = true,
               unsigned threads = 1) {
  const raycontact::opensim::ForsimSettings s = raycontact::opensim::read_forsim_settings(settings);
  const raycontact::opensim::Model m = raycontact::opensim::read_model(s.model_file);
  const std::string dir = !out.empty() ? out : !s.results_directory.empty() ? s.results_directory : "results";
  std::filesystem::create_directories(dir);
  const raycontact::simbody::ForsimResult r = raycontact::simbody::run_forsim(m, s, stop, contact_cache, threads);
  const std::string base = dir + "/" + s.results_file_basename;
  raycontact::simbody::write_forsim_states(base + "_states.sto", m, r);
  raycontact::simbody::write_forsim_forces(base + "_ForceReporter_forces.sto", m, r);
  if (!quiet) {
    std::printf("forsim: %zu reports, t = %.3f to %.3f s, %ld integrator steps, %ld contact evaluations "
                "(%.3f ms each, cache %s), %.1f s\n",
                r.time.size(), r.time.front(), r.time.back(), r.steps, r.contact_evaluations,
                r.contact_evaluations ? 1e3 * r.contact_seconds / double(r.contact_evaluations) : 0.0,
                contact_cache ? "on" : "off", r.seconds);
    std::printf("  integrator: %ld steps attempted (%ld error-test failures), %ld Newton iterations, %ld "
                "realizations\n",
                r.steps_attempted, r.error_test_failures, r.newton_iterations, r.realizations);
    for (const std::string& n : r.notes) std::printf("  note: %s\n", n.c_str());
    std::printf("wrote %s_states.sto and %s_ForceReporter_forces.sto\n", base.c_str(), base.c_str());
  }
  return 0;
}

}  // namespace cli_forsim
