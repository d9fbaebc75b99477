#pragma once
/// An OpenSim ExternalLoads file's forces as one Simbody force element (issue 28 item 2): at each
/// evaluation the forces, points and torques at the state's time (opensim::external_loads_at:
/// linear interpolation of the data, forces and points expressed in their bodies at the
/// state's poses), each force applied at its point on its body and each torque to its body.
#include <utility>

#include <raycontact/opensim/external_loads.hpp>

#include "path_force.hpp"

namespace raycontact::simbody {

class ExternalLoadsForceImpl : public SimTK::Force::Custom::Implementation {
 public:
  /// `bodies` must outlive the element; `loads` bound to the model the system was built from.
  ExternalLoadsForceImpl(opensim::ExternalLoads loads, const SimbodyModel& bodies)
      : loads_(std::move(loads)), s_(&bodies) {}
  void calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>& body_forces,
                 SimTK::Vector_<SimTK::Vec3>&, SimTK::Vector&) const override {
    const BodyMotion b = body_motion(*s_, s, false);
    for (const opensim::AppliedForce& f : opensim::external_loads_at(loads_, s.getTime(), b.pose)) {
      const auto i = std::size_t(f.body);
      const Eigen::Vector3d torque = f.torque + (f.point - b.pose[i].translation()).cross(f.force);
      body_forces[b.index[i]] += SimTK::SpatialVec(to_simtk(torque), to_simtk(f.force));
    }
  }
  SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0; }
  bool dependsOnlyOnPositions() const override { return false; }

 private:
  opensim::ExternalLoads loads_;
  const SimbodyModel* s_;
};

/// The loads as a force element of `bodies`' force subsystem.
class ExternalLoadsForce : public SimTK::Force::Custom {
 public:
  ExternalLoadsForce(opensim::ExternalLoads loads, SimbodyModel& bodies)
      : SimTK::Force::Custom(bodies.forces, new ExternalLoadsForceImpl(std::move(loads), bodies)) {}
};

}  // namespace raycontact::simbody
