#pragma once
/// An OpenSim model (.osim, OpenSim 4 XML) read with pugixml into plain structs: bodies with their
/// masses and centres of mass, offset frames, joints with their spatial transforms, coordinates,
/// the forces a knee model needs (Blankevoort1991Ligament, Millard2012EquilibriumMuscle paths and
/// strengths, SpringGeneralizedForce, Smith2018ArticularContactForce), wrap surfaces and
/// Smith2018ContactMesh entries. Everything else is listed by name in Model::unsupported, never
/// silently dropped. Units as in the file (metres, kilograms, newtons, radians).
///
/// Optional module: needs pugixml (Debian libpugixml-dev); the core never includes it.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <pugixml.hpp>

#include <raycontact/contact/pose.hpp>
#include <raycontact/core/constants.hpp>
#include <raycontact/core/error.hpp>
#include <raycontact/geometry/rotation.hpp>
#include <raycontact/wrapping/wrap.hpp>

namespace raycontact::opensim {

/// A scalar function of one coordinate, as OpenSim's Constant, LinearFunction, SimmSpline (read
/// as a natural cubic spline through its points) and MultiplierFunction (scale x inner).
struct Function {
  enum Kind { constant, linear, spline } kind = constant;
  double scale = 1;          // MultiplierFunction's factor (products of nested ones)
  bool multiplied = false;   // read through a MultiplierFunction (not a LinearFunction for OpenSim)
  double a = 0, b = 0;       // constant: a; linear: a x + b
  std::vector<double> x, y;  // spline knots
  std::vector<double> m;     // spline second derivatives at the knots (natural ends)

  [[nodiscard]] double value(double q) const { return scale * raw(q); }
  /// d^order value / dq^order (order 1 or 2; the spline's are its cubic's, the linear ends' the
  /// end slope and 0).
  [[nodiscard]] double derivative(double q, int order) const {
    if (kind == constant || order > 2) return 0;
    if (kind == linear) return order == 1 ? scale * a : 0;
    const std::size_t n = x.size();
    if (q <= x.front() || q >= x.back()) {
      if (order == 2) return 0;
      const bool lo = q <= x.front();
      const std::size_t i = lo ? 0 : n - 2;
      const double h = x[i + 1] - x[i];
      return scale * (lo ? (y[1] - y[0]) / h - h * (2 * m[0] + m[1]) / 6
                         : (y[n - 1] - y[n - 2]) / h + h * (m[n - 2] + 2 * m[n - 1]) / 6);
    }
    std::size_t i = std::size_t(std::upper_bound(x.begin(), x.end(), q) - x.begin()) - 1;
    const double h = x[i + 1] - x[i], t = (q - x[i]) / h, u = 1 - t;
    if (order == 2) return scale * (u * m[i] + t * m[i + 1]);
    return scale * ((y[i + 1] - y[i]) / h + h * ((1 - 3 * u * u) * m[i] + (3 * t * t - 1) * m[i + 1]) / 6);
  }

 private:
  [[nodiscard]] double raw(double q) const {
    if (kind == constant) return a;
    if (kind == linear) return a * q + b;
    const std::size_t n = x.size();
    if (q <= x.front() || q >= x.back()) {  // linear beyond the ends, with the end slopes
      const bool lo = q <= x.front();
      const std::size_t i = lo ? 0 : n - 2;
      const double h = x[i + 1] - x[i];
      const double slope = lo ? (y[1] - y[0]) / h - h * (2 * m[0] + m[1]) / 6
                              : (y[n - 1] - y[n - 2]) / h + h * (m[n - 2] + 2 * m[n - 1]) / 6;
      return (lo ? y[0] : y[n - 1]) + slope * (q - (lo ? x[0] : x[n - 1]));
    }
    std::size_t i = std::size_t(std::upper_bound(x.begin(), x.end(), q) - x.begin()) - 1;
    const double h = x[i + 1] - x[i], t = (q - x[i]) / h, u = 1 - t;
    return u * y[i] + t * y[i + 1] +
           h * h * ((u * u * u - u) * m[i] + (t * t * t - t) * m[i + 1]) / 6;
  }
};

/// One of a CustomJoint's six transform axes: value = function(coordinate), about (rotation) or
/// along (translation) `axis`. coordinate < 0: no coordinate (the function of 0).
struct TransformAxis {
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();
  int coordinate = -1;
  Function function;
};

/// OpenSim's Coordinate::MotionType: what a motion file's inDegrees converts (rotational only).
enum class MotionType { undefined, rotational, translational, coupled };

struct Coordinate {
  std::string name;
  int joint = -1;
  double default_value = 0, min = -1e30, max = 1e30;
  MotionType motion = MotionType::rotational;
  /// Converted from degrees when a motion says inDegrees=yes.
  [[nodiscard]] bool rotational() const { return motion == MotionType::rotational; }
  /// A motion file's value in the model's units (rad, m): degrees converted for rotational
  /// coordinates only, as OpenSim converts by motion type.
  [[nodiscard]] double from_motion(double v, bool in_degrees) const {
    return in_degrees && rotational() ? v * pi<double> / 180 : v;
  }
};

/// A frame fixed in a body: a body itself (identity) or a PhysicalOffsetFrame.
struct Frame {
  std::string name;
  int body = 0;  // 0 = ground
  Pose<double> pose = Pose<double>::Identity();
};

/// A joint: child body placed in the parent frame by the spatial transform (OpenSim CustomJoint
/// convention, as SimTK's FunctionBasedMobilizer: rotations about axes 1, 2, 3 in turn, each
/// about its axis in the frame left by the previous ones (body-fixed); the translations along
/// their axes in the parent frame). Weld: identity. Pin: rotation about the frames' z.
struct Joint {
  std::string name, type;
  int parent_frame = -1, child_frame = -1;  // indices into Model::frames
  int parent_body = 0, child_body = 0;
  std::vector<int> coordinates;
  TransformAxis axes[6];  // rotation1-3, translation1-3

  /// Pose<double> of the child frame in the parent frame at coordinate values q (all of the
  /// model's).
  [[nodiscard]] Pose<double> transform(const std::vector<double>& q) const {
    Pose<double> x = Pose<double>::Identity();
    Eigen::Vector3d t = Eigen::Vector3d::Zero();
    for (int k = 3; k < 6; ++k) t += value(k, q) * axes[k].axis;
    x.translation() = t;
    for (int k = 0; k < 3; ++k)
      x.linear() = x.linear() * Eigen::AngleAxisd(value(k, q), axes[k].axis).toRotationMatrix();
    return x;
  }
  [[nodiscard]] double value(int k, const std::vector<double>& q) const {
    const TransformAxis& a = axes[k];
    return a.function.value(a.coordinate >= 0 ? q[std::size_t(a.coordinate)] : 0.0);
  }
};

struct Body {
  std::string name;
  double mass = 0;
  Eigen::Vector3d mass_center = Eigen::Vector3d::Zero();
  int parent_joint = -1;
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();  // about the mass centre, body frame (kg m^2)
};

struct PathPoint {
  int frame = 0;
  Eigen::Vector3d location = Eigen::Vector3d::Zero();
};

struct GeometryPath {
  std::vector<PathPoint> points;
  std::vector<int> wraps;  // indices into Model::wraps, in the PathWrapSet's order
};

struct Ligament {
  std::string name;
  GeometryPath path;
  double linear_stiffness = 0, slack_length = 0, transition_strain = 0.06, damping = 0.003;
};

/// A muscle's path and the parameters of its fibre and tendon (Millard2012EquilibriumMuscle's,
/// OpenSim 4 defaults where the file gives none; raycontact/opensim/muscle.hpp uses them).
struct Muscle {
  std::string name, type;  // type: the element, e.g. Millard2012EquilibriumMuscle
  GeometryPath path;
  double max_isometric_force = 0;
  double optimal_fiber_length = 0;  // m; 0 where the file gives none
  double tendon_slack_length = 0;   // m
  double pennation_angle = 0;       // rad, at the optimal fibre length
  double max_contraction_velocity = 10;  // optimal fibre lengths per second
  double fiber_damping = 0.1;
  double minimum_activation = 0.01;
  bool ignore_tendon_compliance = false, ignore_activation_dynamics = false;  // the file's flags
  /// ActiveForceLengthCurve: min_norm_active_fiber_length, transition_norm_fiber_length,
  /// max_norm_active_fiber_length, shallow_ascending_slope, minimum_value.
  double active_fl[5] = {0.47 - 0.0259, 0.73, 1.8123, 0.8616, 0.1};
  /// ForceVelocityCurve: concentric slope at and near vmax, isometric slope, eccentric slope at and
  /// near vmax, max_eccentric_velocity_force_multiplier, concentric and eccentric curviness.
  double force_velocity[8] = {0, 0.25, 5, 0, 0.15, 1.4, 0.6, 0.9};
  /// FiberForceLengthCurve: strain_at_zero_force, strain_at_one_norm_force, then the optional
  /// stiffness_at_low_force, stiffness_at_one_norm_force, curviness (-1: not given).
  double passive_fl[5] = {0, 0.7, -1, -1, -1};
  /// TendonForceLengthCurve: strain_at_one_norm_force, then the optional
  /// stiffness_at_one_norm_force, norm_force_at_toe_end, curviness (-1: not given).
  double tendon_fl[4] = {0.049, -1, -1, -1};
  /// Activation dynamics (MuscleFirstOrderActivationDynamicModel): time constants (s) and the
  /// activation a muscle starts from.
  double activation_time_constant = 0.01, deactivation_time_constant = 0.04, default_activation = 0.05;
};

/// SpringGeneralizedForce: generalized force -stiffness (q - rest_length) - viscosity qdot.
struct CoordinateSpring {
  std::string name;
  int coordinate = -1;
  double stiffness = 0, rest_length = 0, viscosity = 0;
};

struct ContactMesh {
  std::string name, mesh_file, mesh_back_file;  // paths as written (see resolve_file)
  int frame = 0;
  Pose<double> pose = Pose<double>::Identity();  // mesh in its frame
  Eigen::Vector3d scale =
      Eigen::Vector3d(1, 1, 1);  // scale_factors, applied to the files' vertices
  double elastic_modulus = 0, poissons_ratio = 0, thickness = 0;
  bool use_variable_thickness = false;
  double min_thickness = 0, max_thickness = 0;
};

/// A Mesh in a frame's attached_geometry (bones, cartilage as displayed): what JointMechanicsTool
/// writes per frame as BASE_mesh_NAME_dynamic_ground_ground_N.vtp.
struct AttachedMesh {
  std::string name, mesh_file;  // the file as written (see Model::resolve_file)
  int frame = 0;                // index into Model::frames
  Eigen::Vector3d scale = Eigen::Vector3d(1, 1, 1);
};

struct ContactForce {
  std::string name;
  int casting = -1, target = -1;  // indices into Model::contact_meshes
  double min_proximity = 0, max_proximity = 0;
  bool linear = false, lumped = true;
};

struct Model {
  std::string path, directory, name;
  Eigen::Vector3d gravity = Eigen::Vector3d(0, -9.80665, 0);
  std::vector<Body> bodies;   // bodies[0] is ground
  std::vector<Frame> frames;  // frames[i] for i < bodies.size() is body i itself
  std::vector<Joint> joints;
  std::vector<Coordinate> coordinates;
  std::vector<WrapObject> wraps;
  std::vector<Ligament> ligaments;
  std::vector<Muscle> muscles;
  std::vector<CoordinateSpring> springs;
  std::vector<ContactMesh> contact_meshes;
  std::vector<ContactForce> contact_forces;
  std::vector<AttachedMesh> attached_meshes;  // bodies' and offset frames' Mesh geometry, once per name
  std::vector<std::string> unsupported;  // "ForceSet/PointActuator foo", ...

  static constexpr int npos = -1;
  [[nodiscard]] int body(const std::string& n) const { return find(bodies, n); }
  [[nodiscard]] int coordinate(const std::string& n) const { return find(coordinates, n); }
  [[nodiscard]] int joint(const std::string& n) const { return find(joints, n); }
  [[nodiscard]] int frame(const std::string& n) const { return find(frames, n); }
  [[nodiscard]] int contact_force(const std::string& n) const { return find(contact_forces, n); }
  [[nodiscard]] double total_mass() const {
    double m = 0;
    for (const Body& b : bodies) m += b.mass;
    return m;
  }
  [[nodiscard]] std::vector<double> default_coordinates() const {
    std::vector<double> q;
    for (const Coordinate& c : coordinates) q.push_back(c.default_value);
    return q;
  }
  /// A coordinate's OpenSim component path, /jointset/JOINT/COORDINATE (empty for one no joint
  /// moves: it has no state of OpenSim's).
  [[nodiscard]] std::string coordinate_path(const Coordinate& c) const {
    return c.joint < 0 ? std::string() : "/jointset/" + joints[std::size_t(c.joint)].name + "/" + c.name;
  }
  /// A mesh file named in the model, looked up as OpenSim does: beside the model file, then in
  /// its Geometry folder. Throws naming both places if neither exists.
  [[nodiscard]] std::string resolve_file(const std::string& f) const {
    for (const std::string& p : {directory + "/" + f, directory + "/Geometry/" + f, f})
      if (std::ifstream(p)) return p;
    throw Error(path + ": mesh file '" + f + "' not found beside the model or in " + directory +
                "/Geometry");
  }

 private:
  template <class T>
  static int find(const std::vector<T>& v, const std::string& n) {
    for (std::size_t i = 0; i < v.size(); ++i)
      if (v[i].name == n) return int(i);
    return npos;
  }
};

namespace detail {

inline std::string last_name(const std::string& s) {
  const auto k = s.find_last_of('/');
  return k == std::string::npos ? s : s.substr(k + 1);
}

/// Loads an OpenSim XML document and returns its OpenSimDocument/`element` node: a missing file,
/// malformed XML or another kind of document is an Error naming the file (`kind`: what the
/// caller expected, for the message).
inline pugi::xml_node open_document(pugi::xml_document& doc, const std::string& path,
                                    const char* element, const char* kind) {
  const pugi::xml_parse_result pr = doc.load_file(path.c_str());
  if (!pr) {
    if (!std::ifstream(path)) throw Error(path + ": cannot open (missing file?)");
    throw Error(path + ": XML error at byte " + std::to_string(pr.offset) + ": " + pr.description());
  }
  const pugi::xml_node n = doc.child("OpenSimDocument").child(element);
  if (!n)
    throw Error(path + ": no <OpenSimDocument><" + element + "> element (is this " + kind + "?)");
  return n;
}

struct Reader {
  const std::string& path;

  [[noreturn]] void fail(const std::string& what) const { throw Error(path + ": " + what); }

  [[nodiscard]] std::vector<double> numbers(const pugi::xml_node& n,
                                            const std::string& what) const {
    std::istringstream s(n.child_value());
    std::vector<double> v;
    std::string w;
    while (s >> w) {
      char* end = nullptr;
      const double x = std::strtod(w.c_str(), &end);
      if (*end || !std::isfinite(x)) fail(what + ": '" + w + "' is not a finite number");
      v.push_back(x);
    }
    return v;
  }
  [[nodiscard]] double number(const pugi::xml_node& parent, const char* child, double fallback,
                              const std::string& owner) const {
    const pugi::xml_node n = parent.child(child);
    if (!n) return fallback;
    const std::vector<double> v = numbers(n, owner + " " + child);
    if (v.size() != 1) fail(owner + " " + child + ": expected one number");
    return v[0];
  }
  [[nodiscard]] Eigen::Vector3d vec3(const pugi::xml_node& parent, const char* child,
                                     const std::string& owner,
                                     Eigen::Vector3d fallback = Eigen::Vector3d::Zero()) const {
    const pugi::xml_node n = parent.child(child);
    if (!n) return fallback;
    const std::vector<double> v = numbers(n, owner + " " + child);
    if (v.size() != 3) fail(owner + " " + child + ": expected three numbers");
    return Eigen::Vector3d(v[0], v[1], v[2]);
  }
  /// translation + orientation (body-fixed X-Y-Z angles), or the given child names.
  [[nodiscard]] Pose<double> pose(const pugi::xml_node& n, const std::string& owner,
                                  const char* translation = "translation",
                                  const char* orientation = "orientation") const {
    Pose<double> p = Pose<double>::Identity();
    p.translation() = vec3(n, translation, owner);
    const Eigen::Vector3d a = vec3(n, orientation, owner);
    p.linear() = rotation_xyz(a.x(), a.y(), a.z());
    return p;
  }
  [[nodiscard]] static bool flag(const pugi::xml_node& parent, const char* child, bool fallback) {
    const pugi::xml_node n = parent.child(child);
    if (!n) return fallback;
    std::string v = n.child_value();
    v.erase(0, v.find_first_not_of(" \t\r\n"));
    return v.rfind("true", 0) == 0;
  }

  [[nodiscard]] Function function(const pugi::xml_node& n, const std::string& owner) const {
    const std::string kind = n.name();
    Function f;
    if (kind == "Constant") {
      f.kind = Function::constant;
      f.a = number(n, "value", 0, owner);
    } else if (kind == "LinearFunction") {
      const std::vector<double> c = numbers(n.child("coefficients"), owner + " coefficients");
      if (c.size() != 2) fail(owner + ": LinearFunction needs two coefficients");
      f.kind = Function::linear;
      f.a = c[0];
      f.b = c[1];
    } else if (kind == "SimmSpline" || kind == "NaturalCubicSpline") {
      f.kind = Function::spline;
      f.x = numbers(n.child("x"), owner + " x");
      f.y = numbers(n.child("y"), owner + " y");
      if (f.x.size() < 2 || f.x.size() != f.y.size())
        fail(owner + ": a spline needs matching x and y with at least two points");
      for (std::size_t i = 1; i < f.x.size(); ++i)
        if (!(f.x[i] > f.x[i - 1])) fail(owner + ": spline x values must increase");
      // Natural cubic spline: tridiagonal system for the second derivatives.
      const std::size_t k = f.x.size();
      f.m.assign(k, 0.0);
      std::vector<double> c(k, 0.0), r(k, 0.0);
      for (std::size_t i = 1; i + 1 < k; ++i) {
        const double h0 = f.x[i] - f.x[i - 1], h1 = f.x[i + 1] - f.x[i];
        const double rhs = 6 * ((f.y[i + 1] - f.y[i]) / h1 - (f.y[i] - f.y[i - 1]) / h0);
        const double diag = 2 * (h0 + h1) - h0 * c[i - 1];
        c[i] = h1 / diag;
        r[i] = (rhs - h0 * r[i - 1]) / diag;
      }
      for (std::size_t i = k - 2; i >= 1; --i) f.m[i] = r[i] - c[i] * f.m[i + 1];
    } else if (kind == "MultiplierFunction") {
      pugi::xml_node inner;
      for (const pugi::xml_node& c : n.child("function").children())
        if (c.type() == pugi::node_element) inner = c;
      if (!inner) fail(owner + ": MultiplierFunction without a function");
      f = function(inner, owner);
      f.scale *= number(n, "scale", 1, owner);
      f.multiplied = true;
    } else {
      fail(owner + ": unsupported function type " + kind);
    }
    return f;
  }
};

/// A tool's settings element as JAM's tools read it: text with its whitespace runs made single
/// spaces, file paths resolved against the settings file's folder, true/false flags (anything
/// else an Error naming the element).
struct ToolElement {
  pugi::xml_node tool;
  const Reader& rd;
  std::filesystem::path dir;
  [[nodiscard]] std::string text(const char* child) const {
    std::istringstream in(tool.child_value(child));
    std::string v, w;
    while (in >> w) v += (v.empty() ? "" : " ") + w;
    return v;
  }
  [[nodiscard]] std::string file(const char* child) const {
    const std::string v = text(child);
    return v.empty() ? v : (dir / v).lexically_normal().string();
  }
  [[nodiscard]] bool flag(const char* child, bool fallback) const {
    const std::string v = text(child);
    if (v.empty()) return fallback;
    if (v == "true") return true;
    if (v == "false") return false;
    rd.fail(std::string(child) + ": '" + v + "' is neither true nor false");
  }
};

/// The Mesh entries of a frame's attached_geometry (a name already seen is skipped, as JAM does).
inline void read_attached_meshes(Model& m, const Reader& rd, const pugi::xml_node& frame_node,
                                 int frame) {
  for (const pugi::xml_node& g : frame_node.child("attached_geometry").children("Mesh")) {
    AttachedMesh a;
    a.name = g.attribute("name").value();
    a.frame = frame;
    a.mesh_file = g.child_value("mesh_file");
    const std::string owner = "attached_geometry Mesh " + a.name;
    a.scale = rd.vec3(g, "scale_factors", owner, Eigen::Vector3d(1, 1, 1));
    if (!(a.scale.minCoeff() > 0)) rd.fail(owner + ": scale_factors must be positive");
    if (a.mesh_file.empty()) rd.fail(owner + ": no mesh_file");
    bool seen = false;
    for (const AttachedMesh& e : m.attached_meshes) seen = seen || e.name == a.name;
    if (!seen) m.attached_meshes.push_back(a);
  }
}

/// BodySet: ground, then every Body (mass, mass centre); each body is a frame.
inline void read_bodies(Model& m, const Reader& rd, const pugi::xml_node& xm) {
  m.bodies.push_back(Body{"ground", 0, Eigen::Vector3d::Zero(), -1, Eigen::Matrix3d::Zero()});
  for (const pugi::xml_node& b : xm.child("BodySet").child("objects").children()) {
    if (std::string(b.name()) != "Body") {
      m.unsupported.push_back(std::string("BodySet/") + b.name() + " " +
                              b.attribute("name").value());
      continue;
    }
    Body body;
    body.name = b.attribute("name").value();
    body.mass = rd.number(b, "mass", 0, "body " + body.name);
    body.mass_center = rd.vec3(b, "mass_center", "body " + body.name);
    if (!(body.mass >= 0)) rd.fail("body " + body.name + " has a negative mass");
    if (const pugi::xml_node in = b.child("inertia")) {  // Ixx Iyy Izz Ixy Ixz Iyz
      const std::vector<double> v = rd.numbers(in, "body " + body.name + " inertia");
      if (v.size() != 6) rd.fail("body " + body.name + " inertia: expected 6 numbers");
      body.inertia << v[0], v[3], v[4], v[3], v[1], v[5], v[4], v[5], v[2];
      if (v[0] < 0 || v[1] < 0 || v[2] < 0) rd.fail("body " + body.name + " has a negative moment of inertia");
    }
    m.bodies.push_back(body);
  }
  for (const Body& b : m.bodies)
    m.frames.push_back(Frame{b.name, int(&b - m.bodies.data()), Pose<double>::Identity()});
  read_attached_meshes(m, rd, xm.child("Ground"), 0);
  for (const pugi::xml_node& b : xm.child("BodySet").child("objects").children("Body"))
    read_attached_meshes(m, rd, b, m.body(b.attribute("name").value()));
}

/// A frame named by a socket: a joint's offset frame ("/jointset/J/F", or "F" relative to its
/// own joint J: joints may reuse a name, as hip_l and pelvis_torso both have a pelvis_offset),
/// a body ("/bodyset/B") or ground. Offset frames are stored as "J/F".
inline int frame_of(const Model& m, const Reader& rd, const std::string& socket,
                    const std::string& owner, const std::string& joint = "") {
  static const std::string js = "/jointset/";
  int f = -1;
  if (socket.rfind(js, 0) == 0) {
    f = m.frame(socket.substr(js.size()));
  } else {
    if (!joint.empty() && socket.find('/') == std::string::npos) f = m.frame(joint + "/" + socket);
    if (f < 0) f = m.frame(last_name(socket));
  }
  if (f < 0) rd.fail(owner + ": frame '" + socket + "' does not exist");
  return f;
}

/// The joints' PhysicalOffsetFrames (their parents are bodies), as frames "J/F".
inline void read_offset_frames(Model& m, const Reader& rd, const pugi::xml_node& xm) {
  for (const pugi::xml_node& j : xm.child("JointSet").child("objects").children()) {
    const std::string jname = j.attribute("name").value();
    for (const pugi::xml_node& f : j.child("frames").children("PhysicalOffsetFrame")) {
      Frame fr;
      fr.name = jname + "/" + f.attribute("name").value();
      const int base = frame_of(m, rd, f.child_value("socket_parent"),
                                "joint " + jname + " frame " + fr.name, jname);
      fr.body = m.frames[std::size_t(base)].body;
      fr.pose =
          m.frames[std::size_t(base)].pose * rd.pose(f, "joint " + jname + " frame " + fr.name);
      m.frames.push_back(fr);
      read_attached_meshes(m, rd, f, int(m.frames.size()) - 1);
    }
  }
}

/// A CustomJoint's SpatialTransform: each TransformAxis's axis, coordinate (one of the joint's,
/// `local`: name -> index) and function; each coordinate's motion type.
inline void read_custom_axes(Model& m, const Reader& rd, const pugi::xml_node& j,
                             const std::map<std::string, int>& local, const std::string& owner,
                             Joint& jt) {
  const char* names[6] = {"rotation1",    "rotation2",    "rotation3",
                          "translation1", "translation2", "translation3"};
  for (const pugi::xml_node& ta : j.child("SpatialTransform").children("TransformAxis")) {
    const std::string an = ta.attribute("name").value();
    const int k = int(std::find(names, names + 6, an) - names);
    if (k == 6) rd.fail(owner + ": unknown TransformAxis " + an);
    TransformAxis& axis = jt.axes[k];
    axis.axis = rd.vec3(ta, "axis", owner + " " + an);
    if (!(axis.axis.norm() > 0)) rd.fail(owner + " " + an + ": zero axis");
    axis.axis.normalize();
    std::istringstream cs(ta.child_value("coordinates"));
    std::string cname;
    if (cs >> cname) {
      auto it = local.find(cname);
      if (it == local.end())
        rd.fail(owner + " " + an + ": coordinate " + cname + " is not the joint's");
      axis.coordinate = it->second;
      if (cs >> cname)
        rd.fail(owner + " " + an + ": functions of several coordinates are not supported");
    }
    pugi::xml_node fn;
    for (const pugi::xml_node& c : ta.children())
      if (c.type() == pugi::node_element && std::string(c.name()) != "coordinates" &&
          std::string(c.name()) != "axis")
        fn = c;
    if (fn)
      axis.function = rd.function(fn, owner + " " + an);
    else
      axis.function.kind = axis.coordinate >= 0 ? Function::linear : Function::constant,
      axis.function.a = axis.coordinate >= 0 ? 1 : 0;
  }
  // Motion types as OpenSim 4.5's CustomJoint::constructCoordinates sets them: over the six axes
  // in order, an axis that is a LinearFunction of the coordinate with slope +-1 makes it
  // rotational (axes 1-3) or translational (4-6), the last such axis deciding; any other function
  // of it (spline, scaled, multiplied) makes it coupled unless a pure axis already decided.
  for (const int c : jt.coordinates) {
    MotionType mt = MotionType::undefined;
    for (int k = 0; k < 6; ++k) {
      const TransformAxis& ax = jt.axes[std::size_t(k)];
      if (ax.coordinate != c) continue;
      const Function& f = ax.function;
      if (f.kind == Function::linear && !f.multiplied && f.scale == 1 && (f.a == 1 || f.a == -1))
        mt = k < 3 ? MotionType::rotational : MotionType::translational;
      else if (mt == MotionType::undefined)
        mt = MotionType::coupled;
    }
    m.coordinates[std::size_t(c)].motion = mt;
  }
}

/// JointSet: CustomJoint (coordinates, SpatialTransform axes and functions), PinJoint, WeldJoint;
/// other kinds are held at identity and listed in unsupported.
inline void read_joints(Model& m, const Reader& rd, const pugi::xml_node& xm) {
  for (const pugi::xml_node& j : xm.child("JointSet").child("objects").children()) {
    Joint jt;
    jt.name = j.attribute("name").value();
    jt.type = j.name();
    const std::string owner = "joint " + jt.name;
    jt.parent_frame = frame_of(m, rd, j.child_value("socket_parent_frame"), owner, jt.name);
    jt.child_frame = frame_of(m, rd, j.child_value("socket_child_frame"), owner, jt.name);
    jt.parent_body = m.frames[std::size_t(jt.parent_frame)].body;
    jt.child_body = m.frames[std::size_t(jt.child_frame)].body;
    if (jt.child_body == 0) rd.fail(owner + ": ground cannot be a child");
    if (m.bodies[std::size_t(jt.child_body)].parent_joint >= 0)
      rd.fail(owner + ": body " + m.bodies[std::size_t(jt.child_body)].name +
              " is the child of two joints (closed loops are not supported)");
    std::map<std::string, int> local;
    for (const pugi::xml_node& c : j.child("coordinates").children("Coordinate")) {
      Coordinate co;
      co.name = c.attribute("name").value();
      co.joint = int(m.joints.size());
      co.default_value = rd.number(c, "default_value", 0, "coordinate " + co.name);
      if (c.child("range")) {
        const std::vector<double> r =
            rd.numbers(c.child("range"), "coordinate " + co.name + " range");
        if (r.size() != 2 || !(r[0] <= r[1])) rd.fail("coordinate " + co.name + ": bad range");
        co.min = r[0];
        co.max = r[1];
      }
      local[co.name] = int(m.coordinates.size());
      jt.coordinates.push_back(int(m.coordinates.size()));
      m.coordinates.push_back(co);
    }
    if (jt.type == "CustomJoint") {
      read_custom_axes(m, rd, j, local, owner, jt);
    } else if (jt.type == "PinJoint") {
      jt.axes[0] = {Eigen::Vector3d::UnitZ(), jt.coordinates.empty() ? -1 : jt.coordinates[0], {}};
      jt.axes[0].function.kind = Function::linear;
      jt.axes[0].function.a = 1;
      for (int k = 1; k < 6; ++k)
        jt.axes[k].axis = k % 3 == 1   ? Eigen::Vector3d::UnitX()
                          : k % 3 == 2 ? Eigen::Vector3d::UnitY()
                                       : Eigen::Vector3d::UnitZ();
    } else if (jt.type != "WeldJoint") {
      m.unsupported.push_back("JointSet/" + jt.type + " " + jt.name + " (held at identity)");
    }
    m.bodies[std::size_t(jt.child_body)].parent_joint = int(m.joints.size());
    m.joints.push_back(jt);
  }
}

/// Each body's WrapObjectSet: WrapEllipsoid and WrapCylinder with quadrants.
inline void read_wraps(Model& m, const Reader& rd, const pugi::xml_node& xm) {
  for (std::size_t bi = 1; bi < m.bodies.size(); ++bi) {
    pugi::xml_node b;
    for (const pugi::xml_node& c : xm.child("BodySet").child("objects").children("Body"))
      if (m.bodies[bi].name == c.attribute("name").value()) b = c;
    for (const pugi::xml_node& w : b.child("WrapObjectSet").child("objects").children()) {
      WrapObject wo;
      wo.name = w.attribute("name").value();
      const std::string type = w.name();
      wo.body = int(bi);
      const std::string owner = "wrap " + wo.name;
      if (type != "WrapEllipsoid" && type != "WrapCylinder") {
        m.unsupported.push_back("WrapObjectSet/" + type + " " + wo.name + " (not wrapped)");
        continue;
      }
      wo.cylinder = type == "WrapCylinder";
      wo.pose = rd.pose(w, owner, "translation", "xyz_body_rotation");
      wo.active = Reader::flag(w, "active", true);
      if (!wo.cylinder) {
        wo.dimensions = rd.vec3(w, "dimensions", owner);
        if (!(wo.dimensions.minCoeff() > 0)) rd.fail(owner + ": non-positive dimensions");
      } else {
        wo.radius = rd.number(w, "radius", 0, owner);
        wo.length = rd.number(w, "length", 1, owner);
        if (!(wo.radius > 0 && wo.length > 0)) rd.fail(owner + ": non-positive radius or length");
      }
      std::string q = w.child_value("quadrant");
      q.erase(std::remove_if(q.begin(), q.end(), [](char c) { return std::isspace(c); }), q.end());
      if (!q.empty() && q != "all") {
        const char ax = q.back();
        if (ax < 'x' || ax > 'z' || q.size() > 2 || (q.size() == 2 && q[0] != '-' && q[0] != '+'))
          rd.fail(owner + ": quadrant '" + q + "' is not all, x, -x, y, -y, z or -z");
        wo.quadrant_axis = ax - 'x';
        wo.quadrant_sign = q[0] == '-' ? -1 : 1;
      }
      m.wraps.push_back(wo);
    }
  }
}

/// A force's GeometryPath: its PathPoints (others listed in unsupported) and PathWraps.
inline GeometryPath read_path(Model& m, const Reader& rd, const pugi::xml_node& f,
                              const std::string& owner) {
  GeometryPath gp;
  for (const pugi::xml_node& p :
       f.child("GeometryPath").child("PathPointSet").child("objects").children()) {
    if (std::string(p.name()) != "PathPoint") {
      m.unsupported.push_back(owner + " " + p.name() + " " + p.attribute("name").value() +
                              " (left out of the path)");
      continue;
    }
    gp.points.push_back({frame_of(m, rd, p.child_value("socket_parent_frame"), owner),
                         rd.vec3(p, "location", owner + " path point")});
  }
  for (const pugi::xml_node& pw :
       f.child("GeometryPath").child("PathWrapSet").child("objects").children()) {
    const std::string wn = pw.child_value("wrap_object");
    int w = -1;
    for (std::size_t i = 0; i < m.wraps.size(); ++i)
      if (m.wraps[i].name == wn) w = int(i);
    if (w < 0) rd.fail(owner + ": wrap object '" + wn + "' does not exist");
    const std::vector<double> range =
        pw.child("range") ? rd.numbers(pw.child("range"), owner + " range") : std::vector<double>{};
    if (range.size() == 2 && !(range[0] == -1 && range[1] == -1))
      m.unsupported.push_back(owner + " PathWrap " + wn + " range (wrapped over the whole path)");
    gp.wraps.push_back(w);
  }
  if (gp.points.size() < 2) rd.fail(owner + ": a path needs at least two points");
  return gp;
}

/// ContactGeometrySet: every Smith2018ContactMesh.
inline void read_contact_meshes(Model& m, const Reader& rd, const pugi::xml_node& xm) {
  for (const pugi::xml_node& cg : xm.child("ContactGeometrySet").child("objects").children()) {
    const std::string kind = cg.name();
    if (kind != "Smith2018ContactMesh") {
      m.unsupported.push_back("ContactGeometrySet/" + kind + " " + cg.attribute("name").value());
      continue;
    }
    ContactMesh c;
    c.name = cg.attribute("name").value();
    const std::string owner = "contact mesh " + c.name;
    c.frame = frame_of(m, rd, cg.child_value("socket_frame"), owner);
    c.pose = rd.pose(cg, owner, "location", "orientation");
    c.mesh_file = cg.child_value("mesh_file");
    c.mesh_back_file = cg.child_value("mesh_back_file");
    c.scale = rd.vec3(cg, "scale_factors", owner, Eigen::Vector3d(1, 1, 1));
    if (!(c.scale.minCoeff() > 0)) rd.fail(owner + ": scale_factors must be positive");
    c.elastic_modulus = rd.number(cg, "elastic_modulus", 0, owner);
    c.poissons_ratio = rd.number(cg, "poissons_ratio", 0, owner);
    c.thickness = rd.number(cg, "thickness", 0, owner);
    c.use_variable_thickness = Reader::flag(cg, "use_variable_thickness", false);
    c.min_thickness = rd.number(cg, "min_thickness", 0, owner);
    c.max_thickness = rd.number(cg, "max_thickness", 1e30, owner);
    if (c.mesh_file.empty()) rd.fail(owner + ": no mesh_file");
    m.contact_meshes.push_back(c);
  }
}

/// The contact mesh a force's socket names.
inline int mesh_of(const Model& m, const Reader& rd, const std::string& socket,
                   const std::string& owner) {
  const std::string n = last_name(socket);
  for (std::size_t i = 0; i < m.contact_meshes.size(); ++i)
    if (m.contact_meshes[i].name == n) return int(i);
  rd.fail(owner + ": contact mesh '" + socket + "' does not exist");
}

/// ForceSet: Blankevoort1991Ligament, muscles (Millard, Thelen, DeGroote-Fregly),
/// SpringGeneralizedForce, Smith2018ArticularContactForce; the rest listed in unsupported.
inline void read_forces(Model& m, const Reader& rd, const pugi::xml_node& xm) {
  for (const pugi::xml_node& f : xm.child("ForceSet").child("objects").children()) {
    const std::string kind = f.name(), name = f.attribute("name").value();
    const std::string owner = kind + " " + name;
    if (kind == "Blankevoort1991Ligament") {
      Ligament l;
      l.name = name;
      l.linear_stiffness = rd.number(f, "linear_stiffness", 0, owner);
      l.slack_length = rd.number(f, "slack_length", 0, owner);
      l.transition_strain = rd.number(f, "transition_strain", 0.06, owner);
      l.damping = rd.number(f, "damping_coefficient", 0.003, owner);
      if (!(l.linear_stiffness > 0 && l.slack_length > 0 && l.transition_strain > 0))
        rd.fail(owner + ": non-positive stiffness, slack length or transition strain");
      l.path = read_path(m, rd, f, owner);
      m.ligaments.push_back(std::move(l));
    } else if (kind == "Millard2012EquilibriumMuscle" || kind == "Thelen2003Muscle" ||
               kind == "DeGrooteFregly2016Muscle") {
      Muscle mu;
      mu.name = name;
      // The model's <defaults> object of this type supplies what a muscle leaves out, as OpenSim
      // applies it (the Lenhart model's: default_activation 0.01, deactivation_time_constant 0.03).
      const pugi::xml_node dflt = xm.child("defaults").child(kind.c_str());
      const auto num = [&](const char* prop, double builtin) {
        return rd.number(f, prop, rd.number(dflt, prop, builtin, "defaults " + kind), owner);
      };
      const auto flg = [&](const char* prop) { return Reader::flag(f, prop, Reader::flag(dflt, prop, false)); };
      mu.max_isometric_force = rd.number(f, "max_isometric_force", 0, owner);
      if (!(mu.max_isometric_force > 0)) rd.fail(owner + ": non-positive max_isometric_force");
      mu.type = kind;
      mu.optimal_fiber_length = rd.number(f, "optimal_fiber_length", 0, owner);
      if (mu.optimal_fiber_length < 0) rd.fail(owner + ": negative optimal_fiber_length");
      mu.tendon_slack_length = rd.number(f, "tendon_slack_length", 0, owner);
      mu.pennation_angle = rd.number(f, "pennation_angle_at_optimal", 0, owner);
      mu.max_contraction_velocity = num("max_contraction_velocity", 10);
      mu.fiber_damping = num("fiber_damping", 0.1);
      mu.minimum_activation = num("minimum_activation", 0.01);
      mu.ignore_tendon_compliance = flg("ignore_tendon_compliance");
      mu.ignore_activation_dynamics = flg("ignore_activation_dynamics");
      if (mu.tendon_slack_length < 0 || !(mu.pennation_angle >= 0 && mu.pennation_angle < pi<double> / 2) ||
          !(mu.max_contraction_velocity > 0) || mu.fiber_damping < 0)
        rd.fail(owner + ": negative tendon_slack_length or fiber_damping, pennation_angle_at_optimal "
                        "outside [0, 90) deg, or non-positive max_contraction_velocity");
      const char* afl[5] = {"min_norm_active_fiber_length", "transition_norm_fiber_length",
                            "max_norm_active_fiber_length", "shallow_ascending_slope", "minimum_value"};
      const char* fv[8] = {"concentric_slope_at_vmax", "concentric_slope_near_vmax", "isometric_slope",
                           "eccentric_slope_at_vmax", "eccentric_slope_near_vmax",
                           "max_eccentric_velocity_force_multiplier", "concentric_curviness",
                           "eccentric_curviness"};
      const char* pfl[5] = {"strain_at_zero_force", "strain_at_one_norm_force", "stiffness_at_low_force",
                            "stiffness_at_one_norm_force", "curviness"};
      const pugi::xml_node ca = f.child("ActiveForceLengthCurve"), cv = f.child("ForceVelocityCurve"),
                           cp = f.child("FiberForceLengthCurve");
      for (int k = 0; k < 5; ++k) mu.active_fl[k] = rd.number(ca, afl[k], mu.active_fl[k], owner);
      for (int k = 0; k < 8; ++k) mu.force_velocity[k] = rd.number(cv, fv[k], mu.force_velocity[k], owner);
      for (int k = 0; k < 5; ++k) mu.passive_fl[k] = rd.number(cp, pfl[k], mu.passive_fl[k], owner);
      const char* tfl[4] = {"strain_at_one_norm_force", "stiffness_at_one_norm_force", "norm_force_at_toe_end",
                            "curviness"};
      const pugi::xml_node ct = f.child("TendonForceLengthCurve");
      for (int k = 0; k < 4; ++k) mu.tendon_fl[k] = rd.number(ct, tfl[k], mu.tendon_fl[k], owner);
      mu.activation_time_constant = num("activation_time_constant", 0.01);
      mu.deactivation_time_constant = num("deactivation_time_constant", 0.04);
      mu.default_activation = num("default_activation", 0.05);
      if (!(mu.activation_time_constant > 0) || !(mu.deactivation_time_constant > 0) ||
          !(mu.default_activation >= 0 && mu.default_activation <= 1))
        rd.fail(owner + ": non-positive activation or deactivation time constant, or a default_activation "
                        "outside [0, 1]");
      mu.path = read_path(m, rd, f, owner);
      m.muscles.push_back(std::move(mu));
    } else if (kind == "SpringGeneralizedForce") {
      CoordinateSpring s;
      s.name = name;
      const std::string cn = f.child_value("coordinate");
      s.coordinate = m.coordinate(cn);
      if (s.coordinate < 0) rd.fail(owner + ": coordinate '" + cn + "' does not exist");
      s.stiffness = rd.number(f, "stiffness", 0, owner);
      s.rest_length = rd.number(f, "rest_length", 0, owner);
      s.viscosity = rd.number(f, "viscosity", 0, owner);
      m.springs.push_back(s);
    } else if (kind == "Smith2018ArticularContactForce") {
      ContactForce c;
      c.name = name;
      c.casting = mesh_of(m, rd, f.child_value("socket_casting_mesh"), owner);
      c.target = mesh_of(m, rd, f.child_value("socket_target_mesh"), owner);
      c.min_proximity = rd.number(f, "min_proximity", 0, owner);
      c.max_proximity = rd.number(f, "max_proximity", 0.01, owner);
      std::string law = f.child_value("elastic_foundation_formulation");
      law.erase(std::remove_if(law.begin(), law.end(), [](char ch) { return std::isspace(ch); }),
                law.end());
      if (law != "linear" && law != "nonlinear")
        rd.fail(owner + ": elastic_foundation_formulation '" + law +
                "' is not linear or nonlinear");
      c.linear = law == "linear";
      c.lumped = Reader::flag(f, "use_lumped_contact_model", true);
      if (!(c.max_proximity > c.min_proximity)) rd.fail(owner + ": max_proximity <= min_proximity");
      m.contact_forces.push_back(c);
    } else {
      m.unsupported.push_back("ForceSet/" + owner);
    }
  }
}

/// ConstraintSet and ControllerSet entries (not read): listed in unsupported.
inline void list_unsupported_sets(Model& m, const pugi::xml_node& xm) {
  for (const char* set : {"ConstraintSet", "ControllerSet"})
    for (const pugi::xml_node& c : xm.child(set).child("objects").children())
      m.unsupported.push_back(std::string(set) + "/" + c.name() + " " +
                              c.attribute("name").value());
}

}  // namespace detail

/// Reads an .osim. Throws raycontact::Error naming the file on a missing or malformed file, an
/// element that names a frame, body, coordinate, wrap or mesh that does not exist, or a
/// non-positive ligament or muscle parameter.
inline Model read_model(const std::string& path) {
  pugi::xml_document doc;
  const pugi::xml_node xm = detail::open_document(doc, path, "Model", "an OpenSim model");
  const detail::Reader rd{path};
  Model m;
  m.path = path;
  const auto slash = path.find_last_of('/');
  m.directory = slash == std::string::npos ? "." : path.substr(0, slash);
  m.name = xm.attribute("name").value();
  if (xm.child("gravity")) m.gravity = rd.vec3(xm, "gravity", "model");

  detail::read_bodies(m, rd, xm);
  detail::read_offset_frames(m, rd, xm);
  detail::read_joints(m, rd, xm);
  detail::read_wraps(m, rd, xm);
  detail::read_contact_meshes(m, rd, xm);
  detail::read_forces(m, rd, xm);
  detail::list_unsupported_sets(m, xm);
  return m;
}

}  // namespace raycontact::opensim
