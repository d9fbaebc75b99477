// raycontact::simbody::ContactForce (issue 28 item 1): a sphere cap on a slider dropped with
// gravity onto a flat layer fixed to ground (the casting mesh: its rays follow the motion, so the
// linear law's force is the gradient of its energy sum 1/2 p d A).
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include <cmath>
#include <string>

#include <raycontact/simbody/contact_force.hpp>
#include <raycontact/synthetic.hpp>

namespace rc = raycontact;
namespace rs = raycontact::simbody;

namespace {

constexpr double kRadius = 0.03, kMass = 70, kDrop = 0.002;

rc::ContactPair<double> drop_pair(rc::PressureLaw law = rc::PressureLaw::linear) {
  // layer: 30 x 30 mm, 0.75 mm cells (2,400 faces), normals +z; cap: radius 30 mm, lowest point
  // at its frame's origin, outward normals
  auto layer = rc::make_height_field<double>(-0.015, 0.015, -0.015, 0.015, 40, 40,
                                             [](double, double) { return 0.0; });
  auto cap = rc::make_sphere_cap<double>(kRadius, kRadius, 0.014, 40);
  rc::ContactConfig<double> cfg;
  cfg.law = law;
  cfg.min_proximity = -0.002;
  cfg.max_proximity = 0.004;
  const rc::Layer<double> cartilage{5e6, 0.45, 0.002};
  return rc::make_contact_pair(rc::seq, std::move(layer), std::move(cap), cartilage, cartilage, cfg);
}

/// ground (the layer) and a body on a slider along z (the cap), gravity along -z.
struct Drop {
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter{system};
  SimTK::GeneralForceSubsystem forces{system};
  SimTK::Force::Gravity gravity{forces, matter, SimTK::Vec3(0, 0, -9.80665)};
  SimTK::MobilizedBody::Slider sphere;
  rs::ContactForce<> contact;

  explicit Drop(bool cache, rc::PressureLaw law = rc::PressureLaw::linear)
      : sphere(matter.Ground(), SimTK::Transform(SimTK::Rotation(-SimTK::Pi / 2, SimTK::YAxis)),
               SimTK::Body::Rigid(SimTK::MassProperties(kMass, SimTK::Vec3(0), SimTK::UnitInertia(1))),
               SimTK::Transform(SimTK::Rotation(-SimTK::Pi / 2, SimTK::YAxis))),
        contact(forces, matter.Ground(), rc::Pose<double>::Identity(), sphere,
                rc::Pose<double>::Identity(), drop_pair(law), cache) {
    system.realizeTopology();
  }
};

}  // namespace

TEST_CASE("simbody ContactForce: the static force and moment are evaluate's, on both bodies") {
  Drop d(true);
  SimTK::State s = d.system.getDefaultState();
  d.sphere.setOneQ(s, 0, -0.001);  // the cap's lowest point 1 mm into the layer
  d.system.realize(s, SimTK::Stage::Position);
  // the casting layer in the cap's frame: 1 mm up
  const rc::Pose<double> pose = d.contact.impl().casting_in_target(s);
  CHECK((pose.translation() - Eigen::Vector3d(0, 0, 0.001)).norm() < 1e-15);
  CHECK((pose.linear() - Eigen::Matrix3d::Identity()).norm() < 1e-15);
  rc::ContactFields<double> f;
  const rc::ContactReport<double> ref = rc::evaluate(d.contact.impl().pair(), pose, f);
  REQUIRE(ref.total.force.z < -100);  // on the casting layer: pushed down, hundreds of N
  SimTK::Vector_<SimTK::SpatialVec> body(d.matter.getNumBodies(), SimTK::SpatialVec(SimTK::Vec3(0), SimTK::Vec3(0)));
  SimTK::Vector_<SimTK::Vec3> particles;
  SimTK::Vector mobility(d.matter.getNumMobilities(), 0.0);
  d.contact.impl().calcForce(s, body, particles, mobility);
  const SimTK::SpatialVec& on_cap = body[d.sphere.getMobilizedBodyIndex()];
  const SimTK::SpatialVec& on_ground = body[SimTK::GroundIndex];
  // the cap's frame is ground's rotated by nothing (slider along z): forces compare directly
  for (int i = 0; i < 3; ++i) {
    CHECK(on_cap[1][i] == doctest::Approx(-rc::to_eigen(ref.total.force)[i]).epsilon(1e-12));
    CHECK(on_ground[1][i] == doctest::Approx(rc::to_eigen(ref.total.force)[i]).epsilon(1e-12));
  }
  // moments about each body's origin balance: ground's = cap's + r x F with r the cap origin
  // (0, 0, -1 mm) from ground's
  const SimTK::Vec3 r(0, 0, -0.001);
  const SimTK::Vec3 balance = on_ground[0] + on_cap[0] + SimTK::cross(r, on_cap[1]);
  CHECK(balance.norm() < 1e-12 * std::abs(ref.total.force.z));
  // the energy is 1/2 p d A over the loaded faces, positive
  double e = 0;
  for (std::size_t i = 0; i < f.pressure.size(); ++i)
    if (f.pressure[i] > 0) e += 0.5 * f.pressure[i] * f.depth[i] * d.contact.impl().pair().casting.areas()[i];
  CHECK(d.contact.impl().calcPotentialEnergy(s) == doctest::Approx(e).epsilon(1e-14));
  CHECK(e > 0);
}

TEST_CASE("simbody ContactForce: a dropped body conserves energy; the cache changes no bit") {
  // RK-Merson at 1e-8 accuracy over 60 ms: free fall from 2 mm, compression to about 1.5 mm,
  // rebound. Energy drift is bounded by the integrator's error (accuracy x the energy scale,
  // a few 1e-5 of the 1.4 J the fall stores in the layer) plus the discretization of the contact
  // region (faces entering with d = 0: the energy is continuous).
  double final_q[2], final_u[2], min_q = 1;
  std::size_t evaluations[2];
  for (int run = 0; run < 2; ++run) {
    Drop d(run == 0);
    SimTK::State s = d.system.getDefaultState();
    d.sphere.setOneQ(s, 0, kDrop);
    SimTK::RungeKuttaMersonIntegrator integ(d.system);
    integ.setAccuracy(1e-8);
    SimTK::TimeStepper ts(d.system, integ);
    ts.initialize(s);
    d.system.realize(integ.getState(), SimTK::Stage::Dynamics);
    const double e0 = d.system.calcEnergy(integ.getState());
    double drift = 0, contact_peak = 0;
    for (int k = 1; k <= 120; ++k) {
      ts.stepTo(k * 0.0005);
      const SimTK::State& st = integ.getState();
      d.system.realize(st, SimTK::Stage::Dynamics);
      drift = std::max(drift, std::abs(d.system.calcEnergy(st) - e0));
      contact_peak = std::max(contact_peak, d.contact.impl().calcPotentialEnergy(st));
      if (run == 0) min_q = std::min(min_q, d.sphere.getOneQ(st, 0));
    }
    final_q[run] = d.sphere.getOneQ(integ.getState(), 0);
    final_u[run] = d.sphere.getOneU(integ.getState(), 0);
    evaluations[run] = d.contact.impl().evaluations();
    MESSAGE("run ", std::string(run == 0 ? "with" : "without"), " the cache: ", evaluations[run],
            " contact evaluations, energy drift ", drift, " J of a contact energy peak ",
            contact_peak, " J, deepest ", -min_q * 1e3, " mm");
    CHECK(contact_peak > 0.5);                // the layer took the fall: kDrop x m g = 1.37 J
    CHECK(drift < 1e-4 * contact_peak);
  }
  CHECK(min_q < -0.001);  // pressed more than 1 mm in
  CHECK(final_q[0] == final_q[1]);  // bit for bit
  CHECK(final_u[0] == final_u[1]);
  CHECK(evaluations[0] == evaluations[1]);
}

TEST_CASE("simbody ContactForce: refuses one body twice; the log law reports no energy") {
  Drop d(true, rc::PressureLaw::logarithmic);
  CHECK_FALSE(d.contact.impl().has_potential_energy());
  SimTK::State s = d.system.getDefaultState();
  d.sphere.setOneQ(s, 0, -0.001);
  d.system.realize(s, SimTK::Stage::Position);
  CHECK(d.contact.impl().calcPotentialEnergy(s) == 0.0);
  CHECK_THROWS_AS(rs::ContactForce<>(d.forces, d.sphere, rc::Pose<double>::Identity(), d.sphere,
                                     rc::Pose<double>::Identity(), drop_pair()),
                  rc::Error);
}

TEST_CASE("simbody ContactForce: both bodies moved together: the same forces about each body") {
  // The layer on a slider along x, the cap carried by it on a second x slider held at 0, 2^-10 m
  // into the layer: moving the layer moves both. Identity rotations and dyadic offsets keep the
  // relative pose the same to the bit, so the second state reuses the first's evaluation, and each
  // body's spatial force about its own origin must not change.
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter(system);
  SimTK::GeneralForceSubsystem forces(system);
  const SimTK::Body::Rigid unit(SimTK::MassProperties(1, SimTK::Vec3(0), SimTK::UnitInertia(1)));
  SimTK::MobilizedBody::Slider layer(matter.Ground(), SimTK::Transform(), unit, SimTK::Transform());
  SimTK::MobilizedBody::Slider cap(layer, SimTK::Transform(SimTK::Vec3(0, 0, -0.0009765625)), unit,
                                   SimTK::Transform());
  rs::ContactForce<> contact(forces, layer, rc::Pose<double>::Identity(), cap, rc::Pose<double>::Identity(),
                             drop_pair());
  system.realizeTopology();
  SimTK::State s = system.getDefaultState();
  SimTK::SpatialVec on_layer[2], on_cap[2];
  for (int k = 0; k < 2; ++k) {
    layer.setOneQ(s, 0, 0.5 * k);
    system.realize(s, SimTK::Stage::Position);
    SimTK::Vector_<SimTK::SpatialVec> body(matter.getNumBodies(), SimTK::SpatialVec(SimTK::Vec3(0), SimTK::Vec3(0)));
    SimTK::Vector_<SimTK::Vec3> particles;
    SimTK::Vector mobility(matter.getNumMobilities(), 0.0);
    contact.impl().calcForce(s, body, particles, mobility);
    on_layer[k] = body[layer.getMobilizedBodyIndex()];
    on_cap[k] = body[cap.getMobilizedBodyIndex()];
  }
  CHECK(contact.impl().evaluations() == 1);  // the second state reused the first's evaluation
  CHECK(on_cap[0][1][2] > 100);
  for (int a = 0; a < 2; ++a)
    for (int i = 0; i < 3; ++i) {
      CHECK(std::abs(on_layer[1][a][i] - on_layer[0][a][i]) < 1e-9);  // N, N m: round-off only
      CHECK(std::abs(on_cap[1][a][i] - on_cap[0][a][i]) < 1e-9);
    }
}
