#pragma once
/// An OpenSim model's muscles as one Simbody force element on the system build_simbody_model made
/// (issue 28 item 2): each muscle's path placed at the bodies' poses, its length and lengthening
/// speed (path_speed), a rigid-tendon Millard2012EquilibriumMuscle's force at its control
/// (opensim::rigid_tendon_force: OpenSim's curves, the activation the control clamped to
/// [minimum_activation, 1], as ForsimTool with ignore_activation_dynamics and
/// ignore_tendon_compliance), applied along the path (apply_path_tension). Controls are constant
/// per muscle (ForsimTool's constant_muscle_control) or functions of time (set_control_function:
/// ForsimTool's actuator_input_file columns NAME_control / NAME_activation).
/// Per muscle (MuscleMode), as ForsimTool sets each one up: a compliant tendon (the fibre length a
/// continuous state, its rate from opensim::compliant_tendon_force) and activation dynamics (the
/// activation a state, opensim::activation_rate of the control); the states are Simbody Z
/// variables of the force subsystem, `equilibrate` starts the fibres in static equilibrium
/// (ForsimTool's equilibrate_muscles) and the activations at their default_activation.
#include <algorithm>
#include <cmath>
#include <functional>
#include <vector>

#include <raycontact/opensim/muscle.hpp>

#include "path_force.hpp"

namespace raycontact::simbody {

/// How one muscle runs (ForsimTool: the settings' or the model's ignore flags).
struct MuscleMode {
  bool compliant_tendon = false;      // the fibre length is a state
  bool activation_dynamics = false;   // the activation is a state driven by the control
};

class MuscleForceImpl : public SimTK::Force::Custom::Implementation {
 public:
  /// `model` and `bodies` must outlive the element; `controls` and `modes` (empty: every muscle
  /// rigid, activation = control): one per model muscle.
  MuscleForceImpl(const opensim::Model& model, const SimbodyModel& bodies, std::vector<double> controls,
                  std::vector<MuscleMode> modes = {})
      : m_(&model), s_(&bodies), controls_(std::move(controls)), functions_(controls_.size()),
        modes_(modes.empty() ? std::vector<MuscleMode>(model.muscles.size()) : std::move(modes)) {
    if (controls_.size() != model.muscles.size() || modes_.size() != model.muscles.size())
      throw Error("simbody::MuscleForce: " + std::to_string(controls_.size()) + " controls and " +
                  std::to_string(modes_.size()) + " modes for " + std::to_string(model.muscles.size()) + " muscles");
    for (const opensim::Muscle& mu : model.muscles) curves_.push_back(opensim::millard_curves(mu));
    for (const MuscleMode& md : modes_) {
      fiber_z_.push_back(md.compliant_tendon ? nz_++ : -1);
      activation_z_.push_back(md.activation_dynamics ? nz_++ : -1);
    }
  }

  void realizeTopology(SimTK::State& s) const override {
    if (nz_ == 0) return;
    SimTK::Vector z(nz_, 0.0);
    for (std::size_t i = 0; i < modes_.size(); ++i) {
      if (fiber_z_[i] >= 0) z[fiber_z_[i]] = m_->muscles[i].optimal_fiber_length;
      if (activation_z_[i] >= 0) z[activation_z_[i]] = m_->muscles[i].default_activation;
    }
    z0_ = s.allocateZ(s_->forces.getMySubsystemIndex(), z);
  }

  void calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>& body_forces,
                 SimTK::Vector_<SimTK::Vec3>&, SimTK::Vector&) const override {
    const BodyMotion b = body_motion(*s_, s);
    last_.resize(m_->muscles.size());
    for (std::size_t i = 0; i < m_->muscles.size(); ++i) {
      const opensim::PlacedPath p = opensim::place_path(*m_, b.pose, m_->muscles[i].path);
      last_[i] = evaluate_muscle(s, i, p.length(), path_speed(b, p));
      apply_path_tension(b, p, last_[i].tendon_force, body_forces);
    }
  }

  /// The states' rates: each compliant fibre's velocity, each activation's rate.
  void realizeAcceleration(const SimTK::State& s) const override {
    if (nz_ == 0) return;
    SimTK::Vector& zdot = s.updZDot(s_->forces.getMySubsystemIndex());
    const BodyMotion b = body_motion(*s_, s, false);
    for (std::size_t i = 0; i < m_->muscles.size(); ++i) {
      if (activation_z_[i] >= 0)
        zdot[z0_ + activation_z_[i]] =
            opensim::activation_rate(m_->muscles[i], z(s, activation_z_[i]), control(s, i));
      if (fiber_z_[i] >= 0) {
        const opensim::PlacedPath p = opensim::place_path(*m_, b.pose, m_->muscles[i].path);
        zdot[z0_ + fiber_z_[i]] = evaluate_muscle(s, i, p.length(), 0).fiber_velocity;
      }
    }
  }

  SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0; }
  bool dependsOnlyOnPositions() const override { return false; }

  /// ForsimTool's equilibrate_muscles at state `s` (positions set): every activation state at its
  /// muscle's default_activation (the .osim's, or its <defaults>'), every compliant fibre at its
  /// static equilibrium length for that activation (or the control's, without activation dynamics).
  void equilibrate(SimTK::State& s) const {
    if (nz_ == 0) return;
    s_->system.realize(s, SimTK::Stage::Position);
    const BodyMotion b = body_motion(*s_, s, false);
    SimTK::Vector& zv = s.updZ(s_->forces.getMySubsystemIndex());
    for (std::size_t i = 0; i < m_->muscles.size(); ++i) {
      const opensim::Muscle& mu = m_->muscles[i];
      const double a = std::clamp(activation_z_[i] >= 0 ? mu.default_activation : control(s, i),
                                  mu.minimum_activation, 1.0);
      if (activation_z_[i] >= 0) zv[z0_ + activation_z_[i]] = mu.default_activation;
      if (fiber_z_[i] < 0) continue;
      const double length = opensim::place_path(*m_, b.pose, mu.path).length();
      zv[z0_ + fiber_z_[i]] = opensim::equilibrium_fiber_length(mu, curves_[i], a, length);
    }
  }

  /// Muscle i's control as a function of time (replaces its constant control).
  void set_control_function(std::size_t i, std::function<double(double)> f) { functions_.at(i) = std::move(f); }
  /// Each muscle's state and force at the latest force evaluation (model order).
  [[nodiscard]] const std::vector<opensim::MuscleForce>& last() const { return last_; }
  /// Muscle i's fibre length and activation states (NaN where it has none), at state `s`.
  [[nodiscard]] double fiber_length_state(const SimTK::State& s, std::size_t i) const {
    return fiber_z_.at(i) >= 0 ? z(s, fiber_z_[i]) : std::nan("");
  }
  [[nodiscard]] double activation_state(const SimTK::State& s, std::size_t i) const {
    return activation_z_.at(i) >= 0 ? z(s, activation_z_[i]) : std::nan("");
  }

 private:
  [[nodiscard]] double z(const SimTK::State& s, int k) const { return s.getZ(s_->forces.getMySubsystemIndex())[z0_ + k]; }
  [[nodiscard]] double control(const SimTK::State& s, std::size_t i) const {
    return functions_[i] ? functions_[i](s.getTime()) : controls_[i];
  }
  [[nodiscard]] opensim::MuscleForce evaluate_muscle(const SimTK::State& s, std::size_t i, double length,
                                                     double speed) const {
    const opensim::Muscle& mu = m_->muscles[i];
    const double a = activation_z_[i] >= 0 ? z(s, activation_z_[i]) : control(s, i);
    if (fiber_z_[i] >= 0) return opensim::compliant_tendon_force(mu, curves_[i], a, z(s, fiber_z_[i]), length);
    return opensim::rigid_tendon_force(mu, curves_[i], a, length, speed);
  }

  const opensim::Model* m_;
  const SimbodyModel* s_;
  std::vector<double> controls_;
  std::vector<std::function<double(double)>> functions_;
  std::vector<MuscleMode> modes_;
  std::vector<int> fiber_z_, activation_z_;  // offsets into the element's Z block, -1: none
  int nz_ = 0;
  mutable SimTK::ZIndex z0_;
  std::vector<opensim::MillardCurves> curves_;
  mutable std::vector<opensim::MuscleForce> last_;
};

/// The muscles as a force element of `bodies`' force subsystem, all at control `control`, each
/// run as `modes` says (empty: rigid tendons, activation = control).
class MuscleForce : public SimTK::Force::Custom {
 public:
  MuscleForce(const opensim::Model& model, SimbodyModel& bodies, double control, std::vector<MuscleMode> modes = {})
      : MuscleForce(model, bodies, std::vector<double>(model.muscles.size(), control), std::move(modes)) {}
  /// One constant control per model muscle.
  MuscleForce(const opensim::Model& model, SimbodyModel& bodies, std::vector<double> controls,
              std::vector<MuscleMode> modes = {})
      : SimTK::Force::Custom(bodies.forces, new MuscleForceImpl(model, bodies, std::move(controls), std::move(modes))) {}
  [[nodiscard]] const MuscleForceImpl& impl() const {
    return static_cast<const MuscleForceImpl&>(getImplementation());
  }
  [[nodiscard]] MuscleForceImpl& impl_mut() { return static_cast<MuscleForceImpl&>(updImplementation()); }
};

}  // namespace raycontact::simbody
