#pragma once
/// The knee model of the gait example: bodies, joints (OpenSim CustomJoint convention), ligaments
/// (Blankevoort 1991 springs), muscles (lines through via points, wrapped over cylinders and
/// ellipsoids), two contact pairs, and the leg's other segments carried in each frame's posture.
/// Units: metres, newtons, radians. Frames: the femur frame (x anterior, y superior, z lateral,
/// right knee) is the ground of the quasi-static problem.
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include <raycontact/contact/contact_pair.hpp>
#include <raycontact/contact/pose.hpp>
#include <raycontact/core/warning.hpp>
#include <raycontact/wrapping/wrap.hpp>

#include <raycontact/knee/blankevoort.hpp>
#include <raycontact/knee/knee_joint.hpp>

namespace raycontact::knee {

using Vec3 = Eigen::Vector3d;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using Pose = raycontact::Pose<double>;

enum Body : int { femur = 0, tibia = 1, patella = 2 };

/// A knee CustomJoint's spatial transform (the tibiofemoral or patellofemoral joint): the child
/// frame is rotated by R = R(a0, c0 q0) R(a1, c1 q1) R(a2, c2 q2) (body-fixed, each about its axis
/// in the frame the previous ones left) and translated by offset + sum_i c_{3+i} q_{3+i} a_{3+i}
/// in the parent frame; q: three rotations (rad), three translations (m); c: each axis's linear
/// coefficient. The default is the Lenhart 2015 right knee's (flexion about z with coefficient
/// -1, adduction about x, rotation about y, translations along x, y, z); a left knee's axes are
/// the model's own (opensim::comak reads them from the .osim).
struct JointAxes {
  std::array<Vec3, 6> axis{Vec3::UnitZ(), Vec3::UnitX(), Vec3::UnitY(),
                           Vec3::UnitX(), Vec3::UnitY(), Vec3::UnitZ()};
  std::array<double, 6> coefficient{-1, 1, 1, 1, 1, 1};
  /// The translation of coordinates q (rows 3-5) plus offset.
  [[nodiscard]] Vec3 translation(const Vec6& q, const Vec3& offset) const {
    Vec3 t = offset;
    for (int i = 3; i < 6; ++i) t += (coefficient[std::size_t(i)] * q[i]) * axis[std::size_t(i)];
    return t;
  }
  /// The rotation after the first k of the three rotations (k = 0..3).
  [[nodiscard]] Eigen::Matrix3d rotation(const Vec6& q, int k = 3) const {
    Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
    for (int i = 0; i < k; ++i)
      r = r * Eigen::AngleAxisd(coefficient[std::size_t(i)] * q[i], axis[std::size_t(i)]).toRotationMatrix();
    return r;
  }
  [[nodiscard]] Pose pose(const Vec6& q, const Vec3& offset = Vec3::Zero()) const {
    Pose p = Pose::Identity();
    p.translate(translation(q, offset));
    p.linear() = rotation(q);
    return p;
  }
};

/// OpenSim CustomJoint with the Lenhart knee's spatial transform: the child frame is rotated by
/// R = Rz(-q0) Rx(q1) Ry(q2) (flexion about z with coefficient -1, then adduction about the new x,
/// then internal rotation about the new y, body-fixed) and translated by offset + (q3, q4, q5) in
/// the parent frame. q: flexion, adduction, rotation (rad), tx, ty, tz (m). A model's own axes:
/// JointAxes::pose.
inline Pose custom_joint(const Vec6& q, const Vec3& offset = Vec3::Zero()) {
  return knee_joint_pose(q[0], q[1], q[2], offset + q.tail<3>());
}

/// The paper's contact settings (the synthetic knee's, and the real knee's with --paper-contact): the log law with E = 5 MPa, nu = 0.45 for both layers
/// (lumped), the thickness per face from the synthetic knee's generating fields (or a bone ray).
inline raycontact::ContactConfig<double> paper_contact_config() {
  raycontact::ContactConfig<double> c;
  c.law = raycontact::PressureLaw::logarithmic;
  c.layers = raycontact::LayerModel::lumped;
  c.min_proximity = -0.002;
  c.max_proximity = 0.008;
  return c;
}

inline raycontact::Layer<double> paper_layer(double thickness = 0.003) {
  return {5e6, 0.45, thickness};
}

/// A point fixed in a solved body (femur, tibia, patella): what forces and gradients use.
struct PathPoint {
  Body body;
  Vec3 local;
};

/// A point fixed in a segment of the model (a body of the leg: pelvis, femur, tibia, foot, ...).
/// Each segment rides on one solved body; where it sits on it depends on the frame's posture
/// (hip, ankle and subtalar angles), see Posture.
struct SegmentPoint {
  int segment;
  Vec3 local;
};

/// A wrap surface fixed in a segment (its pose in the segment: surface.pose).
struct WrapSurface {
  int segment = 0;
  raycontact::WrapObject surface;
};

/// A line of action: points in order, wrapped over the surfaces in `wraps` (Model::wraps).
struct LinePath {
  std::vector<SegmentPoint> points;
  std::vector<int> wraps;
};

/// A ligament bundle.
struct Ligament {
  std::string name;
  LinePath path;
  Blankevoort law;
};

/// A muscle: force = activation x max isometric force (no force-length-velocity or tendon: a
/// documented simplification of the example).
/// COMAK's muscle specific tension (Pa): its muscle volume is l0 Fmax / this (JAM COMAKTool,
/// computeMuscleVolumes).
constexpr double kComakSpecificTension = 350e3;

struct Muscle {
  std::string name;
  LinePath path;
  double max_force = 0;  // N
  double volume = 0;     // m^3: COMAK's l0 Fmax / 350 kPa (0: unknown; see SolverOptions::muscle_cost)
  double cost_weight = 1;  // COMAKCostFunctionParameter weight (COMAK's cost only)
};

/// Body poses in the femur frame from the 12 coordinates (6 tibiofemoral, 6 patellofemoral).
struct Coordinates {
  Vec6 tf = Vec6::Zero();
  Vec6 pf = Vec6::Zero();
};

/// Where each segment sits on its solved body at one frame.
struct Posture {
  std::vector<Pose> segment;  // pose of segment s in body Model::segments[s].body
};

struct Segment {
  std::string name;
  Body body;
};

struct Model {
  std::string name;
  double body_mass = 0;                // kg
  double gravity = 9.81;               // m/s^2: body weight = body_mass x gravity
  Vec3 patella_offset = Vec3::Zero();  // patella frame origin in the femur frame at pf = 0
  /// The model's patellar translation coordinates (pf_tx, pf_ty, pf_tz) at pf = 0: Coordinates::pf
  /// holds them relative to these. patella_offset itself where the axes are x, y, z with
  /// coefficient 1 (a right knee's); pf_axes.translation of these otherwise.
  Vec3 patella_default = Vec3::Zero();
  raycontact::ContactPair<double> tf_pair, pf_pair;  // casting tibia / patella, target femur
  std::string contact_source;     // how the contact pairs were set up (for the summary)
  std::vector<Segment> segments;  // [0..2]: femur, tibia, patella themselves
  Posture default_posture;        // the model pose
  std::vector<WrapSurface> wraps;
  std::vector<Ligament> ligaments;
  std::vector<Muscle> muscles;
  /// Primary coordinates besides knee flexion whose moments the muscles must balance (hip,
  /// ankle), in the order of GaitFrame::demand.
  std::vector<std::string> primary;
  /// Tibial plateau outline (tibia frame, m) for the COP plot: polylines.
  std::vector<std::vector<Vec3>> plateau_outline;
  /// Names of the 12 solved coordinates (the model's: knee_flex_r ... pf_tz_r).
  std::array<std::string, 12> coordinate_names{
      "knee_flex_r", "knee_add_r", "knee_rot_r", "knee_tx_r", "knee_ty_r", "knee_tz_r",
      "pf_flex_r",   "pf_rot_r",   "pf_tilt_r",  "pf_tx_r",   "pf_ty_r",   "pf_tz_r"};
  std::vector<std::string> notes;  // simplifications of a model read from a file, for the summary
  std::vector<raycontact::Warning> warnings;  // inputs taken as the reference tool takes them

  /// The tibiofemoral (femur -> tibia) and patellofemoral (femur -> patella) joints' axes.
  JointAxes tf_axes, pf_axes;

  [[nodiscard]] std::array<Pose, 3> poses(const Coordinates& q) const {
    return {Pose::Identity(), tf_axes.pose(q.tf), pf_axes.pose(q.pf, patella_offset)};
  }
  /// Adds the three solved bodies as segments 0-2 (identity in themselves).
  void add_solved_segments() {
    segments = {{"femur", femur}, {"tibia", tibia}, {"patella", patella}};
    default_posture.segment.assign(3, Pose::Identity());
  }
};

/// What a frame prescribes besides flexion.
struct FrameLoad {
  Vec6 generalized = Vec6::Zero();  // on the tibiofemoral coordinates directly (N m; N)
  Vec6 wrench = Vec6::Zero();  // on the tibia: force, moment about the femur origin (femur frame)
  Posture posture;             // empty: the model's default
  std::vector<Posture> plus, minus;  // posture with primary coordinate j at +-h
  double h = 1e-4;
  /// Net internal moment at Model::primary (N m): what the muscles and the ligaments spanning
  /// those joints provide together (the solver gives the muscles what the ligaments do not).
  std::vector<double> demand;
};

inline Vec3 world(const std::array<Pose, 3>& poses, const PathPoint& p) {
  return poses[p.body] * p.local;
}

}  // namespace raycontact::knee
