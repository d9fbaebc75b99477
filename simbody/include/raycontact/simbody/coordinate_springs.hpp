#pragma once
/// An OpenSim model's SpringGeneralizedForces (opensim::CoordinateSpring) as one Simbody force
/// element: each applies -stiffness (q - rest_length) - viscosity qdot to its coordinate's
/// mobility (JAM's knee models damp every knee and patella coordinate this way), with the spring's
/// energy 1/2 stiffness (q - rest_length)^2.
#include <vector>

#include "model_builder.hpp"

namespace raycontact::simbody {

class CoordinateSpringsImpl : public SimTK::Force::Custom::Implementation {
 public:
  CoordinateSpringsImpl(const opensim::Model& model, const SimbodyModel& bodies) : m_(&model), s_(&bodies) {
    for (const opensim::CoordinateSpring& c : model.springs)
      if (c.coordinate < 0 || std::size_t(c.coordinate) >= bodies.coordinate.size())
        throw Error("simbody::CoordinateSprings: spring " + c.name + " has no coordinate");
  }
  void calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>&, SimTK::Vector_<SimTK::Vec3>&,
                 SimTK::Vector& mobility_forces) const override {
    for (const opensim::CoordinateSpring& c : m_->springs) {
      const SimbodyModel::Slot& slot = s_->coordinate[std::size_t(c.coordinate)];
      if (slot.body < 0) continue;
      const SimTK::MobilizedBody& b = s_->body[std::size_t(slot.body)];
      const double q = b.getOneQ(s, slot.q), u = b.getOneU(s, SimTK::MobilizerUIndex(slot.q));
      b.applyOneMobilityForce(s, SimTK::MobilizerUIndex(slot.q), -c.stiffness * (q - c.rest_length) - c.viscosity * u,
                              mobility_forces);
    }
  }
  SimTK::Real calcPotentialEnergy(const SimTK::State& s) const override {
    double e = 0;
    for (const opensim::CoordinateSpring& c : m_->springs) {
      const SimbodyModel::Slot& slot = s_->coordinate[std::size_t(c.coordinate)];
      if (slot.body < 0) continue;
      const double d = s_->body[std::size_t(slot.body)].getOneQ(s, slot.q) - c.rest_length;
      e += 0.5 * c.stiffness * d * d;
    }
    return e;
  }
  bool dependsOnlyOnPositions() const override { return false; }

 private:
  const opensim::Model* m_;
  const SimbodyModel* s_;
};

/// The model's coordinate springs as a force element of `bodies`' force subsystem.
class CoordinateSprings : public SimTK::Force::Custom {
 public:
  CoordinateSprings(const opensim::Model& model, SimbodyModel& bodies)
      : SimTK::Force::Custom(bodies.forces, new CoordinateSpringsImpl(model, bodies)) {}
};

}  // namespace raycontact::simbody
