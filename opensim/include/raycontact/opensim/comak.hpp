#pragma once
/// COMAK on an OpenSim JAM knee model (the Lenhart 2015 knee and models like it, right or left:
/// knee_S, pf_S, femur_distal_S, tibia_proximal_S, patella_S with S = r or l) and a COMAKTool
/// settings file. What the knee model (raycontact::knee::Model) takes from the .osim:
/// - the knee's and the patella's CustomJoint axes and linear coefficients (knee::JointAxes);
/// - the leg's chain (ground, pelvis, femur, tibia, talus, calcaneus, toes) with the
///   model's joints, driven every frame by the inverse-kinematics coordinates, so that every
///   path point and wrap surface sits in its body's real posture (Posture);
/// - every Blankevoort1991Ligament and every muscle (44, hip to toes), with their wrap surfaces
///   (cylinders and ellipsoids with quadrants, shortest paths at every evaluation);
/// - the contact definitions (Smith2018ArticularContactForce / Smith2018ContactMesh: meshes,
///   elastic modulus, Poisson's ratio, thickness or variable thickness from the back mesh,
///   proximity window, linear or nonlinear law, lumped or not), unless overridden;
/// - the mass (the bodies' sum).
/// The load on the tibia side and the primary coordinates' demands at each frame are the model's
/// own inverse dynamics at the solver's knee state (measured_frame: weights, the settings'
/// external loads, linear and rotational inertia from the processed trial), as COMAK's equations
/// of motion. One call: make_problem, solve, write_comak_outputs; a settings file solving both
/// knees: make_problems (one Problem per knee, knee_settings), then write_comak_outputs over both.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <fstream>
#include <iomanip>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <raycontact/core/constants.hpp>
#include <raycontact/contact/thickness.hpp>
#include <raycontact/core/error.hpp>
#include <raycontact/mesh/boundary_edges.hpp>
#include <raycontact/mesh/stl.hpp>

#include <raycontact/knee.hpp>
#include <raycontact/opensim/comak_inputs.hpp>
#include <raycontact/opensim/comak_settings.hpp>
#include <raycontact/opensim/contact.hpp>
#include <raycontact/opensim/external_loads.hpp>
#include <raycontact/opensim/inverse_dynamics.hpp>
#include <raycontact/opensim/joint_mechanics.hpp>
#include <raycontact/opensim/kinematics.hpp>
#include <raycontact/opensim/model.hpp>

namespace raycontact::opensim::comak {

namespace os = raycontact::opensim;
// The knee-mechanics module's names this file builds on (comak::Model is the knee model solved;
// the OpenSim model it is read from is os::Model).
using knee::Body;
using knee::Coordinates;
using knee::CycleResult;
using knee::CycleSettings;
using knee::FrameResult;
using knee::GaitFrame;
using knee::Ligament;
using knee::LinePath;
using knee::Model;
using knee::Muscle;
using knee::MuscleCost;
using knee::PathPoint;
using knee::Pose;
using knee::Posture;
using knee::SolverOptions;
using knee::Vec3;
using knee::Vec6;
using knee::femur;
using knee::patella;
using knee::tibia;
using knee::joint_twists;
using knee::kComakSpecificTension;
using knee::paper_contact_config;
using knee::paper_layer;

/// The leg of an OpenSim knee model: which bodies ride on femur_distal_S, tibia_proximal_S and
/// patella_S (S = side: "r" or "l"), and the posture of each at a set of coordinates.
struct Leg {
  os::Model model;
  std::string side;  // "r" or "l": the suffix of the leg's names
  int femur_body = 0, tibia_body = 0, patella_body = 0;
  std::vector<char> on_tibia, on_patella;  // subtrees of knee_S and pf_S
  std::vector<int> segment_of;             // osim body -> gait segment (-1: none)
  std::vector<int> segment_body;           // gait segment -> osim body

  /// The leg `side` ("r", "l"; empty: the model's knee_r, else its knee_l) of the model in `osim`.
  explicit Leg(const std::string& osim, const std::string& leg_side = {})
      : Leg(os::read_model(osim), leg_side) {}
  /// The same for a model in memory (opensim::mirror_model's, say).
  explicit Leg(os::Model m, const std::string& leg_side = {}) : model(std::move(m)), side(leg_side) {
    if (side.empty()) side = model.joint("knee_r") >= 0 || model.joint("knee_l") < 0 ? "r" : "l";
    if (side != "r" && side != "l")
      throw raycontact::Error(model.path + ": leg side '" + side + "' (r or l)");
    auto need = [&](const std::string& name) {
      const int b = model.body(name);
      if (b < 0) throw raycontact::Error(model.path + ": no body " + name);
      return b;
    };
    femur_body = need(name("femur_distal"));
    tibia_body = need(name("tibia_proximal"));
    patella_body = need(name("patella"));
    for (const std::string& j : {name("knee"), name("pf")})
      if (model.joint(j) < 0) throw raycontact::Error(model.path + ": no joint " + j);
    on_tibia = os::subtree(model, model.joint(name("knee")));
    on_patella = os::subtree(model, model.joint(name("pf")));
    // Segments: the three solved bodies first, then the leg's other bodies.
    segment_body = {femur_body, tibia_body, patella_body};
    segment_body.push_back(need("pelvis"));
    for (const char* b : {"femur", "tibia", "talus", "calcn", "toes"}) segment_body.push_back(need(name(b)));
    segment_of.assign(model.bodies.size(), -1);
    for (std::size_t s = 0; s < segment_body.size(); ++s)
      segment_of[std::size_t(segment_body[s])] = int(s);
  }
  /// A name of this leg: name("knee_flex") = "knee_flex_r" on the right.
  [[nodiscard]] std::string name(const std::string& base) const { return base + "_" + side; }
  [[nodiscard]] Body solved_body(int osim_body) const {
    return on_patella[std::size_t(osim_body)] ? patella
           : on_tibia[std::size_t(osim_body)] ? tibia
                                              : femur;
  }
  [[nodiscard]] int solved_osim_body(Body b) const {
    return b == femur ? femur_body : b == tibia ? tibia_body : patella_body;
  }
  /// Each segment's pose in its solved body at coordinates q (relative poses within a side do
  /// not depend on the knee's or the patella's coordinates).
  [[nodiscard]] Posture posture(const std::vector<double>& q) const {
    const std::vector<raycontact::Pose<double>> x = os::body_poses(model, q);
    Posture p;
    for (int b : segment_body)
      p.segment.push_back(x[std::size_t(solved_osim_body(solved_body(b)))].inverse() *
                          x[std::size_t(b)]);
    return p;
  }
};

/// How the real knee's contact is set up: the model's Smith2018 definitions, or the paper's.
enum class ContactDefinition { model, paper };

/// Boundary edges of a mesh, as segments (tibia frame), for the COP plot's outline.
inline std::vector<std::vector<Vec3>> boundary_segments(const raycontact::TriangleMesh<double>& m) {
  std::vector<std::vector<Vec3>> out;
  for (const auto& e : raycontact::boundary_edges(m)) {
    const auto& a = m.vertices()[e[0]];
    const auto& b = m.vertices()[e[1]];
    out.push_back({Vec3(a.x, a.y, a.z), Vec3(b.x, b.y, b.z)});
  }
  return out;
}

/// The contact pair of a Smith2018ArticularContactForce (ContactDefinition::model: the library's
/// os::contact_definition), or the paper's settings on the same meshes (log law, E = 5 MPa,
/// nu = 0.45, thickness from rays to the bone, window -2..8 mm). Meshes are in their bodies'
/// frames (location and orientation applied). `compartments`: two regions, medial (z < 0 in the
/// casting frame for medial_z = -1, a right knee's; z > 0 for +1) and lateral, else one.
inline raycontact::ContactPair<double> contact_pair_of(const Leg& leg, const std::string& force,
                                                       ContactDefinition def, bool compartments,
                                                       std::string& description, double medial_z = -1) {
  const os::Model& om = leg.model;
  os::ContactDefinition d = os::contact_definition(om, force);  // throws for an unknown force
  const os::ContactForce& cf = om.contact_forces[std::size_t(om.contact_force(force))];
  const os::ContactMesh& cc = om.contact_meshes[std::size_t(cf.casting)];
  const bool model = def == ContactDefinition::model;
  if (!model) {  // the paper's: thickness from rays to the bone, whatever the model says
    d.config = paper_contact_config();
    d.casting_layer = d.target_layer = paper_layer();
    auto bone = [&](int mesh, const raycontact::TriangleMesh<double>& cartilage) {
      const os::ContactMesh& cm = om.contact_meshes[std::size_t(mesh)];
      if (cm.mesh_back_file.empty())
        throw raycontact::Error(om.path + ": " + cm.name + " has no mesh_back_file");
      return raycontact::bone_ray_thickness(
                 raycontact::seq, cartilage,
                 os::read_contact_mesh(om, cm, cm.mesh_back_file))
          .thickness;
    };
    d.casting_thickness = bone(cf.casting, d.casting);
    d.target_thickness = bone(cf.target, d.target);
  }
  d.casting.transform(d.casting_pose.linear(), d.casting_pose.translation());
  d.target.transform(d.target_pose.linear(), d.target_pose.translation());
  const raycontact::ContactConfig<double>& cfg = d.config;
  const raycontact::Layer<double>& lc = d.casting_layer;
  const raycontact::Layer<double>& lt = d.target_layer;
  char th[32], buf[256];
  std::snprintf(th, sizeof th, "%.3g mm", lc.thickness * 1e3);
  std::snprintf(
      buf, sizeof buf,
      "%s: %s law, %s, E = %.3g / %.3g MPa, nu = %.3g, thickness %s, window %.3g..%.3g mm",
      force.c_str(), cfg.law == raycontact::PressureLaw::linear ? "linear" : "logarithmic",
      cfg.layers == raycontact::LayerModel::lumped ? "lumped" : "two layers",
      lc.youngs_modulus * 1e-6, lt.youngs_modulus * 1e-6, lc.poissons_ratio,
      !model || cc.use_variable_thickness ? "from rays to the bone" : th, cfg.min_proximity * 1e3,
      cfg.max_proximity * 1e3);
  description = buf;
  std::vector<std::int32_t> region;
  if (compartments)
    for (const auto& c : d.casting.centroids()) region.push_back(medial_z * c.z > 0 ? 0 : 1);
  raycontact::PairFaceData<double> data{std::move(d.casting_thickness),
                                        std::move(d.target_thickness), std::move(region),
                                        compartments ? 2 : 1};
  return raycontact::make_contact_pair(raycontact::seq, std::move(d.casting), std::move(d.target),
                                       lc, lt, cfg, std::move(data));
}

/// The axes and linear coefficients of a knee CustomJoint of the leg (knee_S or pf_S) whose six
/// transform axes are functions of `coordinates` in order (three rotations, three translations)
/// between the solved bodies' own frames. Refused by name: another joint type, a coupled or
/// nonlinear function, a transform axis of another coordinate, an offset parent or child frame.
inline knee::JointAxes knee_joint_axes(const os::Model& om, const std::string& joint, int parent_body,
                                       int child_body, const std::array<std::string, 6>& coordinates) {
  const std::string who = om.path + ": joint " + joint + ": ";
  const int ji = om.joint(joint);
  if (ji < 0) throw raycontact::Error(om.path + ": no joint " + joint);
  const os::Joint& j = om.joints[std::size_t(ji)];
  if (j.type != "CustomJoint") throw raycontact::Error(who + j.type + " is not supported (a CustomJoint)");
  auto body_frame = [&](int frame, int body, const char* which) {
    const os::Frame& f = om.frames[std::size_t(frame)];
    if (f.body != body || !f.pose.isApprox(raycontact::Pose<double>::Identity(), 0.0))
      throw raycontact::Error(who + "its " + which + " frame " + f.name + " is not the body " +
                              om.bodies[std::size_t(body)].name +
                              " itself (offset joint frames are not supported)");
  };
  body_frame(j.parent_frame, parent_body, "parent");
  body_frame(j.child_frame, child_body, "child");
  knee::JointAxes a;
  for (int k = 0; k < 6; ++k) {
    const os::TransformAxis& t = j.axes[k];
    const std::string axis = (k < 3 ? "rotation" : "translation") + std::to_string(k % 3 + 1);
    if (t.coordinate != om.coordinate(coordinates[std::size_t(k)]))
      throw raycontact::Error(who + axis + " is not a function of " + coordinates[std::size_t(k)] +
                              " (the solver's joint: " + coordinates[0] + ", ... in that order)");
    if (t.function.kind != os::Function::linear || t.function.b != 0)
      throw raycontact::Error(who + axis + ": only a linear function through 0 of " +
                              coordinates[std::size_t(k)] + " is supported");
    a.axis[std::size_t(k)] = t.axis.normalized();
    a.coefficient[std::size_t(k)] = t.function.scale * t.function.a * t.axis.norm();
  }
  return a;
}

/// The leg's Smith2018 contact of a casting mesh on `body` against the femur: the one named
/// `name` or name_S (JAM's tf_contact, pf_contact), else the only one between those bodies.
inline std::string knee_contact(const Leg& leg, const std::string& name, int body) {
  const os::Model& om = leg.model;
  for (const std::string& n : {name, leg.name(name)})
    if (om.contact_force(n) >= 0) return n;
  std::vector<std::string> found;
  for (const os::ContactForce& cf : om.contact_forces) {
    const int cb = om.frames[std::size_t(om.contact_meshes[std::size_t(cf.casting)].frame)].body;
    const int tb = om.frames[std::size_t(om.contact_meshes[std::size_t(cf.target)].frame)].body;
    if (cb == body && tb == leg.femur_body) found.push_back(cf.name);
  }
  if (found.size() != 1)
    throw raycontact::Error(om.path + ": " + (found.empty() ? "no" : std::to_string(found.size())) +
                            " Smith2018ArticularContactForce of a mesh on " +
                            om.bodies[std::size_t(body)].name + " against " +
                            om.bodies[std::size_t(leg.femur_body)].name + " (and none named " +
                            name + " or " + leg.name(name) + ")");
  return found.front();
}

/// The knee of a Leg (the Lenhart 2015 knee, data/lenhart2015/lenhart2015.osim, and knees like
/// it on either side). TF regions: medial and lateral (tibia frame), medial the side of the
/// tibia's z axis where the pelvis's origin lies at the default pose (z < 0 on a right knee).
inline Model make_knee_model(const Leg& leg, ContactDefinition def = ContactDefinition::model) {
  const os::Model& om = leg.model;
  Model m;
  m.name = om.name.empty() ? "the knee " + leg.name("knee") : om.name + ", " + leg.name("knee");
  m.body_mass = om.total_mass();
  m.gravity = om.gravity.norm();  // as the loads' weights
  const std::vector<double> q0 = om.default_coordinates();
  const char* tf[6] = {"knee_flex", "knee_add", "knee_rot", "knee_tx", "knee_ty", "knee_tz"};
  const char* pf[6] = {"pf_flex", "pf_rot", "pf_tilt", "pf_tx", "pf_ty", "pf_tz"};
  std::array<std::string, 6> tf_names, pf_names;
  for (std::size_t k = 0; k < 6; ++k) {
    tf_names[k] = m.coordinate_names[k] = leg.name(tf[k]);
    pf_names[k] = m.coordinate_names[6 + k] = leg.name(pf[k]);
    for (const std::string& c : {tf_names[k], pf_names[k]})
      if (om.coordinate(c) < 0) throw raycontact::Error(om.path + ": no coordinate " + c);
  }
  m.tf_axes = knee_joint_axes(om, leg.name("knee"), leg.femur_body, leg.tibia_body, tf_names);
  m.pf_axes = knee_joint_axes(om, leg.name("pf"), leg.femur_body, leg.patella_body, pf_names);
  m.patella_default = Vec3(q0[std::size_t(om.coordinate(pf_names[3]))],
                           q0[std::size_t(om.coordinate(pf_names[4]))],
                           q0[std::size_t(om.coordinate(pf_names[5]))]);
  Vec6 pf0 = Vec6::Zero();
  pf0.tail<3>() = m.patella_default;
  m.patella_offset = m.pf_axes.translation(pf0, Vec3::Zero());
  for (int b : leg.segment_body)
    m.segments.push_back({om.bodies[std::size_t(b)].name, leg.solved_body(b)});
  m.default_posture = leg.posture(q0);
  std::string d1, d2;
  const std::vector<raycontact::Pose<double>> x0 = os::body_poses(om, q0);
  const double pelvis_z =
      (x0[std::size_t(leg.tibia_body)].inverse() * x0[std::size_t(om.body("pelvis"))].translation()).z();
  m.tf_pair = contact_pair_of(leg, knee_contact(leg, "tf_contact", leg.tibia_body), def, true, d1,
                              pelvis_z < 0 ? -1.0 : 1.0);
  m.pf_pair = contact_pair_of(leg, knee_contact(leg, "pf_contact", leg.patella_body), def, false, d2);
  m.contact_source = (def == ContactDefinition::model ? "the model's (lenhart2015.osim): "
                                                      : "the paper's (--paper-contact): ") +
                     d1 + "; " + d2;
  m.plateau_outline = boundary_segments(m.tf_pair.casting);
  // Wraps on the leg's segments.
  std::map<int, int> wrap_index;
  for (std::size_t w = 0; w < om.wraps.size(); ++w) {
    const int seg = leg.segment_of[std::size_t(om.wraps[w].body)];
    if (seg < 0 || !om.wraps[w].active) continue;
    wrap_index[int(w)] = int(m.wraps.size());
    m.wraps.push_back({seg, om.wraps[w]});
  }
  std::size_t off_leg = 0;
  auto line = [&](const os::GeometryPath& gp, LinePath& out) {
    for (const os::PathPoint& p : gp.points) {
      const os::Frame& f = om.frames[std::size_t(p.frame)];
      const int seg = leg.segment_of[std::size_t(f.body)];
      if (seg < 0) return false;
      out.points.push_back({seg, f.pose * p.location});
    }
    for (int w : gp.wraps) {
      auto it = wrap_index.find(w);
      if (it != wrap_index.end()) out.wraps.push_back(it->second);
    }
    return true;
  };
  for (const os::Ligament& l : om.ligaments) {
    Ligament g;
    g.name = l.name;
    g.law = {l.linear_stiffness, l.slack_length, l.transition_strain, l.damping};
    if (line(l.path, g.path))
      m.ligaments.push_back(std::move(g));
    else
      ++off_leg;
  }
  for (const os::Muscle& mu : om.muscles) {
    Muscle g;
    g.name = mu.name;
    g.max_force = mu.max_isometric_force;
    g.volume = mu.optimal_fiber_length * mu.max_isometric_force / kComakSpecificTension;
    if (line(mu.path, g.path))
      m.muscles.push_back(std::move(g));
    else
      ++off_leg;
  }
  if (m.ligaments.empty())
    throw raycontact::Error(om.path + ": no Blankevoort1991Ligament on the leg of " + leg.name("knee"));
  // COMAK's primary coordinates in JAM's walking example (comak_settings.xml): the subtalar
  // angle is prescribed, its moment balanced by nothing (as in COMAK).
  for (const char* c : {"hip_flex", "hip_add", "hip_rot", "ankle_flex"})
    if (om.coordinate(leg.name(c)) >= 0) m.primary.push_back(leg.name(c));
  if (off_leg)
    m.notes.push_back(std::to_string(off_leg) + " ligaments or muscles off the leg of " +
                      leg.name("knee") + " left out");
  for (const auto& u : om.unsupported) m.notes.push_back("not used: " + u);
  m.notes.push_back("muscle force = activation x max isometric force (no force-length-velocity)");
  m.notes.push_back(leg.name("mtp") + " held (its moment is not balanced; the inverse dynamics gives < 1 N m)");
  return m;
}

/// A COMAK trial of the leg: the frames and inputs a COMAKTool settings file names (its model,
/// coordinates file processed as COMAK processes it, external loads, start/stop/step), read by
/// opensim::read_comak_inputs' rules. Percent of the cycle is percent of [start, stop].
struct MeasuredGait {
  os::CoordinateTrajectory motion;  // processed: resampled, low-passed, spline speeds/accelerations
  os::ExternalLoads loads;
  std::shared_ptr<const Leg> leg;
  std::string settings_path;
  double mass = 0;      // kg, the model's
  double grf_mass = 0;  // kg implied by the ground reaction (mean vertical force / g)
  double toe_off = 0;   // % of the cycle where the leg's foot unloads
  std::vector<int> foot_forces;  // the external forces applied on the solved leg's foot
  [[nodiscard]] double t0() const { return motion.time.front(); }
  [[nodiscard]] double t1() const { return motion.time.back(); }
  [[nodiscard]] double time(double percent) const { return t0() + (t1() - t0()) * percent / 100; }
  /// Seconds between frames of a cycle of `frames` frames (CycleSettings::frame_dt).
  [[nodiscard]] double frame_dt(int frames) const { return (t1() - t0()) / (frames - 1); }
  /// The trial's own frame count (COMAK's frames).
  [[nodiscard]] int frames() const { return int(motion.time.size()); }
  /// Processed (q, u, udot) at time t: linear between the processed frames.
  void state_at(double t, std::vector<double>& q, std::vector<double>& u, std::vector<double>& a) const {
    const std::vector<double>& ts = motion.time;
    std::size_t k = std::size_t(std::upper_bound(ts.begin(), ts.end(), t) - ts.begin());
    k = k == 0 ? 0 : std::min(k - 1, ts.size() - 1);
    const std::size_t k1 = std::min(k + 1, ts.size() - 1);
    const double w = k1 == k ? 0.0 : std::clamp((t - ts[k]) / (ts[k1] - ts[k]), 0.0, 1.0);
    q = motion.q[k], u = motion.u[k], a = motion.udot[k];
    for (std::size_t c = 0; c < q.size(); ++c) {
      q[c] += w * (motion.q[k1][c] - q[c]);
      u[c] += w * (motion.u[k1][c] - u[c]);
      a[c] += w * (motion.udot[k1][c] - a[c]);
    }
  }
  /// The leg's foot's ground reaction at t (ground frame, N).
  [[nodiscard]] Vec3 foot_force(double t) const {
    Vec3 f = Vec3::Zero();
    for (int i : foot_forces) {
      const os::ExternalForce& e = loads.forces[std::size_t(i)];
      if (e.force_col == os::Table::npos) continue;
      f += Vec3(loads.data.at(e.force_col, t), loads.data.at(e.force_col + 1, t),
                loads.data.at(e.force_col + 2, t));
    }
    return f;
  }
};

/// Takes what a COMAKTool settings file (JAM's, read by opensim::read_comak_settings) says about
/// the problem the solver solves: the primary coordinates (the knee's flexion, knee_flex_S,
/// required: the knee row; the others must be among the leg's hip_flex_S, hip_add_S, hip_rot_S,
/// ankle_flex_S, subt_angle_S; S the side of the model's knee, m.coordinate_names), every secondary coordinate's comak_damping (exactly the knee's and patella's 11),
/// the cost function's muscle weights (Constant). Refused by name: another secondary or primary
/// coordinate, a desired activation, a contact energy weight; a weight for no muscle of the leg is
/// ignored as COMAK ignores it, with a warning (Model::warnings). The trial it
/// names (model, coordinates processed with its time step and low-pass, external loads, time
/// range) is read_comak_trial's. Listed in the model's notes as not applied: the force set file
/// (the solver's own reserves), max_change and the settle settings (solver details).
inline void apply_comak_settings(const os::ComakSettings& cs, Model& m, SolverOptions& opt) {
  const std::string who = cs.path + ": ";
  const std::string& flexion = m.coordinate_names[0];  // knee_flex_S
  const std::string side = flexion.substr(flexion.size() - 2);  // "_r" or "_l"
  bool knee = false;
  std::vector<std::string> primary;
  for (const std::string& p : cs.primary_coordinates) {
    const std::string c = os::ComakSettings::name_of(p);
    if (c == flexion) {
      knee = true;
      continue;
    }
    if (c != "hip_flex" + side && c != "hip_add" + side && c != "hip_rot" + side &&
        c != "ankle_flex" + side && c != "subt_angle" + side)
      throw raycontact::Error(who + "primary coordinate " + p +
                              " is not supported (the gait solver's primary coordinates: " + flexion +
                              ", hip_flex" + side + ", hip_add" + side + ", hip_rot" + side +
                              ", ankle_flex" + side + ", subt_angle" + side + ")");
    primary.push_back(c);
  }
  if (!knee) throw raycontact::Error(who + flexion + " must be a primary coordinate");
  m.primary = primary;
  // The 11 secondary coordinates in Solver::coord's order: the model's names but knee flexion.
  const auto secondary = m.coordinate_names.begin() + 1;
  for (const os::ComakSecondaryCoordinate& s : cs.secondary)
    if (std::find(secondary, m.coordinate_names.end(), os::ComakSettings::name_of(s.coordinate)) ==
        m.coordinate_names.end())
      throw raycontact::Error(who + "secondary coordinate " + s.coordinate +
                              " is not supported (the gait solver's: the knee" + side + " and pf" + side +
                              " coordinates but flexion)");
  for (int i = 0; i < 11; ++i) {
    const std::string& name = secondary[i];
    const os::ComakSecondaryCoordinate* s = cs.find_secondary(name);
    if (!s)
      throw raycontact::Error(who + name +
                              " is not a secondary coordinate (the gait solver solves all 11 of knee" + side +
                                  " and pf" + side + ")");
    opt.damping[std::size_t(i)] = s->damping;
  }
  for (const os::ComakCostParameter& p : cs.cost) {
    // As COMAKTool: a parameter applies to the muscle whose absolute path is its actuator; one
    // that matches none is ignored (JAM says nothing; we warn, counted in the summary).
    const auto mu = std::find_if(m.muscles.begin(), m.muscles.end(),
                                 [&](const Muscle& x) { return p.actuator == "/forceset/" + x.name; });
    if (mu == m.muscles.end()) {
      m.warnings.push_back({"comak_cost_parameter_unmatched",
                            "COMAKCostFunctionParameter " + p.actuator +
                                " matches no muscle of the leg: ignored, as COMAK ignores it (weight 1 stays)",
                            1});
      continue;
    }
    if (p.desired_activation != 0)
      throw raycontact::Error(who + "COMAKCostFunctionParameter " + p.actuator +
                              ": desired_activation is not supported");
    mu->cost_weight = p.weight;
  }
  if (cs.contact_energy_weight != 0)
    throw raycontact::Error(who + "contact_energy_weight " + std::to_string(cs.contact_energy_weight) +
                            " is not supported (0 only)");
  opt.muscle_cost = MuscleCost::comak;
  std::string note = "COMAK settings " + cs.path + ": primary coordinates, secondary damping";
  if (!cs.cost.empty()) note += ", " + std::to_string(cs.cost.size()) + " cost weights";
  note += " applied; not applied: the force set file (the solver's own reserves), max_change and "
          "settle settings (solver details)";
  m.notes.push_back(note);
  for (const std::string& u : cs.unsupported) m.notes.push_back("COMAK settings, not used: " + u);
}

/// The JAM walking example's settings file in a data folder (data/lenhart2015's layout).
inline std::string shipped_comak_settings(const std::string& data_dir) {
  return data_dir + "/comak/comak_settings.xml";
}

/// The COMAK settings a real-knee run solves: `file` if given, none for "none", else the data
/// folder's comak/comak_settings.xml (JAM's walking example) where it exists.
inline std::optional<os::ComakSettings> comak_settings_for(const std::string& data_dir,
                                                           const std::string& file = {}) {
  if (file == "none") return std::nullopt;
  if (!file.empty()) return os::read_comak_settings(file);
  const std::string shipped = shipped_comak_settings(data_dir);
  if (!std::filesystem::exists(shipped)) return std::nullopt;
  return os::read_comak_settings(shipped);
}

/// The leg's foot's vertical ground reaction above which it is on the ground (N).
constexpr double kStanceForce = 20;

/// Reads a COMAK trial for `leg` from COMAK settings (the leg's model must be the settings' model:
/// its coordinates are matched by name). The ground reaction on the leg's foot is the external
/// forces applied to calcn_S (the forces must be expressed in ground for the stance test).
inline MeasuredGait read_comak_trial(const os::ComakSettings& cs, std::shared_ptr<const Leg> leg) {
  if (cs.external_loads_file.empty()) throw raycontact::Error(cs.path + ": no external_loads_file");
  os::ComakInputs in = os::read_comak_inputs(cs, leg->model);
  if (in.motion.time.size() < 2) throw raycontact::Error(cs.path + ": fewer than 2 frames in the time range");
  MeasuredGait g;
  g.settings_path = cs.path;
  g.motion = std::move(in.motion);
  g.loads = std::move(*in.loads);
  g.leg = std::move(leg);
  const std::string foot = g.leg->name("calcn");
  const int calcn = g.leg->model.body(foot);
  for (std::size_t i = 0; i < g.loads.forces.size(); ++i)
    if (g.loads.forces[i].body == calcn) {
      if (g.loads.forces[i].force_frame != 0)
        throw raycontact::Error(g.loads.path + ": ExternalForce " + g.loads.forces[i].name +
                                " on " + foot + ": the force must be expressed in ground");
      g.foot_forces.push_back(int(i));
    }
  if (g.foot_forces.empty())
    throw raycontact::Error(g.loads.path + ": no ExternalForce applied to " + foot + " (the solved leg's foot)");
  g.mass = g.leg->model.total_mass();
  // GRF-implied mass: mean vertical force of all forces over the trial / g.
  double sum = 0;
  int n = 0;
  for (double t = g.t0(); t <= g.t1(); t += 0.001, ++n)
    for (const os::ExternalForce& e : g.loads.forces)
      if (e.force_col != os::Table::npos && e.force_frame == 0) sum += g.loads.data.at(e.force_col + 1, t);
  g.grf_mass = sum / n / g.leg->model.gravity.norm();
  // Toe-off: the foot's vertical force falls below the stance threshold after mid-stance.
  g.toe_off = 100;
  for (double pc = 30; pc <= 100; pc += 0.1)
    if (g.foot_force(g.time(pc)).y() < kStanceForce) {
      g.toe_off = pc;
      break;
    }
  return g;
}

/// The trial of the shipped JAM walking settings of DATA (DATA/comak/comak_settings.xml): what a
/// real-knee run walks without settings of its own (--comak-settings none, a study).
inline MeasuredGait read_measured_gait(const std::string& dir, std::shared_ptr<const Leg> leg) {
  return read_comak_trial(os::read_comak_settings(shipped_comak_settings(dir)), std::move(leg));
}

/// The 12 solved knee coordinates of a model coordinate vector q (patella translations relative
/// to the model's default patella offset, as Coordinates holds them).
inline Coordinates knee_coordinates(const Model& m, const os::Model& om,
                                    const std::vector<double>& q) {
  Coordinates c;
  for (int k = 0; k < 12; ++k) {
    const double v = q[std::size_t(om.coordinate(m.coordinate_names[std::size_t(k)]))];
    (k < 6 ? c.tf[k] : c.pf[k - 6]) = v;
  }
  c.pf.tail<3>() -= m.patella_default;
  return c;
}

/// The model coordinates of the trial at t with the 12 knee coordinates replaced by `knee` (where
/// given): speeds and accelerations stay the trial's.
inline void trial_state(const MeasuredGait& g, const Model& m, double t, const Coordinates* knee,
                        std::vector<double>& q, std::vector<double>& u, std::vector<double>& a) {
  g.state_at(t, q, u, a);
  if (!knee) return;
  const os::Model& om = g.leg->model;
  for (int k = 0; k < 12; ++k) {
    const int ci = om.coordinate(m.coordinate_names[std::size_t(k)]);
    const Vec6& side = k < 6 ? knee->tf : knee->pf;
    q[std::size_t(ci)] = side[k % 6] + (k >= 9 ? m.patella_default[k - 9] : 0.0);
  }
}

/// One frame of the trial at `percent` of its time range, with the knee at `knee` (the predicted
/// or solved secondary coordinates; the trial's where null). The load on the tibia side and the
/// primary coordinates' demands are the model's inverse dynamics at that state
/// (opensim::inverse_dynamics: weights, the external loads, linear and rotational inertia from
/// the processed speeds and accelerations), as COMAK's equations of motion at the frame: the
/// demand of a primary coordinate is what muscles, ligaments and reserves must supply there.
inline GaitFrame measured_frame(const MeasuredGait& g, const Model& m, double percent,
                                const Coordinates* knee = nullptr) {
  const Leg& leg = *g.leg;
  const os::Model& om = leg.model;
  const double t = g.time(percent);
  const double bw = m.body_mass * m.gravity;
  std::vector<double> q, u, a;
  trial_state(g, m, t, knee, q, u, a);
  GaitFrame f;
  f.percent = percent;
  f.time_s = t;
  f.flexion_deg = q[std::size_t(om.coordinate(m.coordinate_names[0]))] * 180 / raycontact::pi<double>;
  const Vec3 grf = g.foot_force(t);
  f.stance = grf.y() > kStanceForce;
  f.grf_ap_bw = grf.x() / bw;
  f.grf_vertical_bw = grf.y() / bw;
  f.grf_ml_bw = grf.z() / bw;
  const os::BodyMotion motion = os::body_motion(om, q, u, a);
  const std::vector<os::AppliedForce> ext = os::external_loads_at(g.loads, t, motion.poses);
  // The load on the tibia side of the knee, in the femur frame about its origin.
  f.load.wrench = os::resultant(os::body_loads(om, motion, ext, leg.on_tibia), leg.femur_body);
  // For display: its generalized forces at the knee coordinates.
  const Coordinates qk = knee_coordinates(m, om, q);
  const Vec6 gen = joint_twists(qk.tf, Vec3::Zero(), m.tf_axes).transpose() * f.load.wrench;
  f.flexion_moment = gen[0] / g.mass;
  f.adduction_moment = gen[1] / g.mass;
  f.rotation_moment = gen[2] / g.mass;
  f.load.posture = leg.posture(q);
  const os::BodyLoads all = os::body_loads(om, motion, ext);
  for (const std::string& c : m.primary) {
    std::vector<double> qp = q, qm = q;
    qp[std::size_t(om.coordinate(c))] += f.load.h;
    qm[std::size_t(om.coordinate(c))] -= f.load.h;
    f.load.plus.push_back(leg.posture(qp));
    f.load.minus.push_back(leg.posture(qm));
    f.load.demand.push_back(-os::generalized_force(om, q, all, om.coordinate(c)));
  }
  return f;
}

/// The model's coordinates over a solved cycle as a motion (time in s, every coordinate in the
/// model's order, radians and metres): the solved knee_S and pf_S coordinates, the others the
/// trial's processed kinematics at each frame's time. PREFIX_values.sto writes it (in degrees);
/// joint_mechanics takes it to report every contact along the solution.
inline os::Table solution_motion(const Leg& leg, const MeasuredGait& g, const Model& m, const CycleResult& c) {
  const os::Model& om = leg.model;
  os::Table t;
  t.columns.push_back("time");
  for (const auto& co : om.coordinates) t.columns.push_back(co.name);
  t.path = "the solved cycle";
  t.in_degrees = false;
  t.in_degrees_given = true;
  for (const FrameResult& f : c.frames) {
    const double time = g.time(f.input.percent);
    std::vector<double> q, u, a;
    trial_state(g, m, time, &f.q, q, u, a);  // the processed trial with the solved knee
    q.insert(q.begin(), time);
    t.rows.push_back(std::move(q));
  }
  return t;
}

/// The solved rows' reserve actuators in COMAK's order for its force tables: the primary
/// coordinates, then knee flexion (names without the /forceset/ and _reserve).
inline std::vector<std::string> reserve_names(const Model& m) {
  std::vector<std::string> r = m.primary;
  r.push_back(m.coordinate_names[0]);
  return r;
}

/// Reserve j of reserve_names(m) at a solved state (N m).
inline double reserve_value(const Model& m, const knee::ForceState& s, std::size_t j) {
  return j < m.primary.size() ? s.primary_reserve[j] : s.reserve;
}

/// One solved knee of a COMAK run: its leg, trial, knee model and cycle (all must outlive it).
struct SolvedKnee {
  const Leg* leg;
  const MeasuredGait* trial;
  const Model* model;
  const CycleResult* cycle;
};

/// The model's coordinates over solved knees of one model and trial (a both-knees run: one per
/// knee, the same frames): solution_motion of the first with each other knee's 12 solved
/// coordinates (knee_S, pf_S) taken from its own solution.
inline os::Table solution_motion(const std::vector<SolvedKnee>& knees) {
  if (knees.empty()) throw raycontact::Error("comak: no solved knee");
  const SolvedKnee& k0 = knees[0];
  os::Table t = solution_motion(*k0.leg, *k0.trial, *k0.model, *k0.cycle);
  for (std::size_t j = 1; j < knees.size(); ++j) {
    const SolvedKnee& k = knees[j];
    if (k.cycle->frames.size() != k0.cycle->frames.size())
      throw raycontact::Error("comak: the knees' cycles have different frame counts");
    const os::Table other = solution_motion(*k.leg, *k.trial, *k.model, *k.cycle);
    for (std::size_t r = 0; r < t.rows.size(); ++r) {
      if (std::abs(other.rows[r][0] - t.rows[r][0]) > 1e-12)
        throw raycontact::Error("comak: the knees' cycles have different frame times");
      for (const std::string& name : k.model->coordinate_names) {
        const int c = k.leg->model.coordinate(name);
        t.rows[r][std::size_t(c) + 1] = other.rows[r][std::size_t(c) + 1];
      }
    }
  }
  return t;
}

/// COMAK's three result tables for solved knees of one model and trial, named and laid out as
/// COMAK writes them (COMAKTool, opensim-jam fb77705): DIR/PREFIX_values.sto (time in s, then every
/// model coordinate in the model's order, degrees for rotational ones: the solved knee_S and pf_S
/// coordinates, the others the trial's processed kinematics at that time, as COMAK writes them),
/// DIR/PREFIX_activation.sto and DIR/PREFIX_force.sto (/forceset/<muscle> activations and forces
/// in N, each knee's muscles in turn, then the reserves /forceset/<coordinate>_reserve of the
/// solved rows in N m, whose optimal force is 1 as in JAM's reserve set, so activation = moment).
/// Frames the solver did not converge are written too; the gait's CSV says which.
inline void write_comak_outputs(const std::string& dir, const std::string& prefix,
                                const std::vector<SolvedKnee>& knees) {
  const os::Table motion = solution_motion(knees);
  const os::Model& om = knees[0].leg->model;
  const std::size_t frames = motion.rows.size();
  auto open = [&](const std::string& name, const char* title, std::size_t columns, bool degrees) {
    auto out = std::make_unique<std::ofstream>(dir + "/" + prefix + "_" + name + ".sto");
    if (!*out) throw raycontact::Error(dir + "/" + prefix + "_" + name + ".sto: cannot open for writing");
    *out << title << "\nnColumns=" << columns + 1 << "\nnRows=" << frames
         << "\nDataType=double\nversion=3\n" << (degrees ? "inDegrees=yes\n" : "") << "endheader\ntime";
    *out << std::setprecision(12);
    return out;
  };
  std::vector<std::vector<std::string>> reserves;  // each knee's (reserve_names)
  std::size_t actuators = 0;
  for (const SolvedKnee& k : knees) {
    reserves.push_back(reserve_names(*k.model));
    actuators += k.model->muscles.size() + reserves.back().size();
  }
  auto values = open("values", "raycontact-gait Model Values", om.coordinates.size(), true);
  for (const auto& co : om.coordinates) *values << '\t' << co.name;
  *values << '\n';
  auto act = open("activation", "raycontact-gait Actuator Activations", actuators, false);
  auto force = open("force", "raycontact-gait Actuator Forces", actuators, false);
  for (auto* out : {act.get(), force.get()}) {
    for (const SolvedKnee& k : knees)
      for (const Muscle& mu : k.model->muscles) *out << "\t/forceset/" << mu.name;
    for (const std::vector<std::string>& rs : reserves)
      for (const std::string& r : rs) *out << "\t/forceset/" << r << "_reserve";
    *out << '\n';
  }
  for (std::size_t f = 0; f < frames; ++f) {
    const std::vector<double>& row = motion.rows[f];
    *values << row[0];
    for (std::size_t i = 0; i < om.coordinates.size(); ++i)
      *values << '\t' << (om.coordinates[i].rotational() ? row[i + 1] * 180 / raycontact::pi<double> : row[i + 1]);
    *values << '\n';
    *act << row[0];
    *force << row[0];
    for (const SolvedKnee& k : knees) {
      const knee::ForceState& st = k.cycle->frames[f].state;
      for (std::size_t i = 0; i < k.model->muscles.size(); ++i) {
        *act << '\t' << st.activation[i];
        *force << '\t' << st.muscle_force[i];
      }
    }
    for (std::size_t n = 0; n < knees.size(); ++n) {
      const knee::ForceState& st = knees[n].cycle->frames[f].state;
      for (std::size_t j = 0; j < reserves[n].size(); ++j) {
        const double r = reserve_value(*knees[n].model, st, j);
        *act << '\t' << r;
        *force << '\t' << r;
      }
    }
    *act << '\n';
    *force << '\n';
  }
  for (auto* out : {values.get(), act.get(), force.get()})
    if (!*out) throw raycontact::Error(dir + "/" + prefix + "_*.sto: write failed");
}

/// The same for one solved knee.
inline void write_comak_outputs(const std::string& dir, const std::string& prefix, const Leg& leg,
                                const MeasuredGait& g, const Model& m, const CycleResult& c) {
  write_comak_outputs(dir, prefix, {SolvedKnee{&leg, &g, &m, &c}});
}

/// A COMAK problem read and ready to solve: the leg of the settings' model, the knee model built
/// from it with the settings applied (apply_comak_settings), the trial (read_comak_trial) and
/// the cycle's settings (one frame per processed frame of the trial, the frames' sources at the
/// solver's knee state, the damping's time step). What a simulator calls: make_problem, then
/// knee::run_cycle(*p.model, p.options, p.cycle), then write_comak_outputs.
struct Problem {
  std::shared_ptr<const Leg> leg;
  std::shared_ptr<const Model> model;
  std::shared_ptr<const MeasuredGait> trial;
  SolverOptions options;
  CycleSettings cycle;
  std::string results_prefix = "comak";  // the settings' results_prefix (COMAK's file names)
  std::string results_directory;         // the settings' results_directory
};

/// The problem of `solve` (COMAK settings whose problem to solve: primary coordinates, damping,
/// cost weights, results names; without them, each frame's own equilibrium with COMAK's
/// volume-weighted cost and no damping) for `model_file` along the trial `trial` names, with the
/// contact definition `def`. Throws raycontact::Error on what it
/// cannot read or does not support (by name).
inline Problem make_problem(std::shared_ptr<const Leg> leg, const std::optional<os::ComakSettings>& solve,
                            const os::ComakSettings& trial, ContactDefinition def = ContactDefinition::model) {
  Problem p;
  p.leg = std::move(leg);
  Model m = make_knee_model(*p.leg, def);
  if (solve) {
    apply_comak_settings(*solve, m, p.options);
    p.results_prefix = solve->results_prefix;
    p.results_directory = solve->results_directory;
  }
  p.model = std::make_shared<const Model>(std::move(m));
  p.trial = std::make_shared<const MeasuredGait>(read_comak_trial(trial, p.leg));
  p.cycle.frames = p.trial->frames();
  p.cycle.frame_dt = p.trial->frame_dt(p.cycle.frames);
  p.cycle.source = [g = p.trial, m = p.model](double percent) { return measured_frame(*g, *m, percent); };
  p.cycle.source_at = [g = p.trial, m = p.model](double percent, const Coordinates& knee) {
    return measured_frame(*g, *m, percent, &knee);
  };
  return p;
}

/// The knees a COMAK settings file solves, in the order "r", "l": the sides whose knee_flex_S is a
/// primary coordinate (none: an empty list).
inline std::vector<std::string> comak_knees(const os::ComakSettings& cs) {
  std::vector<std::string> sides;
  for (const char* side : {"r", "l"})
    for (const std::string& p : cs.primary_coordinates)
      if (os::ComakSettings::name_of(p) == std::string("knee_flex_") + side) {
        sides.emplace_back(side);
        break;
      }
  return sides;
}

/// The knee side a one-knee COMAK settings file solves: "r" or "l" where a primary coordinate is
/// knee_flex_r or knee_flex_l, empty where neither (the model's knee_r, else knee_l). Both knees
/// are refused here: make_problems splits such a file into one problem per knee.
inline std::string comak_side(const os::ComakSettings& cs) {
  const std::vector<std::string> sides = comak_knees(cs);
  if (sides.size() > 1)
    throw raycontact::Error(cs.path + ": knee_flex_r and knee_flex_l are both primary coordinates: "
                                      "a one-knee problem (make_problems solves both knees)");
  return sides.empty() ? std::string() : sides[0];
}

/// The part of a both-knees COMAK settings file that concerns the knee `side` ("r" or "l"): its
/// primary and secondary coordinates (names ending in _S) and the cost parameters of all but the
/// other leg's actuators; the trial, the prescribed coordinates and the results names unchanged.
/// COMAK solves both knees in one optimization, but with the pelvis prescribed (as COMAK
/// requires: a primary or secondary coordinate of the pelvis is refused) the two legs are separate
/// subtrees whose coordinates' equations involve only their own leg's muscles, ligaments,
/// contacts, reserves and external loads, and the cost is a sum over actuators: the joint
/// optimum is the two legs' optima.
inline os::ComakSettings knee_settings(const os::ComakSettings& cs, const std::string& side) {
  if (side != "r" && side != "l") throw raycontact::Error(cs.path + ": knee side '" + side + "' (r or l)");
  const std::string own = "_" + side, other = side == "r" ? "_l" : "_r";
  auto ends = [](const std::string& s, const std::string& t) {
    return s.size() >= t.size() && s.compare(s.size() - t.size(), t.size(), t) == 0;
  };
  os::ComakSettings k = cs;
  k.primary_coordinates.clear();
  for (const std::string& p : cs.primary_coordinates) {
    const std::string c = os::ComakSettings::name_of(p);
    if (ends(c, own)) k.primary_coordinates.push_back(p);
    else if (!ends(c, other))
      throw raycontact::Error(cs.path + ": primary coordinate " + p +
                              " belongs to neither leg (both knees: each primary coordinate ends in _r or _l)");
  }
  k.secondary.clear();
  for (const os::ComakSecondaryCoordinate& s : cs.secondary)
    if (!ends(os::ComakSettings::name_of(s.coordinate), other)) k.secondary.push_back(s);
  k.cost.clear();
  for (const os::ComakCostParameter& c : cs.cost)
    if (!ends(c.actuator, other)) k.cost.push_back(c);
  return k;
}

/// The problem of `solve` for the model in `model_file` (the leg of `solve`'s knee, comak_side).
inline Problem make_problem(const std::string& model_file, const std::optional<os::ComakSettings>& solve,
                            const os::ComakSettings& trial, ContactDefinition def = ContactDefinition::model) {
  if (model_file.empty()) throw raycontact::Error(trial.path + ": no model_file");
  return make_problem(std::make_shared<const Leg>(model_file, solve ? comak_side(*solve) : std::string()),
                      solve, trial, def);
}

/// COMAK's problem as its settings file states it: the model, trial, problem and results names.
inline Problem make_problem(const os::ComakSettings& cs, ContactDefinition def = ContactDefinition::model) {
  return make_problem(cs.model_file, cs, cs, def);
}

/// The problem of one knee (`side`) of a settings file that may solve both: its leg of `model`
/// (the settings' model, read), knee_settings' part of the file, the file's trial.
inline Problem make_knee_problem(const os::Model& model, const os::ComakSettings& cs, const std::string& side,
                                 ContactDefinition def = ContactDefinition::model) {
  return make_problem(std::make_shared<const Leg>(model, side), knee_settings(cs, side), cs, def);
}

/// COMAK's problem as its settings file states it, one Problem per knee it solves (knee_settings:
/// a both-knees file gives the right knee's, then the left's, each on the same model and trial;
/// a one-knee file gives make_problem's).
inline std::vector<Problem> make_problems(const os::ComakSettings& cs, ContactDefinition def = ContactDefinition::model) {
  const std::vector<std::string> sides = comak_knees(cs);
  if (sides.size() < 2) return {make_problem(cs, def)};
  if (cs.model_file.empty()) throw raycontact::Error(cs.path + ": no model_file");
  const os::Model model = os::read_model(cs.model_file);
  std::vector<Problem> out;
  for (const std::string& side : sides) out.push_back(make_knee_problem(model, cs, side, def));
  return out;
}

/// Sets the frame count (the trial's by default): the damping's time step follows.
inline void set_frames(Problem& p, int frames) {
  if (frames < 2) throw raycontact::Error("comak: at least 2 frames");
  p.cycle.frames = frames;
  p.cycle.frame_dt = p.trial->frame_dt(frames);
}

/// Solves the problem's cycle (knee::run_cycle).
inline CycleResult solve(const Problem& p) { return knee::run_cycle(*p.model, p.options, p.cycle); }

/// COMAK's three result tables of a solved problem in DIR (write_comak_outputs above).
inline void write_comak_outputs(const std::string& dir, const Problem& p, const CycleResult& c) {
  write_comak_outputs(dir, p.results_prefix, *p.leg, *p.trial, *p.model, c);
}

/// Solved knees of problems (make_problems) and their cycles, in the same order.
inline std::vector<SolvedKnee> solved_knees(const std::vector<Problem>& ps, const std::vector<CycleResult>& cs) {
  if (ps.size() != cs.size() || ps.empty()) throw raycontact::Error("comak: one cycle per problem");
  std::vector<SolvedKnee> k;
  for (std::size_t i = 0; i < ps.size(); ++i) k.push_back({ps[i].leg.get(), ps[i].trial.get(), ps[i].model.get(), &cs[i]});
  return k;
}

/// COMAK's three result tables of solved problems of one settings file (both knees: one file
/// each, both knees' columns).
inline void write_comak_outputs(const std::string& dir, const std::vector<Problem>& ps,
                                const std::vector<CycleResult>& cs) {
  write_comak_outputs(dir, ps.at(0).results_prefix, solved_knees(ps, cs));
}

/// Every Smith2018 contact of the model along the solved cycle (joint_mechanics: OpenSim JAM's
/// statistics and column names), what JAM's JointMechanicsTool reports after COMAK.
inline os::JointMechanics solution_joint_mechanics(const Problem& p, const CycleResult& c,
                                                   const os::JointMechanicsOptions& o = {}) {
  return os::joint_mechanics(p.leg->model, solution_motion(*p.leg, *p.trial, *p.model, c), o);
}

/// The same along both knees' solutions of one model (solution_motion of the solved knees).
inline os::JointMechanics solution_joint_mechanics(const std::vector<Problem>& ps, const std::vector<CycleResult>& cs,
                                                   const os::JointMechanicsOptions& o = {}) {
  return os::joint_mechanics(ps.at(0).leg->model, solution_motion(solved_knees(ps, cs)), o);
}

/// Frames of a solved cycle that did not converge, with the reason (the residual left, the
/// iterations spent), one line each: what a tool prints rather than dropping them.
inline std::vector<std::string> unconverged_frames(const CycleResult& c) {
  std::vector<std::string> out;
  for (std::size_t i = 0; i < c.frames.size(); ++i) {
    const FrameResult& f = c.frames[i];
    if (f.diag.converged) continue;
    char buf[200];
    std::snprintf(buf, sizeof buf,
                  "frame %zu (t = %.4f s, %.1f %%): not converged, residual %.3g after %d iterations",
                  i, f.input.time_s, f.input.percent, f.diag.residual, f.diag.iterations);
    out.emplace_back(buf);
  }
  return out;
}

}  // namespace raycontact::opensim::comak
