#pragma once
/// Forward kinematics of an opensim::Model: every body's pose in ground at a set of coordinate
/// values, through the joint tree (child in ground = parent body in ground x parent frame x joint
/// transform x child frame^-1).
#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "model.hpp"

namespace raycontact::opensim {

/// Poses of all bodies in ground (index as Model::bodies; [0] is ground, identity).
inline std::vector<Pose<double>> body_poses(const Model& m, const std::vector<double>& q) {
  if (q.size() != m.coordinates.size())
    throw Error(m.path + ": " + std::to_string(q.size()) + " coordinate values for " +
                std::to_string(m.coordinates.size()) + " coordinates");
  std::vector<Pose<double>> x(m.bodies.size(), Pose<double>::Identity());
  std::vector<char> done(m.bodies.size(), 0);
  done[0] = 1;
  // Joints may come in any order: resolve bodies whose parent is known until none is left.
  for (std::size_t pass = 0, left = m.joints.size(); left > 0; ++pass) {
    if (pass > m.joints.size()) throw Error(m.path + ": a body is not connected to ground");
    left = 0;
    for (const Joint& j : m.joints) {
      const auto c = std::size_t(j.child_body);
      if (done[c]) continue;
      if (!done[std::size_t(j.parent_body)]) {
        ++left;
        continue;
      }
      const Frame& pf = m.frames[std::size_t(j.parent_frame)];
      const Frame& cf = m.frames[std::size_t(j.child_frame)];
      x[c] = x[std::size_t(j.parent_body)] * pf.pose * j.transform(q) * cf.pose.inverse();
      done[c] = 1;
    }
  }
  for (std::size_t b = 1; b < m.bodies.size(); ++b)
    if (!done[b]) throw Error(m.path + ": body " + m.bodies[b].name + " has no joint to ground");
  return x;
}

/// The bodies on the child side of joint `j` (the subtree it carries), as a mask.
inline std::vector<char> subtree(const Model& m, int j) {
  std::vector<char> in(m.bodies.size(), 0);
  in[std::size_t(m.joints[std::size_t(j)].child_body)] = 1;
  for (bool grew = true; grew;) {
    grew = false;
    for (const Joint& k : m.joints)
      if (in[std::size_t(k.parent_body)] && !in[std::size_t(k.child_body)])
        in[std::size_t(k.child_body)] = 1, grew = true;
  }
  return in;
}

/// The inverse of a joint: the values of joint `j`'s coordinates that put its child body at
/// `child_in_parent` (the child body's pose in the parent body's frame, e.g. two measured bone
/// poses A^-1 B), written into `q` (all of the model's coordinates; the others are kept: a
/// function of another joint's coordinate reads them). Gauss-Newton on the joint's spatial
/// transform (rotation error as an angle-axis vector, translation in metres) from q's values;
/// returns the remaining pose error (rad + m), so a caller can refuse a pose the joint cannot
/// reach (a locked or coupled axis). Throws Error for a joint without coordinates.
inline double joint_coordinates(const Model& m, int j, const Pose<double>& child_in_parent, std::vector<double>& q,
                                int iterations = 50) {
  const Joint& joint = m.joints[std::size_t(j)];
  if (joint.coordinates.empty()) throw Error(m.path + ": joint " + joint.name + " has no coordinates to solve");
  if (q.size() != m.coordinates.size())
    throw Error(m.path + ": " + std::to_string(q.size()) + " coordinate values for " +
                std::to_string(m.coordinates.size()) + " coordinates");
  const Pose<double> target = m.frames[std::size_t(joint.parent_frame)].pose.inverse() * child_in_parent *
                              m.frames[std::size_t(joint.child_frame)].pose;  // in the joint's frames
  const auto error = [&](const std::vector<double>& x) {
    const Pose<double> p = joint.transform(x);
    const Eigen::AngleAxisd turn(target.linear() * p.linear().transpose());
    Eigen::Matrix<double, 6, 1> e;
    e.head<3>() = turn.angle() * turn.axis();
    e.tail<3>() = target.translation() - p.translation();
    return e;
  };
  const std::size_t n = joint.coordinates.size();
  Eigen::Matrix<double, 6, 1> e0 = error(q);
  double norm = e0.norm();
  for (int it = 0; it < iterations && norm > 1e-13; ++it) {
    Eigen::MatrixXd jac(6, Eigen::Index(n));
    for (std::size_t k = 0; k < n; ++k) {
      const auto c = std::size_t(joint.coordinates[k]);
      const double h = 1e-7, keep = q[c];
      q[c] = keep + h;
      const Eigen::Matrix<double, 6, 1> ep = error(q);
      q[c] = keep - h;
      const Eigen::Matrix<double, 6, 1> em = error(q);
      q[c] = keep;
      jac.col(Eigen::Index(k)) = -(ep - em) / (2 * h);  // d(pose)/dq: the error falls as q moves
    }
    const Eigen::VectorXd step = jac.completeOrthogonalDecomposition().solve(e0);
    std::vector<double> trial = q;
    for (std::size_t k = 0; k < n; ++k) trial[std::size_t(joint.coordinates[k])] += step[Eigen::Index(k)];
    const Eigen::Matrix<double, 6, 1> et = error(trial);
    if (!(et.norm() < norm)) break;  // no progress: the pose is as near as this joint gets
    q = trial;
    e0 = et;
    norm = et.norm();
  }
  return norm;
}

}  // namespace raycontact::opensim
