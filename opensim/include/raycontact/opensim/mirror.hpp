#pragma once
/// The mirror image of an OpenSim model across the ground's x-y plane (z -> -z: OpenSim's
/// sagittal plane, x forward, y up, z to the right), a right knee made a left one and back:
/// - every position and frame is reflected (M = diag(1, 1, -1): points M p, frames M X M, inertia
///   M I M, gravity M g), contact and display meshes by a scale factor z -> -z (read_model_mesh
///   reverses the winding of a mirroring scale, so normals stay outward);
/// - a CustomJoint's rotation axis a becomes -M a and a translation axis M a, so every coordinate
///   keeps its value: the mirrored model at the same coordinate values is the mirror image of the
///   original's pose (M X(q) M), and the same motion file (its columns renamed) drives it;
/// - names ending in "_r" and "_l" swap (bodies, frames, joints, coordinates, wraps, ligaments,
///   muscles, contact meshes and forces): the right leg becomes the left one and the left the
///   right; wrap quadrants on z change sign.
/// What it is for: left-leg models and trials run through the same tools (a test that the tools
/// treat both sides alike: a mirrored model walks the mirrored trial to the same results).
#include <string>

#include <Eigen/Dense>

#include <raycontact/opensim/model.hpp>

namespace raycontact::opensim {

/// "knee_flex_r" <-> "knee_flex_l"; other names unchanged.
inline std::string mirror_name(const std::string& n) {
  if (n.size() < 3 || n[n.size() - 2] != '_') return n;
  const char s = n.back();
  if (s != 'r' && s != 'l') return n;
  std::string m = n;
  m.back() = s == 'r' ? 'l' : 'r';
  return m;
}

/// Each component of an OpenSim component path mirrored: "/jointset/knee_r/knee_rot_r" ->
/// "/jointset/knee_l/knee_rot_l".
inline std::string mirror_path(const std::string& p) {
  std::string out, part;
  for (char c : p + '/') {
    if (c == '/') {
      out += mirror_name(part);
      out += c;
      part.clear();
    } else {
      part += c;
    }
  }
  out.pop_back();
  return out;
}

namespace detail {
inline const Eigen::Matrix3d& mirror_matrix() {
  static const Eigen::Matrix3d m = Eigen::Vector3d(1, 1, -1).asDiagonal();
  return m;
}
inline Eigen::Vector3d mirror_point(const Eigen::Vector3d& p) { return {p.x(), p.y(), -p.z()}; }
inline Pose<double> mirror_pose(const Pose<double>& x) {
  const Eigen::Matrix3d& m = mirror_matrix();
  Pose<double> y = Pose<double>::Identity();
  y.linear() = m * x.linear() * m;
  y.translation() = mirror_point(x.translation());
  return y;
}
}  // namespace detail

/// The mirror image of `m` (see the file comment). Mesh files stay the same files, read mirrored.
inline Model mirror_model(const Model& m) {
  const Eigen::Matrix3d& mm = detail::mirror_matrix();
  Model r = m;
  r.name = m.name + " (mirrored)";
  r.gravity = detail::mirror_point(m.gravity);
  for (Body& b : r.bodies) {
    b.name = mirror_name(b.name);
    b.mass_center = detail::mirror_point(b.mass_center);
    b.inertia = mm * b.inertia * mm;
  }
  for (Frame& f : r.frames) {
    f.name = mirror_name(f.name);
    f.pose = detail::mirror_pose(f.pose);
  }
  for (Joint& j : r.joints) {
    j.name = mirror_name(j.name);
    for (int k = 0; k < 6; ++k) {
      const Eigen::Vector3d a = mm * j.axes[k].axis;
      j.axes[k].axis = k < 3 ? Eigen::Vector3d(-a) : a;  // M R(a, t) M = R(-M a, t)
    }
  }
  for (Coordinate& c : r.coordinates) c.name = mirror_name(c.name);
  for (WrapObject& w : r.wraps) {
    w.name = mirror_name(w.name);
    w.pose = detail::mirror_pose(w.pose);
    if (w.quadrant_axis == 2) w.quadrant_sign = -w.quadrant_sign;  // local z is mirrored too
  }
  auto path = [](GeometryPath& p) {
    for (PathPoint& q : p.points) q.location = detail::mirror_point(q.location);
  };
  for (Ligament& l : r.ligaments) l.name = mirror_name(l.name), path(l.path);
  for (Muscle& u : r.muscles) u.name = mirror_name(u.name), path(u.path);
  for (CoordinateSpring& s : r.springs) s.name = mirror_name(s.name);
  for (ContactMesh& c : r.contact_meshes) {
    c.name = mirror_name(c.name);
    c.pose = detail::mirror_pose(c.pose);
    c.scale.z() = -c.scale.z();
  }
  for (ContactForce& c : r.contact_forces) c.name = mirror_name(c.name);
  for (AttachedMesh& a : r.attached_meshes) {
    a.name = mirror_name(a.name);
    a.scale.z() = -a.scale.z();
  }
  return r;
}

}  // namespace raycontact::opensim
