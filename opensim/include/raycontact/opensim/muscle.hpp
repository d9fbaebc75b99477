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
  SegmentedCurve active_force_length, force_velocity, passive_force_length;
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
    return {active_force_length_curve(a[0], a[1], a[2], a[3], a[4]),
            force_velocity_curve(v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7]),
            fiber_force_length_curve(p[0], p[1], p[2], p[3], p[4])};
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
};

/// The muscle's force at path length `path_length` (m) lengthening at `path_speed` (m/s) with
/// `control` (activation, clamped to [minimum_activation, 1]).
inline MuscleForce rigid_tendon_force(const Muscle& m, const MillardCurves& c, double control,
                                      double path_length, double path_speed) {
  if (!std::isfinite(path_length) || !std::isfinite(path_speed) || !std::isfinite(control))
    throw Error("muscle " + m.name + ": non-finite path length, speed or control");
  MuscleForce f;
  const double l0 = m.optimal_fiber_length;
  const double h = l0 * std::sin(m.pennation_angle);
  const double max_pennation = std::acos(0.1);
  const double min_length = std::max(0.01 * l0, h / std::sin(max_pennation));
  const double along = path_length - m.tendon_slack_length;  // fibre length along the tendon
  f.activation = std::clamp(control, m.minimum_activation, 1.0);
  f.fiber_length = std::max(std::sqrt(h * h + along * along), min_length);
  const double cos_a = std::clamp(along / f.fiber_length, std::cos(max_pennation), 1.0);
  f.pennation = std::acos(cos_a);
  f.norm_fiber_length = f.fiber_length / l0;
  f.norm_fiber_velocity = path_speed * cos_a / (m.max_contraction_velocity * l0);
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

}  // namespace raycontact::opensim
