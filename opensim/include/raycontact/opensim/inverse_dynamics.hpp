#pragma once
/// Inverse dynamics of an opensim::Model along a motion, by virtual work: the loads on the bodies
/// (weights, external forces, and the inertial loads -m a at each mass centre and -(I alpha +
/// omega x I omega) about it, from the coordinates' values, speeds and accelerations) and the
/// generalized force each asks of a coordinate (tau_c = -sum of the loads' virtual work per unit
/// q_c, which is OpenSim's inverse dynamics M qdd + C - G - Q_ext for a coordinate whose motion
/// moves only bodies of the tree). The body kinematics are central differences of the forward
/// kinematics along q + u s + udot s^2 / 2 (s = +-1 ms), the Jacobians central differences in q.
#include <cmath>
#include <vector>

#include <Eigen/Geometry>

#include "external_loads.hpp"
#include "kinematics.hpp"
#include "model.hpp"

namespace raycontact::opensim {

/// Loads in ground on the bodies at one instant: forces at points (ground), free torques.
struct BodyLoads {
  struct Point {
    int body = 0;
    Eigen::Vector3d local = Eigen::Vector3d::Zero();  // the point in the body's frame
    Eigen::Vector3d force = Eigen::Vector3d::Zero();  // ground frame, N
  };
  struct Torque {
    int body = 0;
    Eigen::Vector3d torque = Eigen::Vector3d::Zero();  // ground frame, N m
  };
  std::vector<Point> points;
  std::vector<Torque> torques;
  std::vector<Pose<double>> poses;  // every body in ground at the instant
};

/// Each body's mass-centre acceleration and angular velocity and acceleration (ground frame) at
/// coordinates q with speeds u and accelerations udot.
struct BodyMotion {
  std::vector<Pose<double>> poses;
  std::vector<Eigen::Vector3d> com_acceleration, angular_velocity, angular_acceleration;
};

namespace detail {
/// The rotation vector of a (near-identity) rotation matrix.
inline Eigen::Vector3d rotation_vector(const Eigen::Matrix3d& r) {
  const Eigen::AngleAxisd aa(r);
  return aa.angle() * aa.axis();
}
inline std::vector<double> along(const std::vector<double>& q, const std::vector<double>& u,
                                 const std::vector<double>& a, double s) {
  std::vector<double> out(q.size());
  for (std::size_t i = 0; i < q.size(); ++i) out[i] = q[i] + u[i] * s + a[i] * s * s / 2;
  return out;
}
}  // namespace detail

inline BodyMotion body_motion(const Model& m, const std::vector<double>& q, const std::vector<double>& u,
                              const std::vector<double>& udot, double s = 1e-3) {
  if (u.size() != q.size() || udot.size() != q.size())
    throw Error(m.path + ": body_motion: q, u and udot differ in size");
  BodyMotion out;
  out.poses = body_poses(m, q);
  const auto xp = body_poses(m, detail::along(q, u, udot, s));
  const auto xm = body_poses(m, detail::along(q, u, udot, -s));
  // Angular velocities at 0 and +-s: the rotation over a further +-e at the speeds there.
  const double e = s / 4;
  const std::vector<double> zero(q.size(), 0.0);
  auto spin = [&](const std::vector<double>& q0, const std::vector<double>& v) {
    const auto a = body_poses(m, detail::along(q0, v, zero, e));
    const auto z = body_poses(m, detail::along(q0, v, zero, -e));
    std::vector<Eigen::Vector3d> w(a.size());
    for (std::size_t b = 0; b < a.size(); ++b)
      w[b] = detail::rotation_vector(a[b].linear() * z[b].linear().transpose()) / (2 * e);
    return w;
  };
  std::vector<double> up(q.size()), um(q.size());
  for (std::size_t i = 0; i < q.size(); ++i) up[i] = u[i] + udot[i] * s, um[i] = u[i] - udot[i] * s;
  out.angular_velocity = spin(q, u);
  const auto wp = spin(detail::along(q, u, udot, s), up), wm = spin(detail::along(q, u, udot, -s), um);
  const std::size_t nb = m.bodies.size();
  out.com_acceleration.resize(nb), out.angular_acceleration.resize(nb);
  for (std::size_t b = 0; b < nb; ++b) {
    const Eigen::Vector3d c = m.bodies[b].mass_center;
    out.com_acceleration[b] = (xp[b] * c - 2 * (out.poses[b] * c) + xm[b] * c) / (s * s);
    out.angular_acceleration[b] = (wp[b] - wm[b]) / (2 * s);
  }
  return out;
}

/// The loads on the bodies in `mask` (all where empty): weight and inertial loads of each body with
/// mass, and the external forces applied to them.
inline BodyLoads body_loads(const Model& m, const BodyMotion& motion,
                            const std::vector<AppliedForce>& external, const std::vector<char>& mask = {}) {
  BodyLoads l;
  l.poses = motion.poses;
  auto in = [&](int b) { return mask.empty() || mask[std::size_t(b)]; };
  for (std::size_t b = 1; b < m.bodies.size(); ++b) {
    const Body& body = m.bodies[b];
    if (!in(int(b)) || !(body.mass > 0)) continue;
    l.points.push_back({int(b), body.mass_center,
                        body.mass * (m.gravity - motion.com_acceleration[b])});
    const Eigen::Matrix3d r = motion.poses[b].linear();
    const Eigen::Matrix3d ig = r * body.inertia * r.transpose();
    const Eigen::Vector3d& w = motion.angular_velocity[b];
    const Eigen::Vector3d t = -(ig * motion.angular_acceleration[b] + w.cross(ig * w));
    if (t.squaredNorm() > 0) l.torques.push_back({int(b), t});
  }
  for (const AppliedForce& f : external) {
    if (!in(f.body)) continue;
    const Pose<double>& x = motion.poses[std::size_t(f.body)];
    if (f.force.squaredNorm() > 0) l.points.push_back({f.body, x.inverse() * f.point, f.force});
    if (f.torque.squaredNorm() > 0) l.torques.push_back({f.body, f.torque});
  }
  return l;
}

/// The loads' resultant about the origin of body `frame`, in its frame: (force; moment).
inline Eigen::Matrix<double, 6, 1> resultant(const BodyLoads& l, int frame) {
  const Pose<double>& xf = l.poses[std::size_t(frame)];
  Eigen::Vector3d f = Eigen::Vector3d::Zero(), mo = Eigen::Vector3d::Zero();
  for (const auto& p : l.points) {
    f += p.force;
    mo += (l.poses[std::size_t(p.body)] * p.local - xf.translation()).cross(p.force);
  }
  for (const auto& t : l.torques) mo += t.torque;
  Eigen::Matrix<double, 6, 1> w;
  w << xf.linear().transpose() * f, xf.linear().transpose() * mo;
  return w;
}

/// The loads' generalized force on coordinate c at q (virtual work, central differences h).
inline double generalized_force(const Model& m, std::vector<double> q, const BodyLoads& l, int c,
                                double h = 1e-6) {
  const double q0 = q[std::size_t(c)];
  q[std::size_t(c)] = q0 + h;
  const auto xp = body_poses(m, q);
  q[std::size_t(c)] = q0 - h;
  const auto xm = body_poses(m, q);
  double w = 0;
  for (const auto& p : l.points)
    w += p.force.dot(xp[std::size_t(p.body)] * p.local - xm[std::size_t(p.body)] * p.local) / (2 * h);
  for (const auto& t : l.torques)
    w += t.torque.dot(detail::rotation_vector(xp[std::size_t(t.body)].linear() *
                                              xm[std::size_t(t.body)].linear().transpose())) /
         (2 * h);
  return w;
}

/// Inverse dynamics: the generalized force each coordinate in `coordinates` needs (N m or N) at
/// (q, u, udot) under the external forces, as OpenSim's InverseDynamicsTool reports it with no
/// model forces (no muscles, ligaments or contact: add theirs to compare with a file that had them).
inline std::vector<double> inverse_dynamics(const Model& m, const std::vector<double>& q,
                                            const std::vector<double>& u, const std::vector<double>& udot,
                                            const std::vector<AppliedForce>& external,
                                            const std::vector<int>& coordinates) {
  const BodyLoads l = body_loads(m, body_motion(m, q, u, udot), external);
  std::vector<double> tau;
  for (int c : coordinates) tau.push_back(-generalized_force(m, q, l, c));
  return tau;
}

}  // namespace raycontact::opensim
