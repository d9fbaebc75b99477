#pragma once
/// The knee's kinematics for the solver: joint twists of the custom joints, body poses at a set of
/// coordinates, and the gradient of a ligament or muscle path's length over the 12 coordinates.
#include <Eigen/Dense>

#include <raycontact/knee/model.hpp>
#include <raycontact/knee/paths.hpp>

namespace raycontact::knee {

using Vec12 = Eigen::Matrix<double, 12, 1>;
using Mat6x6 = Eigen::Matrix<double, 6, 6>;

/// Twist (v at the femur origin; w) of a body per unit change of each coordinate of
/// axes.pose(q, offset): column i moves a body point x by (v_i + w_i x x) dq_i. Analytic:
/// w_i = R_i c_i a_i with R_i the rotation of the rotations before i, v = -w x t for the
/// rotations; v = c_i a_i, w = 0 for the translations (the Lenhart right knee's: w_0 = -z,
/// w_1 = Rz(-q0) x, w_2 = Rz(-q0) Rx(q1) y, v = e_i).
inline Mat6x6 joint_twists(const Vec6& q, const Vec3& offset, const JointAxes& axes = {}) {
  const Vec3 t = axes.translation(q, offset);
  Mat6x6 j = Mat6x6::Zero();
  Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
  for (int i = 0; i < 3; ++i) {
    const auto ui = std::size_t(i);
    const Vec3 w = r * (axes.coefficient[ui] * axes.axis[ui]);
    j.col(i) << -w.cross(t), w;
    j.col(3 + i).head<3>() = axes.coefficient[ui + 3] * axes.axis[ui + 3];
    r = r * Eigen::AngleAxisd(axes.coefficient[ui] * q[i], axes.axis[ui]).toRotationMatrix();
  }
  return j;
}

/// Body poses and joint twists at a set of coordinates: what every force evaluation needs.
struct Kinematics {
  std::array<Pose, 3> poses;
  Mat6x6 jt, jp;  // joint_twists of the tibia and the patella
};

inline Kinematics kinematics(const Model& m, const Coordinates& q) {
  return {m.poses(q), joint_twists(q.tf, Vec3::Zero(), m.tf_axes),
          joint_twists(q.pf, m.patella_offset, m.pf_axes)};
}

/// Derivative of a path's length with respect to the 12 coordinates: the straight segments' unit
/// vectors against their end points' velocities. Over a wrap surface the tangent points are held
/// in the surface's body: the path is the shortest, so sliding them changes its length only to
/// second order, and the arc turns rigidly with its surface.
inline Vec12 path_gradient(const Kinematics& k, const PathShape& path) {
  Vec12 g = Vec12::Zero();
  auto add = [&](const PathPoint& p, const Vec3& u, double sign) {
    if (p.body == femur) return;
    const Mat6x6& j = p.body == tibia ? k.jt : k.jp;
    const Vec3 x = world(k.poses, p);
    for (int i = 0; i < 6; ++i) {
      const Vec3 dx = j.col(i).head<3>() + j.col(i).tail<3>().cross(x);
      g[(p.body == tibia ? 0 : 6) + i] += sign * u.dot(dx);
    }
  };
  for (std::size_t n = 1; n < path.nodes.size(); ++n) {
    if (path.arc[n - 1] > 0) continue;
    const Vec3 d = world(k.poses, path.nodes[n]) - world(k.poses, path.nodes[n - 1]);
    const double l = d.norm();
    if (!(l > 0)) continue;
    const Vec3 u = d / l;
    add(path.nodes[n], u, 1);
    add(path.nodes[n - 1], u, -1);
  }
  return g;
}

}  // namespace raycontact::knee
