// OpenSim's Millard2012EquilibriumMuscle with a rigid tendon (raycontact/opensim/muscle.hpp):
// the curves' defining points and slopes, and the forces JAM's ForsimTool reported for the Lenhart
// model's 44 muscles along its own passive-flexion states.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <doctest/doctest.h>

#include <raycontact/opensim.hpp>
#include <raycontact/opensim/muscle.hpp>

#include "helpers.hpp"

namespace os = raycontact::opensim;

TEST_CASE("muscle curves: OpenSim's defining points, slopes and linear extensions") {
  // Each curve passes through the points it is built from with the slopes given there (the corners
  // join C1), and continues linearly: what OpenSim's SmoothSegmentedFunction guarantees.
  const os::SegmentedCurve fl = os::active_force_length_curve();
  CHECK(fl.value(1.0) == doctest::Approx(1.0).epsilon(1e-12));
  CHECK(fl.slope(1.0) == doctest::Approx(0.0).epsilon(1e-9));
  CHECK(fl.value(0.4441) == doctest::Approx(0.1).epsilon(1e-12));  // minimum_value
  CHECK(fl.value(0.2) == doctest::Approx(0.1).epsilon(1e-12));
  CHECK(fl.value(2.5) == doctest::Approx(0.1).epsilon(1e-12));
  for (double x = 0.45; x < 1.8; x += 0.01) {  // smooth: value and slope continuous everywhere
    CHECK(std::abs(fl.value(x + 1e-7) - fl.value(x - 1e-7)) < 1e-5);
    CHECK(fl.slope(x) == doctest::Approx((fl.value(x + 1e-6) - fl.value(x - 1e-6)) / 2e-6).epsilon(1e-5).scale(1));
  }
  const os::SegmentedCurve fv = os::force_velocity_curve();
  CHECK(fv.value(0.0) == doctest::Approx(1.0).epsilon(1e-12));
  CHECK(fv.slope(0.0) == doctest::Approx(5.0).epsilon(1e-9));  // isometric_slope
  CHECK(fv.value(-1.0) == doctest::Approx(0.0).epsilon(1e-12));
  CHECK(fv.value(1.0) == doctest::Approx(1.4).epsilon(1e-12));
  CHECK(fv.value(-2.0) == doctest::Approx(0.0).epsilon(1e-12));  // slope 0 beyond vmax
  const os::SegmentedCurve pe = os::fiber_force_length_curve();
  CHECK(pe.value(1.0) == 0.0);
  CHECK(pe.value(0.8) == 0.0);
  CHECK(pe.value(1.7) == doctest::Approx(1.0).epsilon(1e-12));
  CHECK(pe.slope(1.7) == doctest::Approx(2.0 / 0.7).epsilon(1e-9));
  CHECK(pe.value(1.8) == doctest::Approx(1.0 + 0.1 * 2.0 / 0.7).epsilon(1e-12));
  double prev = 0;
  for (double x = 1.0; x < 1.7; x += 0.005) {  // monotonic
    CHECK(pe.value(x) >= prev);
    prev = pe.value(x);
  }
  CHECK_THROWS_WITH(os::fiber_force_length_curve(0.5, 0.2), doctest::Contains("FiberForceLengthCurve"));
  CHECK_THROWS_WITH(os::force_velocity_curve(0, 0.25, 5, 0, 0.15, 0.9), doctest::Contains("ForceVelocityCurve"));
  CHECK_THROWS_WITH(os::active_force_length_curve(0.8, 0.7), doctest::Contains("ActiveForceLengthCurve"));
}

TEST_CASE("muscle: the tendon curve, the compliant tendon's equilibrium and the activation rate") {
  // TendonForceLengthCurve with OpenSim 4's defaults: 0 up to slack, 1 at 1 + e0 with slope
  // 1.375 / e0, the toe's end (2/3) on the linear part, smooth between.
  const double e0 = 0.049, k = 1.375 / e0;
  const os::SegmentedCurve t = os::tendon_force_length_curve();
  CHECK(t.value(1.0) == doctest::Approx(0.0).scale(1));
  CHECK(t.value(0.9) == doctest::Approx(0.0).scale(1));
  CHECK(t.value(1 + e0) == doctest::Approx(1.0).epsilon(1e-12));
  CHECK(t.slope(1 + e0) == doctest::Approx(k).epsilon(1e-9));
  const double x_toe = (2.0 / 3.0 - 1) / k + 1 + e0;
  CHECK(t.value(x_toe) == doctest::Approx(2.0 / 3.0).epsilon(1e-12));
  for (double x = 1.0005; x < 1.06; x += 0.0005) {
    CHECK(t.slope(x) >= 0);
    CHECK(t.slope(x) == doctest::Approx((t.value(x + 1e-7) - t.value(x - 1e-7)) / 2e-7).epsilon(1e-4).scale(1));
  }
  CHECK_THROWS_AS(os::tendon_force_length_curve(0.049, 10.0, 0.5, 0.5), raycontact::Error);  // k <= 1 / e0

  // The Lenhart vasmed_r with a compliant tendon: at the static equilibrium fibre length the fibre
  // velocity that balances fibre and tendon is 0; a longer fibre in the same path leaves the
  // tendon less stretched, so the fibre must shorten (v < 0) to pull less; a shorter one lengthens.
  const os::Model m = os::read_model(std::string(RAYCONTACT_KNEE_DIR) + "/lenhart2015.osim");
  const auto it = std::find_if(m.muscles.begin(), m.muscles.end(), [](const os::Muscle& x) { return x.name == "vasmed_r"; });
  REQUIRE(it != m.muscles.end());
  const os::Muscle& mu = *it;
  const os::MillardCurves c = os::millard_curves(mu);
  CHECK(mu.default_activation == doctest::Approx(0.01).epsilon(1e-9));   // the model's <defaults>
  CHECK(mu.deactivation_time_constant == doctest::Approx(0.03).epsilon(1e-9));
  for (double a : {0.01, 0.3, 1.0})
    for (double stretch : {0.0, 0.01, 0.03}) {
      const double path = mu.tendon_slack_length * (1 + stretch) + mu.optimal_fiber_length;
      const double l = os::equilibrium_fiber_length(mu, c, a, path);
      const os::MuscleForce f = os::compliant_tendon_force(mu, c, a, l, path);
      CHECK(std::abs(f.norm_fiber_velocity) < 1e-9);
      // equilibrium: the tendon carries the fibre's force along it
      CHECK(f.tendon_force == doctest::Approx(f.fiber_force * std::cos(f.pennation)).epsilon(1e-9).scale(1));
      if (f.tendon_force > 1) {
        CHECK(os::compliant_tendon_force(mu, c, a, l * 1.01, path).fiber_velocity < 0);
        CHECK(os::compliant_tendon_force(mu, c, a, l * 0.99, path).fiber_velocity > 0);
      }
    }
  // the velocity solves F_T = Fmax (a f_L f_V(v) + f_PE + damping v) cos(alpha) away from equilibrium
  const double path = mu.tendon_slack_length * 1.02 + mu.optimal_fiber_length;
  const os::MuscleForce f = os::compliant_tendon_force(mu, c, 0.5, 0.9 * mu.optimal_fiber_length, path);
  CHECK(f.norm_fiber_velocity != 0);
  CHECK(f.fiber_force * std::cos(f.pennation) == doctest::Approx(f.tendon_force).epsilon(1e-9));
  os::Muscle undamped = mu;
  undamped.fiber_damping = 0;
  CHECK_THROWS_AS(os::compliant_tendon_force(undamped, c, 0.5, 0.08, path), raycontact::Error);

  // activation: rises with tau_act (0.5 + 1.5 a), falls with tau_deact / (0.5 + 1.5 a), the
  // activation clamped to [a_min, 1], the control to [0, 1]
  CHECK(os::activation_rate(mu, 0.2, 1.0) == doctest::Approx(0.8 / (0.01 * (0.5 + 0.3))));
  CHECK(os::activation_rate(mu, 0.2, 0.0) == doctest::Approx(-0.2 / (0.03 / (0.5 + 0.3))));
  CHECK(os::activation_rate(mu, -0.3, 0.0) == doctest::Approx(-0.01 / (0.03 / 0.515)));  // JAM's drift
  CHECK(os::activation_rate(mu, 0.5, 0.5) == 0);
}

TEST_CASE("muscle: JAM's passive flexion (ForsimTool, Lenhart model): every muscle's force along JAM's states") {
  // OpenSim JAM's passive flexion example (opensim-jam fb77705, examples/passive_flexion; shipped
  // trimmed to every 5th frame in data/lenhart2015/forsim/passive_flexion): constant control 0.02,
  // ignore_tendon_compliance and ignore_activation_dynamics, the knee flexed 0 -> 90 deg with the
  // hip at 90 deg. Along JAM's own states (every coordinate's value and speed), our paths (wraps
  // included) and the rigid-tendon Millard muscle give each muscle's force; JAM's ForceReporter
  // printed OpenSim's. Tolerance per muscle-frame: 2 % of the force or 1 N, what a 0.05 mm
  // path-length difference makes through the passive curve's 34 N/mm (rectus femoris) at 90 deg;
  // measured: 0.43 N worst (gasmed_r), 0.42 % worst relative above 10 N; bounds 1 N and 1 %.
  REQUIRE_KNEE();
  const std::string dir = test::knee_dir() + "/forsim/passive_flexion/";
  const os::Model m = os::read_model(test::knee_dir() + "/lenhart2015.osim");
  const os::Table states = os::read_table(dir + "passive_flexion_states.sto");
  const os::Table forces = os::read_table(dir + "passive_flexion_ForceReporter_forces.sto");
  REQUIRE(states.rows.size() == forces.rows.size());
  // Each model coordinate's value and speed columns (/jointset/J/C/value, /speed).
  std::vector<std::size_t> vc, sc;
  for (const os::Coordinate& c : m.coordinates) {
    const std::string p = m.coordinate_path(c);
    vc.push_back(states.find(p + "/value"));
    sc.push_back(states.find(p + "/speed"));
    REQUIRE_MESSAGE(vc.back() != os::Table::npos, p);
  }
  std::vector<os::MillardCurves> curves;
  for (const os::Muscle& mu : m.muscles) curves.push_back(os::millard_curves(mu));
  double worst_rel = 0, worst_abs = 0;
  std::string worst_name;
  int compared = 0, outside = 0;
  for (std::size_t r = 0; r < states.rows.size(); ++r) {
    std::vector<double> q(m.coordinates.size()), u(m.coordinates.size());
    for (std::size_t c = 0; c < q.size(); ++c) {
      q[c] = states.rows[r][vc[c]];
      u[c] = sc[c] == os::Table::npos ? 0.0 : states.rows[r][sc[c]];
    }
    const double h = 1e-6;  // path speed by a central difference along the state's velocity
    std::vector<double> qp = q, qm = q;
    for (std::size_t c = 0; c < q.size(); ++c) qp[c] += h * u[c], qm[c] -= h * u[c];
    const auto x = os::body_poses(m, q), xp = os::body_poses(m, qp), xm = os::body_poses(m, qm);
    for (std::size_t i = 0; i < m.muscles.size(); ++i) {
      const os::Muscle& mu = m.muscles[i];
      const std::size_t fc = forces.find(mu.name);
      if (fc == os::Table::npos) continue;
      const double len = os::path_length(m, x, mu.path);
      const double speed = (os::path_length(m, xp, mu.path) - os::path_length(m, xm, mu.path)) / (2 * h);
      const double ours = os::rigid_tendon_force(mu, curves[i], 0.02, len, speed).tendon_force;
      const double jam = forces.rows[r][fc];
      const double err = std::abs(ours - jam);
      ++compared;
      if (err > std::max(0.02 * std::abs(jam), 1.0)) {
        ++outside;
        MESSAGE(mu.name << " at t = " << states.rows[r][0] << ": ours " << ours << " N, JAM " << jam << " N");
      }
      if (err > worst_abs) worst_abs = err, worst_name = mu.name;
      if (std::abs(jam) > 10) worst_rel = std::max(worst_rel, err / std::abs(jam));
    }
  }
  MESSAGE(compared << " muscle-frames against JAM's ForceReporter: worst " << worst_abs << " N (" << worst_name
                   << "), worst relative above 10 N " << worst_rel);
  CHECK(compared >= 44 * 51);
  CHECK(outside == 0);
  CHECK(worst_abs < 1.0);
  CHECK(worst_rel < 0.01);
}
