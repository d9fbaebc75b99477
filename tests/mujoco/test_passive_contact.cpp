// raycontact::mujoco::PassiveContact (issue 28 item 5): the wrench MuJoCo applies through the
// passive-force callback is evaluate's, in the right frames and with the right signs. A 30 mm
// spherical cap on a free joint pressed 1 mm into a flat 2 + 2 mm layer that is itself turned and
// moved in the world (so every frame conversion is exercised); the reference is an independent
// evaluate at the same relative pose, mapped to generalized forces with mj_jac (J^T F + J_r^T T).
#include <doctest/doctest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <unistd.h>

#include <raycontact/mujoco/passive_contact.hpp>
#include <raycontact/synthetic.hpp>

namespace rc = raycontact;

namespace {

rc::ContactPair<double> sphere_on_layer() {
  const rc::Layer<double> layer{5e6, 0.45, 0.002};
  rc::ContactConfig<double> cfg;
  cfg.law = rc::PressureLaw::linear;
  cfg.min_proximity = -0.002;
  cfg.max_proximity = 0.004;
  return rc::make_contact_pair(
      rc::seq, rc::make_height_field<double>(-0.015, 0.015, -0.015, 0.015, 40, 40, [](double, double) { return 0.0; }),
      rc::make_sphere_cap<double>(0.03, 0.03, 0.014, 40), layer, layer, cfg);
}

/// An MJCF model: body "layer" welded to the world at (0.1, 0.2, 0.3), turned 30 deg about
/// (1, 1, 0); body "ball" (the cap, its lowest point at its origin) at `ball_z` along the layer's
/// normal, on a free joint or on a damped slider along that normal.
mjModel* load(double ball_z, bool free_joint = true) {
  const std::string path =
      (std::filesystem::temp_directory_path() / ("raycontact_mujoco_" + std::to_string(::getpid()) + ".xml")).string();
  const double a = rc::pi<double> / 6, s = std::sin(a / 2) / std::sqrt(2.0), c = std::cos(a / 2);
  const Eigen::Quaterniond q(c, s, s, 0);
  const Eigen::Vector3d at = Eigen::Vector3d(0.1, 0.2, 0.3) + q * Eigen::Vector3d(0, 0, ball_z);
  {
    std::ofstream f(path);
    f.precision(17);
    f << "<mujoco><option gravity='0 0 0' timestep='0.0005'/><worldbody>"
      << "<body name='layer' pos='0.1 0.2 0.3' quat='" << c << " " << s << " " << s << " 0'>"
      << "<geom type='box' size='0.015 0.015 0.001' contype='0' conaffinity='0'/></body>"
      << "<body name='ball' pos='" << at.x() << " " << at.y() << " " << at.z() << "' quat='" << c << " " << s << " "
      << s << " 0'>"
      << (free_joint ? "<freejoint/>" : "<joint name='press' type='slide' axis='0 0 1' damping='3000'/>")
      << "<inertial pos='0 0 0.03' mass='7' diaginertia='0.003 0.003 0.003'/>"
      << "<geom type='sphere' size='0.005' pos='0 0 0.03' contype='0' conaffinity='0'/>"
      << "</body></worldbody></mujoco>";
  }
  char error[1000] = "";
  mjModel* m = mj_loadXML(path.c_str(), nullptr, error, sizeof error);
  std::filesystem::remove(path);
  REQUIRE_MESSAGE(m != nullptr, error);
  return m;
}

}  // namespace

TEST_CASE("mujoco: the passive callback applies evaluate's wrench, generalized through mj_jac") {
  // the cap's lowest point (its frame's origin) 1 mm below the layer's surface (z = 0)
  mjModel* m = load(-0.001);
  mjData* d = mj_makeData(m);
  // the pair's casting mesh is the layer, its target the cap
  rc::mujoco::PassiveContact<> ball(m, "layer", rc::Pose<double>::Identity(), "ball", rc::Pose<double>::Identity(),
                                    sphere_on_layer());
  rc::mujoco::PassiveContact<> uncached(m, "layer", rc::Pose<double>::Identity(), "ball",
                                        rc::Pose<double>::Identity(), sphere_on_layer(), false);
  rc::mujoco::PassiveCallback::uninstall();
  mj_forward(m, d);
  const std::vector<mjtNum> without(d->qfrc_passive, d->qfrc_passive + m->nv);
  rc::mujoco::PassiveCallback::install({&ball});
  mj_forward(m, d);
  const std::vector<mjtNum> with(d->qfrc_passive, d->qfrc_passive + m->nv);
  rc::mujoco::PassiveCallback::uninstall();
  CHECK(ball.evaluations() == 1);

  // the reference: evaluate at the relative pose (the layer in the cap's frame), the wrench on
  // the layer turned into the world by the cap's pose; the cap receives its opposite: J^T of
  // (-f, -t) at the moment point (the layer is welded: no generalized force of its own)
  const rc::Pose<double> cap = rc::mujoco::body_pose(d, ball.target_body());
  const rc::Pose<double> rel = cap.inverse() * rc::mujoco::body_pose(d, ball.casting_body());
  CHECK((rel.inverse().translation() - Eigen::Vector3d(0, 0, -0.001)).norm() < 1e-12);
  rc::ContactFields<double> fields;
  const rc::ContactPair<double> pair = sphere_on_layer();
  const rc::ContactReport<double> ref = rc::evaluate(pair, rel, fields);
  const Eigen::Vector3d f = -(cap.linear() * rc::to_eigen(ref.total.force));  // on the cap
  const Eigen::Vector3d t = -(cap.linear() * rc::to_eigen(ref.total.moment));
  const Eigen::Vector3d p = cap * rc::to_eigen(pair.config.moment_point);
  std::vector<mjtNum> jp(std::size_t(3 * m->nv)), jr(std::size_t(3 * m->nv));
  mj_jac(m, d, jp.data(), jr.data(), p.data(), ball.target_body());
  double worst = 0, scale = 0;
  for (int k = 0; k < m->nv; ++k) {
    double q = 0;
    for (int i = 0; i < 3; ++i) q += jp[std::size_t(i * m->nv + k)] * f[i] + jr[std::size_t(i * m->nv + k)] * t[i];
    worst = std::max(worst, std::abs((with[std::size_t(k)] - without[std::size_t(k)]) - q));
    scale = std::max(scale, std::abs(q));
  }
  const Eigen::Vector3d normal = rc::mujoco::body_pose(d, ball.casting_body()).linear() * Eigen::Vector3d::UnitZ();
  std::printf("mujoco: contact force %.2f N (along the layer's normal %.2f N), %ld faces in contact; generalized "
              "forces equal J^T of evaluate's wrench to %.2e of %.1f\n",
              f.norm(), f.dot(normal), long(ref.total.contacting_faces), worst, scale);
  CHECK(f.norm() > 10);                   // pressed: a real force
  CHECK(f.dot(normal) > 0.999 * f.norm());  // pushes the cap out of the layer, along its normal
  CHECK(worst <= 1e-9 * scale);
  CHECK((ball.last_wrench().force + f).norm() <= 1e-12 * f.norm());  // last_wrench: on the casting body

  // the same generalized forces from a second evaluation (its search seeded by the first's hits)
  // and from a contact without the cache
  rc::mujoco::PassiveCallback::install({&ball});
  mj_forward(m, d);
  CHECK(ball.evaluations() == 2);
  CHECK(ball.last_report().cache_seeds > 0);  // the cache was used
  for (int k = 0; k < m->nv; ++k) CHECK(d->qfrc_passive[k] == with[std::size_t(k)]);
  rc::mujoco::PassiveCallback::install({&uncached});
  mj_forward(m, d);
  rc::mujoco::PassiveCallback::uninstall();
  for (int k = 0; k < m->nv; ++k) CHECK(d->qfrc_passive[k] == with[std::size_t(k)]);

  CHECK_THROWS_AS(rc::mujoco::PassiveContact<>(m, "nope", rc::Pose<double>::Identity(), "layer",
                                               rc::Pose<double>::Identity(), sphere_on_layer()),
                  rc::Error);
  CHECK_THROWS_AS(rc::mujoco::PassiveContact<>(m, "ball", rc::Pose<double>::Identity(), "ball",
                                               rc::Pose<double>::Identity(), sphere_on_layer()),
                  rc::Error);
  mj_deleteData(d);
  mj_deleteModel(m);
}

TEST_CASE("mujoco: a loaded cap comes to rest where the contact balances the load") {
  // the cap on a damped slider along the layer's normal, pushed into it by 200 N (xfrc_applied),
  // stepped by MuJoCo for 0.3 s: at rest the contact force equals the load (0.5 %: the remaining
  // motion of the damped slider)
  mjModel* m = load(0.0005, false);
  mjData* d = mj_makeData(m);
  rc::mujoco::PassiveContact<> ball(m, "layer", rc::Pose<double>::Identity(), "ball", rc::Pose<double>::Identity(),
                                    sphere_on_layer());
  rc::mujoco::PassiveCallback::install({&ball});
  mj_forward(m, d);
  const Eigen::Vector3d normal = rc::mujoco::body_pose(d, ball.casting_body()).linear() * Eigen::Vector3d::UnitZ();
  const double load = 200;
  for (int i = 0; i < 3; ++i) d->xfrc_applied[6 * ball.target_body() + i] = -load * normal[i];
  for (int step = 0; step < 600; ++step) mj_step(m, d);
  rc::mujoco::PassiveCallback::uninstall();
  const double along = -ball.last_wrench().force.dot(normal);  // on the cap, along the normal
  std::printf("mujoco: at rest after %zu evaluations: contact %.2f N against the %.0f N load, depth %.3f mm\n",
              ball.evaluations(), along, load, -(0.0005 + d->qpos[0]) * 1e3);
  CHECK(std::abs(along - load) < 0.005 * load);
  CHECK(0.0005 + d->qpos[0] < 0);  // pressed below the surface (the slider starts 0.5 mm above it)
  // the elastic foundation's closed form for a sphere at that depth (simbody_drop's): 2 % (the
  // mesh's 0.75 mm faces)
  const double R = 0.03, depth = -(0.0005 + d->qpos[0]), E = 5e6, nu = 0.45, h = 0.004;
  const double K = E * (1 - nu) / ((1 + nu) * (1 - 2 * nu));
  const double closed = K / h * 2 * rc::pi<double> *
                        ((depth - R) * (R * R - (R - depth) * (R - depth)) / 2 +
                         (R * R * R - (R - depth) * (R - depth) * (R - depth)) / 3);
  std::printf("mujoco: closed form at that depth %.2f N\n", closed);
  CHECK(std::abs(closed - load) < 0.02 * load);
  mj_deleteData(d);
  mj_deleteModel(m);
}
