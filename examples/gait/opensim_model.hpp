#pragma once
/// The real knee: Lenhart 2015 meshes, ligaments and muscles read from an OpenSim JAM model
/// (.osim, XML through pugixml), walking data from .mot/.sto files. What is read:
/// - every Blankevoort1991Ligament (linear_stiffness, slack_length, transition_strain,
///   damping_coefficient, path points);
/// - every Millard2012EquilibriumMuscle whose path crosses the knee (points on the thigh side and
///   on the shank or patella), with max_isometric_force and its fixed path points;
/// - the joints' offset frames, to carry points on pelvis, femur_r, tibia_r, talus_r, calcn_r
///   into the three solved bodies with the other joints at zero (hip, ankle, subtalar held).
/// Simplified: a wrap surface a path crosses at the model pose becomes one fixed via point (see
/// add_wrap_via_point). Not read: moving and conditional path points (skipped, counted), muscle
/// force-length-velocity (force = activation x max force).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <pugixml.hpp>

#include <raycontact/contact/thickness.hpp>
#include <raycontact/core/error.hpp>
#include <raycontact/geometry/rotation.hpp>
#include <raycontact/mesh/stl.hpp>
#include <raycontact/tree/build.hpp>

#include "normative.hpp"
#include "synthetic_model.hpp"

namespace gait {

/// A numeric table from an OpenSim .mot/.sto file: header up to "endheader", a line of column
/// names, rows of numbers. Angles stay as written (see in_degrees).
struct Table {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
  bool in_degrees = false;
  std::string path;

  [[nodiscard]] std::size_t column(const std::string& name) const {
    for (std::size_t i = 0; i < columns.size(); ++i)
      if (columns[i] == name) return i;
    throw raycontact::Error(path + ": no column '" + name + "'");
  }
  /// Linear interpolation of column `c` at time `t` (column 0), clamped to the table's range.
  [[nodiscard]] double at(std::size_t c, double t) const {
    if (t <= rows.front()[0]) return rows.front()[c];
    if (t >= rows.back()[0]) return rows.back()[c];
    std::size_t i = 1;
    while (rows[i][0] < t) ++i;
    const double w = (t - rows[i - 1][0]) / (rows[i][0] - rows[i - 1][0]);
    return (1 - w) * rows[i - 1][c] + w * rows[i][c];
  }
};

inline Table read_table(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw raycontact::Error(path + ": cannot open (missing file?)");
  Table t;
  t.path = path;
  std::string line;
  int lineno = 0;
  bool header_done = false;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.rfind("inDegrees=yes", 0) == 0) t.in_degrees = true;
    if (line.rfind("endheader", 0) == 0) {
      header_done = true;
      break;
    }
  }
  if (!header_done)
    throw raycontact::Error(path + ": no 'endheader' line (not an OpenSim .mot/.sto file)");
  while (std::getline(in, line)) {
    ++lineno;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    std::istringstream s(line);
    std::string w;
    while (s >> w) t.columns.push_back(w);
    break;
  }
  if (t.columns.empty() || t.columns[0] != "time")
    throw raycontact::Error(path + ": the column line must start with 'time'");
  while (std::getline(in, line)) {
    ++lineno;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    std::vector<double> row;
    const char* p = line.c_str();
    for (;;) {
      while (*p == ' ' || *p == '\t' || *p == '\r') ++p;
      if (!*p) break;
      char* end = nullptr;
      const double v = std::strtod(p, &end);
      if (end == p || !std::isfinite(v))
        throw raycontact::Error(path + ":" + std::to_string(lineno) +
                                ": not a finite number near '" + std::string(p).substr(0, 16) +
                                "'");
      row.push_back(v);
      p = end;
    }
    if (row.size() != t.columns.size())
      throw raycontact::Error(path + ":" + std::to_string(lineno) + ": " +
                              std::to_string(row.size()) + " values for " +
                              std::to_string(t.columns.size()) + " columns (truncated?)");
    if (!t.rows.empty() && !(row[0] > t.rows.back()[0]))
      throw raycontact::Error(path + ":" + std::to_string(lineno) + ": time does not increase");
    t.rows.push_back(std::move(row));
  }
  if (t.rows.size() < 2) throw raycontact::Error(path + ": fewer than two rows of data");
  return t;
}

/// The patella frame in the femur frame at the Lenhart model's default pf_r coordinates (data
/// README): translating the patella meshes by it gives their model pose.
inline const Vec3 kLenhartPatellaOffset(0.053, 0.005, 0.004);

namespace detail {

inline Vec3 vec3_of(const pugi::xml_node& n, const std::string& what, const std::string& path) {
  std::istringstream s(n.child_value());
  Vec3 v;
  if (!(s >> v.x() >> v.y() >> v.z()) || !v.allFinite())
    throw raycontact::Error(path + ": " + what + " is not three numbers");
  return v;
}

/// An OpenSim orientation (body-fixed X-Y-Z angles) of a node.
inline Eigen::Matrix3d orientation_of(const pugi::xml_node& n, const std::string& what,
                                      const std::string& path) {
  const Vec3 a = vec3_of(n, what, path);
  return raycontact::rotation_xyz(a.x(), a.y(), a.z());
}

inline std::string last_name(std::string s) {
  const auto k = s.find_last_of('/');
  return k == std::string::npos ? s : s.substr(k + 1);
}

/// Frames of an .osim: each body, and each joint offset frame as (base body, pose in it).
/// Rigid links between bodies from every joint at zero coordinates, except the solved knee and
/// patellofemoral joints.
struct FrameGraph {
  std::map<std::string, std::pair<std::string, Pose>> frames;  // frame -> (body, pose in body)
  std::map<std::string, std::vector<std::pair<std::string, Pose>>>
      links;  // body -> (body, pose of other in this)

  /// Pose of `frame` in `body` (one of the solved bodies), or false if not rigidly connected.
  bool pose_in(const std::string& frame, const std::string& body, Pose& out) const {
    auto f = frames.find(frame);
    const std::string start = f == frames.end() ? frame : f->second.first;
    const Pose local = f == frames.end() ? Pose::Identity() : f->second.second;
    std::map<std::string, Pose> seen{{body, Pose::Identity()}};
    std::vector<std::string> todo{body};
    while (!todo.empty()) {
      const std::string b = todo.back();
      todo.pop_back();
      if (b == start) {
        out = seen[b] * local;
        return true;
      }
      auto l = links.find(b);
      if (l == links.end()) continue;
      for (const auto& [other, pose] : l->second)
        if (!seen.count(other)) {
          seen[other] = seen[b] * pose;
          todo.push_back(other);
        }
    }
    return false;
  }
};

inline FrameGraph frame_graph(const pugi::xml_node& model, const std::string& path) {
  FrameGraph g;
  for (const pugi::xml_node& joint : model.child("JointSet").child("objects").children()) {
    const std::string jname = joint.attribute("name").value();
    for (const pugi::xml_node& f : joint.child("frames").children("PhysicalOffsetFrame")) {
      const std::string body = last_name(f.child_value("socket_parent"));
      Pose p = Pose::Identity();
      p.translate(vec3_of(f.child("translation"), jname + " frame translation", path));
      p.linear() = orientation_of(f.child("orientation"), jname + " frame orientation", path);
      g.frames[f.attribute("name").value()] = {body, p};
    }
    if (jname == "knee_r" || jname == "pf_r") continue;
    const std::string pf = last_name(joint.child_value("socket_parent_frame")),
                      cf = last_name(joint.child_value("socket_child_frame"));
    auto a = g.frames.find(pf), b = g.frames.find(cf);
    const std::string pb = a == g.frames.end() ? pf : a->second.first,
                      cb = b == g.frames.end() ? cf : b->second.first;
    const Pose pp = a == g.frames.end() ? Pose::Identity() : a->second.second;
    const Pose cp = b == g.frames.end() ? Pose::Identity() : b->second.second;
    const Pose child_in_parent = pp * cp.inverse();  // the joint's transform is identity at zero
    g.links[pb].push_back({cb, child_in_parent});
    g.links[cb].push_back({pb, child_in_parent.inverse()});
  }
  return g;
}

}  // namespace detail

/// A wrap surface (ellipsoid, or cylinder about its local z) in a solved body's frame.
struct WrapSurface {
  Body body;
  Pose pose;       // wrap frame in the body
  Vec3 semi_axes;  // ellipsoid semi-axes; cylinder: (r, r, huge)
};

/// Wrapping replaced by one fixed via point: if the straight path crosses the wrap surface at
/// the model pose, the point where the surface meets the ray from the wrap centre through the
/// path's closest approach becomes a via point on the wrap's body. Exact at the model pose in
/// the plane of the path, an approximation away from it (documented in the README).
inline void add_wrap_via_point(std::vector<PathPoint>& path, const WrapSurface& w,
                               const std::array<Pose, 3>& poses) {
  const Vec3 centre = poses[w.body] * w.pose.translation();
  const Eigen::Matrix3d r = poses[w.body].linear() * w.pose.linear();
  for (std::size_t k = 0; k + 1 < path.size(); ++k) {
    const Vec3 a = world(poses, path[k]), b = world(poses, path[k + 1]);
    const Vec3 ab = b - a;
    const double t = std::clamp((centre - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
    const Vec3 local = r.transpose() * (a + t * ab - centre);  // closest approach, wrap frame
    const Vec3 scaled = local.cwiseQuotient(w.semi_axes);
    if (!(scaled.norm() < 1) || !(local.norm() > 0)) continue;
    // A cylinder, or an ellipsoid much longer along one axis (as the condylar ones): go out
    // radially, keeping the closest approach's position along that axis.
    int axis = -1;
    Eigen::Index longest = 0;
    const double big = w.semi_axes.maxCoeff(&longest);
    Vec3 others = w.semi_axes;
    others[longest] = 0;
    if (big > 2 * others.maxCoeff()) axis = int(longest);
    Vec3 dir = local, along = Vec3::Zero();
    if (axis >= 0) {
      along[axis] = local[axis];
      dir[axis] = 0;
    }
    if (!(dir.norm() > 0)) continue;
    dir.normalize();
    const Vec3 on = dir / dir.cwiseQuotient(w.semi_axes).norm() + along;  // surface point along dir
    const Vec3 x = centre + r * on;
    path.insert(path.begin() + long(k) + 1, PathPoint{w.body, poses[w.body].inverse() * x});
    return;
  }
}

struct OsimSoftTissue {
  std::vector<Ligament> ligaments;
  std::vector<Muscle> muscles;
  std::size_t points_skipped = 0;   // moving / conditional path points, or frames not connected
  std::size_t wrap_via_points = 0;  // wrap surfaces replaced by a via point
};

/// Ligaments and knee-crossing muscles of an OpenSim JAM knee model (bodies femur_distal_r,
/// tibia_proximal_r, patella_r as femur, tibia, patella). Throws naming the file on a missing or
/// malformed file.
inline OsimSoftTissue read_osim_soft_tissue(const std::string& path) {
  pugi::xml_document doc;
  const pugi::xml_parse_result r = doc.load_file(path.c_str());
  if (!r) {
    std::ifstream probe(path);
    if (!probe) throw raycontact::Error(path + ": cannot open (missing file?)");
    throw raycontact::Error(path + ": XML error at byte " + std::to_string(r.offset) + ": " +
                            r.description());
  }
  const pugi::xml_node model = doc.child("OpenSimDocument").child("Model");
  if (!model) throw raycontact::Error(path + ": no <OpenSimDocument><Model> element");
  const detail::FrameGraph g = detail::frame_graph(model, path);
  const std::pair<Body, std::string> solved[] = {
      {femur, "femur_distal_r"}, {tibia, "tibia_proximal_r"}, {patella, "patella_r"}};
  OsimSoftTissue out;
  // Wrap surfaces of the bodies rigidly connected to a solved body.
  std::map<std::string, WrapSurface> wraps;
  for (const pugi::xml_node& b : model.child("BodySet").child("objects").children("Body"))
    for (const pugi::xml_node& w : b.child("WrapObjectSet").child("objects").children()) {
      const std::string kind = w.name();
      if (kind != "WrapEllipsoid" && kind != "WrapCylinder") continue;
      for (const auto& [body, name] : solved) {
        Pose base;
        if (!g.pose_in(b.attribute("name").value(), name, base)) continue;
        Pose local = Pose::Identity();
        local.translate(detail::vec3_of(w.child("translation"), "wrap translation", path));
        local.linear() =
            detail::orientation_of(w.child("xyz_body_rotation"), "wrap rotation", path);
        Vec3 axes;
        if (kind == "WrapEllipsoid")
          axes = detail::vec3_of(w.child("dimensions"), "wrap dimensions", path);
        else
          axes = Vec3(std::atof(w.child_value("radius")), std::atof(w.child_value("radius")), 1e9);
        if (axes.minCoeff() > 0) wraps[w.attribute("name").value()] = {body, base * local, axes};
        break;
      }
    }
  const std::array<Pose, 3> model_pose{Pose::Identity(), Pose::Identity(),
                                       custom_joint(Vec6::Zero(), kLenhartPatellaOffset)};
  auto wrap_path = [&](const pugi::xml_node& force, std::vector<PathPoint>& pts) {
    for (const pugi::xml_node& pw :
         force.child("GeometryPath").child("PathWrapSet").child("objects").children()) {
      auto w = wraps.find(pw.child_value("wrap_object"));
      if (w == wraps.end()) continue;
      const std::size_t before = pts.size();
      add_wrap_via_point(pts, w->second, model_pose);
      out.wrap_via_points += pts.size() - before;
    }
  };
  auto read_path = [&](const pugi::xml_node& force, std::vector<PathPoint>& pts) {
    for (const pugi::xml_node& p :
         force.child("GeometryPath").child("PathPointSet").child("objects").children()) {
      if (std::string(p.name()) != "PathPoint") {
        ++out.points_skipped;
        continue;
      }
      const std::string frame = detail::last_name(p.child_value("socket_parent_frame"));
      const Vec3 loc = detail::vec3_of(
          p.child("location"), std::string(force.attribute("name").value()) + " path point", path);
      bool placed = false;
      for (const auto& [body, name] : solved) {
        Pose pose;
        if (g.pose_in(frame, name, pose)) {
          pts.push_back({body, pose * loc});
          placed = true;
          break;
        }
      }
      if (!placed) ++out.points_skipped;
    }
  };
  const pugi::xml_node forces = model.child("ForceSet").child("objects");
  for (const pugi::xml_node& f : forces.children("Blankevoort1991Ligament")) {
    Ligament l;
    l.name = f.attribute("name").value();
    l.law.stiffness = std::atof(f.child_value("linear_stiffness"));
    l.law.slack_length = std::atof(f.child_value("slack_length"));
    if (f.child("transition_strain"))
      l.law.transition_strain = std::atof(f.child_value("transition_strain"));
    if (f.child("damping_coefficient"))
      l.law.damping = std::atof(f.child_value("damping_coefficient"));
    if (!(l.law.stiffness > 0 && l.law.slack_length > 0 && l.law.transition_strain > 0))
      throw raycontact::Error(path + ": ligament " + l.name +
                              " has a non-positive stiffness, slack length or transition strain");
    read_path(f, l.path);
    if (l.path.size() < 2) continue;
    wrap_path(f, l.path);
    out.ligaments.push_back(std::move(l));
  }
  for (const pugi::xml_node& f : forces.children("Millard2012EquilibriumMuscle")) {
    Muscle m;
    m.name = f.attribute("name").value();
    m.max_force = std::atof(f.child_value("max_isometric_force"));
    read_path(f, m.path);
    bool thigh = false, shank = false;
    for (const auto& p : m.path) (p.body == femur ? thigh : shank) = true;
    if (!(thigh && shank && m.max_force > 0)) continue;
    wrap_path(f, m.path);
    out.muscles.push_back(std::move(m));
  }
  if (out.ligaments.empty()) throw raycontact::Error(path + ": no Blankevoort1991Ligament found");
  return out;
}

/// Boundary edges of a mesh, as segments (tibia frame), for the COP plot's outline.
inline std::vector<std::vector<Vec3>> boundary_segments(const raycontact::TriangleMesh<double>& m) {
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> uses;
  for (const auto& f : m.faces())
    for (int k = 0; k < 3; ++k) {
      std::uint32_t a = f[std::size_t(k)], b = f[std::size_t((k + 1) % 3)];
      if (a > b) std::swap(a, b);
      ++uses[{a, b}];
    }
  std::vector<std::vector<Vec3>> out;
  for (const auto& [e, n] : uses)
    if (n == 1) {
      const auto& a = m.vertices()[e.first];
      const auto& b = m.vertices()[e.second];
      out.push_back({Vec3(a.x, a.y, a.z), Vec3(b.x, b.y, b.z)});
    }
  return out;
}

/// The Lenhart 2015 knee from `dir` (data/lenhart2015): cartilage and bone STLs,
/// lenhart2015.osim. Contact as the paper: log law, E = 5 MPa, nu = 0.45, thickness from rays to
/// the bone. TF regions: medial z < 0 (tibia frame).
inline Model make_lenhart_model(const std::string& dir) {
  auto stl = [&](const std::string& name) {
    return raycontact::read_stl<double>(dir + "/lenhart2015-R-" + name + ".stl");
  };
  Model m;
  m.name = "Lenhart 2015 knee";
  m.patella_offset = kLenhartPatellaOffset;
  auto femur_c = stl("femur-cartilage"), tibia_c = stl("tibia-cartilage"),
       patella_c = stl("patella-cartilage");
  const auto femur_b = stl("femur-bone"), tibia_b = stl("tibia-bone"),
             patella_b = stl("patella-bone");
  auto thickness = [](const raycontact::TriangleMesh<double>& c,
                      const raycontact::TriangleMesh<double>& bone) {
    return raycontact::bone_ray_thickness(raycontact::seq, c, bone).thickness;
  };
  const auto cfg = gait_contact_config();
  std::vector<std::int32_t> compartment;  // 0 medial (z < 0), 1 lateral
  for (const auto& c : tibia_c.centroids()) compartment.push_back(c.z < 0 ? 0 : 1);
  const std::vector<double> femur_h = thickness(femur_c, femur_b);
  m.tf_pair =
      raycontact::make_contact_pair(raycontact::seq, tibia_c, femur_c, gait_layer(), gait_layer(),
                                    cfg, {thickness(tibia_c, tibia_b), femur_h, compartment, 2});
  m.pf_pair =
      raycontact::make_contact_pair(raycontact::seq, patella_c, femur_c, gait_layer(), gait_layer(),
                                    cfg, {thickness(patella_c, patella_b), femur_h, {}, 1});
  m.plateau_outline = boundary_segments(m.tf_pair.casting);
  OsimSoftTissue st = read_osim_soft_tissue(dir + "/lenhart2015.osim");
  m.ligaments = std::move(st.ligaments);
  m.muscles = std::move(st.muscles);
  m.points_skipped = st.points_skipped;
  m.wrap_via_points = st.wrap_via_points;
  return m;
}

/// The measured walking cycle of the Lenhart data over the ID file's time range (one right-leg
/// cycle, 1.26-2.32 s): flexion from inverse kinematics; the external force on the tibia from the
/// right foot's ground reaction (plate 2), its ground-frame components taken as femur-frame
/// components (x anterior, y up, z right; as for the built-in curves); the external knee
/// moments from the inverse-dynamics file. Its sign convention, checked against the physiology:
/// knee_flex_r_moment is positive (+24 N m) in loading response, where the knee needs an
/// internal extensor moment, and knee_add_r_moment positive in stance, where it needs an internal
/// abduction moment, so the file holds the loads the joint must resist in the coordinates'
/// directions: they are used as they are. Its translational forces are not used: they disagree
/// with the ground reaction (983 N at heel strike, where the plate reads 0).
struct MeasuredGait {
  Table ik, id, grf;
  [[nodiscard]] double t0() const { return id.rows.front()[0]; }
  [[nodiscard]] double t1() const { return id.rows.back()[0]; }
};

inline MeasuredGait read_measured_gait(const std::string& dir) {
  MeasuredGait g{read_table(dir + "/walking/overground_17_ik.mot"),
                 read_table(dir + "/walking/walking_inverse_dynamics.sto"),
                 read_table(dir + "/walking/overground_17_grf.mot")};
  (void)g.ik.column("knee_flex_r");
  for (const char* c : {"knee_flex_r_moment", "knee_add_r_moment", "knee_rot_r_moment"})
    (void)g.id.column(c);
  for (const char* c : {"ground_force_2_vx", "ground_force_2_vy", "ground_force_2_vz"})
    (void)g.grf.column(c);
  return g;
}

/// One frame of the measured cycle at `percent` (0-100 % of the ID file's time range).
inline GaitFrame measured_frame(const MeasuredGait& g, double percent, double mass) {
  const double t = g.t0() + (g.t1() - g.t0()) * percent / 100.0;
  const double bw = mass * 9.81;
  GaitFrame f;
  f.percent = percent;
  f.flexion_deg = g.ik.at(g.ik.column("knee_flex_r"), t) *
                  (g.ik.in_degrees ? 1.0 : 180.0 / 3.14159265358979323846);
  f.flexion_moment = g.id.at(g.id.column("knee_flex_r_moment"), t) / mass;
  f.adduction_moment = g.id.at(g.id.column("knee_add_r_moment"), t) / mass;
  f.rotation_moment = g.id.at(g.id.column("knee_rot_r_moment"), t) / mass;
  f.grf_ap_bw = g.grf.at(g.grf.column("ground_force_2_vx"), t) / bw;
  f.grf_vertical_bw = g.grf.at(g.grf.column("ground_force_2_vy"), t) / bw;
  f.grf_ml_bw = g.grf.at(g.grf.column("ground_force_2_vz"), t) / bw;
  return f;
}

}  // namespace gait
