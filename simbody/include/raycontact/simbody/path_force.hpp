#pragma once
/// An OpenSim GeometryPath at a Simbody state (issue 28 item 2), shared by the ligament and muscle
/// force elements: the bodies' poses and velocities read from the state once per evaluation
/// (BodyMotion), the path placed over its wraps (opensim::place_path), its lengthening speed, and
/// a tension applied along it.
#include <vector>

#include <raycontact/opensim/paths.hpp>

#include "model_builder.hpp"

namespace raycontact::simbody {

/// Every body's pose, origin velocity and angular velocity in ground at a state (opensim::Model's
/// body order).
struct BodyMotion {
  std::vector<Pose<double>> pose;
  std::vector<Eigen::Vector3d> velocity, angular;
  std::vector<SimTK::MobilizedBodyIndex> index;
  /// Velocity in ground of the point `p` (ground) fixed in body `b`.
  [[nodiscard]] Eigen::Vector3d point_velocity(int b, const Eigen::Vector3d& p) const {
    const auto i = std::size_t(b);
    return velocity[i] + angular[i].cross(p - pose[i].translation());
  }
};

/// Reads the bodies' motion from `s` (realized to positions; to velocities for the velocities,
/// `with_velocities`).
inline BodyMotion body_motion(const SimbodyModel& m, const SimTK::State& s, bool with_velocities = true) {
  BodyMotion b;
  b.pose.reserve(m.body.size());
  for (const SimTK::MobilizedBody& mb : m.body) {
    b.pose.push_back(to_pose(mb.getBodyTransform(s)));
    b.index.push_back(mb.getMobilizedBodyIndex());
    if (with_velocities) {
      const SimTK::SpatialVec& v = mb.getBodyVelocity(s);
      b.angular.emplace_back(v[0][0], v[0][1], v[0][2]);
      b.velocity.emplace_back(v[1][0], v[1][1], v[1][2]);
    }
  }
  return b;
}

/// Every body's pose in ground at state `s` (opensim::Model's body order).
inline std::vector<Pose<double>> body_poses(const SimbodyModel& m, const SimTK::State& s) {
  return body_motion(m, s, false).pose;
}

/// d(length)/dt of a placed path: over each straight segment the unit vector times the relative
/// velocity of its ends, each end moving with the body it is fixed in (a wrap's tangent points
/// with the wrap's body: the path is the shortest, so their sliding changes its length only to
/// second order, and the arc turns with its surface).
inline double path_speed(const BodyMotion& b, const opensim::PlacedPath& p) {
  double speed = 0;
  for (std::size_t k = 0; k + 1 < p.nodes.size(); ++k) {
    if (p.arc[k] > 0) continue;
    const Eigen::Vector3d d = p.nodes[k + 1] - p.nodes[k];
    const double l = d.norm();
    if (!(l > 0)) continue;
    speed += d.dot(b.point_velocity(p.body[k + 1], p.nodes[k + 1]) - b.point_velocity(p.body[k], p.nodes[k])) / l;
  }
  return speed;
}

/// Applies `tension` (N) along a placed path: every node pulled toward its neighbours along the
/// straight segments, on the body it is fixed in (at a wrap, the tangent points pull on the wrap
/// surface's body: the frictionless surface's reaction on the arc). Forces and their moments
/// about each body's origin, in ground, as Simbody's body forces.
inline void apply_path_tension(const BodyMotion& b, const opensim::PlacedPath& p, double tension,
                               SimTK::Vector_<SimTK::SpatialVec>& body_forces) {
  if (!(tension > 0)) return;
  for (std::size_t k = 0; k < p.nodes.size(); ++k) {
    Eigen::Vector3d pull = Eigen::Vector3d::Zero();
    if (k > 0 && p.arc[k - 1] == 0) pull += (p.nodes[k - 1] - p.nodes[k]).normalized();
    if (k + 1 < p.nodes.size() && p.arc[k] == 0) pull += (p.nodes[k + 1] - p.nodes[k]).normalized();
    const auto i = std::size_t(p.body[k]);
    const Eigen::Vector3d f = tension * pull;
    const Eigen::Vector3d torque = (p.nodes[k] - b.pose[i].translation()).cross(f);
    body_forces[b.index[i]] += SimTK::SpatialVec(to_simtk(torque), to_simtk(f));
  }
}

}  // namespace raycontact::simbody
