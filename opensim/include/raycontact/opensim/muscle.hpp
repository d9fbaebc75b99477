#pragma once
/// A Millard2012EquilibriumMuscle with a rigid tendon (OpenSim 4, as ForsimTool runs muscles with
/// ignore_tendon_compliance, and as COMAK's and JAM's passive settings use them): from the
/// musculotendon path's length and lengthening speed and an activation, the fibre length by the
/// constant-height pennation model (l sin(alpha) = l0 sin(alpha0), l cos(alpha) = path - tendon
/// slack length), its normalized velocity (path speed x cos(alpha) / (vmax l0)), and the force along
/// the tendon
///   F = max(0, Fmax (a f_L(l / l0) f_V(v) + f_PE(l / l0) + damping v)) cos(alpha)
/// with OpenSim's own curves (muscle_curves.hpp). Left out: tendon compliance, activation
/// dynamics (the activation is the control, clamped to [minimum_activation, 1]), and the
/// compressive forces OpenSim adds only below the minimum fibre length or at the maximum pennation
/// (here the fibre is held at that minimum: the larger of 0.01 l0 and the length at
/// acos(0.1) pennation, OpenSim's default maximum). Thelen2003Muscle and DeGrooteFregly2016Muscle
/// have other curves: refused by name.
#include <algorithm>
#include <cmath>
#include <string>

#include <raycontact/core/error.hpp>
#include <raycontact/opensim/model.hpp>
#include <raycontact/opensim/muscle_curves.hpp>

namespace raycontact::opensim {

/// The three curves of a Millard2012EquilibriumMuscle, built from its parameters.
struct MillardCurves {
  SegmentedCurve active_force_length, force_velocity, passive_force_length, tendon_force_length;
};

/// Builds a muscle's curves; a muscle of another type, or without an optimal fibre length, is an
/// Error naming it.
inline MillardCurves millard_curves(const Muscle& m) {
  if (m.type != "Millard2012EquilibriumMuscle")
    throw Error("muscle " + m.name + ": " + (m.type.empty() ? std::string("a muscle of no type") : m.type) +
                " is not modelled (Millard2012EquilibriumMuscle only)");
  if (!(m.optimal_fiber_length > 0)) throw Error("muscle " + m.name + ": no optimal_fiber_length");
  try {
    const double* a = m.active_fl;
    const double* v = m.force_velocity;
    const double* p = m.passive_fl;
    const double* t = m.tendon_fl;
    return {active_force_length_curve(a[0], a[1], a[2], a[3], a[4]),
            force_velocity_curve(v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7]),
            fiber_force_length_curve(p[0], p[1], p[2], p[3], p[4]), tendon_force_length_curve(t[0], t[1], t[2], t[3])};
  } catch (const Error& e) {
    throw Error("muscle " + m.name + ": " + e.what());
  }
}

/// One evaluation of a rigid-tendon Millard muscle.
struct MuscleForce {
  double activation = 0;
  double fiber_length = 0;         // m
  double norm_fiber_length = 0;    // l / l0
  double pennation = 0;            // rad
  double norm_fiber_velocity = 0;  // fibre lengthening speed / (vmax l0)
  double active_force_length = 0, force_velocity = 0, passive_force_length = 0;  // f_L, f_V, f_PE
  double fiber_force = 0;   // N, along the fibre
  double tendon_force = 0;  // N, along the path: what OpenSim reports as the muscle's force
  double tendon_length = 0;   // m (the slack length with a rigid tendon)
  double fiber_velocity = 0;  // m/s, the fibre's lengthening speed (compliant: its state's rate)
};

namespace detail {
/// The constant-height pennation model's height, and the shortest fibre (OpenSim's: 0.01 l0, or the
/// length at its default maximum pennation acos(0.1)). at_fiber_length: the compliant muscle's
/// state at one fibre length and velocity.
inline double pennation_height(const Muscle& m) { return m.optimal_fiber_length * std::sin(m.pennation_angle); }
inline double min_fiber_length(const Muscle& m) {
  return std::max(0.01 * m.optimal_fiber_length, pennation_height(m) / std::sin(std::acos(0.1)));
}
/// The muscle at fibre length l (clamped to the minimum): pennation, tendon length and force,
/// the curves' values at fibre velocity v (normalized).
inline MuscleForce at_fiber_length(const Muscle& m, const MillardCurves& c, double activation, double l,
                                   double path_length, double v) {
  MuscleForce f;
  const double l0 = m.optimal_fiber_length, h = pennation_height(m);
  f.activation = std::clamp(activation, m.minimum_activation, 1.0);
  f.fiber_length = std::max(l, min_fiber_length(m));
  const double sin_a = std::min(h / f.fiber_length, 1.0);
  const double cos_a = std::sqrt(1 - sin_a * sin_a);
  f.pennation = std::asin(sin_a);
  f.norm_fiber_length = f.fiber_length / l0;
  f.norm_fiber_velocity = v;
  f.tendon_length = path_length - f.fiber_length * cos_a;
  f.tendon_force = m.max_isometric_force * c.tendon_force_length.value(f.tendon_length / m.tendon_slack_length);
  f.active_force_length = c.active_force_length.value(f.norm_fiber_length);
  f.force_velocity = c.force_velocity.value(v);
  f.passive_force_length = c.passive_force_length.value(f.norm_fiber_length);
  f.fiber_force = m.max_isometric_force * (f.activation * f.active_force_length * f.force_velocity +
                                           f.passive_force_length + m.fiber_damping * v);
  f.fiber_velocity = v * m.max_contraction_velocity * l0;
  return f;
}
}  // namespace detail

/// The muscle's force at path length `path_length` (m) lengthening at `path_speed` (m/s) with
/// `control` (activation, clamped to [minimum_activation, 1]).
inline MuscleForce rigid_tendon_force(const Muscle& m, const MillardCurves& c, double control,
                                      double path_length, double path_speed) {
  if (!std::isfinite(path_length) || !std::isfinite(path_speed) || !std::isfinite(control))
    throw Error("muscle " + m.name + ": non-finite path length, speed or control");
  MuscleForce f;
  const double l0 = m.optimal_fiber_length, h = detail::pennation_height(m);
  const double along = path_length - m.tendon_slack_length;  // fibre length along the tendon
  f.activation = std::clamp(control, m.minimum_activation, 1.0);
  f.fiber_length = std::max(std::sqrt(h * h + along * along), detail::min_fiber_length(m));
  f.tendon_length = m.tendon_slack_length;
  const double cos_a = std::clamp(along / f.fiber_length, std::cos(std::acos(0.1)), 1.0);  // OpenSim's maximum pennation
  f.pennation = std::acos(cos_a);
  f.norm_fiber_length = f.fiber_length / l0;
  f.norm_fiber_velocity = path_speed * cos_a / (m.max_contraction_velocity * l0);
  f.fiber_velocity = path_speed * cos_a;
  f.active_force_length = c.active_force_length.value(f.norm_fiber_length);
  f.force_velocity = c.force_velocity.value(f.norm_fiber_velocity);
  f.passive_force_length = c.passive_force_length.value(f.norm_fiber_length);
  f.fiber_force = m.max_isometric_force *
                  (f.activation * f.active_force_length * f.force_velocity + f.passive_force_length +
                   m.fiber_damping * f.norm_fiber_velocity);
  // A muscle pulls only: where the damping of a fast-shortening fibre outweighs its tension the
  // force is 0 (OpenSim prints 0 there: JAM's passive flexion, 25 muscle-frames of 2,244).
  f.fiber_force = std::max(f.fiber_force, 0.0);
  f.tendon_force = f.fiber_force * cos_a;
  return f;
}


/// A Millard2012EquilibriumMuscle with a compliant tendon (OpenSim 4's damped model, as ForsimTool
/// runs a muscle whose ignore_tendon_compliance is false): at fibre length `fiber_length` (the
/// muscle's state) inside a path of length `path_length`, the tendon's length and force
/// (TendonForceLengthCurve of length / tendon slack length) and the normalized fibre velocity v
/// that balances fibre and tendon,
///   F_T = Fmax (a f_L f_V(v) + f_PE + damping v) cos(alpha),
/// unique where damping > 0 (the left side grows with v), found by Newton inside a bracket to
/// 1e-12. MuscleForce::fiber_velocity is the state's rate (0 where the fibre is at its minimum
/// length and would shorten further, as OpenSim clamps it); tendon_force is what OpenSim reports.
/// Throws Error for a muscle without damping (the undamped model inverts f_V: not modelled) or a
/// non-finite input.
inline MuscleForce compliant_tendon_force(const Muscle& m, const MillardCurves& c, double activation,
                                          double fiber_length, double path_length) {
  if (!std::isfinite(fiber_length) || !std::isfinite(path_length) || !std::isfinite(activation))
    throw Error("muscle " + m.name + ": non-finite fibre length, path length or activation");
  if (!(m.fiber_damping > 0))
    throw Error("muscle " + m.name + ": a compliant tendon needs fiber_damping > 0 (the undamped "
                "Millard model is not modelled)");
  if (!(m.tendon_slack_length > 0)) throw Error("muscle " + m.name + ": a compliant tendon needs a tendon_slack_length");
  // Everything but f_V(v) and the damping term is independent of v: computed once.
  const MuscleForce at0 = detail::at_fiber_length(m, c, activation, fiber_length, path_length, 0);
  const double fmax = m.max_isometric_force, cos_a = std::cos(at0.pennation);
  const double afl = at0.activation * at0.active_force_length;
  const auto residual = [&](double v) {
    return fmax * (afl * c.force_velocity.value(v) + at0.passive_force_length + m.fiber_damping * v) * cos_a -
           at0.tendon_force;
  };
  double lo = -1, hi = 1;
  for (int k = 0; k < 60 && residual(lo) > 0; ++k) lo *= 2;
  for (int k = 0; k < 60 && residual(hi) < 0; ++k) hi *= 2;
  double v = 0;
  for (int it = 0; it < 200; ++it) {
    const double g = residual(v);
    if (g > 0) hi = v; else lo = v;
    if (std::abs(g) < 1e-12 * fmax || hi - lo < 1e-15) break;
    const double slope = fmax * (afl * c.force_velocity.slope(v) + m.fiber_damping) * cos_a;  // > 0
    double next = v - g / slope;
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    v = next;
  }
  MuscleForce f = detail::at_fiber_length(m, c, activation, fiber_length, path_length, v);
  if (fiber_length <= detail::min_fiber_length(m) && f.fiber_velocity < 0) f.fiber_velocity = 0;
  return f;
}

/// The fibre length at which a compliant-tendon muscle at `activation` is in static equilibrium
/// in a path of length `path_length` (fibre velocity 0: F_T = Fmax (a f_L + f_PE) cos(alpha)),
/// by bisection between the minimum fibre length and the length that leaves the tendon slack;
/// what ForsimTool's equilibrate_muscles gives a muscle at rest.
inline double equilibrium_fiber_length(const Muscle& m, const MillardCurves& c, double activation,
                                       double path_length) {
  const auto h = [&](double l) {
    const MuscleForce f = detail::at_fiber_length(m, c, activation, l, path_length, 0);
    return f.tendon_force - f.fiber_force * std::cos(f.pennation);
  };
  double lo = detail::min_fiber_length(m);
  const double along = path_length - m.tendon_slack_length;
  double hi = std::max(lo, std::sqrt(along * along + detail::pennation_height(m) * detail::pennation_height(m)));
  if (h(lo) <= 0) return lo;  // the tendon is slack even at the shortest fibre
  for (int it = 0; it < 200 && hi - lo > 1e-15; ++it) {
    const double mid = 0.5 * (lo + hi);
    (h(mid) > 0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

/// Activation dynamics (Millard's first-order model): da/dt = (u - a) / tau, tau = tau_act (0.5 +
/// 1.5 a) while rising, tau_deact / (0.5 + 1.5 a) while falling, the activation clamped to
/// [minimum_activation, 1] and the control to [0, 1]: a control below the minimum activation
/// drives the state below it (it acts clamped), as OpenSim JAM's ForsimTool runs it (its
/// isometric-extension states fall from 0.01 at exactly -0.01 / (0.03 / 0.515) per second at
/// control 0; opensim-core's current source clamps the control to the minimum activation, which
/// would hold them there).
inline double activation_rate(const Muscle& m, double activation, double control) {
  const double u = std::clamp(control, 0.0, 1.0);
  const double a = std::clamp(activation, m.minimum_activation, 1.0);
  const double tau = u > a ? m.activation_time_constant * (0.5 + 1.5 * a) : m.deactivation_time_constant / (0.5 + 1.5 * a);
  return (u - a) / tau;
}

}  // namespace raycontact::opensim
