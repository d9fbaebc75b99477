// raycontact: command-line front end of the library.
//   raycontact contact --casting tibia.stl --target femur.stl [options]   contact summary + VTP
//   pressure map raycontact mesh-info file.stl [--units mm] [--against other.stl]      mesh
//   diagnostics raycontact demo --out DIR                                             sphere
//   pressed into a layer, vs closed form
// Lengths on the command line are in --units (default m) unless they carry a suffix (3mm, 0.003m);
// moduli are in Pa unless suffixed (10MPa). Output is SI: m, m^2, Pa, N, N m.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <raycontact_support/command_line.hpp>

#include <raycontact/core/constants.hpp>
#include <raycontact/core/version.hpp>
#include <raycontact/raycontact.hpp>
#include <raycontact/synthetic.hpp>

#include <raycontact/knee/knee_joint.hpp>
#include "pose_input.hpp"
#include "warnings_output.hpp"

#if defined(RAYCONTACT_HAVE_SIMBODY)
#include "forsim_cmd.hpp"  // before anything includes <Simbody.h> (contact_force.hpp's NDEBUG note)
#endif
#if defined(RAYCONTACT_HAVE_OPENSIM)
#include "joint_mechanics_cmd.hpp"
#endif

namespace {

using namespace raycontact;
using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// The number at the start of text; pos gets the length it took. A clear error when there is none.
double leading_number(const std::string& flag, const std::string& text, std::size_t& pos) {
  pos = 0;
  double v = 0;
  try {
    v = std::stod(text, &pos);
  } catch (...) {
    pos = 0;
  }
  if (pos == 0) throw UsageError(flag + ": '" + text + "' is not a number");
  return v;
}

/// A plain number (no unit suffix).
double parse_number(const std::string& flag, const std::string& text) {
  std::size_t pos = 0;
  const double v = leading_number(flag, text, pos);
  if (pos != text.size()) throw UsageError(flag + ": '" + text + "' is not a number");
  return v;
}

/// Parses "3", "3mm", "10MPa": value times the suffix's SI factor, or times default_scale without
/// one.
double parse_quantity(const std::string& flag, const std::string& text, double default_scale,
                      bool length) {
  std::size_t pos = 0;
  const double v = leading_number(flag, text, pos);
  const std::string suffix = text.substr(pos);
  static const std::map<std::string, double> lengths{
      {"m", 1.0}, {"cm", 1e-2}, {"mm", 1e-3}, {"um", 1e-6}};
  static const std::map<std::string, double> moduli{
      {"Pa", 1.0}, {"kPa", 1e3}, {"MPa", 1e6}, {"GPa", 1e9}};
  if (suffix.empty()) return v * default_scale;
  const auto& table = length ? lengths : moduli;
  const auto it = table.find(suffix);
  if (it == table.end())
    throw UsageError(flag + ": unknown unit '" + suffix + "' in '" + text + "'");
  return v * it->second;
}

/// --units m|mm: the scale of mesh files and of lengths given without a suffix.
double parse_units(const std::string& text) {
  if (text == "m") return 1.0;
  if (text == "mm") return 1e-3;
  throw UsageError("--units must be m or mm");
}

/// A subcommand's parsed command line (CLI11 did the parsing, declared in declare_*): the
/// values of its options by name, its positional arguments in order.
class Args {
 public:
  explicit Args(const CLI::App& sub) : app_(sub) {
    for (const CLI::Option* o : app_.get_options())
      if (o->get_positional())
        for (const std::string& v : o->results()) positional_.push_back(v);
  }
  bool flag(const std::string& name) const { return given(name) != nullptr; }
  std::optional<std::vector<std::string>> values(const std::string& name, std::size_t) const {
    const CLI::Option* o = given(name);
    return o ? std::optional<std::vector<std::string>>(o->results()) : std::nullopt;
  }
  std::optional<std::string> value(const std::string& name) const {
    const CLI::Option* o = given(name);
    return o ? std::optional<std::string>(o->results().front()) : std::nullopt;
  }
  std::optional<std::string> positional() {
    if (next_ >= positional_.size()) return std::nullopt;
    return positional_[next_++];
  }

 private:
  const CLI::Option* given(const std::string& name) const {
    const CLI::Option* o = app_.get_option_no_throw(name);
    return o && o->count() > 0 ? o : nullptr;
  }
  const CLI::App& app_;
  std::vector<std::string> positional_;
  std::size_t next_ = 0;
};

// ---------------------------------------------------------------- JSON output
std::string jnum(double v) {
  if (!std::isfinite(v)) return "null";
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}
std::string jvec(const Vec3<double>& v) {
  return "[" + jnum(v.x) + ", " + jnum(v.y) + ", " + jnum(v.z) + "]";
}
std::string jstr(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}
std::string json_summary(const ContactSummary<double>& s, const std::string& indent) {
  std::ostringstream o;
  o << "{\n"
    << indent << "  \"contacting_faces\": " << s.contacting_faces << ",\n"
    << indent << "  \"contact_area_m2\": " << jnum(s.contact_area) << ",\n"
    << indent << "  \"force_N\": " << jvec(s.force) << ",\n"
    << indent << "  \"force_magnitude_N\": " << jnum(norm(s.force)) << ",\n"
    << indent << "  \"moment_Nm\": " << jvec(s.moment) << ",\n"
    << indent
    << "  \"center_of_pressure_m\": " << (s.contacting_faces ? jvec(s.center_of_pressure) : "null")
    << ",\n"
    << indent << "  \"mean_pressure_area_weighted_Pa\": " << jnum(s.mean_pressure_area_weighted)
    << ",\n"
    << indent << "  \"mean_pressure_per_face_Pa\": " << jnum(s.mean_pressure_per_face) << ",\n"
    << indent << "  \"max_pressure_Pa\": " << jnum(s.max_pressure) << ",\n"
    << indent << "  \"max_depth_m\": " << jnum(s.max_depth) << ",\n"
    << indent << "  \"faces_beyond_thickness\": " << s.faces_beyond_thickness << ",\n"
    << indent << "  \"faces_log_law_extrapolated\": " << s.faces_extrapolated << "\n"
    << indent << "}";
  return o.str();
}

// ---------------------------------------------------------------- contact
struct ContactOptions {
  std::string casting, target, casting_bone, target_bone, vtp, regions;
  double units = 1.0;
  Pose<double> pose = Pose<double>::Identity();
  Layer<double> casting_layer, target_layer;
  ContactConfig<double> config;
  unsigned threads = 0;
  bool json = false;
  std::string tree = "wide";  // wide | obb | aabb
  bool casting_frame =
      false;  // --frame casting: force, moment, COP and moment point in the casting frame
  bool strict = false;                // --strict: any warning makes the exit status 3
  std::vector<Warning> warnings;      // from parsing (suspicious units, repaired pose)
};

struct ContactRun {
  ContactReport<double> report;
  ContactFields<double> fields;
  std::size_t casting_faces = 0, target_faces = 0;
  double build_ms = 0, eval_ms = 0;
  ThicknessResult<double> casting_th, target_th;
  std::vector<Warning> warnings;  // the arguments', the library's (report) and the CLI's own
  std::vector<std::string> notes;  // facts, not doubts (no contact): never fail --strict
};

/// A length argument: without a unit suffix it is in `units`; with --units m a value above 0.5 is
/// most likely millimetres, warned (argument_units) on every length argument.
/// True when `text` is a bare number (no unit suffix).
bool unsuffixed(const std::string& name, const std::string& text) {
  std::size_t pos = 0;
  (void)leading_number(name, text, pos);
  return pos == text.size();
}

double length_argument(const std::string& name, const std::string& text, double units,
                       std::vector<Warning>& warnings) {
  const double v = parse_quantity(name, text, units, true);
  if (units == 1.0 && std::abs(v) > 0.5 && unsuffixed(name, text))
    warnings.push_back({"argument_units",
                        name + " " + text + " is read as " + text +
                            " m (no unit suffix, --units m): a joint's lengths are millimetres; "
                            "write " + text + "mm if that was meant",
                        1});
  return v;
}

/// Shared by `contact` and `demo`: read, build, (thickness), evaluate, write VTP.
template <class TreeKind>
ContactRun run_contact(const ContactOptions& o, TriangleMesh<double> casting,
                       TriangleMesh<double> target) {
  ContactRun run;
  const ParallelPolicy policy(o.threads);
  require_valid(casting, "casting mesh");
  require_valid(target, "target mesh");
  const ReadOptions ro{o.units};
  PairFaceData<double> face_data;
  if (!o.casting_bone.empty()) {
    run.casting_th =
        bone_ray_thickness(policy, casting, read_mesh<double>(o.casting_bone, ro), o.casting_bone);
    face_data.casting_thickness = run.casting_th.thickness;
  }
  if (!o.target_bone.empty()) {
    run.target_th =
        bone_ray_thickness(policy, target, read_mesh<double>(o.target_bone, ro), o.target_bone);
    face_data.target_thickness = run.target_th.thickness;
  }
  if (!o.regions.empty()) {
    // plane:px,py,pz,nx,ny,nz (point in --units, casting frame)
    if (o.regions.rfind("plane:", 0) != 0)
      throw UsageError("--regions: expected plane:px,py,pz,nx,ny,nz");
    std::vector<double> v;
    std::stringstream ss(o.regions.substr(6));
    std::string item;
    while (std::getline(ss, item, ','))  // point: lengths in --units (or suffixed); normal: numbers
      v.push_back(v.size() < 3 ? length_argument("--regions", item, o.units, run.warnings)
                               : parse_number("--regions", item));
    if (v.size() != 6) throw UsageError("--regions plane: needs 6 comma-separated numbers");
    face_data.casting_region =
        plane_regions(casting, Vec3<double>{v[0], v[1], v[2]}, Vec3<double>{v[3], v[4], v[5]});
    face_data.region_count = 2;
  }
  ContactConfig<double> config = o.config;
  const Eigen::Matrix3d R = o.pose.linear();
  const Eigen::Vector3d t = o.pose.translation();
  if (o.casting_frame) {  // the moment point was given in the casting frame: the library takes it
                          // in the target frame
    config.moment_point = to_vec3(R * to_eigen(config.moment_point) + t);
  }
  auto t0 = Clock::now();
  const auto pair =
      make_contact_pair<TreeKind>(policy, std::move(casting), std::move(target), o.casting_layer,
                                  o.target_layer, config, std::move(face_data));
  run.build_ms = ms_since(t0);
  t0 = Clock::now();
  run.report = evaluate(policy, pair, o.pose, run.fields);
  run.eval_ms = ms_since(t0);
  run.casting_faces = pair.casting.face_count();
  run.warnings.insert(run.warnings.begin(), o.warnings.begin(), o.warnings.end());
  // The library's checks (contact/plausibility.hpp): sizes, layers, window, flipped normals,
  // depth beyond thickness. A unit already flagged on its argument is not flagged again.
  const bool argument_units = has_warning(run.warnings, "argument_units");
  for (const Warning& w : run.report.warnings)
    if (!(argument_units && (w.code == "layer_units" || w.code == "window_units")))
      run.warnings.push_back(w);
  if (o.casting_frame) {  // force, moment (about the same physical point) and COP expressed in the
                          // casting frame
    auto to_casting = [&](ContactSummary<double>& s) {
      s.force = to_vec3(R.transpose() * to_eigen(s.force));
      s.moment = to_vec3(R.transpose() * to_eigen(s.moment));
      if (s.contacting_faces)
        s.center_of_pressure = to_vec3(R.transpose() * (to_eigen(s.center_of_pressure) - t));
    };
    to_casting(run.report.total);
    for (auto& r : run.report.regions) to_casting(r);
  }
  if (run.report.total.contacting_faces == 0)
    run.notes.push_back(
        "no contact: no casting face overlaps the target at this pose (" +
        std::to_string(run.report.faces_with_hit) +
        " faces hit it within the window, none in overlap); no centre of pressure");
  for (const auto& [name, mesh] :
       {std::pair<const char*, const TriangleMesh<double>*>{"casting", &pair.casting},
        {"target", &pair.target}}) {
    const MeshDiagnostics d = diagnose(*mesh);
    if (d.inconsistent_edges)
      run.warnings.push_back({"inconsistent_winding",
                              std::string(name) + " mesh: " + std::to_string(d.inconsistent_edges) +
                                  " edges join faces of opposite orientation (inconsistent winding)",
                              d.inconsistent_edges});
  }
  auto placed = pair.casting;  // in the target frame: for the VTP overlay
  placed.transform(o.pose.linear(), o.pose.translation());
  run.target_faces = pair.target.face_count();
  if (!o.vtp.empty()) {
    std::vector<double> region(pair.casting.face_count(), 0.0), face(pair.casting.face_count());
    for (std::size_t f = 0; f < face.size(); ++f) {
      face[f] = run.fields.target_face[f];
      if (!pair.casting_region.empty()) region[f] = pair.casting_region[f];
    }
    write_vtp(o.vtp, placed,
              {{"pressure_Pa", run.fields.pressure, 1},
               {"depth_m", run.fields.depth, 1},
               {"thickness_m", run.fields.thickness, 1},
               {"hit_face", face, 1},
               {"region", region, 1}});
  }
  return run;
}

Eigen::Matrix3d rotation_xyz_degrees(double a, double b, double c) {
  const double d = raycontact::pi<double> / 180.0;
  return rotation_xyz(a * d, b * d, c * d);  // body-fixed X-Y-Z (OpenSim's convention)
}

void print_contact(const ContactOptions& o, const ContactRun& r) {
  const auto& t = r.report.total;
  if (o.json) {
    std::cout << "{\n  \"casting\": {\"file\": " << jstr(o.casting)
              << ", \"faces\": " << r.casting_faces << "},\n"
              << "  \"target\": {\"file\": " << jstr(o.target) << ", \"faces\": " << r.target_faces
              << "},\n"
              << "  \"frame\": "
              << (o.casting_frame ? "\"casting mesh frame" : "\"target mesh frame")
              << "; force and moment act on the casting body\",\n"
              << "  \"moment_point_m\": " << jvec(o.config.moment_point) << ",\n"
              << "  \"total\": " << json_summary(t, "  ") << ",\n  \"regions\": [";
    for (std::size_t i = 0; i < r.report.regions.size(); ++i)
      std::cout << (i ? ", " : "") << json_summary(r.report.regions[i], "  ");
    std::cout << "],\n  \"faces_with_hit\": " << r.report.faces_with_hit
              << ",\n  \"degenerate_casting_faces_skipped\": " << r.report.degenerate_faces_skipped
              << ",\n  \"thickness_rays\": {\"casting_missed\": " << r.casting_th.missed
              << ", \"casting_clamped\": " << r.casting_th.clamped
              << ", \"target_missed\": " << r.target_th.missed
              << ", \"target_clamped\": " << r.target_th.clamped
              << "},\n  \"time_ms\": {\"tree_build\": " << jnum(r.build_ms)
              << ", \"evaluate\": " << jnum(r.eval_ms) << "},\n  \"warnings\": [";
    for (std::size_t i = 0; i < r.warnings.size(); ++i)
      std::cout << (i ? ", " : "") << jstr(r.warnings[i].message);
    std::cout << "],\n  \"warning_codes\": [";
    for (std::size_t i = 0; i < r.warnings.size(); ++i)
      std::cout << (i ? ", " : "") << jstr(r.warnings[i].code);
    std::cout << "],\n  \"notes\": [";
    for (std::size_t i = 0; i < r.notes.size(); ++i)
      std::cout << (i ? ", " : "") << jstr(r.notes[i]);
    std::cout << "]\n}\n";
    return;
  }
  std::printf("casting %s (%zu faces) vs target %s (%zu faces)\n", o.casting.c_str(),
              r.casting_faces, o.target.c_str(), r.target_faces);
  std::printf("contacting faces  %zu (of %zu with a hit)\n", t.contacting_faces,
              r.report.faces_with_hit);
  std::printf("contact area      %.3f mm^2\n", t.contact_area * 1e6);
  const char* frame = o.casting_frame ? "casting frame" : "target frame";
  std::printf("force on casting  (%.4g, %.4g, %.4g) N, |F| = %.4g N (%s)\n", t.force.x, t.force.y,
              t.force.z, norm(t.force), frame);
  if (t.contacting_faces)
    std::printf("centre of press.  (%.4f, %.4f, %.4f) mm (%s)\n", t.center_of_pressure.x * 1e3,
                t.center_of_pressure.y * 1e3, t.center_of_pressure.z * 1e3, frame);
  else
    std::printf("centre of press.  none (no contact)\n");
  std::printf(
      "pressure          mean %.4g MPa (area-weighted), %.4g MPa (per face), max %.4g MPa\n",
      t.mean_pressure_area_weighted * 1e-6, t.mean_pressure_per_face * 1e-6, t.max_pressure * 1e-6);
  std::printf("time              tree %.2f ms, evaluation %.3f ms\n", r.build_ms, r.eval_ms);
  for (const auto& n : r.notes) std::printf("note              %s\n", n.c_str());
}


ContactOptions parse_contact(Args& a) {
  ContactOptions o;
  if (auto u = a.value("--units")) o.units = parse_units(*u);
  auto req = [&](const char* name) {
    auto v = a.value(name);
    if (!v) throw UsageError(std::string(name) + " is required");
    return *v;
  };
  o.casting = req("--casting");
  o.target = req("--target");
  o.casting_bone = a.value("--casting-bone").value_or("");
  o.target_bone = a.value("--target-bone").value_or("");
  o.vtp = a.value("--vtp").value_or("");
  o.regions = a.value("--regions").value_or("");
  auto length = [&](const std::string& name, const std::string& text) {
    return length_argument(name, text, o.units, o.warnings);
  };
  auto len = [&](const char* name, double& out) {
    if (auto v = a.value(name)) out = length(name, *v);
  };
  // A modulus without a suffix is in Pa: below 10 kPa it is most likely MPa.
  auto mod = [&](const char* name, double& out) {
    if (auto v = a.value(name)) {
      out = parse_quantity(name, *v, 1.0, false);
      if (std::abs(out) < kLayerModulusMin && unsuffixed(name, *v))
        o.warnings.push_back({"argument_units",
                              std::string(name) + " " + *v + " is read as " + *v +
                                  " Pa (no unit suffix): cartilage is 1-50 MPa; write " + *v +
                                  "MPa if that was meant",
                              1});
    }
  };
  auto num = [&](const char* name, double& out) {
    if (auto v = a.value(name)) out = parse_number(name, *v);
  };
  double E = o.casting_layer.youngs_modulus, nu = o.casting_layer.poissons_ratio,
         h = o.casting_layer.thickness;
  mod("--E", E);
  num("--nu", nu);
  len("--thickness", h);
  o.casting_layer = o.target_layer = Layer<double>{E, nu, h};
  mod("--casting-E", o.casting_layer.youngs_modulus);
  mod("--target-E", o.target_layer.youngs_modulus);
  num("--casting-nu", o.casting_layer.poissons_ratio);
  num("--target-nu", o.target_layer.poissons_ratio);
  len("--casting-thickness", o.casting_layer.thickness);
  len("--target-thickness", o.target_layer.thickness);
  len("--max-proximity", o.config.max_proximity);
  len("--min-proximity", o.config.min_proximity);
  if (auto law = a.value("--law")) {
    try {
      o.config.law = pressure_law_named(*law);
    } catch (const Error& e) {
      throw UsageError(std::string("--") + e.what());
    }
  }
  const bool lumped = a.flag("--lumped"), two = a.flag("--two-layer");
  if (lumped && two) throw UsageError("--lumped and --two-layer exclude each other");
  o.config.layers = two ? LayerModel::two_layer : LayerModel::lumped;
  o.config.facing_only = a.flag("--facing-only");
  if (auto t = a.value("--tree")) {
    if (*t != "wide" && *t != "obb" && *t != "aabb")
      throw UsageError("--tree must be wide, obb or aabb");
    o.tree = *t;
  }
  o.json = a.flag("--json");
  o.strict = a.flag("--strict");
  if (auto t = a.value("--threads")) {
    const double n = parse_number("--threads", *t);
    if (!(n >= 0 && n <= 4096 && n == std::floor(n)))
      throw UsageError("--threads must be a whole number >= 0");
    o.threads = unsigned(n);
  }
  if (auto mp = a.values("--moment-point", 3))
    for (int k = 0; k < 3; ++k)
      o.config.moment_point[k] = length("--moment-point", (*mp)[std::size_t(k)]);
  if (auto fr = a.value("--frame")) {
    if (*fr != "target" && *fr != "casting") throw UsageError("--frame must be target or casting");
    o.casting_frame = *fr == "casting";
  }
  const auto translate = a.values("--translate", 3), rotate = a.values("--rotate-xyz", 3),
             joint = a.values("--joint-zxy", 6);
  const auto pose_file = a.value("--pose");
  if ((pose_file ? 1 : 0) + (joint ? 1 : 0) + ((translate || rotate) ? 1 : 0) > 1)
    throw UsageError(
        "--pose, --joint-zxy and --translate/--rotate-xyz each give the whole pose: use one of "
        "them");
  if (pose_file) {
    std::ifstream in(*pose_file);
    if (!in) throw Error(*pose_file + ": cannot open pose file");
    std::stringstream text;
    text << in.rdbuf();
    std::vector<std::string> repaired;
    o.pose = cli::parse_pose_text(text.str(), *pose_file, o.units, repaired);
    for (const std::string& w : repaired) o.warnings.push_back({"pose_repaired", w, 1});
  } else if (joint) {
    const double d = raycontact::pi<double> / 180.0;
    Eigen::Vector3d t;
    for (int k = 0; k < 3; ++k)
      t[k] = length("--joint-zxy", (*joint)[std::size_t(3 + k)]);
    o.pose = knee::knee_joint_pose(parse_number("--joint-zxy", (*joint)[0]) * d,
                                   parse_number("--joint-zxy", (*joint)[1]) * d,
                                   parse_number("--joint-zxy", (*joint)[2]) * d, t);
  } else {
    Eigen::Vector3d tr = Eigen::Vector3d::Zero();
    Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
    if (translate)
      for (int k = 0; k < 3; ++k)
        tr[k] = length("--translate", (*translate)[std::size_t(k)]);
    if (rotate)
      R = rotation_xyz_degrees(parse_number("--rotate-xyz", (*rotate)[0]),
                               parse_number("--rotate-xyz", (*rotate)[1]),
                               parse_number("--rotate-xyz", (*rotate)[2]));
    o.pose.linear() = R;
    o.pose.translation() = tr;
  }
  return o;
}

int cmd_contact(Args& a) {
  ContactOptions o = parse_contact(a);
  const ReadOptions ro{o.units};
  auto casting = read_mesh<double>(o.casting, ro);
  auto target = read_mesh<double>(o.target, ro);
  const ContactRun r =
      o.tree == "obb"    ? run_contact<Obb<double>>(o, std::move(casting), std::move(target))
      : o.tree == "aabb" ? run_contact<Aabb<double>>(o, std::move(casting), std::move(target))
                         : run_contact<WideTree<double>>(o, std::move(casting), std::move(target));
  print_contact(o, r);
  return cli::report_warnings(r.warnings, o.strict);
}

// ---------------------------------------------------------------- mesh-info
int cmd_mesh_info(Args& a) {
  double units = 1.0;
  if (auto u = a.value("--units")) units = parse_units(*u);
  const auto against = a.value("--against");
  const bool json = a.flag("--json");
  const auto file = a.positional();
  if (!file) throw UsageError("mesh-info needs a mesh file");
  const auto mesh = read_mesh<double>(*file, ReadOptions{units, true});
  const MeshDiagnostics d = diagnose(mesh);
  std::optional<FacingReport> facing;
  if (against) {
    const auto other = read_mesh<double>(*against, ReadOptions{units});
    require_valid(other, *against);
    if (d.non_finite_vertices == 0) facing = check_facing(mesh, build_wide(par, other), 0.01);
  }
  if (json) {
    std::cout << "{\n  \"file\": " << jstr(*file) << ",\n  \"vertices\": " << d.vertices
              << ",\n  \"faces\": " << d.faces << ",\n  \"area_m2\": " << jnum(d.area)
              << ",\n  \"density_triangles_per_mm2\": " << jnum(d.density_per_mm2)
              << ",\n  \"edge_length_m\": {\"min\": " << jnum(d.edge_min)
              << ", \"mean\": " << jnum(d.edge_mean) << ", \"max\": " << jnum(d.edge_max)
              << "},\n  \"bbox_diagonal_m\": " << jnum(d.bbox_diagonal)
              << ",\n  \"degenerate_faces\": " << d.degenerate_faces
              << ",\n  \"duplicate_faces\": " << d.duplicate_faces
              << ",\n  \"non_finite_vertices\": " << d.non_finite_vertices
              << ",\n  \"unused_vertices\": " << d.unused_vertices
              << ",\n  \"boundary_edges\": " << d.boundary_edges
              << ",\n  \"non_manifold_edges\": " << d.non_manifold_edges
              << ",\n  \"inconsistently_oriented_edges\": " << d.inconsistent_edges;
    if (facing)
      std::cout << ",\n  \"facing\": {\"against\": " << jstr(*against)
                << ", \"faces_with_hit\": " << facing->faces_with_hit
                << ", \"opposed\": " << facing->opposed << ", \"aligned\": " << facing->aligned
                << ", \"hits_in_front\": " << facing->hits_in_front
                << ", \"hits_behind\": " << facing->hits_behind << "}";
    std::cout << ",\n  \"warnings\": [";
    for (std::size_t i = 0; i < d.warnings.size(); ++i)
      std::cout << (i ? ", " : "") << jstr(d.warnings[i]);
    std::cout << "]\n}\n";
    return 0;
  }
  std::printf("%s\n  vertices %zu, faces %zu, area %.2f mm^2, density %.3f triangles/mm^2\n",
              file->c_str(), d.vertices, d.faces, d.area * 1e6, d.density_per_mm2);
  std::printf("  edges: min %.4g mm, mean %.4g mm, max %.4g mm; bounding-box diagonal %.4g mm\n",
              d.edge_min * 1e3, d.edge_mean * 1e3, d.edge_max * 1e3, d.bbox_diagonal * 1e3);
  std::printf("  boundary edges %zu, non-manifold edges %zu, inconsistently oriented edges %zu\n",
              d.boundary_edges, d.non_manifold_edges, d.inconsistent_edges);
  std::printf(
      "  degenerate faces %zu, duplicate faces %zu, non-finite vertices %zu, unused vertices %zu\n",
      d.degenerate_faces, d.duplicate_faces, d.non_finite_vertices, d.unused_vertices);
  if (facing) {
    std::printf("  against %s: %zu faces hit it within 10 mm; normals opposed %zu, aligned %zu%s\n",
                against->c_str(), facing->faces_with_hit, facing->opposed, facing->aligned,
                facing->aligned > facing->opposed
                    ? "  <- normals do not face each other: flip one mesh"
                    : "");
  }
  for (const auto& w : d.warnings) std::printf("  warning: %s\n", w.c_str());
  return 0;
}

// ---------------------------------------------------------------- demo
/// Closed forms of the sphere-on-layer force (see tests/test_contact.cpp for the derivation).
double sphere_force(PressureLaw law, double k, double h, double R, double delta) {
  constexpr double pi_ = raycontact::pi<double>;
  if (law == PressureLaw::linear) return k / h * pi_ * delta * delta * (R - delta / 3);
  const double c = h - delta + R;
  auto G = [&](double w) {
    return -c * (w * std::log(w / h) - w) + 0.5 * w * w * std::log(w / h) - 0.25 * w * w;
  };
  return -2 * pi_ * k * (G(h - delta) - G(h));
}

int cmd_demo(Args& a) {
  const std::string out = a.value("--out").value_or("results");
  const bool quick = a.flag("--quick");
  std::filesystem::create_directories(out);
  // A 50 mm radius sphere (a femoral condyle's order of size) pressed into a 24 x 24 mm layer
  // of 2 x 3 mm cartilage, E = 10 MPa, nu = 0.45.
  const double R = 0.05, half = 0.012;
  const std::size_t n = quick ? 48 : 120;
  const auto plate =
      make_height_field<double>(-half, half, -half, half, n, n, [](double, double) { return 0.0; });
  const auto sphere = make_sphere_cap<double>(R, R, half, 2 * n);  // touching at delta = 0
  write_stl(out + "/layer.stl", plate);
  write_stl(out + "/sphere.stl", sphere);
  std::ofstream csv(out + "/sphere_force.csv");
  csv << "indentation_mm,law,force_N,force_closed_form_N,relative_error,contact_area_mm2,max_"
         "pressure_MPa\n";
  std::printf("sphere (R = 50 mm) into a 6 mm layer: %zu casting faces, %zu target faces\n",
              plate.face_count(), sphere.face_count());
  std::printf("%10s %8s %12s %12s %10s\n", "delta[mm]", "law", "F[N]", "exact[N]", "rel.err");
  double worst = 0;
  ContactRun last;
  for (PressureLaw law : {PressureLaw::linear, PressureLaw::logarithmic})
    for (int i = 1; i <= 12; ++i) {
      const double delta = 0.0001 * i;
      ContactOptions o;
      o.casting = out + "/layer.stl";
      o.target = out + "/sphere.stl";
      o.config.law = law;
      o.config.min_proximity = 0;
      o.config.max_proximity = 0.003;
      o.pose.translation() = Eigen::Vector3d(0, 0, delta);  // raise the layer into the sphere
      if (law == PressureLaw::logarithmic && i == 8) o.vtp = out + "/pressure_map.vtp";
      const ContactRun r =
          run_contact<WideTree<double>>(o, read_stl<double>(o.casting), read_stl<double>(o.target));
      const double k =
          aggregate_modulus(o.casting_layer.youngs_modulus, o.casting_layer.poissons_ratio);
      const double exact = sphere_force(law, k, 0.006, R, delta);
      const double f = -r.report.total.force.z, err = (f - exact) / exact;
      worst = std::max(worst, std::abs(err));
      const char* name = name_of(law);
      std::printf("%10.2f %8s %12.3f %12.3f %10.2e\n", delta * 1e3, name, f, exact, err);
      csv << delta * 1e3 << ',' << name << ',' << f << ',' << exact << ',' << err << ','
          << r.report.total.contact_area * 1e6 << ',' << r.report.total.max_pressure * 1e-6 << '\n';
      if (o.vtp.size()) last = r;
    }
  std::printf(
      "worst relative force error %.2e; wrote %s/layer.stl, sphere.stl (the two meshes), "
      "sphere_force.csv and pressure_map.vtp; plot: python3 apps/cli/plot_demo.py %s\n",
      worst, out.c_str(), out.c_str());
  // Bound from the refinement study in the tests (O(cell^2)): 2.5 mm / n cells.
  const double bound = quick ? 2e-2 : 5e-3;
  if (worst > bound) {
    std::fprintf(stderr, "demo: force error %.3g exceeds %.3g\n", worst, bound);
    return 1;
  }
  return 0;
}

#if defined(RAYCONTACT_HAVE_OPENSIM)
int cmd_joint_mechanics(Args& a) {
  const auto out = a.value("--out");
  const std::string contacts = a.value("--contacts").value_or("");
  const std::string frames = a.value("--frames").value_or("");
  const bool casting_only = a.flag("--casting-only"), quiet = a.flag("--quiet");
  auto model = a.positional();
  auto motion = a.positional();
  cli_jm::Outputs w;
  if (const auto settings = a.value("--settings")) {  // JAM's file; the command line overrides it
    const raycontact::opensim::JointMechanicsSettings js =
        raycontact::opensim::read_joint_mechanics_settings(*settings);
    w.settings = js;
    if (!model) model = js.model_file;
    if (!motion) motion = js.states_file;
    if (!out) w.out = js.results_directory;
    w.basename = js.results_file_basename;
  }
  if (!model || !motion)
    throw UsageError("joint-mechanics needs MODEL.osim and MOTION.sto|.mot (or --settings FILE)");
  if (out) w.out = *out;
  if (w.out.empty()) throw UsageError("joint-mechanics needs --out DIR (or a settings file's results_directory)");
  w.vtp = a.flag("--vtp"), w.no_vtp = a.flag("--no-vtp"), w.h5 = a.flag("--h5");
  w.ligaments = a.flag("--ligaments"), w.muscles = a.flag("--muscles");
  w.jam_labels = a.value("--jam-labels").value_or("2021");
  w.h5_model_group = a.value("--h5-model-group").value_or("");
  if (const auto layout = a.value("--vtp-layout")) {
    if (*layout != "ours" && *layout != "jam")
      throw UsageError("--vtp-layout: '" + *layout + "' is neither ours nor jam");
    w.jam_vtp = *layout == "jam";
    w.layout_given = true;
  }
  if (const auto g = a.value("--attached-geometry")) {
    w.attached_given = true;
    if (*g == "all") w.attached_geometry.all = true;
    else if (*g != "none") w.attached_geometry.names = cli_jm::split_commas(*g);
  }
  return cli_jm::run(*model, *motion, contacts, frames, w, casting_only, quiet,
                     a.flag("--strict"), a.value("--thickness-rule").value_or("jam"));
}
#endif

/// The options of `contact`, with their help (CLI11 parses, parse_contact interprets).
void declare_contact(CLI::App& c) {
  c.add_option("--casting", "casting mesh (STL, OBJ, VTP): rays are cast from its faces")->required();
  c.add_option("--target", "target mesh (STL, OBJ, VTP)")->required();
  c.add_option("--casting-bone", "casting bone mesh: thickness from rays to it (else uniform)");
  c.add_option("--target-bone", "target bone mesh: thickness from rays to it (else uniform)");
  c.add_option("--units", "units of the files and of unsuffixed lengths: m (default) or mm");
  c.add_option("--translate", "casting mesh position in the target frame")->expected(3)->type_name("X Y Z");
  c.add_option("--rotate-xyz",
               "degrees, body-fixed X-Y-Z (how OpenSim writes a frame's orientation, not a knee "
               "joint's coordinates: see --joint-zxy), applied before --translate")
      ->expected(3)->type_name("A B C");
  c.add_option("--pose",
               "4x4 row-major casting-to-target transform (translation in --units); refused "
               "unless the bottom row is 0 0 0 1 and the 3x3 block a rotation (det +1)")
      ->type_name("FILE");
  c.add_option("--joint-zxy",
               "OpenSim knee_r CustomJoint coordinates (Lenhart / JAM knee): Rz(-FLEX) Rx(ADD) "
               "Ry(ROT) in degrees, then TX TY TZ in the target frame")
      ->expected(6)->type_name("FLEX ADD ROT TX TY TZ");
  c.add_option("--frame", "frame of the reported force, moment, COP and --moment-point: target (default) or casting");
  c.add_option("--E", "Young's modulus of both layers (default 10MPa)")->type_name("PA");
  c.add_option("--nu", "Poisson's ratio of both layers (default 0.45)")->type_name("V");
  c.add_option("--thickness", "thickness of both layers (default 3mm)")->type_name("L");
  c.add_option("--casting-E", "the casting layer's Young's modulus")->type_name("PA");
  c.add_option("--target-E", "the target layer's Young's modulus")->type_name("PA");
  c.add_option("--casting-nu", "the casting layer's Poisson's ratio")->type_name("V");
  c.add_option("--target-nu", "the target layer's Poisson's ratio")->type_name("V");
  c.add_option("--casting-thickness", "the casting layer's thickness")->type_name("L");
  c.add_option("--target-thickness", "the target layer's thickness")->type_name("L");
  c.add_option("--law", "pressure law: log (Eq. 1, default) or linear");
  c.add_flag("--lumped", "h = h_c + h_t with averaged E, nu (default)");
  c.add_flag("--two-layer", "the two layers as springs in series");
  c.add_option("--min-proximity", "depth window, lower end (default -10mm)")->type_name("L");
  c.add_option("--max-proximity", "depth window, upper end (default 10mm)")->type_name("L");
  c.add_flag("--facing-only", "only target faces facing the casting face are hits");
  c.add_option("--regions", "two regions split by a plane (casting frame)")->type_name("plane:px,py,pz,nx,ny,nz");
  c.add_option("--moment-point", "moment reference point, in the --frame frame (default its origin)")
      ->expected(3)->type_name("X Y Z");
  c.add_option("--vtp", "pressure map (casting mesh in the target frame, per-face arrays)")->type_name("FILE");
  c.add_flag("--json", "print the summary as JSON");
  c.add_flag("--strict", "any warning (implausible units, flipped normals, depth beyond thickness) is an error: exit status 3");
  c.add_option("--threads", "worker threads (0 = all hardware threads)")->type_name("N");
  c.add_option("--tree",
               "wide (4-wide float-box tree, default, fastest), obb (the paper's binary OBB tree) "
               "or aabb (binary AABB tree): all give identical results");
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"raycontact: ray-cast OBB-tree cartilage contact (elastic foundation). Lengths "
               "accept suffixes (3mm, 0.003m), moduli too (10MPa). Output is SI (m, Pa, N).",
               "raycontact"};
  app.set_version_flag("--version", RAYCONTACT_VERSION);
  app.require_subcommand(1, 1);
  CLI::App* contact = app.add_subcommand("contact", "contact of a casting mesh against a target mesh at one pose: summary and pressure map");
  declare_contact(*contact);
  CLI::App* info = app.add_subcommand("mesh-info", "mesh diagnostics: size, density, edges, quality, warnings");
  info->add_option("FILE", "the mesh (STL, OBJ, VTP)")->required();
  info->add_option("--units", "units of the file: m (default) or mm");
  info->add_option("--against", "a second mesh: do the normals face each other?")->type_name("OTHER");
  info->add_flag("--json", "print the diagnostics as JSON");
  CLI::App* demo = app.add_subcommand("demo", "a sphere pressed into a layer against the closed form (writes layer.stl, sphere.stl, sphere_force.csv, pressure_map.vtp)");
  demo->add_option("--out", "output folder (default results)")->type_name("DIR");
  demo->add_flag("--quick", "a coarser mesh (CI)");
  CLI::App* jm = app.add_subcommand("joint-mechanics",
      "every Smith2018ArticularContactForce of an OpenSim model along a motion, OpenSim JAM's "
      "statistics and column names: DIR/joint_mechanics.sto and .csv (and .h5)");
  jm->add_option("MODEL", "the OpenSim model (.osim; default the settings file's model_file)");
  jm->add_option("MOTION", "the motion (.sto or .mot: coordinates by name or state path; default the settings file's states_file)");
  jm->add_option("--settings", "OpenSim JAM's JointMechanicsTool settings file: its model, states, "
                 "time range, resampling, filter, contacts, ligaments, muscles, .h5 and VTP "
                 "switches; the command line overrides it")
      ->type_name("FILE.xml");
  jm->add_option("--out", "output folder (default the settings file's results_directory)")->type_name("DIR");
  jm->add_option("--contacts", "only these contact forces (default all; none: ligaments or muscles only)")->type_name("A,B");
  jm->add_option("--frames", "motion rows, LAST inclusive (default all)")->type_name("FIRST:LAST[:STEP]");
  jm->add_flag("--casting-only", "skip the target meshes' side (half the work)");
  jm->add_flag("--vtp", "per-frame pressure maps DIR/vtp/*.vtp and DIR/joint_mechanics.pvd");
  jm->add_flag("--quiet", "no progress or summary");
  jm->add_option("--thickness-rule",
                 "variable thickness from the back mesh: jam (OpenSim JAM's rule, default) or "
                 "clamp (raycontact's: a miss takes the uniform thickness, bounds clamp)")
      ->type_name("RULE");
  jm->add_flag("--ligaments", "every Blankevoort1991Ligament's length, strain, strain rate and "
               "forces (JAM's ForceReporter columns, after the contacts')");
  jm->add_flag("--muscles", "every muscle's path length (and activation from a states file)");
  jm->add_flag("--h5", "DIR/joint_mechanics.h5 in JointMechanicsTool's layout (needs HDF5)");
  jm->add_option("--vtp-layout",
                 "ours (default: vtp/FORCE_MESH_NNNNN.vtp per contact side, a .pvd) or jam "
                 "(JAM's: BASE_contact_MESH_dynamic_ground_ground_N.vtp, every contact of a "
                 "mesh in one file, its arrays named as JAM's; ligament and muscle lines; the "
                 "default with --settings)")
      ->type_name("LAYOUT");
  jm->add_flag("--no-vtp", "no VTP files, whatever the settings file's write_vtp_files says");
  jm->add_option("--attached-geometry",
                 "with --vtp-layout jam: the attached Mesh geometry (bones) of these bodies or "
                 "frames per frame, all, or none (default: the settings file's "
                 "attached_geometry_bodies, else none)")
      ->type_name("BODIES");
  jm->add_option("--h5-model-group", "the .h5's model group (default the model's name, as JAM)")
      ->type_name("NAME");
  jm->add_option("--jam-labels",
                 "the release of JAM's column names: 2021 (FORCE.MESH.*, moments c x F, default) "
                 "or 2020 (FORCE.casting.*, casting side only, moments F x c: what JAM's 2020 "
                 "example scripts read)")
      ->type_name("YEAR");
  jm->add_flag("--strict", "any warning (unmatched columns, no inDegrees line, depth beyond thickness, ...) is an error: exit status 3");
  CLI::App* fs = app.add_subcommand("forsim",
      "OpenSim JAM's forward simulation (ForsimTool settings) on Simbody: DIR/BASENAME_states.sto "
      "and DIR/BASENAME_ForceReporter_forces.sto");
  fs->add_option("SETTINGS", "ForsimTool settings file (.xml)")->required();
  fs->add_option("--out", "output folder (default the settings file's results_directory)")->type_name("DIR");
  fs->add_option("--stop", "simulate to this time instead of the settings' stop time (s)")->type_name("T");
  fs->add_flag("--no-contact-cache", "each contact evaluation searches from the tree's root (the same answer, "
                                     "to time the temporal-coherence cache)");
  fs->add_option("--threads", "threads per contact evaluation (default 1; the same results for any count)")
      ->type_name("N");
  fs->add_flag("--quiet", "no summary");
  if (argc < 2) {
    std::fputs(app.help().c_str(), stdout);
    return 2;
  }
  if (const int status = raycontact::support::parse_command_line(app, argc, argv); status >= 0)
    return status;
  try {
    if (contact->parsed()) {
      Args a(*contact);
      return cmd_contact(a);
    }
    if (info->parsed()) {
      Args a(*info);
      return cmd_mesh_info(a);
    }
    if (demo->parsed()) {
      Args a(*demo);
      return cmd_demo(a);
    }
    if (fs->parsed()) {
#if defined(RAYCONTACT_HAVE_SIMBODY)
      Args a(*fs);
      const auto settings = a.positional();
      const std::string stop = a.value("--stop").value_or("");
      const double threads = parse_number("--threads", a.value("--threads").value_or("1"));
      if (!(threads >= 1 && threads <= 1024 && threads == std::floor(threads)))
        throw UsageError("--threads must be a whole number from 1 to 1024");
      return cli_forsim::run(*settings, a.value("--out").value_or(""), stop.empty() ? -1.0 : parse_number("--stop", stop),
                             a.flag("--quiet"), !a.flag("--no-contact-cache"),
                             unsigned(threads));
#else
      throw UsageError("forsim needs Simbody (Debian libsimbody-dev) and pugixml at build time");
#endif
    }
#if defined(RAYCONTACT_HAVE_OPENSIM)
    Args a(*jm);
    return cmd_joint_mechanics(a);
#else
    throw UsageError("joint-mechanics needs pugixml (Debian libpugixml-dev) at build time");
#endif
  } catch (const UsageError& e) {
    std::fprintf(stderr, "raycontact: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "raycontact: error: %s\n", e.what());
    return 1;
  }
}
