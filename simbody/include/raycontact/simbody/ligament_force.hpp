#pragma once
/// An OpenSim model's Blankevoort1991Ligaments as one Simbody force element on the system
/// build_simbody_model made (issue 28 item 2): each ligament's path placed at the bodies' poses
/// (opensim::place_path: its points and each active wrap's tangent points), its strain, JAM's
/// spring force (knee::blankevoort_spring_force) as the tension T, and T pulling every path point
/// toward its neighbours on the bodies they are fixed in; at a wrap the two tangent points pull
/// on the wrap surface's body (the surface's reaction on the wrapped arc, exact for a
/// frictionless surface). The tension is the derivative of JAM's potential energy
/// (knee::blankevoort_potential_energy) along the path length, so the element is conservative.
/// Damping (c de/dt) is not applied yet: the element depends on positions only.
#include <vector>

#include <raycontact/knee/blankevoort.hpp>
#include <raycontact/opensim/paths.hpp>

#include "model_builder.hpp"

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
    const std::vector<Pose<double>> x = poses(s);
    for (std::size_t i : which_) {
      const opensim::Ligament& l = m_->ligaments[i];
      const opensim::PlacedPath p = opensim::place_path(*m_, x, l.path);
      const double tension = knee::blankevoort_spring_force(law(l), p.length() / l.slack_length - 1);
      if (!(tension > 0)) continue;
      for (std::size_t k = 0; k < p.nodes.size(); ++k) {
        Eigen::Vector3d pull = Eigen::Vector3d::Zero();  // toward the neighbours along the path
        if (k > 0 && p.arc[k - 1] == 0) pull += (p.nodes[k - 1] - p.nodes[k]).normalized();
        if (k + 1 < p.nodes.size() && p.arc[k] == 0) pull += (p.nodes[k + 1] - p.nodes[k]).normalized();
        const SimTK::MobilizedBody& b = s_->body[std::size_t(p.body[k])];
        const SimTK::Vec3 point_b = ~b.getBodyTransform(s) * to_simtk(p.nodes[k]);
        b.applyForceToBodyPoint(s, point_b, to_simtk(Eigen::Vector3d(tension * pull)), body_forces);
      }
    }
  }

  SimTK::Real calcPotentialEnergy(const SimTK::State& s) const override {
    const std::vector<Pose<double>> x = poses(s);
    double e = 0;
    for (std::size_t i : which_) {
      const opensim::Ligament& l = m_->ligaments[i];
      e += knee::blankevoort_potential_energy(
          law(l), opensim::place_path(*m_, x, l.path).length() / l.slack_length - 1);
    }
    return e;
  }

  bool dependsOnlyOnPositions() const override { return true; }

 private:
  static knee::Blankevoort law(const opensim::Ligament& l) {
    return {l.linear_stiffness, l.slack_length, l.transition_strain, l.damping};
  }
  std::vector<Pose<double>> poses(const SimTK::State& s) const {
    std::vector<Pose<double>> x;
    for (const SimTK::MobilizedBody& b : s_->body) x.push_back(to_pose(b.getBodyTransform(s)));
    return x;
  }
  const opensim::Model* m_;
  const SimbodyModel* s_;
  std::vector<std::size_t> which_;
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
