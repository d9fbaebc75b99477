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
const std::string kJamResources = std::string(RAYCONTACT_KNEE_DIR) + "/../jam-resources";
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
  for (std::size_t c = 0; c < m.coordinates.size(); ++c) {
    const os::Coordinate& co = m.coordinates[c];
    const std::string p = m.coordinate_path(co) + "/value";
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

TEST_CASE("forsim: contact evaluations on two threads and without the cache give the same bits") {
  const os::ForsimSettings s = os::read_forsim_settings(kKnee + "/forsim/passive_flexion/forsim_settings.xml");
  const os::Model m = os::read_model(kKnee + "/lenhart2015.osim");
  const rs::ForsimResult one = rs::run_forsim(m, s, 0.05);
  const rs::ForsimResult two = rs::run_forsim(m, s, 0.05, true, 2);
  const rs::ForsimResult cold = rs::run_forsim(m, s, 0.05, false);
  REQUIRE(one.q.size() == two.q.size());
  REQUIRE(one.q.size() == cold.q.size());
  CHECK(one.steps == two.steps);
  CHECK(one.steps == cold.steps);
  for (std::size_t k = 0; k < one.q.size(); ++k) {
    CHECK(one.q[k] == two.q[k]);
    CHECK(one.q[k] == cold.q[k]);
    for (std::size_t c = 0; c < one.contact_force[k].size(); ++c) CHECK(one.contact_force[k][c] == two.contact_force[k][c]);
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
  {  // compliant tendons need the damped Millard model (the undamped one inverts f_V: not modelled)
    os::ForsimSettings s = good;
    s.ignore_tendon_compliance = false;
    os::Model undamped = m;
    undamped.muscles[0].fiber_damping = 0;
    CHECK_THROWS_WITH(rs::run_forsim(undamped, s, 0.01), doctest::Contains("needs fiber_damping > 0"));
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
  {  // JAM's isometric extension: its listed muscles keep the model's compliant tendons and
     // activation dynamics, and the dropped force override is noted (ctest cli_forsim_isometric
     // runs the whole example against JAM's result)
    const os::ForsimSettings s = os::read_forsim_settings(kKnee + "/forsim/isometric_extension/forsim_settings.xml");
    const rs::ForsimResult r = rs::run_forsim(m, s, 0.01);
    bool noted = false;
    for (const std::string& n : r.notes) noted = noted || n.find("drops MUSCLE_force overrides") != std::string::npos;
    CHECK(noted);
    int compliant = 0;
    for (std::size_t i = 0; i < m.muscles.size(); ++i) compliant += std::isnan(r.muscle_fiber_length[0][i]) ? 0 : 1;
    CHECK(compliant == 3);  // vasmed_r, vaslat_r, vasint_r
  }
  const std::string tmp = std::string(RAYCONTACT_KNEE_DIR) + "/../../build-forsim-test-does-not-exist.xml";
  CHECK_THROWS_WITH(os::read_forsim_settings(tmp), doctest::Contains("cannot open"));
  const std::string other = kKnee + "/comak/comak_settings.xml";  // another tool's file
  CHECK_THROWS_WITH(os::read_forsim_settings(other), doctest::Contains("is this a ForsimTool settings file"));
}

TEST_CASE("dynamic MRI: JAM's three loading conditions simulated on the Lenhart model against the measurement") {
  // Issue 28 item 4. The measurement (jam-resources, data/jam-resources/dynamic_mri): the
  // Lenhart model's own subject's femur, tibia and patella poses over one 0.5 Hz flexion-extension
  // cycle (60 frames) under passive, inertial and elastic loading, in the frames of the model's
  // bone meshes, so knee_r and pf_r's own spatial transforms give the measured coordinates. The
  // simulation: JAM's set-up (data/lenhart2015/forsim/dynamic_mri, make_inputs.py), 5 s, compared
  // over its second cycle (3-5 s) at the measured frames' flexion angles, flexing frames against
  // the flexing half and extending against the extending half; frames outside the simulated
  // 5-45 deg are counted and left out. Bounds: the joints reach every measured pose (residual
  // 1e-9), and each coordinate's RMS within the regression bounds below (README: the numbers).
  const os::Model m = os::read_model(kKnee + "/lenhart2015.osim");
  const std::vector<std::string> secondary = {"knee_add_r", "knee_rot_r", "knee_tx_r", "knee_ty_r",
                                              "knee_tz_r",  "pf_flex_r",  "pf_rot_r",  "pf_tilt_r",
                                              "pf_tx_r",    "pf_ty_r",    "pf_tz_r"};
  const int flex = m.coordinate("knee_flex_r");
  REQUIRE(flex >= 0);
  std::ofstream csv("dynamic_mri_comparison.csv");
  csv << "condition,frame,knee_flex_r,phase";
  for (const std::string& c : secondary) csv << "," << c << "_measured," << c << "_simulated";
  csv << "\n";
  for (const std::string cond : {"passive", "inertia", "elastic"}) {
    const os::ForsimSettings s =
        os::read_forsim_settings(kKnee + "/forsim/dynamic_mri/" + cond + "_forsim_settings.xml");
    const rs::ForsimResult r = rs::run_forsim(m, s);
    const os::BodyTransforms bt =
        os::read_body_transforms(kJamResources + "/dynamic_mri/" + cond + "_body_transformations.sto");
    const os::MeasuredJoint mtf = os::transform_coordinates(m, bt, "knee_r");
    const os::MeasuredJoint mpf = os::transform_coordinates(m, bt, "pf_r");
    CHECK(mtf.worst_residual < 1e-9);
    CHECK(mpf.worst_residual < 1e-9);
    const auto& tf = mtf.q;
    const auto& pf = mpf.q;
    // The elastic trial's patella poses jump by up to 158 deg between frames (9 of 60 frames over 20:
    // a tracking failure in the shipped measurement, not a motion): its patella is reported as
    // unusable and left out; the other trials' bones and every tibia turn by < 7 deg a frame.
    CHECK(mtf.jumps.empty());
    const bool pf_usable = mpf.jumps.empty();
    CHECK(pf_usable == (cond != "elastic"));
    if (!pf_usable)
      std::printf("dynamic MRI, %s: the measured patella jumps by up to %.0f deg between frames at %zu of 60 frames "
                  "(a tracking failure): patellofemoral coordinates not compared\n",
                  cond.c_str(), mpf.largest_step_degrees, mpf.jumps.size());
    const std::size_t n = bt.time.size();
    REQUIRE(n == 60);
    std::vector<double> sum(secondary.size(), 0.0), bias(secondary.size(), 0.0);
    int matched = 0;
    double lo = 1e9, hi = -1e9;
    for (std::size_t i = 0; i < n; ++i) {
      const double theta = tf[i][std::size_t(flex)];
      lo = std::min(lo, theta), hi = std::max(hi, theta);
      const bool flexing = tf[(i + 1) % n][std::size_t(flex)] > tf[(i + n - 1) % n][std::size_t(flex)];
      // the simulated half cycle of the same direction: flexing 3-4 s, extending 4-5 s
      const double t0 = flexing ? 3.0 : 4.0, t1 = t0 + 1.0;
      std::size_t k = 0;
      double w = -1;
      for (std::size_t j = 0; j + 1 < r.time.size(); ++j) {
        if (r.time[j] < t0 - 1e-9 || r.time[j + 1] > t1 + 1e-9) continue;
        const double a = r.q[j][std::size_t(flex)], b = r.q[j + 1][std::size_t(flex)];
        if ((theta - a) * (theta - b) <= 0 && a != b) {
          k = j, w = (theta - a) / (b - a);
          break;
        }
      }
      if (w < 0) continue;  // outside the simulated range
      ++matched;
      csv << cond << "," << i + 1 << "," << theta * 180 / raycontact::pi<double> << ","
          << (flexing ? "flexing" : "extending");
      for (std::size_t c = 0; c < secondary.size(); ++c) {
        const auto ci = std::size_t(m.coordinate(secondary[c]));
        const double sim = (1 - w) * r.q[k][ci] + w * r.q[k + 1][ci];
        const double meas = (secondary[c].rfind("pf_", 0) == 0 ? pf : tf)[i][ci];
        const double scale = m.coordinates[ci].rotational() ? 180 / raycontact::pi<double> : 1e3;
        sum[c] += (sim - meas) * (sim - meas) * scale * scale;
        bias[c] += (sim - meas) * scale;
        csv << "," << meas * scale << "," << sim * scale;
      }
      csv << "\n";
    }
    std::printf("dynamic MRI, %s: %d of %zu measured frames within the simulated flexion (measured %.1f-%.1f deg), "
                "forsim %.1f s (%ld steps); RMS simulated - measured:\n ",
                cond.c_str(), matched, n, lo * 180 / raycontact::pi<double>, hi * 180 / raycontact::pi<double>,
                r.seconds, r.steps);
    REQUIRE(matched >= 30);
    for (std::size_t c = 0; c < secondary.size(); ++c) {
      if (!pf_usable && secondary[c].rfind("pf_", 0) == 0) continue;
      const double rms = std::sqrt(sum[c] / matched);
      std::printf(" %s %.2f (mean %+.2f)", secondary[c].c_str(), rms, bias[c] / matched);
      // Regression bounds over the printed numbers, not published errors: 5 deg / 5 mm for the
      // tibia; 8 deg / 12 mm for the patella, which rides 6-10 mm lower and more posterior than
      // measured (JAM's own passive-flexion result puts it there too: the model, not the
      // simulator) and, in the loaded trials, lacks the quadriceps the subject contracted
      // (a forward simulation at 2 % control; JAM's script solves those trials with COMAK).
      const bool patella = secondary[c].rfind("pf_", 0) == 0;
      CHECK(rms < (secondary[c] == "pf_tx_r" || secondary[c] == "pf_ty_r" ? 12.0 : patella ? 8.0 : 5.0));
    }
    std::printf(" (deg, mm)\n");
  }
}
