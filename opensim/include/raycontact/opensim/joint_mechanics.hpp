#pragma once
/// Joint mechanics of an OpenSim model along a motion, in OpenSim JAM's conventions: for every
/// frame of a .mot/.sto table, the model posed by its coordinates, every
/// Smith2018ArticularContactForce evaluated with the model's settings (the temporal-coherence cache
/// carried along the motion), and per contact and mesh the statistics
/// Smith2018ArticularContactForce reports (computeContactStats), total and in its six regions,
/// under its ForceReporter column names.
#include <algorithm>
#include <array>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <iomanip>
#include <limits>
#include <string>
#include <vector>

#include <raycontact/core/constants.hpp>
#include <raycontact/contact/evaluate.hpp>
#include <raycontact/core/warning.hpp>
#include <raycontact/knee/blankevoort.hpp>
#include "contact.hpp"
#include "kinematics.hpp"
#include "paths.hpp"
#include "table.hpp"

namespace raycontact::opensim {

/// One mesh's contact statistics, as Smith2018ArticularContactForce::computeContactStats defines
/// them, in the mesh's own frame (its file's coordinates), SI units. Proximity is the overlap depth
/// of a face whose ray hit the other mesh inside [min_proximity, max_proximity], else 0; contacting
/// faces are those with pressure > 0.
struct JamStats {
  double contact_area = 0;                 // sum of the contacting faces' areas (m^2)
  double mean_proximity = 0;               // sum of proximities / contacting faces (m)
  double max_proximity = 0;                // max |proximity| (m)
  Eigen::Vector3d center_of_proximity{-1, -1, -1};    // sum(prox A c) / sum(prox A); -1s when that is 0
  double mean_pressure = 0;                // sum p / contacting faces: per face (Pa)
  double max_pressure = 0;                 // (Pa)
  Eigen::Vector3d center_of_pressure{-1, -1, -1};     // sum(p A c) / sum(p A); -1s when either sum is 0
  Eigen::Vector3d contact_force = Eigen::Vector3d::Zero();       // sum -p A n: on this mesh's body (N)
  Eigen::Vector3d contact_moment = Eigen::Vector3d::Zero();      // sum c x (-p A n): about the mesh frame's origin (N m)
  double mean_pressure_area_weighted = 0;  // sum pA / sum A over contacting faces (not in JAM)
};

namespace detail {
/// The running sums of one JamStats. A face with zero pressure and zero proximity adds exact
/// zeros (never a -0 to a +0 sum), so skipping it changes no bit of the result.
struct JamSums {
  JamStats s;
  std::size_t contacting = 0;
  double sum_p = 0, sum_prox = 0, den_prox = 0, den_p = 0;
  Eigen::Vector3d num_prox = Eigen::Vector3d::Zero(), num_p = Eigen::Vector3d::Zero();

  void add(double p, double d, double a, const Eigen::Vector3d& c, const Eigen::Vector3d& nn) {
    if (p > 0) ++contacting, s.contact_area += a;
    sum_p += p;
    sum_prox += d;
    s.max_pressure = std::max(s.max_pressure, std::abs(p));
    s.max_proximity = std::max(s.max_proximity, std::abs(d));
    den_prox += d * a;
    num_prox += d * a * c;
    den_p += p * a;
    num_p += p * a * c;
    const Eigen::Vector3d force = -p * a * nn;
    s.contact_force += force;
    s.contact_moment += c.cross(force);
  }
  JamStats finish() const {
    JamStats r = s;
    if (contacting > 0) {
      r.mean_pressure = sum_p / double(contacting);
      r.mean_proximity = sum_prox / double(contacting);
    }
    if (den_prox != 0) r.center_of_proximity = num_prox / den_prox;
    // JAM tests sum(prox A) here too; sum(p A) = 0 with proximities (gaps, min_proximity < 0)
    // would be 0 / 0 there: -1s here, never NaN.
    if (den_prox != 0 && den_p != 0) r.center_of_pressure = num_p / den_p;
    if (r.contact_area > 0) r.mean_pressure_area_weighted = den_p / r.contact_area;
    return r;
  }
};
inline Eigen::Vector3d as_eigen(const Vec3<double>& v) { return {v.x, v.y, v.z}; }
}  // namespace detail

/// The statistics of the faces `faces` (nullptr: all) of `mesh` from per-face proximity and
/// pressure (ContactFields::depth and ::pressure).
inline JamStats jam_stats(const TriangleMesh<double>& mesh, const std::vector<double>& proximity,
                          const std::vector<double>& pressure,
                          const std::vector<std::uint32_t>* faces = nullptr) {
  detail::JamSums sums;
  const std::size_t n = faces ? faces->size() : mesh.face_count();
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t f = faces ? (*faces)[k] : k;
    const double p = pressure[f], d = proximity[f];
    if (p == 0 && d == 0) continue;
    sums.add(p, d, mesh.areas()[f], detail::as_eigen(mesh.centroids()[f]),
             detail::as_eigen(mesh.normals()[f]));
  }
  return sums.finish();
}

/// OpenSim JAM's six regions of a contact mesh (Smith2018ContactMesh): face f is in region 2j when
/// coordinate j (x, y, z) of its centre is < 0, else in 2j + 1; every face is in three regions.
inline int jam_region(const TriangleMesh<double>& mesh, std::size_t f, int j) {
  return 2 * j + (mesh.centroids()[f][j] < 0 ? 0 : 1);
}
inline std::array<std::vector<std::uint32_t>, 6> jam_regions(const TriangleMesh<double>& mesh) {
  std::array<std::vector<std::uint32_t>, 6> r;
  for (std::size_t f = 0; f < mesh.face_count(); ++f)
    for (int j = 0; j < 3; ++j) r[std::size_t(jam_region(mesh, f, j))].push_back(std::uint32_t(f));
  return r;
}

/// A mesh's total and regional statistics from its per-face results (one side of a contact): the
/// same numbers as jam_stats over all faces and over each of jam_regions' lists (faces in the same
/// order), in one pass over the faces with pressure or proximity.
inline void side_stats(const TriangleMesh<double>& mesh, const ContactFields<double>& fields,
                       std::vector<JamStats>& total,
                       std::vector<std::array<JamStats, 6>>& regional) {
  detail::JamSums all;
  std::array<detail::JamSums, 6> reg;
  for (std::size_t f = 0; f < mesh.face_count(); ++f) {
    const double p = fields.pressure[f], d = fields.depth[f];
    if (p == 0 && d == 0) continue;
    const double a = mesh.areas()[f];
    const Eigen::Vector3d c = detail::as_eigen(mesh.centroids()[f]);
    const Eigen::Vector3d nn = detail::as_eigen(mesh.normals()[f]);
    all.add(p, d, a, c, nn);
    for (int j = 0; j < 3; ++j) reg[std::size_t(jam_region(mesh, f, j))].add(p, d, a, c, nn);
  }
  total.push_back(all.finish());
  std::array<JamStats, 6> out;
  for (std::size_t j = 0; j < 6; ++j) out[j] = reg[j].finish();
  regional.push_back(out);
}

/// Which table column drives each model coordinate.
struct MotionColumns {
  std::vector<std::size_t> column;     // per model coordinate: its column, or Table::npos
  std::vector<std::string> defaulted;  // coordinates with no column (held at their defaults)
  std::vector<std::string> ignored;    // columns that name no coordinate value
  std::vector<std::string> unmatched;  // of those, the ones that look like coordinates (a bare
                                       // name or a /value state path) but match none
};

/// Matches the table's columns to the model's coordinates: by coordinate name (inverse
/// kinematics) or by state path `/jointset/JOINT/COORDINATE/value` (forward simulations; speeds
/// and other states are ignored). Throws Error when no column names a coordinate.
inline MotionColumns match_motion(const Model& m, const Table& t) {
  MotionColumns mc;
  mc.column.assign(m.coordinates.size(), Table::npos);
  for (std::size_t c = 1; c < t.columns.size(); ++c) {
    std::string name = t.columns[c];
    const std::string suffix = "/value";
    if (name.size() > suffix.size() && name[0] == '/' &&
        name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0) {
      name = name.substr(0, name.size() - suffix.size());
      name = name.substr(name.rfind('/') + 1);
    } else if (name[0] == '/') {
      mc.ignored.push_back(t.columns[c]);  // a speed, an activation, ...: not a coordinate value
      continue;
    }
    const int q = m.coordinate(name);
    if (q < 0) {
      mc.ignored.push_back(t.columns[c]);
      mc.unmatched.push_back(t.columns[c]);
      continue;
    }
    if (mc.column[std::size_t(q)] != Table::npos)
      throw Error(t.path + ": coordinate " + name + " has two columns ('" +
                  t.columns[mc.column[std::size_t(q)]] + "' and '" + t.columns[c] + "')");
    mc.column[std::size_t(q)] = c;
  }
  std::size_t matched = 0;
  for (std::size_t q = 0; q < m.coordinates.size(); ++q) {
    if (mc.column[q] != Table::npos)
      ++matched;
    else
      mc.defaulted.push_back(m.coordinates[q].name);
  }
  if (matched == 0)
    throw Error(t.path + ": no column names a coordinate of " + m.path +
                " (expected coordinate names, e.g. '" +
                (m.coordinates.empty() ? std::string("knee_flex_r") : m.coordinates[0].name) +
                "', or state paths such as '/jointset/knee_r/knee_flex_r/value')");
  return mc;
}

/// The model's coordinates at table row `row` (radians for rotational coordinates when the
/// header says inDegrees=yes; defaults where there is no column).
inline std::vector<double> coordinates_at(const Model& m, const Table& t, const MotionColumns& mc,
                                          std::size_t row) {
  std::vector<double> q = m.default_coordinates();
  for (std::size_t c = 0; c < q.size(); ++c) {
    if (mc.column[c] == Table::npos) continue;
    const double v = t.rows[row][mc.column[c]];
    q[c] = m.coordinates[c].from_motion(v, t.in_degrees);
  }
  return q;
}

/// A mesh frame's pose in ground at body poses `x`.
inline Pose<double> mesh_in_ground(const Model& m, const std::vector<Pose<double>>& x, int frame,
                           const Pose<double>& mesh_pose) {
  const Frame& f = m.frames[std::size_t(frame)];
  return x[std::size_t(f.body)] * f.pose * mesh_pose;
}

/// Excess beyond a coordinate's range (rad or m) below which a frame is not counted as outside:
/// solvers write values on the boundary with round-off (JAM's own states reach -3.5e-8 rad).
inline constexpr double kRangeTolerance = 1e-6;

struct JointMechanicsOptions {
  std::vector<std::string> contacts;  // contact forces to evaluate; empty: all; {"none"}: none
  std::size_t first = 0, last = std::numeric_limits<std::size_t>::max(), step = 1;  // rows
  bool target_side = true;  // also the target mesh's statistics (swapped pair, JAM's flip_meshes)
  bool ligaments = false;  // every Blankevoort1991Ligament's outputs (JointMechanicsTool's <ligaments>)
  bool muscles = false;    // every muscle's path length (and activation when the motion has it)
  std::vector<std::string> ligament_names, muscle_names;  // only these (empty: all)
  /// Variable thickness from the back mesh: JAM's rule by default (contact/thickness.hpp).
  ThicknessRule thickness_rule = ThicknessRule::jam;
  /// Called after every frame with (frames done, frames in all).
  std::function<void(std::size_t, std::size_t)> progress;
};

/// Per-face results of one contact at one frame (for pressure maps): the motion's row and time of
/// the frame, the casting side, and the target side when computed; poses of both mesh frames in
/// ground.
struct ContactFrame {
  std::size_t row = 0;  // the motion's row (JointMechanics::row of this frame)
  double time = 0;      // its time (s)
  const ContactDefinition* definition = nullptr;
  const ContactFields<double>* casting = nullptr;
  const ContactFields<double>* target = nullptr;
  Pose<double> casting_in_ground, target_in_ground;
};

struct ContactSeries {
  ContactDefinition definition;
  std::vector<JamStats> casting, target;  // per frame
  std::vector<std::array<JamStats, 6>> casting_regional, target_regional;
};

/// A Blankevoort1991Ligament along the motion, JAM's outputs of that name (SI units). The strain
/// rate is the strain's finite difference over the frames' times (central inside, one-sided at the
/// ends; JAM differentiates with the states' speeds): only the damping force, c de/dt with c =
/// 0.003 N s in JAM's models (under 0.01 N on JAM's walking), depends on it.
struct LigamentSeries {
  std::string name;
  std::vector<double> length, lengthening_speed, strain, strain_rate, spring_force, damping_force,
      total_force;
  std::vector<double> potential_energy;  // J, the spring's (JAM's output; not a ForceReporter column)
};

/// A muscle along the motion: its path's length (m; OpenSim's output "length", the path points
/// and wraps of the model; conditional and moving path points are not read, model.unsupported
/// lists them) and, where the motion has the state /forceset/NAME/activation, its activation and
/// actuation (N): activation x max_isometric_force, the force COMAK optimizes with and writes (its
/// _force.sto, its .h5's Muscle/NAME/actuation: JAM's smith2019 walking.h5 to the last bit). Not
/// OpenSim's Millard2012 fibre force: force-length, force-velocity and passive fibre force are not
/// modelled, so a forward simulation's ForceReporter differs where fibres are off optimal length.
struct MuscleSeries {
  std::string name;
  std::vector<double> length, activation, actuation;
};

struct JointMechanics {
  std::string model_name;  // the .osim's Model name
  std::vector<double> time;
  std::vector<std::size_t> row;  // the motion's row of each frame
  std::vector<ContactSeries> contacts;
  /// The model's coordinates (names, rotational or not) and their values per frame (rad or m),
  /// as the motion posed the model (defaults where it has no column).
  std::vector<std::string> coordinate_names;
  std::vector<char> coordinate_rotational;
  std::vector<std::vector<double>> coordinates;
  std::vector<LigamentSeries> ligaments;  // with JointMechanicsOptions::ligaments
  std::vector<MuscleSeries> muscles;      // with JointMechanicsOptions::muscles
  bool target_side = true;
  /// Counted warnings (codes: coordinates_defaulted, columns_unmatched, in_degrees_missing,
  /// coupled_not_converted,
  /// coordinate_range, thickness notes as contact_note, and per contact the evaluations' own
  /// codes aggregated over the frames: beyond_thickness, log_extrapolated, normals_flipped,
  /// mesh_units, layer_units, window_units).
  std::vector<Warning> warnings;
  double seconds = 0;                 // wall time of the frames (poses, evaluations, statistics)
};

/// Evaluates the model's contacts along the motion. `on_frame` (may be empty) gets each frame's
/// per-face results, e.g. to write pressure maps. Throws Error for a model without contact forces,
/// an unknown contact name, a missing mesh file, a motion whose columns match no coordinate, an
/// empty frame range, or a frame whose pose is not rigid; coordinates outside their ranges are
/// counted in `warnings`.
inline JointMechanics joint_mechanics(
    const Model& m, const Table& motion, const JointMechanicsOptions& opt = {},
    const std::function<void(std::size_t frame, const ContactFrame&)>& on_frame = {}) {
  const bool no_contacts = opt.contacts.size() == 1 && opt.contacts[0] == "none";
  if (m.contact_forces.empty() && !no_contacts)
    throw Error(m.path + ": the model has no Smith2018ArticularContactForce");
  if (no_contacts && !opt.ligaments && !opt.muscles)
    throw Error("joint mechanics: contacts 'none' and neither ligaments nor muscles: nothing to "
                "report");
  if (opt.step == 0) throw Error("joint mechanics: the frame step must be at least 1");
  JointMechanics out;
  out.model_name = m.name;
  out.target_side = opt.target_side;
  const MotionColumns mc = match_motion(m, motion);
  auto listed = [](const std::vector<std::string>& v) {
    std::string list;
    for (std::size_t i = 0; i < v.size() && i < 12; ++i) list += (i ? ", " : "") + v[i];
    if (v.size() > 12) list += ", ... (" + std::to_string(v.size() - 12) + " more)";
    return list;
  };
  if (!mc.defaulted.empty())
    out.warnings.push_back({"coordinates_defaulted",
                            std::to_string(mc.defaulted.size()) +
                                " coordinates not in the motion, held at their defaults: " +
                                listed(mc.defaulted),
                            mc.defaulted.size()});
  if (!mc.unmatched.empty())
    out.warnings.push_back({"columns_unmatched",
                            motion.path + ": " + std::to_string(mc.unmatched.size()) +
                                " columns match no coordinate of the model (not used): " +
                                listed(mc.unmatched),
                            mc.unmatched.size()});
  if (motion.in_degrees) {  // OpenSim converts rotational coordinates only: coupled ones stay
    std::vector<std::string> coupled;
    for (std::size_t c = 0; c < m.coordinates.size(); ++c)
      if (mc.column[c] != Table::npos && m.coordinates[c].motion == MotionType::coupled)
        coupled.push_back(m.coordinates[c].name);
    if (!coupled.empty())
      out.warnings.push_back(
          {"coupled_not_converted",
           motion.path + ": inDegrees=yes, but " + std::to_string(coupled.size()) +
               " coordinates are coupled (driven through a spline or scaled function), which "
               "OpenSim does not convert: used as written: " + listed(coupled),
           coupled.size()});
  }
  if (!motion.in_degrees_given) {
    double largest = 0;  // rotational values: above 2 pi they are degrees whatever the header says
    for (std::size_t c = 0; c < m.coordinates.size(); ++c)
      if (mc.column[c] != Table::npos && m.coordinates[c].rotational())
        for (const auto& row : motion.rows) largest = std::max(largest, std::abs(row[mc.column[c]]));
    out.warnings.push_back(
        {"in_degrees_missing",
         motion.path + ": no inDegrees line in the header: angles read as radians (what "
                       "OpenSim's tools assume without the key)" +
             (largest > 2 * pi<double>
                  ? "; but rotational values reach " + std::to_string(largest) +
                        ", which look like degrees: add inDegrees=yes to the header"
                  : std::string()),
         1});
  }
  std::vector<std::string> names = no_contacts ? std::vector<std::string>{} : opt.contacts;
  if (names.empty() && !no_contacts)
    for (const ContactForce& c : m.contact_forces) names.push_back(c.name);
  struct Work {
    ContactPair<double> pair, swapped;
    ContactCache cache, swapped_cache;
    ContactFields<double> fields, swapped_fields;
  };
  std::vector<Work> work;
  for (const std::string& n : names) {
    ContactSeries s;
    s.definition = contact_definition(m, n, opt.thickness_rule);
    for (const std::string& note : s.definition.notes)
      out.warnings.push_back({"contact_note", note, 1});
    Work w{pair_of(s.definition),
           opt.target_side ? pair_of(s.definition, true) : ContactPair<double>{},
           {},
           {},
           {},
           {}};
    work.push_back(std::move(w));
    out.contacts.push_back(std::move(s));
  }
  if (opt.first > opt.last)
    throw Error("frame range " + std::to_string(opt.first) + ":" + std::to_string(opt.last) +
                " is empty: its first row is after its last");
  if (opt.first >= motion.rows.size())
    throw Error(motion.path + ": frame range starts at row " + std::to_string(opt.first) +
                " but the motion's rows are 0 to " + std::to_string(motion.rows.size() - 1));
  const std::size_t last = std::min(opt.last, motion.rows.size() - 1);
  for (std::size_t r = opt.first; r <= last; r += opt.step) out.row.push_back(r);
  std::vector<std::size_t> outside(m.coordinates.size(), 0);
  std::vector<double> excess(m.coordinates.size(), 0);
  // Each contact's evaluation warnings over the frames, by code: frames, worst count, rows.
  struct Seen {
    std::string code, side, message;
    std::size_t frames = 0, worst = 0, first_row = 0, last_row = 0;
  };
  std::vector<std::vector<Seen>> seen(work.size());
  auto note = [&](std::size_t i, const char* side, const ContactReport<double>& rep,
                  std::size_t row) {
    for (const Warning& w : rep.warnings) {
      Seen* x = nullptr;
      for (Seen& y : seen[i])
        if (y.code == w.code && y.side == side) x = &y;
      if (!x) seen[i].push_back({w.code, side, w.message, 0, 0, row, row}), x = &seen[i].back();
      ++x->frames, x->worst = std::max(x->worst, w.count), x->last_row = row;
    }
  };
  for (const Coordinate& c : m.coordinates)
    out.coordinate_names.push_back(c.name), out.coordinate_rotational.push_back(c.rotational());
  // The ligaments and muscles asked for, as indices into the model's.
  auto pick = [&](const auto& all, const std::vector<std::string>& only, const char* kind) {
    std::vector<std::size_t> idx;
    for (std::size_t i = 0; i < all.size(); ++i)
      if (only.empty() || std::find(only.begin(), only.end(), all[i].name) != only.end())
        idx.push_back(i);
    for (const std::string& n : only) {
      bool found = false;
      for (const auto& x : all) found |= x.name == n;
      if (!found) {
        std::vector<std::string> theirs;
        for (const auto& x : all) theirs.push_back(x.name);
        throw Error(m.path + ": no " + kind + " named '" + n + "' (the model's: " + listed(theirs) + ")");
      }
    }
    return idx;
  };
  const std::vector<std::size_t> ligament_index =
      opt.ligaments ? pick(m.ligaments, opt.ligament_names, "Blankevoort1991Ligament")
                    : std::vector<std::size_t>{};
  const std::vector<std::size_t> muscle_index =
      opt.muscles ? pick(m.muscles, opt.muscle_names, "muscle") : std::vector<std::size_t>{};
  for (std::size_t i : ligament_index)
    out.ligaments.push_back({m.ligaments[i].name, {}, {}, {}, {}, {}, {}, {}, {}});
  std::vector<std::size_t> activation_column;
  for (std::size_t i : muscle_index) {
    out.muscles.push_back({m.muscles[i].name, {}, {}, {}});
    activation_column.push_back(motion.find("/forceset/" + m.muscles[i].name + "/activation"));
  }
  const auto t0 = std::chrono::steady_clock::now();
  for (std::size_t k = 0; k < out.row.size(); ++k) {
    const std::size_t r = out.row[k];
    out.time.push_back(motion.rows[r][0]);
    const std::vector<double> q = coordinates_at(m, motion, mc, r);
    out.coordinates.push_back(q);
    for (std::size_t c = 0; c < q.size(); ++c) {
      const Coordinate& co = m.coordinates[c];
      const double e = std::max(co.min - q[c], q[c] - co.max);
      if (mc.column[c] != Table::npos && e > kRangeTolerance)
        ++outside[c], excess[c] = std::max(excess[c], e);
    }
    const std::vector<Pose<double>> x = body_poses(m, q);
    for (std::size_t i = 0; i < out.ligaments.size(); ++i) {
      const Ligament& l = m.ligaments[ligament_index[i]];
      const double length = path_length(m, x, l.path);
      out.ligaments[i].length.push_back(length);
      out.ligaments[i].strain.push_back(length / l.slack_length - 1);
    }
    for (std::size_t i = 0; i < out.muscles.size(); ++i) {
      out.muscles[i].length.push_back(path_length(m, x, m.muscles[muscle_index[i]].path));
      if (activation_column[i] == Table::npos) continue;
      const double a = motion.rows[r][activation_column[i]];
      out.muscles[i].activation.push_back(a);
      out.muscles[i].actuation.push_back(a * m.muscles[muscle_index[i]].max_isometric_force);
    }
    for (std::size_t i = 0; i < work.size(); ++i) {
      Work& w = work[i];
      ContactSeries& s = out.contacts[i];
      const ContactDefinition& d = s.definition;
      ContactFrame cf;
      cf.row = r;
      cf.time = out.time.back();
      cf.definition = &d;
      cf.casting_in_ground = mesh_in_ground(m, x, d.casting_frame, d.casting_pose);
      cf.target_in_ground = mesh_in_ground(m, x, d.target_frame, d.target_pose);
      const Pose<double> pose = cf.target_in_ground.inverse() * cf.casting_in_ground;
      try {
        check_pose(pose, "pose");
      } catch (const Error& e) {
        throw Error(motion.path + ": row " + std::to_string(r) + " (time " +
                    std::to_string(motion.rows[r][0]) + "): " + d.force + ": " + e.what() +
                    " (the model's joints do not give a rigid transform here)");
      }
      note(i, "casting", evaluate(w.pair, pose, w.fields, &w.cache), r);
      side_stats(d.casting, w.fields, s.casting, s.casting_regional);
      cf.casting = &w.fields;
      if (opt.target_side) {
        note(i, "target",
             evaluate(w.swapped, Pose<double>(pose.inverse()), w.swapped_fields, &w.swapped_cache),
             r);
        side_stats(d.target, w.swapped_fields, s.target, s.target_regional);
        cf.target = &w.swapped_fields;
      }
      if (on_frame) on_frame(k, cf);
    }
    if (opt.progress) opt.progress(k + 1, out.row.size());
  }
  for (std::size_t i = 0; i < out.ligaments.size(); ++i) {  // rates, then JAM's forces
    LigamentSeries& ls = out.ligaments[i];
    const Ligament& l = m.ligaments[ligament_index[i]];
    const knee::Blankevoort law{l.linear_stiffness, l.slack_length, l.transition_strain, l.damping};
    const std::size_t n = ls.strain.size();
    for (std::size_t k = 0; k < n; ++k) {
      const std::size_t a = k > 0 ? k - 1 : 0, b = k + 1 < n ? k + 1 : n - 1;
      const double dt = out.time[b] - out.time[a];
      ls.strain_rate.push_back(b > a && dt > 0 ? (ls.strain[b] - ls.strain[a]) / dt : 0.0);
      ls.lengthening_speed.push_back(ls.strain_rate.back() * l.slack_length);
      ls.spring_force.push_back(knee::blankevoort_spring_force(law, ls.strain[k]));
      ls.damping_force.push_back(
          knee::blankevoort_damping_force(law, ls.strain[k], ls.strain_rate[k]));
      ls.total_force.push_back(knee::blankevoort_force(law, ls.strain[k], ls.strain_rate[k]));
      ls.potential_energy.push_back(knee::blankevoort_potential_energy(law, ls.strain[k]));
    }
  }
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  auto g = [](double v) { return short_number(v, 4); };
  for (std::size_t c = 0; c < outside.size(); ++c)
    if (outside[c])
      out.warnings.push_back({"coordinate_range",
                              "coordinate " + m.coordinates[c].name + ": " +
                                  std::to_string(outside[c]) + " frames outside its range [" +
                                  g(m.coordinates[c].min) + ", " + g(m.coordinates[c].max) +
                                  "] (largest excess " + g(excess[c]) +
                                  (m.coordinates[c].rotational() ? " rad)" : " m)"),
                              outside[c]});
  for (std::size_t i = 0; i < seen.size(); ++i)
    for (const Seen& x : seen[i]) {
      const bool every = x.frames == out.row.size();
      out.warnings.push_back(
          {x.code,
           out.contacts[i].definition.force + " (" + x.side + " side): " +
               (every ? "every frame" : std::to_string(x.frames) + " of " +
                                            std::to_string(out.row.size()) + " frames") +
               " (rows " + std::to_string(x.first_row) + "-" + std::to_string(x.last_row) +
               (x.worst > 1 ? ", up to " + std::to_string(x.worst) + " faces" : std::string()) +
               "): " + x.message,
           x.frames});
    }
  return out;
}

namespace detail {
/// Columns per mesh: 17 totals, and the same 17 in each of the six regions.
inline constexpr std::size_t kJamColumnsPerMesh = 17 + 6 * 17;
/// The 17 total statistics' labels under `t` (e.g. "tf_contact.tibia_cartilage.total.").
inline void jam_total_labels(const std::string& t, std::vector<std::string>& out) {
  for (const char* s : {"contact_area", "mean_proximity", "max_proximity"}) out.push_back(t + s);
  for (const char* a : {"_x", "_y", "_z"}) out.push_back(t + "center_of_proximity" + a);
  for (const char* s : {"mean_pressure", "max_pressure"}) out.push_back(t + s);
  for (const char* s : {"center_of_pressure", "contact_force", "contact_moment"})
    for (const char* a : {"_x", "_y", "_z"}) out.push_back(t + s + a);
}
/// Their values; `moment_sign` -1 for JAM 2020's F x c.
inline void jam_total_values(const JamStats& tot, double moment_sign, std::vector<double>& out) {
  auto v3 = [&](const Eigen::Vector3d& v) { out.insert(out.end(), {v.x(), v.y(), v.z()}); };
  out.insert(out.end(), {tot.contact_area, tot.mean_proximity, tot.max_proximity});
  v3(tot.center_of_proximity);
  out.insert(out.end(), {tot.mean_pressure, tot.max_pressure});
  v3(tot.center_of_pressure);
  v3(tot.contact_force);
  v3(moment_sign * tot.contact_moment);
}
inline void jam_labels(const std::string& prefix, std::vector<std::string>& out) {
  jam_total_labels(prefix + ".total.", out);
  const std::string g = prefix + ".regional.";
  for (const char* s : {"contact_area", "mean_proximity", "max_proximity"})
    for (int i = 0; i < 6; ++i) out.push_back(g + s + "_" + std::to_string(i));
  for (const char* s : {"center_of_proximity"})
    for (int i = 0; i < 6; ++i)
      for (const char* a : {"_x", "_y", "_z"}) out.push_back(g + s + "_" + std::to_string(i) + a);
  for (const char* s : {"mean_pressure", "max_pressure"})
    for (int i = 0; i < 6; ++i) out.push_back(g + s + "_" + std::to_string(i));
  for (const char* s : {"center_of_pressure", "contact_force", "contact_moment"})
    for (int i = 0; i < 6; ++i)
      for (const char* a : {"_x", "_y", "_z"}) out.push_back(g + s + "_" + std::to_string(i) + a);
}
inline void jam_values(const JamStats& tot, const std::array<JamStats, 6>& reg,
                       std::vector<double>& out) {
  auto v3 = [&](const Eigen::Vector3d& v) { out.insert(out.end(), {v.x(), v.y(), v.z()}); };
  jam_total_values(tot, 1.0, out);
  for (int i = 0; i < 6; ++i) out.push_back(reg[std::size_t(i)].contact_area);
  for (int i = 0; i < 6; ++i) out.push_back(reg[std::size_t(i)].mean_proximity);
  for (int i = 0; i < 6; ++i) out.push_back(reg[std::size_t(i)].max_proximity);
  for (int i = 0; i < 6; ++i) v3(reg[std::size_t(i)].center_of_proximity);
  for (int i = 0; i < 6; ++i) out.push_back(reg[std::size_t(i)].mean_pressure);
  for (int i = 0; i < 6; ++i) out.push_back(reg[std::size_t(i)].max_pressure);
  for (int i = 0; i < 6; ++i) v3(reg[std::size_t(i)].center_of_pressure);
  for (int i = 0; i < 6; ++i) v3(reg[std::size_t(i)].contact_force);
  for (int i = 0; i < 6; ++i) v3(reg[std::size_t(i)].contact_moment);
}
}  // namespace detail

/// Which release of OpenSim JAM's ForceReporter columns a result table follows.
/// - v2021 (the default; JAM 2021 and later): FORCE.MESH.total.* and .regional.*_0.._5 for the
///   casting mesh, then the target mesh (its columns -1 when the target side was not computed,
///   as JAM writes them without flip_meshes, so positions never move), moments c x F; then our
///   area-weighted mean pressures, which JAM does not report.
/// - v2020 (JAM's 2020 release, what its example results and plotting scripts read):
///   FORCE.casting.total.* (17 columns) and FORCE.casting.regional.contact_force_0.._5 (18), the
///   casting side only, moments F x c (the opposite sign).
enum class JamLabels { v2020, v2021 };

/// "2020" or "2021"; throws Error naming `what` otherwise.
inline JamLabels jam_labels_named(const std::string& s, const std::string& what = "jam labels") {
  if (s == "2020") return JamLabels::v2020;
  if (s == "2021") return JamLabels::v2021;
  throw Error(what + ": '" + s + "' is not a JAM label version (2020 or 2021)");
}

inline const char* jam_labels_name(JamLabels v) { return v == JamLabels::v2020 ? "2020" : "2021"; }

namespace detail {
inline void jam_labels_2020(const std::string& force, std::vector<std::string>& out) {
  jam_total_labels(force + ".casting.total.", out);
  for (int i = 0; i < 6; ++i)
    for (const char* a : {"_x", "_y", "_z"})
      out.push_back(force + ".casting.regional.contact_force_" + std::to_string(i) + a);
}
inline void jam_values_2020(const JamStats& tot, const std::array<JamStats, 6>& reg,
                            std::vector<double>& out) {
  jam_total_values(tot, -1.0, out);  // JAM 2020: cross(force, center)
  for (int i = 0; i < 6; ++i) {
    const Eigen::Vector3d& f = reg[std::size_t(i)].contact_force;
    out.insert(out.end(), {f.x(), f.y(), f.z()});
  }
}
/// Ligaments' and muscles' columns: JAM's ForceReporter labels of Blankevoort1991Ligament
/// (NAME.force_spring, .force_damping, .force_total, .length, .lengthening_speed, .strain,
/// .strain_rate), then per muscle NAME.length and, from a states file, NAME.activation and NAME
/// (ForceReporter's label of a muscle's force; here MuscleSeries::actuation).
inline void line_labels(const JointMechanics& jm, std::vector<std::string>& out) {
  for (const LigamentSeries& l : jm.ligaments)
    for (const char* s : {".force_spring", ".force_damping", ".force_total", ".length",
                          ".lengthening_speed", ".strain", ".strain_rate"})
      out.push_back(l.name + s);
  for (const MuscleSeries& mu : jm.muscles) {
    out.push_back(mu.name + ".length");
    if (!mu.activation.empty()) out.insert(out.end(), {mu.name + ".activation", mu.name});
  }
}
inline void line_values(const JointMechanics& jm, std::size_t k, std::vector<double>& out) {
  for (const LigamentSeries& l : jm.ligaments)
    out.insert(out.end(), {l.spring_force[k], l.damping_force[k], l.total_force[k], l.length[k],
                           l.lengthening_speed[k], l.strain[k], l.strain_rate[k]});
  for (const MuscleSeries& mu : jm.muscles) {
    out.push_back(mu.length[k]);
    if (!mu.activation.empty()) out.insert(out.end(), {mu.activation[k], mu.actuation[k]});
  }
}
}  // namespace detail

/// Column names of the result table, in the release `v`'s order (see JamLabels): "time", then per
/// contact Smith2018ArticularContactForce's ForceReporter labels, then the ligaments' and muscles'
/// (detail::line_labels; with JointMechanicsOptions::ligaments / muscles), then (2021) our
/// area-weighted mean pressures.
/// `placeholders` false leaves the target side's -1 columns out when it was not computed (the
/// Python dict; files keep them).
inline std::vector<std::string> column_labels(const JointMechanics& jm,
                                              JamLabels v = JamLabels::v2021,
                                              bool placeholders = true) {
  std::vector<std::string> out{"time"};
  if (v == JamLabels::v2020) {
    for (const ContactSeries& s : jm.contacts) detail::jam_labels_2020(s.definition.force, out);
    detail::line_labels(jm, out);
    return out;
  }
  for (const ContactSeries& s : jm.contacts) {
    detail::jam_labels(s.definition.force + "." + s.definition.casting_mesh, out);
    if (jm.target_side || placeholders)
      detail::jam_labels(s.definition.force + "." + s.definition.target_mesh, out);
  }
  detail::line_labels(jm, out);
  for (const ContactSeries& s : jm.contacts) {
    out.push_back(s.definition.force + "." + s.definition.casting_mesh +
                  ".total.mean_pressure_area_weighted");
    if (jm.target_side || placeholders)
      out.push_back(s.definition.force + "." + s.definition.target_mesh +
                    ".total.mean_pressure_area_weighted");
  }
  return out;
}

/// Row `k` of the result table, in the order of column_labels(jm, v, placeholders).
inline std::vector<double> table_row(const JointMechanics& jm, std::size_t k,
                                     JamLabels v = JamLabels::v2021, bool placeholders = true) {
  std::vector<double> out{jm.time[k]};
  if (v == JamLabels::v2020) {
    for (const ContactSeries& s : jm.contacts)
      detail::jam_values_2020(s.casting[k], s.casting_regional[k], out);
    detail::line_values(jm, k, out);
    return out;
  }
  for (const ContactSeries& s : jm.contacts) {
    detail::jam_values(s.casting[k], s.casting_regional[k], out);
    if (jm.target_side) {
      detail::jam_values(s.target[k], s.target_regional[k], out);
    } else if (placeholders) {  // JAM's -1s where the target side is not computed
      out.insert(out.end(), detail::kJamColumnsPerMesh, -1.0);
    }
  }
  detail::line_values(jm, k, out);
  for (const ContactSeries& s : jm.contacts) {
    out.push_back(s.casting[k].mean_pressure_area_weighted);
    if (jm.target_side || placeholders)
      out.push_back(jm.target_side ? s.target[k].mean_pressure_area_weighted : -1.0);
  }
  return out;
}

/// Writes the result as an OpenSim storage file (.sto, tab-separated, SI units, inDegrees=no,
/// the header naming the label release: jam_labels=2020|2021) and, with `csv`, as comma-separated
/// values with the same column names.
inline void write_table(const std::string& path, const JointMechanics& jm, bool csv,
                        JamLabels v = JamLabels::v2021) {
  std::ofstream out(path);
  if (!out) throw Error(path + ": cannot open for writing");
  const std::vector<std::string> labels = column_labels(jm, v);
  const char sep = csv ? ',' : '\t';
  if (!csv)
    out << "joint_mechanics\nversion=1\nnRows=" << jm.time.size() << "\nnColumns=" << labels.size()
        << "\ninDegrees=no\njam_labels=" << jam_labels_name(v) << "\nendheader\n";
  for (std::size_t i = 0; i < labels.size(); ++i)
    out << (i ? std::string(1, sep) : "") << labels[i];
  out << '\n';
  // 10 significant digits: std::to_chars' general format is printf's %.10g, as the stream's
  // setprecision(10) wrote them, without the stream's per-value cost (a 1,000-frame run's
  // table has 1.5 million values).
  std::string line;
  char buf[32];
  for (std::size_t k = 0; k < jm.time.size(); ++k) {
    const std::vector<double> row = table_row(jm, k, v);
    line.clear();
    for (std::size_t i = 0; i < row.size(); ++i) {
      if (i) line.push_back(sep);
      line.append(buf, std::to_chars(buf, buf + sizeof buf, row[i], std::chars_format::general, 10).ptr);
    }
    line.push_back('\n');
    out.write(line.data(), std::streamsize(line.size()));
  }
  if (!out) throw Error(path + ": write failed");
}

}  // namespace raycontact::opensim
