// simbody::build_simbody_model (issue 28 item 2, the tree): the Lenhart model's bodies placed by
// Simbody equal raycontact's own forward kinematics (opensim::body_poses, which reproduces
// OpenSim JAM's contact outputs), positions and velocities, along COMAK's walking solution.
#include <doctest/doctest.h>

#include <cmath>
#include <tuple>

#include <raycontact/opensim.hpp>
#include <raycontact/simbody/ligament_force.hpp>
#include <raycontact/simbody/model_builder.hpp>

namespace os = raycontact::opensim;
namespace rs = raycontact::simbody;

namespace {
const std::string kKnee = RAYCONTACT_KNEE_DIR;
}

TEST_CASE("simbody model builder: the Lenhart model's bodies where opensim::body_poses puts them") {
  const os::Model m = os::read_model(kKnee + "/lenhart2015.osim");
  const os::Table t = os::read_table(kKnee + "/comak/walking_values.sto");
  const os::MotionColumns mc = os::match_motion(m, t);
  std::unique_ptr<rs::SimbodyModel> s = rs::build_simbody_model(m);
  SimTK::State state = s->system.realizeTopology();
  CHECK(s->matter.getNumBodies() == int(m.bodies.size()));
  double worst_r = 0, worst_p = 0, worst_v = 0, worst_w = 0, speed = 0;
  for (std::size_t row : {std::size_t(0), std::size_t(40), std::size_t(80)}) {
    const std::vector<double> q = os::coordinates_at(m, t, mc, row);
    s->set_coordinates(state, q);
    s->system.realize(state, SimTK::Stage::Position);
    const std::vector<raycontact::Pose<double>> x = os::body_poses(m, q);
    for (std::size_t b = 1; b < m.bodies.size(); ++b) {
      const SimTK::Transform& g = s->body[b].getBodyTransform(state);
      for (int i = 0; i < 3; ++i) {
        worst_p = std::max(worst_p, std::abs(g.p()[i] - x[b].translation()[i]));
        for (int j = 0; j < 3; ++j) worst_r = std::max(worst_r, std::abs(g.R()[i][j] - x[b].linear()(i, j)));
      }
    }
    // velocities: every coordinate moving at once (1 rad/s or 1 m/s scaled), against central
    // differences of body_poses (h = 1e-6: error ~1e-12 of a unit speed)
    std::vector<double> qd(q.size());
    for (std::size_t c = 0; c < q.size(); ++c) qd[c] = 0.3 + 0.1 * double(c % 7);
    for (std::size_t c = 0; c < q.size(); ++c)
      if (s->coordinate[c].body >= 0) s->body[std::size_t(s->coordinate[c].body)].setOneU(state, s->coordinate[c].q, qd[c]);
    s->system.realize(state, SimTK::Stage::Velocity);
    const double h = 1e-6;
    std::vector<double> qp = q, qm = q;
    for (std::size_t c = 0; c < q.size(); ++c) qp[c] += h * qd[c], qm[c] -= h * qd[c];
    const auto xp = os::body_poses(m, qp), xm = os::body_poses(m, qm);
    for (std::size_t b = 1; b < m.bodies.size(); ++b) {
      const Eigen::Vector3d v_fd = (xp[b].translation() - xm[b].translation()) / (2 * h);
      const Eigen::Matrix3d dr = (xp[b].linear() - xm[b].linear()) / (2 * h);
      const Eigen::Matrix3d w_hat = dr * x[b].linear().transpose();  // skew(omega)
      const Eigen::Vector3d w_fd(w_hat(2, 1), w_hat(0, 2), w_hat(1, 0));
      const SimTK::Vec3 v = s->body[b].getBodyOriginVelocity(state);
      const SimTK::Vec3 w = s->body[b].getBodyAngularVelocity(state);
      for (int i = 0; i < 3; ++i) {
        worst_v = std::max(worst_v, std::abs(v[i] - v_fd[i]));
        worst_w = std::max(worst_w, std::abs(w[i] - w_fd[i]));
      }
      speed = std::max(speed, v_fd.norm());
    }
  }
  MESSAGE(m.bodies.size(), " bodies at 3 walking frames: rotation to ", worst_r, ", position to ",
          worst_p, " m; velocities to ", worst_v, " m/s and ", worst_w, " rad/s of speeds up to ",
          speed, " m/s");
  CHECK(worst_r < 1e-12);
  CHECK(worst_p < 1e-12);
  CHECK(speed > 0.5);          // the test moves the bodies
  CHECK(worst_v < 1e-6);       // central differences: O(h^2) and round-off 1e-16 / h
  CHECK(worst_w < 1e-6);
}

TEST_CASE("simbody model builder: frozen coordinates (welds and constant axes) put the bodies where their values do") {
  // every coordinate but the right knee's and patella's frozen at a walking frame's values (what
  // forsim does with locked coordinates): the same body poses as opensim::body_poses, with 12
  // mobilities instead of the model's 52
  const os::Model m = os::read_model(kKnee + "/lenhart2015.osim");
  const os::Table t = os::read_table(kKnee + "/comak/walking_values.sto");
  const std::vector<double> q = os::coordinates_at(m, t, os::match_motion(m, t), 40);
  std::vector<double> frozen = q;
  int mobile = 0;
  for (std::size_t c = 0; c < q.size(); ++c) {
    const std::string& j = m.joints[std::size_t(m.coordinates[c].joint)].name;
    if (j == "knee_r" || j == "pf_r") frozen[c] = std::nan(""), ++mobile;
  }
  std::unique_ptr<rs::SimbodyModel> s = rs::build_simbody_model(m, frozen);
  SimTK::State state = s->system.realizeTopology();
  CHECK(mobile == 12);
  CHECK(state.getNU() == mobile);
  s->set_coordinates(state, q);
  s->system.realize(state, SimTK::Stage::Position);
  const std::vector<raycontact::Pose<double>> x = os::body_poses(m, q);
  double worst = 0;
  for (std::size_t b = 1; b < m.bodies.size(); ++b) {
    const SimTK::Transform& g = s->body[b].getBodyTransform(state);
    for (int i = 0; i < 3; ++i) {
      worst = std::max(worst, std::abs(g.p()[i] - x[b].translation()[i]));
      for (int k = 0; k < 3; ++k) worst = std::max(worst, std::abs(g.R()[i][k] - x[b].linear()(i, k)));
    }
  }
  MESSAGE(m.bodies.size(), " bodies, ", state.getNU(), " mobilities: poses to ", worst);
  CHECK(worst < 1e-12);
  CHECK_THROWS_AS(rs::build_simbody_model(m, std::vector<double>(3, 0.0)), raycontact::Error);
}

TEST_CASE("simbody model builder: spline derivatives (CustomJoint functions) match differences") {
  const os::Model m = os::read_model(kKnee + "/lenhart2015.osim");
  std::size_t splines = 0;
  double worst1 = 0, worst2 = 0;
  for (const os::Joint& j : m.joints)
    for (const os::TransformAxis& a : j.axes) {
      if (a.function.kind != os::Function::spline) continue;
      ++splines;
      const double x0 = a.function.x.front(), x1 = a.function.x.back();
      for (int k = -2; k <= 22; ++k) {  // inside and beyond the knots
        const double q = x0 + (x1 - x0) * (k + 0.37) / 20, h = 1e-5;
        const double d1 = (a.function.value(q + h) - a.function.value(q - h)) / (2 * h);
        const double d2 = (a.function.value(q + h) - 2 * a.function.value(q) + a.function.value(q - h)) / (h * h);
        worst1 = std::max(worst1, std::abs(a.function.derivative(q, 1) - d1));
        worst2 = std::max(worst2, std::abs(a.function.derivative(q, 2) - d2));
      }
    }
  MESSAGE(splines, " spline transform axes: first derivatives to ", worst1, ", second to ", worst2);
  CHECK(splines > 0);
  CHECK(worst1 < 1e-8);
  CHECK(worst2 < 1e-3);  // second differences: round-off 1e-16 / h^2 = 1e-6 relative, cubics' kinks at knots none
}

TEST_CASE("simbody LigamentForce: the Lenhart ligaments' generalized forces are -dE/dq") {
  // The element pulls every path point toward its neighbours with the spring tension (tangent
  // points on the wrap bodies). Its generalized forces J^T F must be minus the gradient of its
  // potential energy (JAM's) over every mobility, by central differences (h = 1e-7: truncation
  // and round-off far below 1e-6 of the largest force). Straight ligaments: to 1e-6 of the
  // largest. Wrapped ones (MCL, capsule, PT over their surfaces) to 1e-3: the tension at the
  // tangent points is the exact gradient only for the exactly shortest path, and the wrap solver's
  // paths are shortest to about that (it matches OpenSim's wrapped strains to 2.6e-4).
  const os::Model m = os::read_model(kKnee + "/lenhart2015.osim");
  const os::Table t = os::read_table(kKnee + "/comak/walking_values.sto");
  std::vector<std::size_t> straight, wrapped;
  for (std::size_t i = 0; i < m.ligaments.size(); ++i) (m.ligaments[i].path.wraps.empty() ? straight : wrapped).push_back(i);
  REQUIRE(!straight.empty());
  REQUIRE(!wrapped.empty());
  for (const auto& [name, which, bound] : {std::tuple{"straight", straight, 1e-6}, std::tuple{"wrapped", wrapped, 1e-3}}) {
    std::unique_ptr<rs::SimbodyModel> s = rs::build_simbody_model(m);
    rs::LigamentForce ligaments(m, *s, which);
    s->system.realizeTopology();
    SimTK::State state = s->system.getDefaultState();
    s->set_coordinates(state, os::coordinates_at(m, t, os::match_motion(m, t), 40));
    s->system.realize(state, SimTK::Stage::Velocity);  // at rest: the damping adds nothing
    SimTK::Vector_<SimTK::SpatialVec> body(s->matter.getNumBodies(), SimTK::SpatialVec(SimTK::Vec3(0), SimTK::Vec3(0)));
    SimTK::Vector_<SimTK::Vec3> particles;
    SimTK::Vector mobility(s->matter.getNumMobilities(), 0.0);
    const rs::LigamentForceImpl& impl = ligaments.impl();
    impl.calcForce(state, body, particles, mobility);
    SimTK::Vector f;
    s->matter.multiplyBySystemJacobianTranspose(state, body, f);
    const double e = impl.calcPotentialEnergy(state);
    double worst = 0, largest = 0;
    // differences over the model's coordinates (by their mobilizers' setOneQ)
    std::vector<double> q = os::coordinates_at(m, t, os::match_motion(m, t), 40);
    for (std::size_t c = 0; c < q.size(); ++c) {
      const rs::SimbodyModel::Slot slot = s->coordinate[c];
      if (slot.body < 0) continue;
      const SimTK::MobilizedBody& b = s->body[std::size_t(slot.body)];
      const double h = 1e-7, q0 = q[c];
      b.setOneQ(state, slot.q, q0 + h);
      s->system.realize(state, SimTK::Stage::Position);
      const double ep = impl.calcPotentialEnergy(state);
      b.setOneQ(state, slot.q, q0 - h);
      s->system.realize(state, SimTK::Stage::Position);
      const double em = impl.calcPotentialEnergy(state);
      b.setOneQ(state, slot.q, q0);
      const double gradient = -(ep - em) / (2 * h);
      const double applied = f[int(b.getFirstUIndex(state)) + slot.q];
      worst = std::max(worst, std::abs(applied - gradient));
      largest = std::max(largest, std::abs(gradient));
    }
    MESSAGE(which.size(), " ", std::string(name), " ligaments: energy ", e, " J; J^T F against -dE/dq over ",
            q.size(), " coordinates: worst ", worst, " of the largest ", largest, " (N or N m)");
    CHECK(e > 0.001);
    CHECK(largest > 1);
    CHECK(worst < bound * largest);
  }
}

TEST_CASE("simbody headers: State code inlined in a unit built with NDEBUG matches Debian's library") {
  // Debian's SimTKcommon is built without NDEBUG and State's cache-entry layout depends on it;
  // contact_force.hpp includes Simbody with NDEBUG undefined. This unit is built as the project's
  // build type says (Release: NDEBUG): updQ and invalidateAll inline StateImpl code here.
  const os::Model m = os::read_model(kKnee + "/lenhart2015.osim");
  std::unique_ptr<rs::SimbodyModel> s = rs::build_simbody_model(m);
  rs::LigamentForce ligaments(m, *s);
  s->system.realizeTopology();
  SimTK::State state = s->system.getDefaultState();
  state.updQ()[0] = 0.1;
  state.invalidateAll(SimTK::Stage::Position);
  s->system.realize(state, SimTK::Stage::Dynamics);
  CHECK(std::isfinite(s->system.calcEnergy(state)));
#ifdef NDEBUG
  MESSAGE("built with NDEBUG: the layout guard is what keeps this from crashing");
#endif
}
