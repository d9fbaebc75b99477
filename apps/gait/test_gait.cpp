// Model-level tests of the gait example (apps/gait): ligament law, joint transforms, the
// generalized-force mapping, equilibrium at a few frames, reproducibility; with pugixml, the
// .osim and .sto readers on the shipped Lenhart model. Target gait_tests, registered with ctest.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>

#include <raycontact/core/constants.hpp>
#include <raycontact/opensim/mirror.hpp>
#include "knee.hpp"
#include "normative.hpp"
#include "output.hpp"
#include "synthetic_model.hpp"

using namespace gait;

namespace {
constexpr double kPi = raycontact::pi<double>;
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
  // Damping c de/dt (JAM: not times k) acts only while stretched and lengthening, phased in
  // by Simbody's smooth step over 0 < e < 0.01 (half at e = 0.005).
  CHECK(blankevoort_force(b, 0.05, 0.5) ==
        doctest::Approx(blankevoort_force(b, 0.05) + 0.003 * 0.5));
  CHECK(blankevoort_damping_force(b, 0.005, 0.5) == doctest::Approx(0.5 * 0.003 * 0.5));
  CHECK(blankevoort_damping_force(b, 0.0099, 0.5) < 0.003 * 0.5);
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
    const Vec12 grad =
        path_gradient(kinematics(m, c), shape(m.poses(c), place(m, m.default_posture, g.path)));
    for (int i = 0; i < 12; ++i) {
      Coordinates a = c, b = c;
      (i < 6 ? a.tf[i] : a.pf[i - 6]) += 1e-7;
      (i < 6 ? b.tf[i] : b.pf[i - 6]) -= 1e-7;
      const double fd = (line_length(m, m.default_posture, a, g.path) -
                         line_length(m, m.default_posture, b, g.path)) /
                        2e-7;
      CHECK(grad[i] == doctest::Approx(fd).epsilon(1e-5).scale(1e-3));
    }
  }
}

namespace {
GaitFrame normative_frame_61(double percent) {
  Model m;
  m.body_mass = 61;
  return normative_frame(percent, m);
}
}  // namespace

TEST_CASE("normative gait curves: periodic, double-humped stance load, swing unloaded") {
  CHECK(normative_frame_61(0).flexion_deg == doctest::Approx(normative_frame_61(100).flexion_deg));
  CHECK(normative_frame_61(13).grf_vertical_bw > 1.05);
  CHECK(normative_frame_61(48).grf_vertical_bw > 1.05);
  CHECK(normative_frame_61(30).grf_vertical_bw < normative_frame_61(13).grf_vertical_bw - 0.2);
  CHECK(normative_frame_61(80).grf_vertical_bw == 0);
  CHECK(normative_frame_61(72).flexion_deg > 55);
}

TEST_CASE("synthetic knee: the ground reaction acts on the knee's translations in the femur frame") {
  // The knee translations are femur-frame coordinates: the ground reaction (ground frame: x
  // anterior, y up, z lateral) must be turned by the femur's orientation, the same the leg's
  // posture uses (the pelvis segment sits in the femur frame with the hip's inverse rotation), so
  // F_femur = R_pelvis-in-femur F_ground; the force's magnitude is kept, and with the hip flexed
  // part of the vertical force becomes femur-frame AP shear.
  const Model m = make_synthetic_model(2.6);
  const double bw = m.body_mass * m.gravity;
  for (double pc : {0.0, 13.0, 30.0, 48.0}) {
    CAPTURE(pc);
    const GaitFrame f = normative_frame(pc, m);
    const Vec3 ground = Vec3(f.grf_ap_bw, f.grf_vertical_bw, f.grf_ml_bw) * bw;
    const Vec3 femur = f.load.generalized.tail<3>();
    const Vec3 expected = f.load.posture.segment[pelvis].linear() * ground;
    CHECK((femur - expected).norm() <= 1e-9 * ground.norm());
    CHECK(femur.norm() == doctest::Approx(ground.norm()).epsilon(1e-12));
    if (std::abs(f.hip_flexion_deg) > 10 && ground.norm() > 100)
      CHECK(std::abs(femur.x() - ground.x()) > 0.1 * ground.norm());  // not the ground components
  }
}

TEST_CASE(
    "synthetic leg: OpenSim's hip and ankle conventions; ligament hip moments are minus the "
    "derivative of their elastic energy") {
  const Model m = make_synthetic_model(0.3);
  REQUIRE(m.primary == kSyntheticPrimary);
  const double deg = kPi / 180;
  // The knee centre (femur origin) seen from the pelvis: hip flexion moves it anterior (+x),
  // adduction medial (-z); ankle dorsiflexion lifts the toes.
  const Vec3 knee_flexed =
      synthetic_posture({20 * deg, 0, 0}).segment[pelvis].inverse() * Vec3::Zero();
  const Vec3 knee_adducted =
      synthetic_posture({0, 10 * deg, 0}).segment[pelvis].inverse() * Vec3::Zero();
  CHECK(knee_flexed.x() == doctest::Approx(kHipCentre.norm() * std::sin(20 * deg)).epsilon(0.02));
  CHECK(knee_adducted.z() < -0.06);  // 0.374 m x sin(10 deg)
  const Vec3 toes = synthetic_posture({0, 0, 10 * deg}).segment[foot] * Vec3(0.1, 0, 0);
  CHECK(toes.y() > kAnkleCentre.y() + 0.015);
  // Elastic energy of the Blankevoort law: k L0 e^3 / (6 e_t) in the toe, then linear.
  auto energy = [&](const Posture& p) {
    double e_sum = 0;
    for (const Ligament& l : m.ligaments) {
      const double e = line_length(m, p, Coordinates{}, l.path) / l.law.slack_length - 1,
                   et = l.law.transition_strain, k = l.law.stiffness * l.law.slack_length;
      if (e <= 0) continue;
      e_sum += e < et ? k * e * e * e / (6 * et)
                      : k * (et * et / 6 + (e * e - et * et) / 2 - et / 2 * (e - et));
    }
    return e_sum;
  };
  for (double pc : {15.0, 45.0}) {
    const GaitFrame f = normative_frame(pc, m);
    const std::vector<double> q = primary_ligament_forces(m, Coordinates{}, f.load);
    REQUIRE(q.size() == 3);
    for (std::size_t j = 0; j < 3; ++j) {
      const double fd = -(energy(f.load.plus[j]) - energy(f.load.minus[j])) / (2 * f.load.h);
      INFO(m.primary[j] << " at " << pc << " %");
      CHECK(q[j] == doctest::Approx(fd).epsilon(1e-4).scale(1e-3));
    }
    CHECK(q[1] < -1.0);            // the ITB, lateral of the hip, abducts it (> 1 N m)
    CHECK(std::abs(q[2]) < 1e-9);  // no ligament spans the ankle
  }
}

TEST_CASE(
    "equilibrium at a few frames: residuals below tolerance, forces on the tibia balance as "
    "vectors") {
  // The solver balances generalized forces; here the tibia's translational balance is rebuilt
  // independently from force vectors (contact resultant + tensions along the path segments +
  // the external force), so a wrong path gradient or joint mapping would show. Tolerance: the
  // solver's 1 N per row, times sqrt(3) for the vector norm.
  const Model m = make_synthetic_model(2.6);
  CycleSettings cs = normative_cycle(m);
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
    auto add_path = [&](const LinePath& line, double tension) {
      const std::vector<PathPoint> path = shape(poses, place(m, f.input.load.posture, line)).nodes;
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
    sum += f.input.load.generalized.tail<3>();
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
  CycleSettings cs = normative_cycle(m);
  cs.frames = 4;
  cs.progress = false;
  // The plain sum of squares: with COMAK's cost (the synthetic knee's default since its muscles
  // have volumes) the coupled problem has distinct equilibria in swing, and the two Jacobians'
  // iterates can settle on different ones (62 N apart at 67 % in this 4-frame cycle, both
  // residuals under 1 N; 19 N at most over a damped 101-frame cycle): a property of the problem,
  // not of the Jacobians, which this test compares.
  SolverOptions an;
  an.muscle_cost = MuscleCost::unweighted;
  const CycleResult a = run_cycle(m, an, cs), b = run_cycle(m, an, cs);
  SolverOptions fd = an;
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

TEST_CASE("activation QP: equals a brute-force search over active sets on small problems") {
  // Brute force: for every assignment of each activation to lower bound, upper bound or free,
  // solve the equality-constrained QP in the free ones (KKT system) and keep the feasible
  // assignment of least cost; the dual Newton solution must equal it.
  const double lo = 0.01, hi = 1;
  std::uint64_t seed = 12345;
  auto rnd = [&] {
    seed = seed * 6364136223846793005ull + 1442695040888963407ull;
    return double(seed >> 11) / double(1ull << 53) * 2 - 1;
  };
  // Trials 0-39 with unit weights (the gait program's cost), 40-79 with per-muscle weights in
  // [0.05, 1] (COMAK's volume-weighted cost has this form).
  for (int trial = 0; trial < 80; ++trial) {
    const int rows = 1 + trial % 3, n = 3 + trial % 4;
    Eigen::MatrixXd A(rows, n);
    for (int r = 0; r < rows; ++r)
      for (int c = 0; c < n; ++c) A(r, c) = 60 * rnd();
    Eigen::VectorXd tau(rows), R = Eigen::VectorXd::Constant(rows, 10.0);
    for (int r = 0; r < rows; ++r) tau[r] = 80 * rnd();
    Eigen::VectorXd w = Eigen::VectorXd::Ones(n);
    if (trial >= 40)
      for (int c = 0; c < n; ++c) w[c] = 0.05 + 0.95 * (0.5 + 0.5 * rnd());
    const ActivationSolution so =
        trial >= 40 ? solve_activations(A, tau, R, lo, hi, {}, w) : solve_activations(A, tau, R, lo, hi);
    CHECK(so.residual < 1e-8);
    double best = 1e300;
    Eigen::VectorXd best_a;
    int combos = 1;
    for (int k = 0; k < n; ++k) combos *= 3;
    for (int code = 0; code < combos; ++code) {
      std::vector<int> state;
      for (int k = 0, c = code; k < n; ++k, c /= 3) state.push_back(c % 3);
      // Unknowns: free activations and the reserves; minimize sum w a_F^2 + |r|^2 subject to
      // A_F a_F + R r = tau - A_B a_B (a Lagrange system).
      std::vector<int> fr;
      Eigen::VectorXd a = Eigen::VectorXd::Zero(n), rhs = tau;
      for (int k = 0; k < n; ++k) {
        if (state[std::size_t(k)] == 2)
          fr.push_back(k);
        else
          a[k] = state[std::size_t(k)] == 0 ? lo : hi;
      }
      rhs -= A * a;
      const int nf = int(fr.size()), nv = nf + rows;
      Eigen::MatrixXd kkt = Eigen::MatrixXd::Zero(nv + rows, nv + rows);
      Eigen::VectorXd b = Eigen::VectorXd::Zero(nv + rows);
      kkt.topLeftCorner(nv, nv).setIdentity();
      for (int i = 0; i < nf; ++i) kkt(i, i) = w[fr[std::size_t(i)]];
      for (int i = 0; i < nf; ++i) kkt.block(nv, i, rows, 1) = A.col(fr[std::size_t(i)]);
      kkt.block(nv, nf, rows, rows) = R.asDiagonal();
      kkt.topRightCorner(nv, rows) = kkt.bottomLeftCorner(rows, nv).transpose();
      b.tail(rows) = rhs;
      const Eigen::VectorXd x = kkt.fullPivLu().solve(b);
      bool ok = true;
      for (int i = 0; i < nf; ++i) {
        a[fr[std::size_t(i)]] = x[i];
        ok = ok && x[i] >= lo - 1e-12 && x[i] <= hi + 1e-12;
      }
      if (!ok) continue;
      const double cost = a.cwiseAbs2().dot(w) + x.segment(nf, rows).squaredNorm();
      if (cost < best) best = cost, best_a = a;
    }
    CAPTURE(trial);
    const double cost = so.a.cwiseAbs2().dot(w) + so.r.squaredNorm();
    CHECK(cost == doctest::Approx(best).epsilon(1e-9));
    CHECK((so.a - best_a).cwiseAbs().maxCoeff() < 1e-7);
  }
}

TEST_CASE("COMAK's muscle cost: weights 1e3 V / R^2, and the QP's solution minimizes COMAK's objective") {
  // COMAKTarget::objectiveFunc: J = 1e6 sum V_i a_i^2 + 1e3 sum (reserve force)^2, reserves of
  // optimal force 1 N m. Our reserves are tau_j = R r_j. The solution with muscle_cost_weights
  // must be no worse in J than any feasible point: random activations within bounds (reserves
  // then take the rest of each row: always feasible), and small moves around the solution.
  Model m;
  const double volumes[5] = {4.5e-4, 2.9e-5, 1.2e-4, 8.0e-5, 3.3e-4};  // m^3, a VL to a small muscle
  for (double v : volumes) {
    Muscle mu;
    mu.volume = v;
    m.muscles.push_back(mu);
  }
  SolverOptions opt;
  const Eigen::VectorXd w = muscle_cost_weights(m, opt);
  REQUIRE(w.size() == 5);
  for (int i = 0; i < 5; ++i) CHECK(w[i] == doctest::Approx(1e3 * volumes[i] / 100).epsilon(1e-15));
  std::uint64_t seed = 777;
  auto rnd = [&] {
    seed = seed * 6364136223846793005ull + 1442695040888963407ull;
    return double(seed >> 11) / double(1ull << 53);
  };
  const double lo = 0.01, hi = 1, Rv = opt.reserve_weight;
  for (int trial = 0; trial < 20; ++trial) {
    const int rows = 1 + trial % 3;
    Eigen::MatrixXd A(rows, 5);
    for (int r = 0; r < rows; ++r)
      for (int c = 0; c < 5; ++c) A(r, c) = 120 * (rnd() - 0.5);
    Eigen::VectorXd tau(rows), R = Eigen::VectorXd::Constant(rows, Rv);
    for (int r = 0; r < rows; ++r) tau[r] = 150 * (rnd() - 0.5);
    auto comak_cost = [&](const Eigen::VectorXd& a) {  // reserves take what the muscles leave
      double j = 0;
      for (int i = 0; i < 5; ++i) j += 1e6 * volumes[i] * a[i] * a[i];
      return j + 1e3 * (tau - A * a).squaredNorm();
    };
    const ActivationSolution so = solve_activations(A, tau, R, lo, hi, {}, w);
    CHECK(so.residual < 1e-8);
    const double best = comak_cost(so.a);
    CAPTURE(trial);
    for (int k = 0; k < 3000; ++k) {
      Eigen::VectorXd a(5);
      for (int i = 0; i < 5; ++i)
        a[i] = k % 2 ? lo + (hi - lo) * rnd()
                     : std::clamp(so.a[i] + 0.02 * (rnd() - 0.5), lo, hi);
      CHECK(comak_cost(a) >= best * (1 - 1e-12));
    }
  }
  // automatic: COMAK's where every muscle has a volume, else unit weights; comak refuses a muscle
  // without one, by name.
  m.muscles[2].volume = 0;
  m.muscles[2].name = "vasint_r";
  CHECK(muscle_cost_weights(m, opt).size() == 0);
  opt.muscle_cost = MuscleCost::comak;
  CHECK_THROWS_WITH(muscle_cost_weights(m, opt), doctest::Contains("vasint_r"));
  opt.muscle_cost = MuscleCost::unweighted;
  m.muscles[2].volume = 1e-4;
  CHECK(muscle_cost_weights(m, opt).size() == 0);
}

TEST_CASE("COMAK's secondary damping: -c (q - q_prev) / dt in the residual, its Jacobian, and its limits") {
  // The synthetic knee at 30 % of the cycle, solved from the 0 % frame's solution q0 with the
  // damping referenced to q0: zero damping gives the undamped frame exactly; with damping the
  // residual rows still balance (the damping is part of them); as the damping grows the solution
  // approaches q0 (|q - q0| falls monotonically, to about 3 % of the undamped move at 1e4; the
  // patella, pulled by its tendon as flexion changes, keeps the last bit), as a stiff spring would.
  const Model m = make_synthetic_model(2.6);
  const GaitFrame f0 = normative_frame(0, m), f30 = normative_frame(30, m);
  Coordinates q0;
  q0.tf[0] = f0.flexion_deg * raycontact::pi<double> / 180;
  ForceState st;
  {
    Solver s(m);
    REQUIRE(s.solve(q0, f0.load, st, 300).converged);
  }
  auto solve = [&](double c, bool reference) {
    SolverOptions opt;
    opt.damping.fill(c);
    Solver s(m, opt);
    if (reference) s.set_damping_reference(q0, 0.0106);
    Coordinates q = q0;
    q.tf[0] = f30.flexion_deg * raycontact::pi<double> / 180;
    ForceState out;
    const FrameDiagnostics d = s.solve(q, f30.load, out, 300);
    CAPTURE(c);
    CHECK(d.converged);
    double dq = 0;
    for (int i = 0; i < 11; ++i) dq = std::max(dq, std::abs(Solver::coord(q, i) - Solver::coord(q0, i)));
    return std::make_pair(dq, out);
  };
  const auto [free_dq, free_state] = solve(0, false);
  const auto [zero_dq, zero_state] = solve(0, true);
  CHECK(zero_dq == free_dq);  // zero damping: bit-identical
  CHECK(zero_state.q_damping.isZero());
  double last = free_dq;
  for (double c : {1.0, 100.0, 1e4}) {
    const auto [dq, out] = solve(c, true);
    CAPTURE(c);
    CHECK(dq < last);
    CHECK(!out.q_damping.tail<11>().isZero());
    CHECK(out.q_damping[0] == 0);  // flexion is prescribed: never damped
    MESSAGE("damping " << c << ": max |q - q0| " << dq << " (undamped " << free_dq << ")");
    last = dq;
  }
  CHECK(last < 0.05 * free_dq);
}

#ifdef RAYCONTACT_GAIT_OSIM
#include <filesystem>
#include <fstream>
#include <sstream>

#include "helpers.hpp"
#include "real_knee.hpp"

namespace {
std::string write_tmp(const std::string& name, const std::string& text) {
  const std::string p = test::tmp(name);
  std::ofstream(p) << text;
  return p;
}
}  // namespace

TEST_CASE(
    "OpenSim tables: missing, truncated or malformed files fail with a message naming the file") {
  using raycontact::opensim::read_table;
  using raycontact::opensim::Table;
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
}

namespace {
const std::shared_ptr<const Leg>& lenhart_leg() {
  static const auto leg = std::make_shared<const Leg>(test::knee_dir() + "/lenhart2015.osim");
  return leg;
}
}  // namespace

TEST_CASE("Lenhart leg: model-pose strains in range, knee flexors' moment arms, wraps engaged") {
  REQUIRE_KNEE();
  const Model m = make_knee_model(*lenhart_leg());
  CHECK(m.ligaments.size() == 76);
  CHECK(m.muscles.size() == 44);
  // COMAK's volumes, l0 Fmax / 350 kPa, from the file's numbers (vaslat_r: Fmax 2255.4 N,
  // l0 0.091523166063757183 m); every muscle has one, so the solver uses COMAK's cost.
  for (const Muscle& mu : m.muscles) CHECK(mu.volume > 0);
  const auto vl = std::find_if(m.muscles.begin(), m.muscles.end(), [](const Muscle& mu) { return mu.name == "vaslat_r"; });
  REQUIRE(vl != m.muscles.end());
  CHECK(vl->volume == doctest::Approx(2255.4 * 0.091523166063757183 / 350e3).epsilon(1e-14));
  CHECK(muscle_cost_weights(m, SolverOptions{}).size() == 44);
  CHECK(std::find(m.primary.begin(), m.primary.end(), "subt_angle_r") == m.primary.end());  // as COMAK's settings
}

TEST_CASE("COMAK settings applied to the Lenhart leg: the example's problem; what is not supported refused by name") {
  REQUIRE_KNEE();
  namespace os = raycontact::opensim;
  const os::ComakSettings example = os::read_comak_settings(test::knee_dir() + "/comak/comak_settings.xml");
  Model m = make_knee_model(*lenhart_leg());
  SolverOptions opt;
  opt.muscle_cost = MuscleCost::unweighted;
  apply_comak_settings(example, m, opt);
  CHECK(opt.muscle_cost == MuscleCost::comak);
  CHECK(m.primary == std::vector<std::string>{"hip_flex_r", "hip_add_r", "hip_rot_r", "ankle_flex_r"});
  const std::array<double, 11> damping{5, 5, 200, 200, 200, 0.1, 2, 2, 30, 30, 30};  // the file's, in coord() order
  CHECK(opt.damping == damping);
  CHECK(m.notes.back().find("not applied: the force set file") != std::string::npos);
  // The trial it names: COMAK's 112 frames, 1.21-2.32 s at 0.01 s, the 6 Hz low-pass applied.
  const MeasuredGait trial = read_comak_trial(example, lenhart_leg());
  CHECK(trial.frames() == 112);
  CHECK(trial.t0() == doctest::Approx(1.21));
  CHECK(trial.t1() == doctest::Approx(2.32));
  CHECK(trial.frame_dt(trial.frames()) == doctest::Approx(0.01));
  auto refused = [&](os::ComakSettings s, const char* what) {
    Model mm = make_knee_model(*lenhart_leg());
    SolverOptions o;
    CHECK_THROWS_WITH(apply_comak_settings(s, mm, o), doctest::Contains(what));
  };
  {
    os::ComakSettings s = example;
    s.primary_coordinates.push_back("/jointset/lumbar/lumbar_ext");
    refused(s, "primary coordinate /jointset/lumbar/lumbar_ext is not supported");
  }
  {
    os::ComakSettings s = example;
    s.primary_coordinates.erase(s.primary_coordinates.begin() + 3);  // knee_flex_r
    refused(s, "knee_flex_r must be a primary coordinate");
  }
  {
    os::ComakSettings s = example;
    s.secondary.pop_back();  // pf_tz_r
    refused(s, "pf_tz_r is not a secondary coordinate");
  }
  {
    os::ComakSettings s = example;
    s.secondary.push_back({"m", "/jointset/meniscus_r/meniscus_flex_r", 1, 0.05});
    refused(s, "secondary coordinate /jointset/meniscus_r/meniscus_flex_r is not supported");
  }
  {
    os::ComakSettings s = example;
    s.contact_energy_weight = 100;
    refused(s, "contact_energy_weight");
  }
  {
    os::ComakSettings s = example;
    // COMAK ignores a weight that names no muscle (JAM's muscle-weights example has one:
    // /forceset/"bflh_r); so do we, with a warning, and the muscles keep their weights.
    s.cost.push_back({"/forceset/nosuch_r", 2, 0});
    Model mm = make_knee_model(*lenhart_leg());
    SolverOptions o;
    apply_comak_settings(s, mm, o);
    REQUIRE(mm.warnings.size() == 1);
    CHECK(mm.warnings[0].code == "comak_cost_parameter_unmatched");
    CHECK(mm.warnings[0].message.rfind("COMAKCostFunctionParameter /forceset/nosuch_r", 0) == 0);
    for (const Muscle& mu : mm.muscles) CHECK(mu.cost_weight == 1);
  }
  {
    os::ComakSettings s = example;
    s.cost.push_back({"/forceset/vaslat_r", 2, 0.1});
    refused(s, "desired_activation is not supported");
  }
  // A weight scales that muscle's COMAK weight and nothing else.
  os::ComakSettings s = example;
  s.cost.push_back({"/forceset/vaslat_r", 2.5, 0});
  Model mw = make_knee_model(*lenhart_leg());
  SolverOptions ow;
  apply_comak_settings(s, mw, ow);
  const Eigen::VectorXd w0 = muscle_cost_weights(m, opt), w1 = muscle_cost_weights(mw, ow);
  for (std::size_t i = 0; i < m.muscles.size(); ++i)
    CHECK(w1[Eigen::Index(i)] ==
          doctest::Approx(m.muscles[i].name == "vaslat_r" ? 2.5 * w0[Eigen::Index(i)] : w0[Eigen::Index(i)]).epsilon(1e-15));
  CHECK(m.body_mass == doctest::Approx(62).epsilon(0.01));
  const Coordinates zero;
  const Kinematics k = kinematics(m, zero);
  for (const auto& g : m.ligaments) {
    INFO(g.name);
    const double e = line_length(m, m.default_posture, zero, g.path) / g.law.slack_length - 1;
    CHECK(e > -0.2);
    CHECK(e < 0.1);
  }
  int wrapped = 0;
  for (const auto& mu : m.muscles) {
    const PathShape ps = shape(k.poses, place(m, m.default_posture, mu.path));
    wrapped += ps.nodes.size() > mu.path.points.size() ? 1 : 0;
    const double dl = path_gradient(k, ps)[0];  // d length / d flexion
    INFO(mu.name << " dL/dflex " << dl);
    if (mu.name.rfind("vas", 0) == 0) CHECK(dl == 0);  // vasti end on the patella
    if (mu.name.rfind("sem", 0) == 0 || mu.name.rfind("bf", 0) == 0 || mu.name.rfind("gas", 0) == 0)
      CHECK(dl < -0.005);  // knee flexors: > 5 mm moment arm
    // A path gradient with wraps equals the derivative of the wrapped length.
    const double h = 1e-6;
    Coordinates a = zero, b = zero;
    a.tf[0] = h, b.tf[0] = -h;
    const double fd = (line_length(m, m.default_posture, a, mu.path) -
                       line_length(m, m.default_posture, b, mu.path)) /
                      (2 * h);
    INFO("finite difference " << fd);
    // Straight and cylinder-wrapped paths: the envelope gradient is exact. Over an ellipsoid the
    // path is planar, not the geodesic, so sliding its tangent points still changes its length:
    // within 1 % for the gastrocnemii; the gracilis (over GR_at_condyles) is off by 23 %, a
    // known limit of the planar ellipsoid wrap (README).
    const bool ellipsoid = mu.name.rfind("gas", 0) == 0;
    if (mu.name != "grac_r")
      CHECK(std::abs(dl - fd) < 1e-7 + (ellipsoid ? 1e-2 : 1e-4) * std::abs(fd));
  }
  CHECK(wrapped >= 4);  // at least the vasti over the femur and the gastrocnemii on the condyles
}

TEST_CASE(
    "inverse dynamics: at COMAK's solution the demands reproduce OpenSim's inverse dynamics file; "
    "the knee's generalized forces are frame-invariant") {
  REQUIRE_KNEE();
  const auto& leg = lenhart_leg();
  const MeasuredGait g = read_measured_gait(test::knee_dir(), leg);
  const auto& om = leg->model;
  const Model m = make_knee_model(*leg);
  // JAM's walking/inverse_dynamics_settings.xml ran OpenSim's InverseDynamicsTool on COMAK's
  // solution (walking_values.sto, low-passed at 6 Hz) with the ligaments applied (only muscles
  // excluded). Our demand at the same knee state is what muscles and ligaments must supply
  // together, so it must equal the file's moment plus the ligaments' moment there.
  const os::Table values = os::read_table(test::knee_dir() + "/comak/walking_values.sto");
  const os::Table id = os::read_table(test::knee_dir() + "/walking/walking_inverse_dynamics.sto");
  // Processed as the tool processed it: its own 0.01 s samples, padded, low-passed at 6 Hz.
  const os::CoordinateTrajectory at = os::process_coordinates(om, values, -1, -1, -1, 6);
  const os::ExternalLoads loads =
      os::read_external_loads(test::knee_dir() + "/walking/overground_17_ext_loads.xml", om);
  std::vector<int> columns;
  for (const std::string& c : m.primary) columns.push_back(om.coordinate(c));
  double worst = 0, sum2 = 0;
  int n = 0;
  for (std::size_t k = 0; k < at.time.size(); k += 2) {
    const double t = at.time[k];
    if (t < id.t0() + 0.01 || t > id.t1() - 0.05) continue;  // the files' end effects (padding)
    const auto poses = os::body_poses(om, at.q[k]);
    const std::vector<double> tau = os::inverse_dynamics(om, at.q[k], at.u[k], at.udot[k],
                                                         os::external_loads_at(loads, t, poses), columns);
    const Coordinates knee = knee_coordinates(m, om, at.q[k]);
    const GaitFrame f = measured_frame(g, m, 100 * (t - g.t0()) / (g.t1() - g.t0()), &knee);
    const std::vector<double> lig = primary_ligament_forces(m, knee, f.load);
    for (std::size_t j = 0; j < m.primary.size(); ++j) {
      const double file = id.at(id.column(m.primary[j] + "_moment"), t);
      INFO(m.primary[j] << " at " << t << " s: ours " << tau[j] << " N m, file " << file
                        << " + ligaments " << lig[j]);
      const double e = std::abs(tau[j] - (file + lig[j]));
      CHECK(e < 0.5);  // 0.04 N m RMS: the tool's splines and interpolation of the loads
      worst = std::max(worst, e);
      sum2 += e * e;
      ++n;
    }
  }
  MESSAGE("demands vs OpenSim's inverse dynamics + ligaments at COMAK's solution (hip x3, ankle; "
          << n << " values): RMS " << std::sqrt(sum2 / n) << " N m, largest " << worst << " N m");
  // Frame invariance: J^T W (femur frame, the gait's twists) equals the virtual work in ground.
  for (double pc : {5.0, 15.0, 45.0, 75.0}) {
    std::vector<double> q, u, a;
    g.state_at(g.time(pc), q, u, a);
    const os::BodyMotion motion = os::body_motion(om, q, u, a);
    const os::BodyLoads l = os::body_loads(
        om, motion, os::external_loads_at(g.loads, g.time(pc), motion.poses), leg->on_tibia);
    const Vec6 w = os::resultant(l, leg->femur_body);
    Vec6 qk;
    for (int k = 0; k < 6; ++k)
      qk[k] = q[std::size_t(om.coordinate(m.coordinate_names[std::size_t(k)]))];
    const Vec6 gen = joint_twists(qk, Vec3::Zero()).transpose() * w;
    for (int k = 0; k < 6; ++k) {
      const double vw = os::generalized_force(om, q, l, om.coordinate(m.coordinate_names[std::size_t(k)]));
      INFO(m.coordinate_names[std::size_t(k)] << " at " << pc << " %");
      CHECK(gen[k] == doctest::Approx(vw).epsilon(1e-6).scale(1e-3));
    }
  }
}

TEST_CASE("COMAK trial: what a settings file names that cannot be walked is refused by name") {
  REQUIRE_KNEE();
  namespace os = raycontact::opensim;
  const os::ComakSettings example = os::read_comak_settings(test::knee_dir() + "/comak/comak_settings.xml");
  auto refused = [&](const os::ComakSettings& s, const char* what) {
    CHECK_THROWS_WITH(read_comak_trial(s, lenhart_leg()), doctest::Contains(what));
  };
  {
    os::ComakSettings s = example;
    s.start_time = 0.5, s.stop_time = 3.0;  // the IK ends at 2.36 s
    refused(s, "is not within the file's");
  }
  {
    os::ComakSettings s = example;
    s.coordinates_file = test::tmp("missing_ik.mot");
    refused(s, "missing_ik.mot");
  }
  {
    os::ComakSettings s = example;
    s.external_loads_file.clear();
    refused(s, "no external_loads_file");
  }
  {  // forces on the left foot only: the solved leg has no ground reaction
    const std::string xml = test::tmp("left_only_loads.xml");
    std::ofstream(xml) << "<OpenSimDocument><ExternalLoads><objects><ExternalForce name=\"FP1\">"
                          "<applied_to_body>calcn_l</applied_to_body><force_identifier>ground_force_1_v"
                          "</force_identifier></ExternalForce></objects><datafile>"
                       << test::knee_dir() << "/walking/overground_17_grf.mot</datafile></ExternalLoads></OpenSimDocument>";
    os::ComakSettings s = example;
    s.external_loads_file = xml;
    refused(s, "no ExternalForce applied to calcn_r");
  }
  {
    os::ComakSettings s = example;
    s.time_step = 0;
    refused(s, "time_step");
  }
}

namespace mirrored_trial {
namespace os = raycontact::opensim;
/// A motion file with, optionally, its header's column names mirrored (os::mirror_name) and, in
/// the columns `negate`, every value negated.
void write_mirrored_table(const std::string& in, const std::string& out, bool rename,
                          const std::vector<std::size_t>& negate = {}) {
  std::ifstream f(in);
  std::ofstream o(out);
  std::string line;
  bool header = true, names = false;
  while (std::getline(f, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (header) {
      o << line << '\n';
      if (line.find("endheader") != std::string::npos) header = false, names = true;
      continue;
    }
    std::istringstream ls(line);
    std::string tok;
    std::vector<std::string> cells;
    while (ls >> tok) cells.push_back(tok);
    for (std::size_t c = 0; c < cells.size(); ++c) {
      if (names && rename)
        cells[c] = os::mirror_name(cells[c]);
      else if (!names && std::find(negate.begin(), negate.end(), c) != negate.end())
        cells[c] = cells[c][0] == '-' ? cells[c].substr(1) : "-" + cells[c];
      o << (c ? "\t" : "") << cells[c];
    }
    o << '\n';
    names = false;
  }
}
}  // namespace mirrored_trial

TEST_CASE("COMAK on a left knee: the mirrored model walks the mirrored trial to the right knee's solution") {
  // The Lenhart model mirrored across the sagittal plane (opensim::mirror_model: z -> -z, names'
  // _r and _l swapped, coordinates keeping their values) is a left knee; the walking trial
  // mirrored the same way (coordinate columns renamed; the ground reactions' force and centre of
  // pressure z and free moment x, y negated, the forces applied to the swapped feet) must walk
  // it to the right knee's solution: the same coordinate values, muscle forces and medial /
  // lateral forces, the centres of pressure mirrored. Everything that assumes a side (names,
  // the joints' axes and signs, the medial compartment, wrap quadrants, mesh winding, the foot
  // the ground reaction acts on) breaks this (a patella offset taken along the wrong axis was off
  // by 8 mm). Tolerances: the two problems differ by rounding only (mirrored meshes and trees,
  // the same faces in the same order): 2e-10 rad or m, 7e-7 N and 7e-12 m were measured, the
  // bounds are 50-100x that.
  REQUIRE_KNEE();
  namespace os = raycontact::opensim;
  namespace mt = mirrored_trial;
  const std::string dir = test::knee_dir();
  const os::ComakSettings right = os::read_comak_settings(dir + "/comak/comak_settings.xml");
  const std::string tmp = test::tmp("mirrored_trial");
  std::filesystem::create_directories(tmp);
  // The trial mirrored: IK columns renamed, loads negated where the mirror flips them.
  mt::write_mirrored_table(right.coordinates_file, tmp + "/ik.mot", true);
  const os::Model model = os::read_model(right.model_file);
  const os::ExternalLoads loads = os::read_external_loads(right.external_loads_file, model);
  std::vector<std::size_t> negate;
  for (const os::ExternalForce& e : loads.forces) {
    if (e.force_col != os::Table::npos) negate.push_back(e.force_col + 2);
    if (e.point_col != os::Table::npos) negate.push_back(e.point_col + 2);
    if (e.torque_col != os::Table::npos) negate.push_back(e.torque_col), negate.push_back(e.torque_col + 1);
  }
  // The forces' names stay (their identifiers are the same); the mirrored components change sign.
  mt::write_mirrored_table(loads.datafile, tmp + "/grf.mot", false, negate);
  {
    std::ifstream in(right.external_loads_file);
    std::stringstream ss;
    ss << in.rdbuf();
    std::string xml = ss.str();
    for (const auto& [a, b] : {std::pair<std::string, std::string>{"calcn_r", "calcn_@"}, {"calcn_l", "calcn_r"}, {"calcn_@", "calcn_l"}})
      for (std::size_t k = xml.find(a); k != std::string::npos; k = xml.find(a, k)) xml.replace(k, a.size(), b);
    const std::size_t k = xml.find(std::filesystem::path(loads.datafile).filename().string());
    REQUIRE(k != std::string::npos);
    xml.replace(k, std::filesystem::path(loads.datafile).filename().string().size(), "grf.mot");
    std::ofstream(tmp + "/loads.xml") << xml;
  }
  os::ComakSettings left = right;
  left.coordinates_file = tmp + "/ik.mot";
  left.external_loads_file = tmp + "/loads.xml";
  for (auto* v : {&left.primary_coordinates, &left.prescribed_coordinates})
    for (std::string& p : *v) p = os::mirror_path(p);
  for (auto& c : left.secondary) c.name = os::mirror_name(c.name), c.coordinate = os::mirror_path(c.coordinate);
  for (auto& c : left.cost) c.actuator = os::mirror_path(c.actuator);
  CHECK(comak_side(left) == "l");

  Problem pr = make_problem(right);
  Problem pl = make_problem(std::make_shared<const Leg>(os::mirror_model(model), comak_side(left)), left, left);
  // The mirrored joints: flexion keeps its axis and sign, adduction and rotation turn about the
  // mirrored axes, the lateral translation runs the other way.
  CHECK(pr.model->tf_axes.axis[1] == Vec3::UnitX());
  CHECK(pl.model->tf_axes.axis[0] == Vec3::UnitZ());
  CHECK(pl.model->tf_axes.coefficient[0] == -1);
  CHECK(pl.model->tf_axes.axis[1] == -Vec3::UnitX());
  CHECK(pl.model->tf_axes.axis[2] == -Vec3::UnitY());
  CHECK(pl.model->tf_axes.axis[5] == -Vec3::UnitZ());
  CHECK(pl.model->coordinate_names[0] == "knee_flex_l");
  CHECK(pl.model->primary == std::vector<std::string>{"hip_flex_l", "hip_add_l", "hip_rot_l", "ankle_flex_l"});
  REQUIRE(pl.model->muscles.size() == pr.model->muscles.size());
  set_frames(pr, 23);
  set_frames(pl, 23);
  pr.cycle.progress = pl.cycle.progress = false;
  const CycleResult cr = solve(pr), cl = solve(pl);
  REQUIRE(cr.frames.size() == cl.frames.size());
  double dq = 0, dmu = 0, dcomp = 0, dcop = 0;
  for (std::size_t k = 0; k < cr.frames.size(); ++k) {
    const FrameResult &a = cr.frames[k], &b = cl.frames[k];
    CHECK(a.diag.converged);
    CHECK(b.diag.converged);
    dq = std::max({dq, (a.q.tf - b.q.tf).cwiseAbs().maxCoeff(), (a.q.pf - b.q.pf).cwiseAbs().maxCoeff()});
    for (std::size_t i = 0; i < a.state.muscle_force.size(); ++i)
      dmu = std::max(dmu, std::abs(a.state.muscle_force[i] - b.state.muscle_force[i]));
    for (std::size_t r = 0; r < 2; ++r) {
      const auto fa = a.state.tf.regions[r].force, fb = b.state.tf.regions[r].force;
      dcomp = std::max({dcomp, std::abs(fa.x - fb.x), std::abs(fa.y - fb.y), std::abs(fa.z + fb.z)});
      if (std::isfinite(a.cop_tibia[r].x()))
        dcop = std::max(dcop, (a.cop_tibia[r] - Vec3(b.cop_tibia[r].x(), b.cop_tibia[r].y(), -b.cop_tibia[r].z())).norm());
    }
  }
  MESSAGE("left (mirrored) vs right over 23 frames: coordinates " << dq << " (rad, m), muscle forces "
          << dmu << " N, medial/lateral forces " << dcomp << " N, centres of pressure " << dcop << " m");
  CHECK(dq < 1e-8);
  CHECK(dmu < 1e-4);
  CHECK(dcomp < 1e-4);
  CHECK(dcop < 1e-9);
}

TEST_CASE("COMAK's knee joints come from the model: what the solver cannot pose is refused by name") {
  REQUIRE_KNEE();
  namespace os = raycontact::opensim;
  const os::Model model = os::read_model(test::knee_dir() + "/lenhart2015.osim");
  {  // The Lenhart right knee read from its CustomJoints is the solver's default joint, exactly.
    const Leg leg(model);
    CHECK(leg.side == "r");
    const std::array<std::string, 6> tf{"knee_flex_r", "knee_add_r", "knee_rot_r", "knee_tx_r", "knee_ty_r", "knee_tz_r"};
    const std::array<std::string, 6> pf{"pf_flex_r", "pf_rot_r", "pf_tilt_r", "pf_tx_r", "pf_ty_r", "pf_tz_r"};
    const raycontact::knee::JointAxes def, a = knee_joint_axes(model, "knee_r", leg.femur_body, leg.tibia_body, tf),
                               b = knee_joint_axes(model, "pf_r", leg.femur_body, leg.patella_body, pf);
    CHECK(a.axis == def.axis);
    CHECK(a.coefficient == def.coefficient);
    CHECK(b.axis == def.axis);
    CHECK(b.coefficient == def.coefficient);
  }
  auto refused = [&](os::Model m, const char* what) {
    CHECK_THROWS_WITH(make_knee_model(Leg(std::move(m))), doctest::Contains(what));
  };
  const int knee = model.joint("knee_r");
  {
    os::Model m = model;
    m.joints[std::size_t(knee)].axes[3].function.kind = os::Function::constant;
    refused(m, "translation1: only a linear function through 0 of knee_tx_r");
  }
  {
    os::Model m = model;
    m.joints[std::size_t(knee)].axes[1].coordinate = m.coordinate("knee_flex_r");  // coupled
    refused(m, "rotation2 is not a function of knee_add_r");
  }
  {
    os::Model m = model;
    m.joints[std::size_t(knee)].type = "PinJoint";
    refused(m, "knee_r: PinJoint is not supported");
  }
  {
    os::Model m = model;
    os::Frame f = m.frames[std::size_t(m.joints[std::size_t(knee)].parent_frame)];
    f.name = "femur_offset";
    f.pose.translation().x() = 0.01;
    m.frames.push_back(f);
    m.joints[std::size_t(knee)].parent_frame = int(m.frames.size()) - 1;
    refused(m, "parent frame femur_offset is not the body femur_distal_r itself");
  }
  {  // both knees in one settings file: one problem per knee, split by side
    os::ComakSettings s = os::read_comak_settings(test::knee_dir() + "/comak/comak_settings.xml");
    for (const char* c : {"/jointset/hip_l/hip_flex_l", "/jointset/knee_l/knee_flex_l", "/jointset/ankle_l/ankle_flex_l"})
      s.primary_coordinates.push_back(c);
    const std::size_t right_secondary = s.secondary.size();
    for (std::size_t i = 0; i < right_secondary; ++i) {
      os::ComakSecondaryCoordinate c = s.secondary[i];
      c.coordinate = os::mirror_path(c.coordinate);
      c.damping += 1;  // tell the sides apart
      s.secondary.push_back(c);
    }
    s.cost.push_back({"/forceset/gasmed_r", 4, 0});
    s.cost.push_back({"/forceset/gasmed_l", 7, 0});
    CHECK(comak_knees(s) == std::vector<std::string>{"r", "l"});
    CHECK_THROWS_WITH(make_problem(s), doctest::Contains("a one-knee problem (make_problems solves both knees)"));
    const os::ComakSettings r = knee_settings(s, "r"), l = knee_settings(s, "l");
    CHECK(r.primary_coordinates.size() == s.primary_coordinates.size() - 3);
    CHECK(l.primary_coordinates == std::vector<std::string>{"/jointset/hip_l/hip_flex_l", "/jointset/knee_l/knee_flex_l",
                                                            "/jointset/ankle_l/ankle_flex_l"});
    REQUIRE(r.secondary.size() == right_secondary);
    REQUIRE(l.secondary.size() == right_secondary);
    CHECK(l.secondary[0].coordinate == "/jointset/knee_l/knee_add_l");
    CHECK(l.secondary[0].damping == r.secondary[0].damping + 1);
    REQUIRE(r.cost.size() == 1);
    CHECK(r.cost[0].actuator == "/forceset/gasmed_r");
    REQUIRE(l.cost.size() == 1);
    CHECK(l.cost[0].weight == 7);
    CHECK(comak_side(l) == "l");
    CHECK_THROWS_WITH(knee_settings(s, "x"), doctest::Contains("knee side 'x'"));
    s.primary_coordinates.push_back("/jointset/gnd_pelvis/pelvis_tilt");
    CHECK_THROWS_WITH(knee_settings(s, "r"), doctest::Contains("pelvis_tilt belongs to neither leg"));
    s.primary_coordinates.pop_back();
    // The Lenhart model has no left knee to solve: refused by the body it lacks.
    CHECK_THROWS_WITH(make_problems(s), doctest::Contains("no body femur_distal_l"));
  }
  {  // a left knee asked of a model that has none of its bodies
    CHECK_THROWS_WITH(Leg(model, "l"), doctest::Contains("no body femur_distal_l"));
    CHECK_THROWS_WITH(Leg(model, "x"), doctest::Contains("leg side 'x'"));
  }
}

TEST_CASE("COMAK as a library call: make_problem reads what the settings name, refuses by name") {
  REQUIRE_KNEE();
  namespace os = raycontact::opensim;
  const os::ComakSettings example = os::read_comak_settings(test::knee_dir() + "/comak/comak_settings.xml");
  Problem p = make_problem(example);
  // The settings' trial (COMAK's 112 frames, 0.01 s apart), names and problem.
  CHECK(p.cycle.frames == 112);
  CHECK(p.cycle.frame_dt == doctest::Approx(0.01).epsilon(1e-9));
  CHECK(p.results_prefix == "walking");
  CHECK(p.options.muscle_cost == MuscleCost::comak);
  CHECK(p.options.damping[2] == example.find_secondary("knee_tx_r")->damping);
  REQUIRE(p.cycle.source);
  REQUIRE(p.cycle.source_at);
  const GaitFrame f = p.cycle.source(50);
  CHECK(f.time_s == doctest::Approx(p.trial->time(50)));
  CHECK(f.load.demand.size() == p.model->primary.size());
  set_frames(p, 12);
  CHECK(p.cycle.frame_dt == doctest::Approx((p.trial->t1() - p.trial->t0()) / 11));
  CHECK_THROWS_WITH(set_frames(p, 1), doctest::Contains("at least 2 frames"));
  {
    os::ComakSettings s = example;
    s.model_file.clear();
    CHECK_THROWS_WITH(make_problem(s), doctest::Contains("no model_file"));
  }
  {  // a model without the knee the solver needs
    const std::string osim = test::tmp("no_knee.osim");
    std::ofstream(osim) << "<OpenSimDocument Version=\"40000\"><Model name=\"m\"><BodySet><objects>"
                           "<Body name=\"pelvis\"><mass>10</mass></Body></objects></BodySet></Model></OpenSimDocument>";
    os::ComakSettings s = example;
    s.model_file = osim;
    CHECK_THROWS_WITH(make_problem(s), doctest::Contains("femur_distal_r"));
  }
  // A frame that did not converge is listed with its time, residual and iterations.
  CycleResult c;
  c.frames.resize(3);
  for (FrameResult& fr : c.frames) fr.diag.converged = true;
  c.frames[1].diag = {57, 120, 3.5, false};
  c.frames[1].input.time_s = 1.5;
  c.frames[1].input.percent = 26;
  const std::vector<std::string> u = unconverged_frames(c);
  REQUIRE(u.size() == 1);
  CHECK(u[0].find("frame 1 (t = 1.5000 s, 26.0 %)") != std::string::npos);
  CHECK(u[0].find("residual 3.5 after 57 iterations") != std::string::npos);
}
#endif

TEST_CASE("robustness: a frame's contact warnings are written per frame, with their counts") {
  ForceState s;
  CHECK(contact_warning_codes(s).empty());
  s.tf.warnings.push_back({"beyond_thickness", "3 faces overlap deeper than the layer", 3});
  s.pf.warnings.push_back({"normals_flipped", "flipped", 12});
  CHECK(contact_warning_codes(s) == "tf:beyond_thickness x3;pf:normals_flipped x12");
}
