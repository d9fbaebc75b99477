#pragma once
/// An OpenSim model's Blankevoort1991Ligaments as one Simbody force element on the system
/// build_simbody_model made (issue 28 item 2): each ligament's path placed at the bodies' poses
/// (opensim::place_path: its points and each active wrap's tangent points), its strain, JAM's
/// spring force (knee::blankevoort_spring_force) as the tension T, and T pulling every path point
/// toward its neighbours on the bodies they are fixed in; at a wrap the two tangent points pull
/// on the wrap surface's body (the surface's reaction on the wrapped arc, exact for a
/// frictionless surface). The tension is the derivative of JAM's potential energy
/// (knee::blankevoort_potential_energy) along the path length, so the spring is conservative;
/// JAM's damping c de/dt (knee::blankevoort_damping_force, the strain rate from the path's
/// lengthening speed, path_speed) adds to it where the ligament lengthens.
#include <vector>

#include <raycontact/knee/blankevoort.hpp>
#include <raycontact/opensim/paths.hpp>

#include "path_force.hpp"

namespace raycontact::simbody {

class LigamentForceImpl : public SimTK::Force::Custom::Implementation {
 public:
  /// `model` and `bodies` must outlive the element; `ligaments`: indices into model.ligaments
  /// (empty: all).
  LigamentForceImpl(const opensim::Model& model, const SimbodyModel& bodies, std::vector<std::size_t> ligaments)
      : m_(&model), s_(&bodies), which_(std::move(ligaments)) {
    if (which_.empty())
      for (std::size_t i = 0; i < model.ligaments.size(); ++i) which_.push_back(i);
    for (std::size_t i : which_)
      if (i >= model.ligaments.size()) throw Error("simbody::LigamentForce: no ligament " + std::to_string(i));
  }

  void calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>& body_forces,
                 SimTK::Vector_<SimTK::Vec3>&, SimTK::Vector&) const override {
    const BodyMotion b = body_motion(*s_, s);
    last_force_.assign(m_->ligaments.size(), 0.0);
    for (std::size_t i : which_) {
      const opensim::Ligament& l = m_->ligaments[i];
      const opensim::PlacedPath p = opensim::place_path(*m_, b.pose, l.path);
      const double strain = p.length() / l.slack_length - 1;
      const double rate = path_speed(b, p) / l.slack_length;
      const double tension = knee::blankevoort_force(law(l), strain, rate);
      last_force_[i] = tension;
      apply_path_tension(b, p, tension, body_forces);
    }
  }

  SimTK::Real calcPotentialEnergy(const SimTK::State& s) const override {
    const std::vector<Pose<double>> x = body_poses(*s_, s);
    double e = 0;
    for (std::size_t i : which_) {
      const opensim::Ligament& l = m_->ligaments[i];
      e += knee::blankevoort_potential_energy(
          law(l), opensim::place_path(*m_, x, l.path).length() / l.slack_length - 1);
    }
    return e;
  }

  /// Each ligament's tension (N, model order; 0 for those not in this element) at the latest
  /// force evaluation.
  [[nodiscard]] const std::vector<double>& last_force() const { return last_force_; }

 private:
  static knee::Blankevoort law(const opensim::Ligament& l) {
    return {l.linear_stiffness, l.slack_length, l.transition_strain, l.damping};
  }
  const opensim::Model* m_;
  const SimbodyModel* s_;
  std::vector<std::size_t> which_;
  mutable std::vector<double> last_force_;
};

/// The ligaments as a force element of `bodies`' force subsystem.
class LigamentForce : public SimTK::Force::Custom {
 public:
  LigamentForce(const opensim::Model& model, SimbodyModel& bodies, std::vector<std::size_t> ligaments = {})
      : SimTK::Force::Custom(bodies.forces, new LigamentForceImpl(model, bodies, std::move(ligaments))) {}
  [[nodiscard]] const LigamentForceImpl& impl() const {
    return static_cast<const LigamentForceImpl&>(getImplementation());
  }
};

}  // namespace raycontact::simbody
