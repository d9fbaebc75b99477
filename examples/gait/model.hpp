#pragma once
/// The knee model of the gait example: bodies, joints (OpenSim CustomJoint convention), ligaments
/// (Blankevoort 1991 springs), muscles (straight lines through via points), two contact pairs.
/// Units: metres, newtons, radians. Frames: the femur frame (x anterior, y superior, z lateral,
/// right knee) is the ground of the quasi-static problem.
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include <raycontact/contact.hpp>

#include "../common/knee_joint.hpp"

namespace gait {

using Vec3 = Eigen::Vector3d;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using Pose = raycontact::Pose<double>;

enum Body : int { femur = 0, tibia = 1, patella = 2 };

/// OpenSim CustomJoint with the Lenhart knee's spatial transform: the child frame is rotated by
/// R = Rz(-q0) Rx(q1) Ry(q2) (flexion about z with coefficient -1, then adduction about the new x,
/// then internal rotation about the new y, body-fixed) and translated by offset + (q3, q4, q5) in
/// the parent frame. q: flexion, adduction, rotation (rad), tx, ty, tz (m).
inline Pose custom_joint(const Vec6& q, const Vec3& offset = Vec3::Zero()) {
  return raycontact::apps::knee_joint_pose(q[0], q[1], q[2], offset + q.tail<3>());
}

/// Blankevoort & Huiskes (1991) ligament law, as OpenSim JAM's Blankevoort1991Ligament: zero in
/// compression; toe region f = k e^2 / (2 e_t) up to the transition strain e_t; linear
/// f = k (e - e_t / 2) beyond (continuous value and slope at e_t); plus damping c k de/dt while
/// stretched and lengthening in the toe or linear region (c = 0.003 s in the Lenhart model; the
/// quasi-static solve passes de/dt = 0). k in N (force per unit strain).
struct Blankevoort {
  double stiffness = 0;     // k, N
  double slack_length = 0;  // m
  double transition_strain = 0.06;
  double damping = 0.003;  // s
};

inline double blankevoort_force(const Blankevoort& b, double strain, double strain_rate = 0) {
  if (!(strain > 0)) return 0;
  const double e_t = b.transition_strain;
  const double elastic =
      strain < e_t ? b.stiffness * strain * strain / (2 * e_t) : b.stiffness * (strain - 0.5 * e_t);
  const double damp = strain_rate > 0 ? b.damping * b.stiffness * strain_rate : 0;
  return elastic + damp;
}

/// df/de of the elastic part.
inline double blankevoort_slope(const Blankevoort& b, double strain) {
  if (!(strain > 0)) return 0;
  return strain < b.transition_strain ? b.stiffness * strain / b.transition_strain : b.stiffness;
}

/// A point fixed in a body.
struct PathPoint {
  Body body;
  Vec3 local;
};

/// A ligament bundle: a path of straight segments (origin, via points, insertion).
struct Ligament {
  std::string name;
  std::vector<PathPoint> path;
  Blankevoort law;
};

/// A muscle: a path of straight segments; force = activation x max isometric force (no
/// force-length-velocity or tendon: a documented simplification of the example).
struct Muscle {
  std::string name;
  std::vector<PathPoint> path;
  double max_force = 0;  // N
};

/// Body poses in the femur frame from the 12 coordinates (6 tibiofemoral, 6 patellofemoral).
struct Coordinates {
  Vec6 tf = Vec6::Zero();
  Vec6 pf = Vec6::Zero();
};

struct Model {
  std::string name;
  double body_mass = 61;               // kg (the Lenhart subject)
  Vec3 patella_offset = Vec3::Zero();  // patella frame origin in the femur frame at pf = 0
  raycontact::ContactPair<double> tf_pair, pf_pair;  // casting tibia / patella, target femur
  std::vector<Ligament> ligaments;
  std::vector<Muscle> muscles;
  /// Tibial plateau outline (tibia frame, m) for the COP plot: polylines.
  std::vector<std::vector<Vec3>> plateau_outline;
  /// Counted simplifications of a model read from a file (see opensim_model.hpp).
  std::size_t points_skipped = 0;   // path points left out (moving, conditional, unconnected)
  std::size_t wrap_via_points = 0;  // wrap surfaces replaced by one via point

  [[nodiscard]] std::array<Pose, 3> poses(const Coordinates& q) const {
    return {Pose::Identity(), custom_joint(q.tf), custom_joint(q.pf, patella_offset)};
  }
};

inline Vec3 world(const std::array<Pose, 3>& poses, const PathPoint& p) {
  return poses[p.body] * p.local;
}

inline double path_length(const std::array<Pose, 3>& poses, const std::vector<PathPoint>& path) {
  double l = 0;
  for (std::size_t i = 1; i < path.size(); ++i)
    l += (world(poses, path[i]) - world(poses, path[i - 1])).norm();
  return l;
}

inline double ligament_strain(const Ligament& g, const std::array<Pose, 3>& poses) {
  return path_length(poses, g.path) / g.law.slack_length - 1;
}

}  // namespace gait
