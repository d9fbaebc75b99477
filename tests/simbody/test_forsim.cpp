// simbody::run_forsim (issue 28 item 3): JAM's passive flexion forward simulation of the Lenhart
// model on Simbody, against JAM's own result (ForsimTool, opensim-jam fb77705; shipped in
// data/lenhart2015/forsim/passive_flexion, every 5th report).
#include <doctest/doctest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <raycontact/opensim.hpp>
#include <raycontact/simbody/forsim.hpp>

namespace os = raycontact::opensim;
namespace rs = raycontact::simbody;

namespace {
const std::string kKnee = RAYCONTACT_KNEE_DIR;
}

TEST_CASE("forsim: JAM's passive flexion on Simbody, the knee's secondary coordinates against JAM's") {
  os::ForsimSettings s = os::read_forsim_settings(kKnee + "/forsim/passive_flexion/forsim_settings.xml");
  CHECK(s.unconstrained_coordinates.size() == 11);
  CHECK(s.constant_muscle_control == doctest::Approx(0.02));
  const os::Model m = os::read_model(kKnee + "/lenhart2015.osim");
  const char* env = std::getenv("RAYCONTACT_FORSIM_STOP");
  const double stop = env ? std::atof(env) : 0.2;  // the first 0.2 s by default (ctest)
  const rs::ForsimResult r = rs::run_forsim(m, s, stop);
  const os::Table jam = os::read_table(kKnee + "/forsim/passive_flexion/passive_flexion_states.sto");
  std::printf("forsim: %zu reports to t = %.2f s, %ld steps, %ld contact evaluations, %.1f s\n", r.time.size(),
              r.time.back(), r.steps, r.contact_evaluations, r.seconds);
  for (const std::string& n : r.notes) std::printf("  note: %s\n", n.c_str());
  if (std::getenv("RAYCONTACT_FORSIM_DEBUG")) {
    const int pf = m.coordinate("pf_flex_r");
    for (std::size_t k = 0; k < r.time.size(); ++k)
    {
      auto mi = [&](const char* n) { for (std::size_t i = 0; i < m.muscles.size(); ++i) if (m.muscles[i].name == n) return i; return std::size_t(0); };
      auto li = [&](const char* n) { for (std::size_t i = 0; i < m.ligaments.size(); ++i) if (m.ligaments[i].name == n) return i; return std::size_t(0); };
      std::printf("t %.3f pf_flex %.5f u %.5f | recfem %.3f vaslat %.3f vasmed %.3f vasint %.3f PT1 %.3f | contacts %.1f %.1f\n", r.time[k], r.q[k][std::size_t(pf)],
                  r.u[k][std::size_t(pf)], r.muscle_force[k][mi("recfem_r")], r.muscle_force[k][mi("vaslat_r")], r.muscle_force[k][mi("vasmed_r")],
                  r.muscle_force[k][mi("vasint_r")], r.ligament_force[k][li("PT1")], r.contact_force[k][0].norm(),
                  r.contact_force[k].size() > 1 ? r.contact_force[k][1].norm() : 0.0);
    }

  }
  for (std::size_t c = 0; c < m.coordinates.size(); ++c) {
    const os::Coordinate& co = m.coordinates[c];
    const std::string p = "/jointset/" + m.joints[std::size_t(co.joint)].name + "/" + co.name + "/value";
    const std::size_t jc = jam.find(p);
    if (jc == os::Table::npos) continue;
    if (co.name.rfind("knee_", 0) != 0 && co.name.rfind("pf_", 0) != 0) continue;
    if (co.name.back() != 'r') continue;
    double worst = 0, sum = 0;
    int n = 0;
    for (std::size_t k = 0; k < r.time.size(); ++k) {
      // JAM's reports shipped: every 0.05 s (its rows); compare there only.
      std::size_t row = jam.rows.size();
      for (std::size_t j = 0; j < jam.rows.size(); ++j)
        if (std::abs(jam.rows[j][0] - r.time[k]) < 1e-9) row = j;
      if (row == jam.rows.size()) continue;
      const double d = r.q[k][c] - jam.rows[row][jc];
      worst = std::max(worst, std::abs(d));
      sum += d * d;
      ++n;
    }
    const double scale = co.rotational() ? 180 / raycontact::pi<double> : 1e3;
    const double rms = n ? std::sqrt(sum / n) * scale : 0.0;
    std::printf("  %-12s at t = %.2f ours %9.4f JAM %9.4f; over %d JAM reports RMS %.3f, worst %.3f %s\n", co.name.c_str(),
                r.time.back(), r.q.back()[c] * scale, jam.at(jc, r.time.back()) * scale, n, rms, worst * scale,
                co.rotational() ? "deg" : "mm");
    CHECK(rms < 1.0);  // issue 28: within 1 deg and 1 mm RMS of JAM's
  }
}

TEST_CASE("forsim: settings it does not run are refused by name, bad files by the file") {
  const std::string dir = kKnee + "/forsim/passive_flexion/";
  const os::ForsimSettings good = os::read_forsim_settings(dir + "forsim_settings.xml");
  const os::Model m = os::read_model(kKnee + "/lenhart2015.osim");
  auto refused = [&](os::ForsimSettings s, const char* what) {
    CHECK_THROWS_WITH(rs::run_forsim(m, s, 0.01), doctest::Contains(what));
  };
  {
    os::ForsimSettings s = good;
    s.actuator_input_file = (std::filesystem::temp_directory_path() / "raycontact_forsim_inputs.sto").string();
    std::ofstream(s.actuator_input_file) << "inputs\nendheader\ntime\tkneecap_r_force\n0\t0\n1\t10\n";
    refused(s, "column kneecap_r_force is not MUSCLE_control, MUSCLE_activation or MUSCLE_force");
    // A muscle the model itself runs with a rigid tendon and no activation dynamics takes the
    // file's control: at the start (the model's default pose, at rest) its force is the rigid-tendon
    // muscle's at that control.
    os::Model rigid = m;
    const int vm = [&] { for (std::size_t i = 0; i < rigid.muscles.size(); ++i) if (rigid.muscles[i].name == "vasmed_r") return int(i); return -1; }();
    REQUIRE(vm >= 0);
    os::Muscle& mu = rigid.muscles[std::size_t(vm)];
    mu.ignore_tendon_compliance = mu.ignore_activation_dynamics = true;
    std::ofstream(s.actuator_input_file) << "inputs\nendheader\ntime\tvasmed_r_control\n0\t0.5\n1\t0.5\n";
    const rs::ForsimResult r = rs::run_forsim(rigid, s, 0.01);
    const auto x = os::body_poses(rigid, rigid.default_coordinates());
    const double expected =
        os::rigid_tendon_force(mu, os::millard_curves(mu), 0.5, os::path_length(rigid, x, mu.path), 0.0).tendon_force;
    CHECK(r.muscle_force[0][std::size_t(vm)] == doctest::Approx(expected).epsilon(1e-9));
    CHECK(expected > 100);  // half activation: the active force, not the 2 % default
  }
  {
    os::ForsimSettings s = good;
    s.ignore_tendon_compliance = false;
    refused(s, "set ignore_tendon_compliance and ignore_activation_dynamics to true");
  }
  {
    os::ForsimSettings s = good;
    s.constant_muscle_control = -1;
    refused(s, "no constant_muscle_control and no actuator_input_file");
  }
  {
    os::ForsimSettings s = good;
    s.unconstrained_coordinates.push_back("/jointset/knee_r/knee_wobble_r");
    refused(s, "unconstrained coordinate /jointset/knee_r/knee_wobble_r is not a coordinate");
  }
  {
    os::ForsimSettings s = good;
    s.prescribed_coordinates_file.clear();
    CHECK_THROWS_WITH(rs::run_forsim(m, s), doctest::Contains("no time range"));
  }
  {  // JAM's isometric extension: its muscle inputs need what ForsimTool actually runs
    os::ForsimSettings s = os::read_forsim_settings(kKnee + "/forsim/isometric_extension/forsim_settings.xml");
    CHECK_THROWS_WITH(rs::run_forsim(m, s, 0.01), doctest::Contains("with the model's tendon compliance"));
    s.actuator_input_file = (std::filesystem::temp_directory_path() / "raycontact_forsim_force.sto").string();
    std::ofstream(s.actuator_input_file) << "inputs\nendheader\ntime\tvasint_r_force\n0\t0\n1\t10\n";
    CHECK_THROWS_WITH(rs::run_forsim(m, s, 0.01), doctest::Contains("drops MUSCLE_force overrides"));
  }
  const std::string tmp = std::string(RAYCONTACT_KNEE_DIR) + "/../../build-forsim-test-does-not-exist.xml";
  CHECK_THROWS_WITH(os::read_forsim_settings(tmp), doctest::Contains("cannot open"));
  const std::string other = kKnee + "/comak/comak_settings.xml";  // another tool's file
  CHECK_THROWS_WITH(os::read_forsim_settings(other), doctest::Contains("is this a ForsimTool settings file"));
}
