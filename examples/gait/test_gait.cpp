// Model-level tests of the gait example (examples/gait): ligament law, joint transforms, the
// generalized-force mapping, equilibrium at a few frames, reproducibility; with pugixml, the
// .osim and .sto readers on the shipped Lenhart model. Target gait_tests, registered with ctest.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include <cmath>

#include "normative.hpp"
#include "output.hpp"
#include "solver.hpp"
#include "synthetic_model.hpp"

using namespace gait;

namespace {
constexpr double kPi = 3.14159265358979323846;
}

TEST_CASE(
    "Blankevoort law: values, zero in compression, value and slope continuous at the transition") {
  const Blankevoort b{2000, 0.03, 0.06, 0.003};
  CHECK(blankevoort_force(b, -0.01) == 0);
  CHECK(blankevoort_force(b, 0) == 0);
  CHECK(blankevoort_force(b, 0.03) ==
        doctest::Approx(2000 * 0.03 * 0.03 / (2 * 0.06)));  // toe: k e^2 / (2 e_t)
  CHECK(blankevoort_force(b, 0.10) ==
        doctest::Approx(2000 * (0.10 - 0.03)));  // linear: k (e - e_t / 2)
  const double e = 1e-9;
  CHECK(blankevoort_force(b, 0.06 - e) ==
        doctest::Approx(blankevoort_force(b, 0.06 + e)).epsilon(1e-7));
  CHECK(blankevoort_slope(b, 0.06 - e) ==
        doctest::Approx(blankevoort_slope(b, 0.06 + e)).epsilon(1e-7));
  CHECK(blankevoort_slope(b, 0.06) == doctest::Approx(2000));
  for (double s : {0.01, 0.05, 0.08}) {  // slope = derivative of the force
    const double h = 1e-7;
    CHECK(blankevoort_slope(b, s) ==
          doctest::Approx((blankevoort_force(b, s + h) - blankevoort_force(b, s - h)) / (2 * h))
              .epsilon(1e-5));
  }
  // Damping acts only while stretched and lengthening.
  CHECK(blankevoort_force(b, 0.05, 0.5) ==
        doctest::Approx(blankevoort_force(b, 0.05) + 0.003 * 2000 * 0.5));
  CHECK(blankevoort_force(b, 0.05, -0.5) == doctest::Approx(blankevoort_force(b, 0.05)));
  CHECK(blankevoort_force(b, -0.05, 0.5) == 0);
}

TEST_CASE(
    "custom joint: hand-computed transforms (flexion about -z, then adduction, then rotation)") {
  Vec6 q = Vec6::Zero();
  q[0] = kPi / 2;  // 90 degrees of flexion: the shank (-y) points posterior (-x)
  Pose p = custom_joint(q);
  CHECK((p * Vec3(0, -0.1, 0) - Vec3(-0.1, 0, 0)).norm() < 1e-12);
  q = Vec6::Zero();
  q[1] = 10 * kPi / 180;  // adduction of the right knee: the distal tibia moves medially (-z)
  p = custom_joint(q);
  CHECK((p * Vec3(0, -0.4, 0) - Vec3(0, -0.4 * std::cos(q[1]), -0.4 * std::sin(q[1]))).norm() <
        1e-12);
  q << kPi / 2, kPi / 2, 0, 0.001, 0.002,
      0.003;  // R = Rz(-90) Rx(90): y -> z -> z; plus translation
  p = custom_joint(q, Vec3(0.05, 0, 0));
  CHECK((p * Vec3(0, 1, 0) - Vec3(0.051, 0.002, 1.003)).norm() < 1e-12);
  q << 0, 0, kPi / 2, 0, 0, 0;  // internal rotation about y: anterior (+x) turns toward -z (medial)
  p = custom_joint(q);
  CHECK((p * Vec3(1, 0, 0) - Vec3(0, 0, -1)).norm() < 1e-12);
}

TEST_CASE("joint twists (analytic) and path gradients equal finite differences") {
  Vec6 q;
  q << 0.4, 0.05, -0.1, 0.002, -0.001, 0.003;
  const Vec3 off(0.05, 0.01, 0);
  const Mat6x6 j = joint_twists(q, off);
  const Vec3 xb(0.01, -0.03, 0.02);
  for (int i = 0; i < 6; ++i) {
    Vec6 a = q, b = q;
    a[i] += 1e-6;
    b[i] -= 1e-6;
    const Vec3 fd = (custom_joint(a, off) * xb - custom_joint(b, off) * xb) / 2e-6;
    const Vec3 x = custom_joint(q, off) * xb;
    CHECK((j.col(i).head<3>() + j.col(i).tail<3>().cross(x) - fd).norm() < 1e-8);
  }
  const Model m = make_synthetic_model(0.3);
  Coordinates c;
  c.tf = q;
  c.pf << 0.2, 0.01, 0.02, -0.001, -0.004, 0.001;
  for (const auto& g : m.ligaments) {
    const Vec12 grad = path_gradient(kinematics(m, c), g.path);
    for (int i = 0; i < 12; ++i) {
      Coordinates a = c, b = c;
      (i < 6 ? a.tf[i] : a.pf[i - 6]) += 1e-7;
      (i < 6 ? b.tf[i] : b.pf[i - 6]) -= 1e-7;
      const double fd = (path_length(m.poses(a), g.path) - path_length(m.poses(b), g.path)) / 2e-7;
      CHECK(grad[i] == doctest::Approx(fd).epsilon(1e-5).scale(1e-3));
    }
  }
}

TEST_CASE("normative gait curves: periodic, double-humped stance load, swing unloaded") {
  CHECK(normative_frame(0).flexion_deg == doctest::Approx(normative_frame(100).flexion_deg));
  CHECK(normative_frame(13).grf_vertical_bw > 1.05);
  CHECK(normative_frame(48).grf_vertical_bw > 1.05);
  CHECK(normative_frame(30).grf_vertical_bw < normative_frame(13).grf_vertical_bw - 0.2);
  CHECK(normative_frame(80).grf_vertical_bw == 0);
  CHECK(normative_frame(72).flexion_deg > 55);
}

TEST_CASE(
    "equilibrium at a few frames: residuals below tolerance, forces on the tibia balance as "
    "vectors") {
  // The solver balances generalized forces; here the tibia's translational balance is rebuilt
  // independently from force vectors (contact resultant + tensions along the path segments +
  // the external force), so a wrong path gradient or joint mapping would show. Tolerance: the
  // solver's 1 N per row, times sqrt(3) for the vector norm.
  const Model m = make_synthetic_model(2.6);
  CycleSettings cs;
  cs.frames = 5;  // 0, 25, 50, 75, 100 % of the cycle
  cs.progress = false;
  const CycleResult c = run_cycle(m, SolverOptions{}, cs);
  REQUIRE(c.frames.size() == 5);
  for (const FrameResult& f : c.frames) {
    INFO("frame at " << f.input.percent << " %");
    CHECK(f.diag.converged);
    CHECK(f.diag.residual <= 1.0);
    const auto poses = m.poses(f.q);
    Vec3 sum(f.state.tf.total.force.x, f.state.tf.total.force.y, f.state.tf.total.force.z);
    auto add_path = [&](const std::vector<PathPoint>& path, double tension) {
      for (std::size_t k = 0; k + 1 < path.size(); ++k) {
        const Vec3 u = (world(poses, path[k + 1]) - world(poses, path[k])).normalized();
        if (path[k].body == tibia) sum += tension * u;
        if (path[k + 1].body == tibia) sum -= tension * u;
      }
    };
    for (std::size_t i = 0; i < m.ligaments.size(); ++i)
      add_path(m.ligaments[i].path, f.state.ligament_force[i]);
    for (std::size_t i = 0; i < m.muscles.size(); ++i)
      add_path(m.muscles[i].path, f.state.muscle_force[i]);
    sum += external_load(f.input, m.body_mass).tail<3>();
    CHECK(sum.norm() < 1.0 * std::sqrt(3.0));
    // Loads the paper's model sees: the TF contact carries the stance load.
    if (f.input.percent > 1 && f.input.percent < 55)
      CHECK(magnitude(f.state.tf.total.force) > f.input.grf_vertical_bw * c.body_weight);
  }
}

TEST_CASE(
    "the cycle is reproducible: same output twice, analytic and finite-difference Jacobians "
    "agree") {
  const Model m = make_synthetic_model(1.0);
  CycleSettings cs;
  cs.frames = 4;
  cs.progress = false;
  const CycleResult a = run_cycle(m, SolverOptions{}, cs), b = run_cycle(m, SolverOptions{}, cs);
  SolverOptions fd;
  fd.analytic_stiffness = false;
  const CycleResult c = run_cycle(m, fd, cs);
  for (std::size_t i = 0; i < a.frames.size(); ++i) {
    CHECK(a.frames[i].q.tf == b.frames[i].q.tf);
    CHECK(a.frames[i].q.pf == b.frames[i].q.pf);
    CHECK(a.frames[i].state.tf.total.force.y == b.frames[i].state.tf.total.force.y);
    // Both Jacobians lead to the same equilibrium (to the solver tolerance: 1 N on forces of
    // ~1000 N; coordinates to 0.05 mm).
    CHECK(std::abs(magnitude(a.frames[i].state.tf.total.force) -
                   magnitude(c.frames[i].state.tf.total.force)) < 5.0);
    CHECK((a.frames[i].q.tf.tail<3>() - c.frames[i].q.tf.tail<3>()).norm() < 5e-5);
  }
}

#ifdef RAYCONTACT_GAIT_OSIM
#include <fstream>

#include "helpers.hpp"
#include "opensim_model.hpp"

namespace {
std::string write_tmp(const std::string& name, const std::string& text) {
  const std::string p = test::tmp(name);
  std::ofstream(p) << text;
  return p;
}
}  // namespace

TEST_CASE(
    "OpenSim files: missing, truncated or malformed files fail with a message naming the file") {
  CHECK(test::error_of([] {
          (void)read_table("/nonexistent/x.sto");
        }).find("/nonexistent/x.sto: cannot open") != std::string::npos);
  const std::string head = "Coordinates\nversion=1\nendheader\ntime\ta\tb\n";
  const std::string trunc = write_tmp("trunc.sto", head + "0 1 2\n0.1 1\n");
  CHECK(test::error_of([&] {
          (void)read_table(trunc);
        }).find("trunc.sto:6: 2 values for 3 columns (truncated?)") != std::string::npos);
  const std::string bad = write_tmp("bad.sto", head + "0 1 2\n0.1 1 nan\n");
  CHECK(test::error_of([&] { (void)read_table(bad); }).find("bad.sto:6: not a finite number") !=
        std::string::npos);
  const std::string nohead = write_tmp("nohead.sto", "time a\n0 1\n");
  CHECK(test::error_of([&] { (void)read_table(nohead); }).find("no 'endheader'") !=
        std::string::npos);
  const std::string back = write_tmp("back.sto", head + "0.1 1 2\n0.1 1 2\n");
  CHECK(test::error_of([&] { (void)read_table(back); }).find("time does not increase") !=
        std::string::npos);
  const Table ok = read_table(write_tmp("ok.sto", head + "0 1 2\n1 3 6\n"));
  CHECK(ok.at(ok.column("b"), 0.5) == doctest::Approx(4));
  CHECK(test::error_of([&] { (void)ok.column("c"); }).find("no column 'c'") != std::string::npos);

  CHECK(test::error_of([] {
          (void)read_osim_soft_tissue("/nonexistent/m.osim");
        }).find("/nonexistent/m.osim: cannot open") != std::string::npos);
  const std::string broken =
      write_tmp("broken.osim", "<OpenSimDocument><Model><ForceSet><objects>");
  CHECK(test::error_of([&] {
          (void)read_osim_soft_tissue(broken);
        }).find("broken.osim: XML error") != std::string::npos);
  const std::string empty = write_tmp("empty.osim", "<OpenSimDocument><Model/></OpenSimDocument>");
  CHECK(test::error_of([&] {
          (void)read_osim_soft_tissue(empty);
        }).find("no Blankevoort1991Ligament") != std::string::npos);
}

TEST_CASE(
    "Lenhart model from the .osim: ligaments, knee muscles, frames through the fixed joints") {
  REQUIRE_KNEE();
  const OsimSoftTissue st = read_osim_soft_tissue(test::knee_dir() + "/lenhart2015.osim");
  CHECK(st.ligaments.size() == 76);
  CHECK(st.muscles.size() >= 10);
  const Coordinates zero;
  Model m;
  m.patella_offset = kLenhartPatellaOffset;
  const Kinematics k = kinematics(m, zero);
  const auto& poses = k.poses;
  // Model pose strains are the model's reference strains: within the Lenhart ranges.
  for (const auto& g : st.ligaments) {
    INFO(g.name);
    CHECK(ligament_strain(g, poses) > -0.2);
    CHECK(ligament_strain(g, poses) < 0.1);
  }
  for (const auto& mu : st.muscles) {
    const double dl = path_gradient(k, mu.path)[0];  // d length / d flexion
    INFO(mu.name << " dL/dflex " << dl);
    if (mu.name.rfind("vas", 0) == 0) CHECK(dl == 0);  // vasti end on the patella
    if (mu.name.rfind("sem", 0) == 0 || mu.name.rfind("bf", 0) == 0 || mu.name.rfind("gas", 0) == 0)
      CHECK(dl < -0.005);  // knee flexors: > 5 mm moment arm (the gastrocnemii through their
                           // condylar wrap)
  }
}
#endif
