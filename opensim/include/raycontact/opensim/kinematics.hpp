#pragma once
/// Forward kinematics of an opensim::Model: every body's pose in ground at a set of coordinate
/// values, through the joint tree (child in ground = parent body in ground x parent frame x joint
/// transform x child frame^-1).
#include <string>
#include <vector>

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

}  // namespace raycontact::opensim
