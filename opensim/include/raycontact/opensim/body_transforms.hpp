#pragma once
/// Measured bone poses as OpenSim JAM writes them (JointMechanicsTool's input_transforms_file;
/// jam-resources' dynamic-MRI `*_body_transformations.sto`): a table whose columns BODY_T11 ..
/// BODY_T44 are each body's 4x4 pose in ground, row-major, in metres. `read_body_transforms`
/// reads them; `transform_coordinates` turns them into a model's joint coordinates (the inverse of
/// each joint's spatial transform: opensim::joint_coordinates), so measured kinematics compare
/// with a simulation's coordinates by the model's own definitions.
#include <string>
#include <vector>

#include "kinematics.hpp"
#include "table.hpp"

namespace raycontact::opensim {

struct BodyTransforms {
  std::string path;
  std::vector<double> time;                   // the table's first column
  std::vector<std::string> bodies;            // in the columns' order
  std::vector<std::vector<Pose<double>>> pose;  // [row][body], in ground
  [[nodiscard]] int body(const std::string& name) const {
    for (std::size_t b = 0; b < bodies.size(); ++b)
      if (bodies[b] == name) return int(b);
    return -1;
  }
};

/// Reads a body-transformations table. Throws Error naming the file for a body without all 16
/// columns, a last row that is not 0 0 0 1, a rotation that is not proper orthonormal (to 1e-4:
/// JAM's own files are orthonormal to 6e-6; each is replaced by its nearest rotation), or a value
/// that is not finite.
inline BodyTransforms read_body_transforms(const std::string& path) {
  const Table t = read_table(path);
  BodyTransforms out;
  out.path = path;
  std::vector<std::size_t> first;  // column of each body's T11
  for (std::size_t c = 1; c < t.columns.size(); ++c) {
    const std::string& n = t.columns[c];
    if (n.size() > 4 && n.compare(n.size() - 4, 4, "_T11") == 0) {
      out.bodies.push_back(n.substr(0, n.size() - 4));
      first.push_back(c);
    }
  }
  if (out.bodies.empty()) throw Error(path + ": no BODY_T11 .. BODY_T44 columns");
  for (std::size_t b = 0; b < out.bodies.size(); ++b)
    for (int k = 0; k < 16; ++k) {
      const std::string want = out.bodies[b] + "_T" + std::to_string(k / 4 + 1) + std::to_string(k % 4 + 1);
      if (first[b] + std::size_t(k) >= t.columns.size() || t.columns[first[b] + std::size_t(k)] != want)
        throw Error(path + ": body " + out.bodies[b] + ": column " + want + " missing or out of order");
    }
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    out.time.push_back(t.rows[r][0]);
    std::vector<Pose<double>> row;
    for (std::size_t b = 0; b < out.bodies.size(); ++b) {
      Eigen::Matrix4d m;
      for (int k = 0; k < 16; ++k) m(k / 4, k % 4) = t.rows[r][first[b] + std::size_t(k)];
      const std::string where = path + ": row " + std::to_string(r + 1) + ", body " + out.bodies[b] + ": ";
      if (!m.allFinite()) throw Error(where + "a value is not finite");
      if ((m.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).norm() > 1e-9) throw Error(where + "last row is not 0 0 0 1");
      const Eigen::Matrix3d rot = m.topLeftCorner<3, 3>();
      if ((rot.transpose() * rot - Eigen::Matrix3d::Identity()).norm() > 1e-4 || rot.determinant() < 0)
        throw Error(where + "the rotation is not a proper orthonormal matrix (a mirror or a scale)");
      const Eigen::JacobiSVD<Eigen::Matrix3d> svd(rot, Eigen::ComputeFullU | Eigen::ComputeFullV);
      Pose<double> p = Pose<double>::Identity();
      p.linear() = svd.matrixU() * svd.matrixV().transpose();  // the nearest rotation
      p.translation() = m.topRightCorner<3, 1>();
      row.push_back(p);
    }
    out.pose.push_back(std::move(row));
  }
  return out;
}

/// A measured joint's coordinates along a BodyTransforms table (transform_coordinates).
struct MeasuredJoint {
  std::vector<std::vector<double>> q;  // [row]: all of the model's coordinates (defaults elsewhere)
  double worst_residual = 0;           // largest pose misfit over the rows (rad + m)
  /// Rows (0-based) where the child turned by more than `jump_degrees` relative to the parent
  /// since the previous row (cyclically): a tracking failure, not a motion (a knee cycle at
  /// 0.5 Hz sampled 30 times a second turns the patella by less than 7 deg a frame).
  std::vector<std::size_t> jumps;
  double largest_step_degrees = 0;
};

/// Per row of `bt`, the coordinates of joint `joint` of model `m` that put its child body where
/// the measurement puts it relative to its parent body (both bodies must be in the table, by the
/// model's names), each row's solve started from the previous row's answer. Rows whose relative
/// rotation jumps by more than `jump_degrees` are listed (MeasuredJoint::jumps), not dropped.
inline MeasuredJoint transform_coordinates(const Model& m, const BodyTransforms& bt, const std::string& joint,
                                           double jump_degrees = 20) {
  const int j = m.joint(joint);
  if (j < 0) throw Error(m.path + ": no joint " + joint);
  const Joint& jt = m.joints[std::size_t(j)];
  const int parent = bt.body(m.bodies[std::size_t(jt.parent_body)].name);
  const int child = bt.body(m.bodies[std::size_t(jt.child_body)].name);
  if (parent < 0 || child < 0)
    throw Error(bt.path + ": joint " + joint + " needs the poses of " + m.bodies[std::size_t(jt.parent_body)].name +
                " and " + m.bodies[std::size_t(jt.child_body)].name);
  MeasuredJoint out;
  std::vector<double> q = m.default_coordinates();
  const std::size_t n = bt.pose.size();
  const auto rel = [&](std::size_t r) {
    return Pose<double>(bt.pose[r][std::size_t(parent)].inverse() * bt.pose[r][std::size_t(child)]);
  };
  Pose<double> previous = n ? rel(n - 1) : Pose<double>::Identity();  // cyclically, row 0 follows the last
  for (std::size_t r = 0; r < n; ++r) {
    const Pose<double> now = rel(r);
    out.worst_residual = std::max(out.worst_residual, joint_coordinates(m, j, now, q));
    out.q.push_back(q);
    const Eigen::Matrix3d step = previous.linear().transpose() * now.linear();
    previous = now;
    const double deg = Eigen::AngleAxisd(step).angle() * 180 / pi<double>;
    out.largest_step_degrees = std::max(out.largest_step_degrees, deg);
    if (deg > jump_degrees) out.jumps.push_back(r);
  }
  return out;
}

}  // namespace raycontact::opensim
