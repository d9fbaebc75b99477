#pragma once
// `raycontact joint-mechanics MODEL.osim MOTION.(sto|mot) --out DIR`: every Smith2018 contact of
// an OpenSim model along a motion, in OpenSim JAM's conventions (raycontact/opensim/
// joint_mechanics.hpp). Included by raycontact_cli.cpp when pugixml is there.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include <raycontact/mesh/vtp.hpp>
#include <raycontact/opensim.hpp>
#ifdef RAYCONTACT_HAVE_HDF5
#include <raycontact/opensim/jam_h5.hpp>
#endif

#include "warnings_output.hpp"

namespace cli_jm {

namespace os = raycontact::opensim;

/// "a:b:step" (any part may be empty: 0, the last row, 1), rows of the motion, b inclusive.
inline void parse_frames(const std::string& s, os::JointMechanicsOptions& o) {
  std::vector<std::string> p;
  std::stringstream ss(s);
  for (std::string item; std::getline(ss, item, ':');) p.push_back(item);
  if (s.back() == ':') p.push_back("");
  if (p.empty() || p.size() > 3) throw raycontact::Error("--frames: expected FIRST:LAST[:STEP]");
  auto num = [&](const std::string& v, std::size_t fallback) -> std::size_t {
    if (v.empty()) return fallback;
    char* end = nullptr;
    const long long x = std::strtoll(v.c_str(), &end, 10);
    if (*end || x < 0) throw raycontact::Error("--frames: '" + v + "' is not a row number >= 0");
    return std::size_t(x);
  };
  o.first = num(p[0], 0);
  if (p.size() > 1) o.last = num(p[1], o.last);
  if (p.size() > 2) o.step = num(p[2], 1);
  if (o.step == 0) throw raycontact::Error("--frames: the step must be at least 1");
}

inline void write_placed_vtp(const std::string& path, const raycontact::TriangleMesh<double>& mesh,
                             const raycontact::Pose<double>& x, const raycontact::ContactFields<double>& f) {
  raycontact::TriangleMesh<double> placed = mesh;  // in ground
  placed.transform(x.linear(), x.translation());
  raycontact::write_vtp(path, placed,
                        {{"pressure_Pa", f.pressure, 1}, {"proximity_m", f.depth, 1}});
}

/// JointMechanicsTool's output_frame and output_origin: every VTP position p (in ground) is
/// written as R_F^T (p - o), R_F the orientation of the frame F = output_frame in ground and o the
/// ground position of the output_origin frame's origin (JAM's findTransformBetween(s, F) * p -
/// origin expressed in F); the file names carry both frames' last names
/// (..._dynamic_FRAME_ORIGIN_N.vtp). Both default to ground (no change).
class OutputPlacement {
 public:
  OutputPlacement(const os::Model& m, const std::string& frame, const std::string& origin)
      : frame_(find(m, frame, "output_frame")), origin_(find(m, origin, "output_origin")),
        tag_(os::detail::last_name(frame) + "_" + os::detail::last_name(origin)), model_(&m) {}
  /// The transform applied to ground positions at body poses `x`.
  [[nodiscard]] raycontact::Pose<double> at(const std::vector<raycontact::Pose<double>>& x) const {
    const raycontact::Pose<double> f = placed(frame_, x), o = placed(origin_, x);
    raycontact::Pose<double> t = raycontact::Pose<double>::Identity();
    t.linear() = f.linear().transpose();
    t.translation() = -(f.linear().transpose() * o.translation());
    return t;
  }
  [[nodiscard]] const std::string& tag() const { return tag_; }  // "ground_ground"

 private:
  static int find(const os::Model& m, const std::string& path, const char* what) {
    const std::string n = os::detail::last_name(path);
    if (n.empty() || n == "ground") return 0;
    for (std::size_t i = 0; i < m.frames.size(); ++i)
      if (m.frames[i].name == n || os::detail::last_name(m.frames[i].name) == n) return int(i);
    throw raycontact::Error(std::string(what) + ": '" + path + "' names no body or frame of " + m.path);
  }
  [[nodiscard]] raycontact::Pose<double> placed(int i, const std::vector<raycontact::Pose<double>>& x) const {
    const os::Frame& fr = model_->frames[std::size_t(i)];
    return x[std::size_t(fr.body)] * fr.pose;
  }
  int frame_, origin_;
  std::string tag_;
  const os::Model* model_;
};

/// JAM's VTP layout (JointMechanicsTool::writeVTPFile, opensim-jam fb77705): per frame one file
/// per contact mesh holding every contact of that mesh, DIR/BASE_contact_MESH_dynamic_ground_
/// ground_N.vtp (N the frame, unpadded, as JAM numbers them), the mesh placed in ground, cell
/// arrays SIDE_triangle_pressure_FORCE and SIDE_triangle_proximity_FORCE per contact (SIDE
/// casting, or target where the mesh is a target and that side is computed) and their sums over
/// the mesh's contacts, SIDE_triangle_pressure / _proximity, and for a linear law
/// SIDE_triangle_potential_energy[_FORCE] (1/2 p d A per face: JAM's lumped and variable linear
/// energies both reduce to it; the log law's are not written, a counted warning).
class JamVtp {
 public:
  JamVtp(std::string dir, std::string base, std::string tag)
      : dir_(std::move(dir)), base_(std::move(base)), tag_(std::move(tag)) {}
  /// `x`: the mesh's pose in the output frame (OutputPlacement::at times its ground pose).
  void add(std::size_t frame, const std::string& force, const std::string& mesh_name,
           const char* side, const raycontact::TriangleMesh<double>& mesh,
           const raycontact::Pose<double>& x, const raycontact::ContactFields<double>& f,
           bool linear_law) {
    if (frame != frame_) flush(), frame_ = frame;
    Mesh* m = nullptr;
    for (Mesh& e : meshes_)
      if (e.name == mesh_name) m = &e;
    if (!m) {
      meshes_.push_back({mesh_name, mesh, {}});
      m = &meshes_.back();
      m->placed.transform(x.linear(), x.translation());
    }
    auto put = [&](const std::string& name, const std::vector<double>& v, bool sum) {
      for (raycontact::VtpCellArray& a : m->arrays)
        if (a.name == name) {
          for (std::size_t i = 0; i < v.size(); ++i) a.values[i] += sum ? v[i] : 0.0;
          return;
        }
      m->arrays.push_back({name, v, 1});
    };
    const std::string prefix = std::string(side) + "_triangle_";
    if (linear_law) {  // JAM's per-face potential energy, linear law: 1/2 p d A (J)
      std::vector<double> energy(mesh.face_count());
      for (std::size_t i = 0; i < energy.size(); ++i)
        energy[i] = f.pressure[i] > 0 ? 0.5 * f.pressure[i] * f.depth[i] * mesh.areas()[i] : 0.0;
      put(prefix + "potential_energy_" + force, energy, false);
      put(prefix + "potential_energy", energy, true);
    } else {
      ++no_energy_;
    }
    put(prefix + "pressure_" + force, f.pressure, false);
    put(prefix + "pressure", f.pressure, true);
    put(prefix + "proximity_" + force, f.depth, false);
    put(prefix + "proximity", f.depth, true);
  }
  /// Contact sides whose law is not linear: their potential energy is not written.
  [[nodiscard]] std::size_t sides_without_energy() const { return no_energy_; }
  void flush() {
    for (const Mesh& m : meshes_) {
      const std::string name = base_ + "_contact_" + m.name + "_dynamic_" + tag_ + "_" +
                               std::to_string(frame_) + ".vtp";
      raycontact::write_vtp(dir_ + "/" + name, m.placed, m.arrays);
      ++files_;
    }
    meshes_.clear();
  }
  [[nodiscard]] std::size_t files() const { return files_; }

 private:
  struct Mesh {
    std::string name;
    raycontact::TriangleMesh<double> placed;
    std::vector<raycontact::VtpCellArray> arrays;
  };
  std::string dir_, base_, tag_;
  std::vector<Mesh> meshes_;
  std::size_t frame_ = SIZE_MAX, files_ = 0, no_energy_ = 0;
};

/// The rest of JAM's VTP layout (JointMechanicsTool::writeLineVTPFiles and
/// writeAttachedGeometryVTPFiles): per frame N, every reported ligament's and muscle's path as a
/// polyline, DIR/BASE_ligament_NAME_FRAME_ORIGIN_N.vtp and BASE_muscle_NAME_FRAME_ORIGIN_N.vtp
/// (its points with each wrap's tangent points, JAM's output names as point arrays, the value
/// repeated per point as JAM writes them), and each attached Mesh of the selected frames (bones),
/// DIR/BASE_mesh_NAME_dynamic_FRAME_ORIGIN_N.vtp; positions placed by OutputPlacement. A mesh file that cannot be
/// found or read is left out, counted in one warning (attached_mesh_unread, count = meshes). Returns the files
/// written.
inline std::size_t write_jam_lines_and_meshes(const std::string& dir, const std::string& base,
                                              const os::Model& model, const os::JointMechanics& jm,
                                              const os::ComponentSelection& bodies,
                                              const OutputPlacement& placement,
                                              std::vector<raycontact::Warning>& warnings) {
  struct Placed {
    std::string name;
    int frame;
    raycontact::TriangleMesh<double> mesh;
  };
  std::vector<Placed> meshes;
  std::vector<std::string> unread;
  std::string first_error;
  for (const os::AttachedMesh& a : model.attached_meshes) {
    const std::string& fname = model.frames[std::size_t(a.frame)].name;
    const std::string short_name = fname.substr(fname.find_last_of('/') + 1);
    bool wanted = bodies.all;
    for (const std::string& n : bodies.names) wanted = wanted || n == fname || n == short_name;
    if (!wanted) continue;
    try {
      meshes.push_back({a.name, a.frame, os::read_model_mesh(model, a.mesh_file, a.scale)});
    } catch (const raycontact::Error& e) {
      if (unread.empty()) first_error = e.what();
      unread.push_back(a.name);
    }
  }
  if (!unread.empty()) {  // one warning, counted per mesh: models name many display files
    std::string names;
    for (std::size_t i = 0; i < unread.size() && i < 6; ++i) names += (i ? ", " : "") + unread[i];
    warnings.push_back({"attached_mesh_unread",
                        std::to_string(unread.size()) + " attached meshes not written (" + names +
                            (unread.size() > 6 ? ", ..." : "") + "); the first: " + first_error,
                        unread.size()});
  }
  auto find_path = [&](const auto& components, const std::string& name) -> const os::GeometryPath& {
    for (const auto& c : components)
      if (c.name == name) return c.path;
    throw raycontact::Error("joint-mechanics: no path named " + name);
  };
  std::vector<const os::GeometryPath*> ligament_paths, muscle_paths;  // found once, not per frame
  for (const os::LigamentSeries& l : jm.ligaments) ligament_paths.push_back(&find_path(model.ligaments, l.name));
  for (const os::MuscleSeries& mu : jm.muscles) muscle_paths.push_back(&find_path(model.muscles, mu.name));
  std::size_t files = 0;
  raycontact::Pose<double> out_of_ground = raycontact::Pose<double>::Identity();
  const auto line = [&](const std::string& kind, const std::string& name,
                        const os::GeometryPath& path, const std::vector<raycontact::Pose<double>>& x,
                        std::size_t k, std::vector<raycontact::VtpCellArray> arrays) {
    std::vector<raycontact::Vec3<double>> points;
    for (const Eigen::Vector3d& g : os::place_path(model, x, path).nodes) {
      const Eigen::Vector3d p = out_of_ground * g;
      points.push_back({p.x(), p.y(), p.z()});
    }
    for (raycontact::VtpCellArray& a : arrays)  // JAM: each output's value at every point
      a.values.assign(points.size(), a.values.front());
    raycontact::write_vtp_lines(dir + "/" + base + "_" + kind + "_" + name + "_" + placement.tag() +
                                    "_" + std::to_string(k) + ".vtp",
                                {points}, {}, arrays);
    ++files;
  };
  for (std::size_t k = 0; k < jm.time.size(); ++k) {
    const std::vector<raycontact::Pose<double>> x = os::body_poses(model, jm.coordinates[k]);
    out_of_ground = placement.at(x);
    for (std::size_t i = 0; i < jm.ligaments.size(); ++i) {
      const os::LigamentSeries& l = jm.ligaments[i];
      line("ligament", l.name, *ligament_paths[i], x, k,
           {{"spring_force", {l.spring_force[k]}, 1}, {"damping_force", {l.damping_force[k]}, 1},
            {"total_force", {l.total_force[k]}, 1}, {"length", {l.length[k]}, 1},
            {"lengthening_speed", {l.lengthening_speed[k]}, 1}, {"strain", {l.strain[k]}, 1},
            {"strain_rate", {l.strain_rate[k]}, 1},
            {"potential_energy", {l.potential_energy[k]}, 1}});
    }
    for (std::size_t i = 0; i < jm.muscles.size(); ++i) {
      const os::MuscleSeries& mu = jm.muscles[i];
      std::vector<raycontact::VtpCellArray> arrays{{"length", {mu.length[k]}, 1}};
      if (!mu.activation.empty())
        arrays.push_back({"activation", {mu.activation[k]}, 1}),
            arrays.push_back({"actuation", {mu.actuation[k]}, 1});
      line("muscle", mu.name, *muscle_paths[i], x, k, arrays);
    }
    for (const Placed& p : meshes) {
      const os::Frame& f = model.frames[std::size_t(p.frame)];
      const raycontact::Pose<double> g = out_of_ground * x[std::size_t(f.body)] * f.pose;
      raycontact::TriangleMesh<double> placed = p.mesh;
      placed.transform(g.linear(), g.translation());
      raycontact::write_vtp(dir + "/" + base + "_mesh_" + p.name + "_dynamic_" + placement.tag() +
                                "_" + std::to_string(k) + ".vtp",
                            placed);
      ++files;
    }
  }
  return files;
}

/// What `joint-mechanics` writes beside the contact table.
struct Outputs {
  bool vtp = false, no_vtp = false, h5 = false, ligaments = false, muscles = false;
  std::string jam_labels = "2021";
  std::string h5_model_group;  // empty: the model's name
  bool jam_vtp = false;        // --vtp-layout jam (JamVtp) instead of ours
  bool layout_given = false;   // --vtp-layout on the command line (else jam with --settings)
  os::ComponentSelection attached_geometry;  // --attached-geometry (JAM layout: bones per frame)
  bool attached_given = false;               // the flag wins over the settings
  std::string output_frame = "ground", output_origin = "ground";  // JAM layout (OutputPlacement)
  std::string out;
  /// With a JointMechanicsTool settings file: its selections and switches (the flags add to
  /// them), its time processing, and JAM's file names (BASENAME_ForceReporter_forces.sto with a
  /// ForceReporter, BASENAME.h5).
  std::optional<os::JointMechanicsSettings> settings;
  std::string basename;
};

inline std::vector<std::string> split_commas(const std::string& s) {
  std::vector<std::string> v;
  std::stringstream ss(s);
  for (std::string c; std::getline(ss, c, ',');)
    if (!c.empty()) v.push_back(c);
  return v;
}

inline int run(const std::string& model_path, const std::string& motion_path,
               const std::string& contacts, const std::string& frames, Outputs w,
               bool casting_only, bool quiet, bool strict, const std::string& thickness_rule) {
  const std::string& out = w.out;
  std::vector<raycontact::Warning> setting_notes;
  os::JointMechanicsOptions o;
  if (w.settings) {
    const os::JointMechanicsSettings& js = *w.settings;
    w.vtp |= js.write_vtp_files;
    w.h5 |= js.write_h5_file;
    if (js.contacts.none()) o.contacts = {"none"};
    else if (!js.contacts.all) o.contacts = js.contacts.names;
    if (!js.ligaments.none()) w.ligaments = true, o.ligament_names = js.ligaments.names;
    if (!js.muscles.none()) w.muscles = true, o.muscle_names = js.muscles.names;
    if (!w.attached_given) w.attached_geometry = js.attached_geometry_bodies;
    if (!w.layout_given) w.jam_vtp = true;  // JAM's settings: JAM's files
    w.output_frame = js.output_frame, w.output_origin = js.output_origin;
    for (const std::string& u : js.unsupported)
      setting_notes.push_back({"settings_not_modelled", js.path + ": " + u, 1});
  }
  const bool vtp = w.vtp && !w.no_vtp;  // --no-vtp wins over --vtp and the settings
#ifndef RAYCONTACT_HAVE_HDF5
  if (w.h5)
    throw raycontact::Error(
        "--h5: this raycontact was built without HDF5 (apt-get install libhdf5-dev, reconfigure)");
#endif
  const auto t0 = std::chrono::steady_clock::now();
  const os::Model model = os::read_model(model_path);
  os::Table motion = os::read_table(motion_path);
  if (w.settings) {  // JointMechanicsTool's cut, filter and resampling
    std::vector<std::string> notes;
    motion = os::process_states(motion, *w.settings, &notes);
    for (const std::string& n : notes) setting_notes.push_back({"settings_filter_skipped", n, 1});
  }
  if (!contacts.empty()) o.contacts = split_commas(contacts);
  if (!frames.empty()) parse_frames(frames, o);
  o.target_side = !casting_only;
  o.thickness_rule = raycontact::thickness_rule_named(thickness_rule, "--thickness-rule");
  const os::JamLabels labels = os::jam_labels_named(w.jam_labels, "--jam-labels");
  o.ligaments = w.ligaments;
  o.muscles = w.muscles;
  if (labels == os::JamLabels::v2020) o.target_side = false;  // 2020 reports the casting side only
  std::filesystem::create_directories(out);
  if (vtp && !w.jam_vtp) std::filesystem::create_directories(out + "/vtp");
  auto last_print = std::chrono::steady_clock::now();
  const bool tty = isatty(2) != 0;  // progress on a terminal only (logs stay clean)
  o.progress = [&](std::size_t done, std::size_t all) {
    const auto now = std::chrono::steady_clock::now();
    if (quiet || !tty || (done != all && now - last_print < std::chrono::milliseconds(500))) return;
    last_print = now;
    std::fprintf(stderr, "\rjoint-mechanics: frame %zu / %zu", done, all);
    if (done == all) std::fprintf(stderr, "\n");
  };
  std::vector<raycontact::PvdDataSet> pvd;
  std::size_t frame = SIZE_MAX;
  int part = 0;  // files of this frame so far (frames come in order, contacts within them)
  const std::string base = w.basename.empty() ? "joint_mechanics" : w.basename;
  const OutputPlacement placement(model, w.output_frame, w.output_origin);
  JamVtp jam_vtp(out, base, placement.tag());
  const os::MotionColumns motion_columns = os::match_motion(model, motion);
  std::size_t placed_frame = SIZE_MAX;
  raycontact::Pose<double> out_of_ground = raycontact::Pose<double>::Identity();
  const auto maps = [&](std::size_t k, const os::ContactFrame& f) {
    const os::ContactDefinition& def = *f.definition;
    if (w.jam_vtp) {
      if (k != placed_frame)  // the output frame's pose at this row (ground: identity)
        placed_frame = k, out_of_ground = placement.at(os::body_poses(
                              model, os::coordinates_at(model, motion, motion_columns, f.row)));
      const bool linear = def.config.law == raycontact::PressureLaw::linear;
      jam_vtp.add(k, def.force, def.casting_mesh, "casting", def.casting,
                  out_of_ground * f.casting_in_ground, *f.casting, linear);
      if (f.target)
        jam_vtp.add(k, def.force, def.target_mesh, "target", def.target,
                    out_of_ground * f.target_in_ground, *f.target, linear);
      return;
    }
    if (k != frame) frame = k, part = 0;
    auto one = [&](const std::string& mesh_name, const raycontact::TriangleMesh<double>& mesh,
                   const raycontact::Pose<double>& x, const raycontact::ContactFields<double>& fields) {
      char name[512];
      std::snprintf(name, sizeof name, "vtp/%s_%s_%05zu.vtp", def.force.c_str(), mesh_name.c_str(),
                    k);
      write_placed_vtp(out + "/" + name, mesh, x, fields);
      pvd.push_back({f.time, part++, name});
    };
    one(def.casting_mesh, def.casting, f.casting_in_ground, *f.casting);
    if (f.target) one(def.target_mesh, def.target, f.target_in_ground, *f.target);
  };
  const os::JointMechanics jm =
      vtp ? os::joint_mechanics(model, motion, o, maps) : os::joint_mechanics(model, motion, o);
  std::size_t jam_files = 0;
  if (vtp && w.jam_vtp) {
    jam_vtp.flush();
    if (jam_vtp.sides_without_energy() > 0)
      setting_notes.push_back({"potential_energy_not_written",
                               "JAM's triangle potential energy is written for linear elastic "
                               "foundations only; left out for the nonlinear (log) law's contact sides",
                               jam_vtp.sides_without_energy()});
    jam_files = jam_vtp.files() +
                write_jam_lines_and_meshes(out, base, model, jm, w.attached_geometry, placement,
                                           setting_notes);
  }
  const std::string table =
      out + "/" + (w.settings && w.settings->force_reporter ? base + "_ForceReporter_forces" : base);
  os::write_table(table + ".sto", jm, false, labels);
  os::write_table(table + ".csv", jm, true, labels);
  if (vtp && !w.jam_vtp) raycontact::write_pvd(out + "/" + base + ".pvd", pvd);
#ifdef RAYCONTACT_HAVE_HDF5
  if (w.h5) {
    const bool states = !w.settings || w.settings->h5_states_data;  // JAM's default: on
    os::write_jam_h5(out + "/" + base + ".h5", jm,
                     {w.h5_model_group, states ? &model : nullptr, states ? &motion : nullptr});
  }
#endif
  const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!quiet) {
    std::printf("%s: %zu frame%s of %s, %zu contact%s%s\n", model_path.c_str(), jm.time.size(),
                jm.time.size() == 1 ? "" : "s", motion_path.c_str(), jm.contacts.size(),
                jm.contacts.size() == 1 ? "" : "s",
                jm.target_side ? " (casting and target sides)" : " (casting side)");
    std::printf("  column names: JAM %s\n", os::jam_labels_name(labels));
    std::printf("  variable thickness: %s\n",
                o.thickness_rule == raycontact::ThicknessRule::jam
                    ? "JAM's rule (a miss or a back mesh deeper than max_thickness: min_thickness)"
                    : "the clamp rule (a miss: the uniform thickness; clamped to the bounds)");
    for (const auto& s : jm.contacts) {
      double fmax = 0, amax = 0, pmax = 0;
      std::size_t kmax = 0;
      for (std::size_t k = 0; k < s.casting.size(); ++k) {
        const double f = s.casting[k].contact_force.norm();
        if (f > fmax) fmax = f, kmax = k;
        amax = std::max(amax, s.casting[k].contact_area);
        pmax = std::max(pmax, s.casting[k].max_pressure);
      }
      std::printf(
          "  %s (%s on %s): peak |force| %.1f N at t = %.4g s, largest area %.1f mm^2, "
          "max pressure %.3g MPa\n",
          s.definition.force.c_str(), s.definition.casting_mesh.c_str(),
          s.definition.target_mesh.c_str(), fmax, jm.time.empty() ? 0.0 : jm.time[kmax], amax * 1e6,
          pmax * 1e-6);
    }
    for (const std::string& u : model.unsupported) std::printf("  not read: %s\n", u.c_str());
    if (!jm.ligaments.empty() || !jm.muscles.empty())
      std::printf("  %zu ligaments, %zu muscles (their columns follow the contacts')\n", jm.ligaments.size(),
                  jm.muscles.size());
    std::printf("wrote %s.sto and .csv%s%s; %.3f s for the frames, %.3f s in all\n",
                table.c_str(),
                !vtp ? ""
                : w.jam_vtp ? (", " + std::to_string(jam_files) + " VTP files in JAM's layout").c_str()
                            : (", vtp/ and " + base + ".pvd").c_str(),
                w.h5 ? (", " + base + ".h5").c_str() : "", jm.seconds, total);
  }
  std::vector<raycontact::Warning> all = setting_notes;
  all.insert(all.end(), jm.warnings.begin(), jm.warnings.end());
  return raycontact::cli::report_warnings(all, strict);
}

}  // namespace cli_jm
