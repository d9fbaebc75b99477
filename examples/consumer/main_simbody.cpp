// Out-of-tree consumer of raycontact::simbody: a body pressed 1 mm into a layer; the force
// Simbody's system applies to it (its rigid-body forces at Stage::Dynamics) equals evaluate's.
#include <cmath>
#include <cstdio>

#include <raycontact/simbody/contact_force.hpp>
#include <raycontact/synthetic.hpp>

int main() {
  namespace rc = raycontact;
  rc::ContactConfig<double> cfg;
  cfg.law = rc::PressureLaw::linear;
  auto pair = rc::make_contact_pair(
      rc::seq, rc::make_height_field<double>(-0.015, 0.015, -0.015, 0.015, 30, 30, [](double, double) { return 0.0; }),
      rc::make_sphere_cap<double>(0.03, 0.03, 0.014, 30), rc::Layer<double>{}, rc::Layer<double>{}, cfg);
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter(system);
  SimTK::GeneralForceSubsystem forces(system);
  const SimTK::Transform z_axis(SimTK::Rotation(-SimTK::Pi / 2, SimTK::YAxis));
  SimTK::MobilizedBody::Slider body(matter.Ground(), z_axis,
                                    SimTK::Body::Rigid(SimTK::MassProperties(1, SimTK::Vec3(0), SimTK::UnitInertia(1))),
                                    z_axis);
  rc::simbody::ContactForce<> contact(forces, matter.Ground(), rc::Pose<double>::Identity(), body,
                                      rc::Pose<double>::Identity(), pair);
  system.realizeTopology();
  SimTK::State s = system.getDefaultState();
  body.setOneQ(s, 0, -0.001);
  system.realize(s, SimTK::Stage::Dynamics);
  const double applied = system.getRigidBodyForces(s, SimTK::Stage::Dynamics)[body.getMobilizedBodyIndex()][1][2];
  rc::ContactFields<double> f;
  const double expected = -rc::evaluate(pair, contact.impl().casting_in_target(s), f).total.force.z;
  std::printf("raycontact::simbody from the install: %.3f N applied, evaluate %.3f N\n", applied, expected);
  return expected > 1 && std::abs(applied - expected) <= 1e-9 * expected ? 0 : 1;
}
