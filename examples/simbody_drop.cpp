// A 70 kg body with a 30 mm spherical cap dropped from 2 mm onto a 2 + 2 mm cartilage-like layer
// (E 5 MPa, nu 0.45, linear elastic foundation), integrated by Simbody with raycontact's contact
// as a force element (raycontact/simbody/contact_force.hpp). Prints the deepest compression and
// checks it against the elastic foundation's closed form for a sphere: energy balance
// m g (drop + d) = integral of F over the compression, F(d) = K/h 2 pi [ (d - R)(R^2 - (R-d)^2)/2
// + (R^3 - (R-d)^3)/3 ], K the aggregate modulus, h the summed thickness. Exit 1 if the simulated
// depth is more than 2 % off (the mesh's 0.75 mm faces).
#include <cmath>
#include <cstdio>

#include <raycontact/simbody/contact_force.hpp>
#include <raycontact/synthetic.hpp>

int main() {
  namespace rc = raycontact;
  const double R = 0.03, m = 70, drop = 0.002, g = 9.80665;
  const rc::Layer<double> layer{5e6, 0.45, 0.002};
  rc::ContactConfig<double> cfg;
  cfg.law = rc::PressureLaw::linear;
  cfg.min_proximity = -0.002;
  cfg.max_proximity = 0.004;
  auto pair = rc::make_contact_pair(
      rc::seq, rc::make_height_field<double>(-0.015, 0.015, -0.015, 0.015, 40, 40, [](double, double) { return 0.0; }),
      rc::make_sphere_cap<double>(R, R, 0.014, 40), layer, layer, cfg);

  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter(system);
  SimTK::GeneralForceSubsystem forces(system);
  SimTK::Force::Gravity gravity(forces, matter, SimTK::Vec3(0, 0, -g));
  const SimTK::Transform z_axis(SimTK::Rotation(-SimTK::Pi / 2, SimTK::YAxis));  // slider x -> z
  SimTK::MobilizedBody::Slider body(matter.Ground(), z_axis,
                                    SimTK::Body::Rigid(SimTK::MassProperties(m, SimTK::Vec3(0), SimTK::UnitInertia(1))),
                                    z_axis);
  rc::simbody::ContactForce<> contact(forces, matter.Ground(), rc::Pose<double>::Identity(), body,
                                      rc::Pose<double>::Identity(), std::move(pair));
  system.realizeTopology();
  SimTK::State s = system.getDefaultState();
  body.setOneQ(s, 0, drop);
  SimTK::RungeKuttaMersonIntegrator integ(system);
  integ.setAccuracy(1e-8);
  SimTK::TimeStepper ts(system, integ);
  ts.initialize(s);
  double deepest = 0;
  for (int k = 1; k <= 80; ++k) {
    ts.stepTo(k * 0.0005);
    deepest = std::max(deepest, -body.getOneQ(integ.getState(), 0));
  }

  const double K = rc::aggregate_modulus(layer.youngs_modulus, layer.poissons_ratio), h = 2 * layer.thickness;
  const auto force = [&](double d) {
    const double c = R - d;
    return K / h * 2 * rc::pi<double> * ((d - R) * (R * R - c * c) / 2 + (R * R * R - c * c * c) / 3);
  };
  const auto energy = [&](double d) {  // Simpson over [0, d]
    const int n = 2000;
    double e = 0;
    for (int i = 0; i <= n; ++i) e += (i == 0 || i == n ? 1 : (i % 2 ? 4 : 2)) * force(d * i / n);
    return e * d / (3 * n);
  };
  double lo = 0, hi = 0.003;  // m g (drop + d) = energy(d)
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    (energy(mid) < m * g * (drop + mid) ? lo : hi) = mid;
  }
  const double closed_form = 0.5 * (lo + hi);
  std::printf("deepest compression %.4f mm (closed form %.4f mm, %+.2f %%), %zu contact evaluations\n",
              deepest * 1e3, closed_form * 1e3, 100 * (deepest / closed_form - 1), contact.impl().evaluations());
  return std::abs(deepest / closed_form - 1) < 0.02 ? 0 : 1;
}
