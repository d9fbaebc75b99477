#pragma once
/// An OpenSim model's muscles as one Simbody force element on the system build_simbody_model made
/// (issue 28 item 2): each muscle's path placed at the bodies' poses, its length and lengthening
/// speed (path_speed), a rigid-tendon Millard2012EquilibriumMuscle's force at its control
/// (opensim::rigid_tendon_force: OpenSim's curves, the activation the control clamped to
/// [minimum_activation, 1], as ForsimTool with ignore_activation_dynamics and
/// ignore_tendon_compliance), applied along the path (apply_path_tension). Controls are constant
/// per muscle (ForsimTool's constant_muscle_control) or functions of time (set_control_function:
/// ForsimTool's actuator_input_file columns NAME_control / NAME_activation).
#include <functional>
#include <vector>

#include <raycontact/opensim/muscle.hpp>

#include "path_force.hpp"

namespace raycontact::simbody {

class MuscleForceImpl : public SimTK::Force::Custom::Implementation {
 public:
  /// `model` and `bodies` must outlive the element; `controls`: one per model muscle.
  MuscleForceImpl(const opensim::Model& model, const SimbodyModel& bodies, std::vector<double> controls)
      : m_(&model), s_(&bodies), controls_(std::move(controls)), functions_(controls_.size()) {
    if (controls_.size() != model.muscles.size())
      throw Error("simbody::MuscleForce: " + std::to_string(controls_.size()) + " controls for " +
                  std::to_string(model.muscles.size()) + " muscles");
    for (const opensim::Muscle& mu : model.muscles) curves_.push_back(opensim::millard_curves(mu));
  }

  void calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>& body_forces,
                 SimTK::Vector_<SimTK::Vec3>&, SimTK::Vector&) const override {
    const BodyMotion b = body_motion(*s_, s);
    last_.resize(m_->muscles.size());
    for (std::size_t i = 0; i < m_->muscles.size(); ++i) {
      const opensim::Muscle& mu = m_->muscles[i];
      const opensim::PlacedPath p = opensim::place_path(*m_, b.pose, mu.path);
      const double control = functions_[i] ? functions_[i](s.getTime()) : controls_[i];
      last_[i] = opensim::rigid_tendon_force(mu, curves_[i], control, p.length(), path_speed(b, p));
      apply_path_tension(b, p, last_[i].tendon_force, body_forces);
    }
  }
  SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0; }
  bool dependsOnlyOnPositions() const override { return false; }

  /// Muscle i's control as a function of time (replaces its constant control).
  void set_control_function(std::size_t i, std::function<double(double)> f) { functions_.at(i) = std::move(f); }
  /// Each muscle's state and force at the latest force evaluation (model order).
  [[nodiscard]] const std::vector<opensim::MuscleForce>& last() const { return last_; }

 private:
  const opensim::Model* m_;
  const SimbodyModel* s_;
  std::vector<double> controls_;
  std::vector<std::function<double(double)>> functions_;
  std::vector<opensim::MillardCurves> curves_;
  mutable std::vector<opensim::MuscleForce> last_;
};

/// The muscles as a force element of `bodies`' force subsystem, all at control `control`.
class MuscleForce : public SimTK::Force::Custom {
 public:
  MuscleForce(const opensim::Model& model, SimbodyModel& bodies, double control)
      : SimTK::Force::Custom(bodies.forces, new MuscleForceImpl(model, bodies,
                                                                std::vector<double>(model.muscles.size(), control))) {}
  [[nodiscard]] const MuscleForceImpl& impl() const {
    return static_cast<const MuscleForceImpl&>(getImplementation());
  }
  [[nodiscard]] MuscleForceImpl& impl_mut() { return static_cast<MuscleForceImpl&>(updImplementation()); }
};

}  // namespace raycontact::simbody
