// raycontact-harness: the paper's mesh-density study (Sec. 2.6, Figures 6 and 7).
//
// At one pose (the casting body pushed along the joint's compressive axis until the contact force
// equals a target load, found at the finest density), both cartilage meshes are generated or
// remeshed at each density of a log-spaced sweep; for each level the harness reports the contact
// metrics and their error against the finest level, and times the CPU paths (sequential and
// parallel, cold and warm cache, the paper's binary OBB tree, a binary AABB tree, the default wide
// tree and the brute-force loop under a time cap). Output: harness.csv, harness.md and, through
// bench/plot_harness.py, the figures.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <raycontact/core/constants.hpp>
#include <raycontact/mesh/diagnostics.hpp>
#include <raycontact/query/box_census.hpp>
#include <raycontact/raycontact.hpp>
#include <raycontact/remeshing/remesh.hpp>
#include <raycontact/synthetic/synthetic_knee.hpp>

#include <CLI/CLI.hpp>
#include <raycontact/core/version.hpp>
#include <raycontact_support/command_line.hpp>
#include <raycontact_support/plot_script.hpp>
#include <raycontact_support/timing.hpp>
#include "../keep_freed_memory.hpp"
#if defined(RAYCONTACT_HAVE_CUDA)
#include <raycontact/cuda/device_pair.hpp>
#endif

using namespace raycontact;
using Clock = std::chrono::steady_clock;

namespace {

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

struct Options {
  std::string out = "results/harness";
  bool quick = false;
  std::string pair = "tf";  // tf: tibia on femur, pf: patella on femur
  bool real_knee = false;
  std::string knee_dir = RAYCONTACT_KNEE_DIR;
  std::string casting, target, casting_bone, target_bone;  // user files (override the knee)
  std::vector<double> densities;
  int levels = 0;
  double min_density = 0.02, max_density = 144;
  double body_mass = 61, bw_multiple = 2.5, load = 0;  // load (N) overrides body weights
  double youngs = 5e6, nu = 0.45;
  std::string law = "log";
  double brute_cap = 60;  // seconds per level
  double census_rays = 20000;
  unsigned threads = 0;
  bool plots = true;
  Vec3<double> axis{0, 0, 0};    // compressive axis in the target frame (default per pair)
  Vec3<double> offset{0, 0, 0};  // casting frame origin in the target frame at the model pose
  bool offset_given = false, axis_given = false;
};

[[noreturn]] void usage(const std::string& why) {
  std::cerr << "raycontact-harness: " << why << " (see --help)\n";
  std::exit(2);
}

std::vector<double> parse_list(const std::string& s) {
  std::vector<double> v;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) {
    char* end = nullptr;
    const double x = std::strtod(item.c_str(), &end);
    if (end == item.c_str() || *end != '\0' || !std::isfinite(x)) usage("not a number list: " + s);
    v.push_back(x);
  }
  return v;
}

Options parse(int argc, char** argv) {
  Options o;
  CLI::App app{"raycontact-harness: the paper's mesh-density study (Figures 6 and 7) at one pose. "
               "Densities in triangles/mm^2, lengths in metres. Defaults: the built-in synthetic "
               "knee, tibia on femur, 2.5 x body weight of a 61 kg subject, E = 5 MPa, nu = 0.45, "
               "log law (the paper).",
               "raycontact-harness"};
  app.set_version_flag("--version", RAYCONTACT_VERSION);
  std::string densities, offset, axis;
  app.add_flag("--quick", o.quick, "13 levels up to 20 tri/mm^2 (10 on a file or the real knee), brute force capped (CI)");
  app.add_option("--out", o.out, "output folder (default results/harness)")->type_name("DIR");
  app.add_option("--pair", o.pair, "tf (tibia on femur, default) or pf (patella on femur)");
  app.add_flag("--real-knee", o.real_knee, "the Lenhart 2015 knee, remeshed, instead of the synthetic one");
  app.add_option("--knee-dir", o.knee_dir, "folder of the real knee (default data/lenhart2015)")->type_name("DIR");
  app.add_option("--casting", o.casting, "casting mesh file (with --target)")->type_name("F");
  app.add_option("--target", o.target, "target mesh file (with --casting)")->type_name("F");
  app.add_option("--casting-bone", o.casting_bone, "casting bone mesh (thickness)")->type_name("F");
  app.add_option("--target-bone", o.target_bone, "target bone mesh (thickness)")->type_name("F");
  app.add_option("--offset", offset, "casting frame origin in the target frame at the model pose")->type_name("X,Y,Z");
  app.add_option("--axis", axis, "compressive axis in the target frame (default per pair)")->type_name("X,Y,Z");
  app.add_option("--densities", densities, "these densities instead of a sweep")->type_name("A,B,..");
  app.add_option("--levels", o.levels, "levels of the sweep (default 14)")->type_name("N");
  app.add_option("--min-density", o.min_density, "lowest density of the sweep (default 0.02)")->type_name("D");
  app.add_option("--max-density", o.max_density, "highest density of the sweep (default 144)")->type_name("D");
  app.add_option("--body-mass", o.body_mass, "subject mass (default 61)")->type_name("KG");
  app.add_option("--bw", o.bw_multiple, "load in body weights (default 2.5)")->type_name("X");
  app.add_option("--load", o.load, "load in N (overrides --bw)")->type_name("N");
  app.add_option("--E", o.youngs, "Young's modulus (default 5e6)")->type_name("PA");
  app.add_option("--nu", o.nu, "Poisson's ratio (default 0.45)")->type_name("V");
  app.add_option("--law", o.law, "log (default) or linear");
  app.add_option("--brute-cap", o.brute_cap, "seconds of brute force per level (default 60)")->type_name("S");
  app.add_option("--census-rays", o.census_rays, "rays of the box census (default 20000)")->type_name("N");
  app.add_option("--threads", o.threads, "threads of the par column (0: all)")->type_name("N");
  bool no_plots = false;
  app.add_flag("--no-plots", no_plots, "no plots");
  if (const int status = raycontact::support::parse_command_line(app, argc, argv); status >= 0)
    std::exit(status);
  o.plots = !no_plots;
  const bool levels_given = app.count("--levels") > 0, max_given = app.count("--max-density") > 0,
             cap_given = app.count("--brute-cap") > 0;
  auto vec = [&](const std::string& name, const std::string& text) {
    const auto v = parse_list(text);
    if (v.size() != 3) usage(name + " needs X,Y,Z");
    return Vec3<double>{v[0], v[1], v[2]};
  };
  if (!densities.empty()) o.densities = parse_list(densities);
  if (!offset.empty()) o.offset = vec("--offset", offset), o.offset_given = true;
  if (!axis.empty()) o.axis = vec("--axis", axis), o.axis_given = true;
  for (double x : {o.min_density, o.max_density, o.body_mass, o.bw_multiple, o.load, o.youngs, o.nu,
                   o.brute_cap, o.census_rays})
    if (!std::isfinite(x)) usage("options must be finite numbers");
  if (o.pair != "tf" && o.pair != "pf") usage("--pair must be tf or pf");
  try {
    (void)pressure_law_named(o.law);
  } catch (const Error& e) {
    usage(std::string("--") + e.what());
  }
  if (o.casting.empty() != o.target.empty()) usage("--casting and --target go together");
  if (o.quick) {
    if (!max_given) o.max_density = o.real_knee || !o.casting.empty() ? 10 : 20;
    if (!levels_given) o.levels = 12;
    if (!cap_given) o.brute_cap = 3;
    o.census_rays = std::min(o.census_rays, 5000.0);
  }
  if (o.levels == 0) o.levels = 14;
  if (o.densities.empty()) {
    if (o.levels < 2 || !(o.min_density > 0) || !(o.max_density > o.min_density))
      usage("need --levels >= 2 and 0 < min < max density");
    for (int k = 0; k < o.levels; ++k)
      o.densities.push_back(o.min_density *
                            std::pow(o.max_density / o.min_density, double(k) / (o.levels - 1)));
    if (2.6 > o.min_density && 2.6 < o.max_density)
      o.densities.push_back(2.6);  // the paper's converged density
  }
  std::sort(o.densities.begin(), o.densities.end());
  o.densities.erase(std::unique(o.densities.begin(), o.densities.end()), o.densities.end());
  for (double d : o.densities)
    if (!(d > 0) || d > 2000) usage("densities must be in (0, 2000] triangles/mm^2");
  if (!(o.body_mass > 0) || !(o.bw_multiple > 0) || o.load < 0)
    usage("load, body mass and multiple must be positive");
  if (!o.axis_given) o.axis = o.pair == "tf" ? Vec3<double>{0, 1, 0} : Vec3<double>{-1, 0, 0};
  if (!(norm(o.axis) > 0)) usage("--axis must not be zero");
  o.axis = normalized(o.axis);
  return o;
}

/// The meshes of one density level, ready for a contact pair.
struct LevelMeshes {
  TriangleMesh<double> casting, target;
  std::vector<double> casting_h, target_h;
  std::size_t thickness_missed = 0;
  MeshDiagnostics qc, qt;
  double prepare_s = 0;
};

/// Where meshes come from: the synthetic knee (generated at each density) or files (remeshed).
class Source {
 public:
  explicit Source(const Options& o) : o_(o) {
    if (!o.casting.empty()) {
      files_ = true;
      load(o.casting, o.target, o.casting_bone, o.target_bone);
      if (o.offset_given) offset_ = o.offset;
      name_ = o.casting + " on " + o.target;
    } else if (o.real_knee) {
      files_ = true;
      const std::string d = o.knee_dir + "/lenhart2015-R-";
      const std::string c = o.pair == "tf" ? "tibia" : "patella";
      if (!std::filesystem::exists(d + "femur-cartilage.stl"))
        throw Error("--real-knee: no Lenhart 2015 meshes in " + o.knee_dir + " (set --knee-dir)");
      load(d + c + "-cartilage.stl", d + "femur-cartilage.stl", d + c + "-bone.stl",
           d + "femur-bone.stl");
      if (o.pair == "pf") offset_ = {0.053, 0.005, 0.004};  // pf_r default pose (the data README)
      if (o.offset_given) offset_ = o.offset;
      name_ = std::string("real knee (Lenhart 2015), ") + (o.pair == "tf" ? "tibia" : "patella") +
              " on femur, remeshed";
    } else {
      name_ =
          std::string("synthetic knee, ") + (o.pair == "tf" ? "tibia" : "patella") + " on femur";
      if (o.pair == "pf") offset_ = make_synthetic_knee<double>(0.05).patella_origin;
      if (o.offset_given) offset_ = o.offset;
    }
  }
  const std::string& name() const { return name_; }
  Vec3<double> offset() const { return offset_; }

  LevelMeshes at(double density) const {
    const auto t0 = Clock::now();
    LevelMeshes m;
    if (!files_) {
      SyntheticKnee<double> k = make_synthetic_knee<double>(density);
      const bool tf = o_.pair == "tf";
      m.casting = tf ? std::move(k.tibia_cartilage) : std::move(k.patella_cartilage);
      m.target = std::move(k.femur_cartilage);
      // Thickness the paper's way: a ray from each face to its bone.
      const auto cb = build_wide(par, tf ? k.tibia_bone : k.patella_bone, BuildConfig{});
      const auto tb = build_wide(par, k.femur_bone, BuildConfig{});
      auto hc = compute_thickness(par, m.casting, cb), ht = compute_thickness(par, m.target, tb);
      m.casting_h = std::move(hc.thickness);
      m.target_h = std::move(ht.thickness);
      m.thickness_missed = hc.missed + ht.missed;
    } else {
      RemeshConfig rc;
      rc.density_per_mm2 = density;
      m.casting = remesh(casting_, rc);
      m.target = remesh(target_, rc);
      if (casting_bone_tree_) {
        auto h = compute_thickness(par, m.casting, *casting_bone_tree_);
        m.casting_h = std::move(h.thickness);
        m.thickness_missed += h.missed;
      }
      if (target_bone_tree_) {
        auto h = compute_thickness(par, m.target, *target_bone_tree_);
        m.target_h = std::move(h.thickness);
        m.thickness_missed += h.missed;
      }
    }
    m.qc = diagnose(m.casting);
    m.qt = diagnose(m.target);
    m.prepare_s = seconds_since(t0);
    return m;
  }

 private:
  void load(const std::string& c, const std::string& t, const std::string& cb,
            const std::string& tb) {
    casting_ = read_mesh<double>(c);
    target_ = read_mesh<double>(t);
    if (!cb.empty())
      casting_bone_tree_ =
          std::make_shared<WideTree<double>>(build_wide(par, read_mesh<double>(cb), BuildConfig{}));
    if (!tb.empty())
      target_bone_tree_ =
          std::make_shared<WideTree<double>>(build_wide(par, read_mesh<double>(tb), BuildConfig{}));
  }
  const Options& o_;
  bool files_ = false;
  std::string name_;
  Vec3<double> offset_{0, 0, 0};
  TriangleMesh<double> casting_, target_;
  std::shared_ptr<WideTree<double>> casting_bone_tree_, target_bone_tree_;
};

Layer<double> layer(const Options& o) {
  Layer<double> l;
  l.youngs_modulus = o.youngs;
  l.poissons_ratio = o.nu;
  l.thickness = 0.003;
  return l;
}

ContactConfig<double> contact_config(const Options& o) {
  ContactConfig<double> c;
  c.law = pressure_law_named(o.law);
  return c;
}

template <class TreeKind>
ContactPair<double, TreeKind> make_pair_for(const Options& o, const LevelMeshes& m) {
  return make_contact_pair<TreeKind>(seq, m.casting, m.target, layer(o), layer(o),
                                     contact_config(o), {m.casting_h, m.target_h, {}, 1});
}

Pose<double> pose_at(const Options& o, const Vec3<double>& offset, double delta) {
  Pose<double> p = Pose<double>::Identity();
  p.translation() = Eigen::Vector3d(offset.x + delta * o.axis.x, offset.y + delta * o.axis.y,
                                    offset.z + delta * o.axis.z);
  return p;
}

/// Median of repeated timings (ms): at least min_reps runs and until min_total_ms is spent.
double median_ms(const std::function<void()>& f, int min_reps, double min_total_ms) {
  return raycontact::support::time_runs(f, min_reps, min_total_ms).median;
}

double build_ms(const std::function<void()>& f, int reps) { return median_ms(f, reps, 0); }

struct Metrics {
  double force = 0, mean_p = 0, max_p = 0, area = 0;
  Vec3<double> cop{0, 0, 0};
  std::size_t faces = 0;
};

Metrics metrics(const ContactReport<double>& r, const Vec3<double>& axis) {
  Metrics m;
  m.force = -dot(r.total.force, axis);  // the compressive reaction on the casting body
  m.mean_p = r.total.mean_pressure_area_weighted;
  m.max_p = r.total.max_pressure;
  m.area = r.total.contact_area;
  m.cop = r.total.center_of_pressure;
  m.faces = r.total.contacting_faces;
  return m;
}

struct Row {
  double requested = 0;
  LevelMeshes meshes;  // counts and quality only (meshes freed after the level)
  Metrics m;
  double err_p = 0, err_area = 0, err_cop = 0;
  double build_wide = 0, build_obb = 0, build_aabb = 0;
  double seq_cold = 0, seq_warm = 0, par_cold = 0, obb = 0, aabb = 0;
  double wide_boxes = 0, obb_boxes = 0, aabb_boxes = 0, wide_tris = 0, obb_tris = 0, aabb_tris = 0;
  double obb_census_hit = 0, obb_census_fp = 0, aabb_census_hit = 0, aabb_census_fp = 0;
  std::size_t census_rays = 0;
  double brute = -1;
  std::string brute_status = "not run";
  double gpu = -1, gpu_build = -1;
  std::string gpu_status = "no CUDA back end in this build";
  std::size_t brute_mismatches = 0;
};

/// Brute force: every casting ray against every target face, with the same pressure kernel.
/// Stops (returns < 0) once `cap_s` is exceeded: its time is only ever measured.
double brute_force_ms(const ContactPair<double>& pair, const Pose<double>& pose,
                      const ContactFields<double>& reference, double cap_s,
                      std::size_t& mismatches) {
  const auto t0 = Clock::now();
  const detail::FaceKernelParams<double> k = detail::face_kernel_params(pair);
  const PoseRows<double> rows = pose_rows(pose);
  double psum = 0;
  mismatches = 0;
  for (std::size_t f = 0; f < pair.casting.face_count(); ++f) {
    if ((f & 31) == 0 && seconds_since(t0) > cap_s) return -1;
    if (!(pair.casting.areas()[f] > 0)) continue;
    const Ray<double> ray{rows.point(pair.casting.centroids()[f]),
                          rows.vector(pair.casting.normals()[f])};
    const RayHit<double> h = nearest_hit_brute_force(pair.target, ray, k.t_min, k.t_max);
    const detail::FaceContact<double> fc = detail::face_contact(h, k, std::uint32_t(f), false);
    psum += fc.pressure;
    if (fc.target_face != reference.target_face[f]) ++mismatches;
  }
  const double ms = seconds_since(t0) * 1e3;
  if (!std::isfinite(psum)) mismatches = pair.casting.face_count();
  return ms;
}

std::string machine_name() {
  std::ifstream in("/proc/cpuinfo");
  std::string line, model = "unknown CPU";
  while (std::getline(in, line))
    if (line.rfind("model name", 0) == 0) {
      model = line.substr(line.find(':') + 2);
      break;
    }
  return model + ", " + std::to_string(std::thread::hardware_concurrency()) + " hardware threads";
}

/// A number for CSV/markdown; "" for NaN/Inf and for the -1 of "not measured" times.
std::string fmt(double x, int prec = 4) {
  if (!std::isfinite(x)) return "";
  char b[64];
  std::snprintf(b, sizeof b, "%.*g", prec, x);
  return b;
}

}  // namespace

int main(int argc, char** argv) try {
  keep_freed_memory();
  const Options o = parse(argc, argv);
  std::filesystem::create_directories(o.out);
  const auto t_start = Clock::now();
  const Source src(o);
  const double load = o.load > 0 ? o.load : o.bw_multiple * o.body_mass * 9.81;
  const ParallelPolicy pol(o.threads);
  std::printf("raycontact-harness: %s, %zu densities %.3g..%.3g triangles/mm^2%s\n",
              src.name().c_str(), o.densities.size(), o.densities.front(), o.densities.back(),
              o.quick ? " (quick)" : "");
  std::printf("  machine: %s; parallel runs use %u threads\n", machine_name().c_str(),
              pol.thread_count());

  // 1. The pose: at the finest density, push the casting body along the axis until the
  //    compressive force equals the load (bracket, then Illinois regula falsi on the force).
  const double finest = o.densities.back();
  LevelMeshes fine = src.at(finest);
  auto fine_pair = make_pair_for<WideTree<double>>(o, fine);
  ContactFields<double> fields;
  auto force_at = [&](double delta) {
    return metrics(evaluate(pol, fine_pair, pose_at(o, src.offset(), delta), fields), o.axis)
               .force -
           load;
  };
  double a = 0, fa = force_at(a), b = 0, fb = fa;
  const double step = 2.5e-4;
  int guard = 0;
  if (fa < 0) {
    do b += step, fb = force_at(b);
    while (fb < 0 && ++guard < 80);
    a = b - step, fa = force_at(a);
  } else {
    do a -= step, fa = force_at(a);
    while (fa > 0 && ++guard < 80);
    b = a + step, fb = force_at(b);
  }
  if (fa > 0 || fb < 0)
    throw Error("could not bracket the target load along the compressive axis (20 mm searched)");
  double delta = b;
  int side = 0;
  for (int it = 0; it < 60; ++it) {
    delta = (a * fb - b * fa) / (fb - fa);
    const double fd = force_at(delta);
    if (std::abs(fd) < 1e-4 * load || b - a < 1e-9) break;
    if (fd < 0) {
      a = delta, fa = fd;
      if (side == -1) fb *= 0.5;
      side = -1;
    } else {
      b = delta, fb = fd;
      if (side == 1) fa *= 0.5;
      side = 1;
    }
  }
  const Pose<double> pose = pose_at(o, src.offset(), delta);
  const Metrics ref = metrics(evaluate(pol, fine_pair, pose, fields), o.axis);
  std::printf(
      "  pose: casting body moved %.4f mm along (%.3g, %.3g, %.3g): force %.1f N (target %.1f N = "
      "%.2f x %.0f kg x g)\n",
      delta * 1e3, o.axis.x, o.axis.y, o.axis.z, ref.force, load, load / (o.body_mass * 9.81),
      o.body_mass);
  fine_pair = {};  // the finest level's meshes are kept for its row of the sweep

  // 2. The sweep, coarse to fine.
  std::vector<Row> rows;
  bool brute_over_cap = false;
  // Progress estimate: a level's cost taken as proportional to density + 0.5 (fixed costs).
  double work_done = 0, work_total = 0;
  for (double d : o.densities) work_total += d + 0.5;
  const auto t_sweep = Clock::now();
  for (std::size_t li = 0; li < o.densities.size(); ++li) {
    const double dens = o.densities[li];
    Row row;
    row.requested = dens;
    LevelMeshes m = li + 1 == o.densities.size() ? std::move(fine) : src.at(dens);
    const int reps = o.quick ? 3 : 5;
    const double min_ms = o.quick ? 30 : 200;
    auto wide = make_pair_for<WideTree<double>>(o, m);
    auto obb = make_pair_for<Obb<double>>(o, m);
    auto aabb = make_pair_for<Aabb<double>>(o, m);
    row.build_wide = build_ms([&] { (void)build_wide(seq, m.target, BuildConfig{}); }, reps);
    row.build_obb = build_ms([&] { (void)build<Obb<double>>(seq, m.target, BuildConfig{}); }, reps);
    row.build_aabb =
        build_ms([&] { (void)build<Aabb<double>>(seq, m.target, BuildConfig{}); }, reps);

    ContactFields<double> f_wide, f_other;
    const ContactReport<double> rep = evaluate(seq, wide, pose, f_wide);
    row.m = metrics(rep, o.axis);
    // The three trees must agree face for face (one acceptance rule, one order).
    (void)evaluate(seq, obb, pose, f_other);
    if (f_other.target_face != f_wide.target_face)
      throw Error("OBB and wide trees disagree at density " + fmt(dens));
    (void)evaluate(seq, aabb, pose, f_other);
    if (f_other.target_face != f_wide.target_face)
      throw Error("AABB and wide trees disagree at density " + fmt(dens));
    QueryStats sw, so, sa;
    (void)evaluate(seq, wide, pose, f_other, nullptr, &sw);
    (void)evaluate(seq, obb, pose, f_other, nullptr, &so);
    (void)evaluate(seq, aabb, pose, f_other, nullptr, &sa);
    const double nrays = double(m.casting.face_count());
    row.wide_boxes = double(sw.boxes_tested) / nrays,
    row.wide_tris = double(sw.triangles_tested) / nrays;
    row.obb_boxes = double(so.boxes_tested) / nrays,
    row.obb_tris = double(so.triangles_tested) / nrays;
    row.aabb_boxes = double(sa.boxes_tested) / nrays,
    row.aabb_tris = double(sa.triangles_tested) / nrays;

    row.seq_cold = median_ms([&] { (void)evaluate(seq, wide, pose, f_other); }, reps, min_ms);
    row.par_cold = median_ms([&] { (void)evaluate(pol, wide, pose, f_other); }, reps, min_ms);
    if (f_other.target_face != f_wide.target_face)
      throw Error("parallel and sequential hits differ at density " + fmt(dens));
    row.obb = median_ms([&] { (void)evaluate(seq, obb, pose, f_other); }, reps, min_ms);
    row.aabb = median_ms([&] { (void)evaluate(seq, aabb, pose, f_other); }, reps, min_ms);
    {  // warm: alternate between the pose and a step of 0.05 mm / 0.1 deg, each seeded by the last
      Pose<double> p2 = pose;
      p2.translate(Eigen::Vector3d(5e-5, 0, 0));
      p2.rotate(Eigen::AngleAxisd(0.1 * raycontact::pi<double> / 180,
                                  Eigen::Vector3d(o.axis.x, o.axis.y, o.axis.z)));
      ContactCache cache;
      (void)evaluate(seq, wide, pose, f_other, &cache);
      int flip = 0;
      row.seq_warm =
          median_ms([&] { (void)evaluate(seq, wide, (flip++ & 1) ? pose : p2, f_other, &cache); },
                    reps, min_ms);
    }
    {  // census on up to census_rays casting faces, evenly spread
      const std::size_t n = m.casting.face_count();
      const std::size_t stride =
          std::max<std::size_t>(1, std::size_t(double(n) / std::max(1.0, o.census_rays)));
      const detail::FaceKernelParams<double> k = detail::face_kernel_params(wide);
      BoxCensus co, ca;
      const PoseRows<double> placed = pose_rows(pose);
      for (std::size_t f = 0; f < n; f += stride) {
        const Ray<double> ray{placed.point(m.casting.centroids()[f]),
                              placed.vector(m.casting.normals()[f])};
        co += box_census(obb.target_tree.view(), ray, k.t_min, k.t_max);
        ca += box_census(aabb.target_tree.view(), ray, k.t_min, k.t_max);
        ++row.census_rays;
      }
      const double cr = double(std::max<std::size_t>(1, row.census_rays));
      row.obb_census_hit = double(co.boxes_hit) / cr,
      row.obb_census_fp = double(co.false_positives) / cr;
      row.aabb_census_hit = double(ca.boxes_hit) / cr,
      row.aabb_census_fp = double(ca.false_positives) / cr;
    }
#if defined(RAYCONTACT_HAVE_CUDA)
    if (cuda::device_available()) {
      // One pose end to end as the paper timed it: pose up, kernels, summaries down.
      static cuda::Stream stream;  // one stream for every density
      const cuda::Policy policy{stream};
      cuda::DevicePair<double> dev(policy, wide);
      row.gpu_build = dev.tree_info().build_ms;
      ContactFields<double> fg;
      (void)cuda::evaluate(policy, dev, pose, &fg, false);
      if (fg.target_face != f_wide.target_face)
        throw Error("GPU and CPU hit faces differ at density " + fmt(dens));
      row.gpu = median_ms([&] { (void)cuda::evaluate(policy, dev, pose, nullptr, false); }, 10, min_ms);
      row.gpu_status = "ok, " + cuda::device_name();
    } else {
      row.gpu_status = "no CUDA device: " + cuda::device_name();
    }
#endif
    if (brute_over_cap) {
      row.brute_status = "skipped (a coarser level exceeded the cap)";
    } else {
      row.brute = brute_force_ms(wide, pose, f_wide, o.brute_cap, row.brute_mismatches);
      if (row.brute < 0) {
        row.brute_status = "exceeded cap of " + fmt(o.brute_cap) + " s";
        brute_over_cap = true;
      } else if (row.brute_mismatches) {
        throw Error("brute force and tree disagree on " + std::to_string(row.brute_mismatches) +
                    " faces at density " + fmt(dens));
      } else {
        row.brute_status = "ok";
      }
    }
    m.casting = {};
    m.target = {};
    m.casting_h.clear();
    m.target_h.clear();
    row.meshes = std::move(m);
    rows.push_back(std::move(row));
    work_done += dens + 0.5;
    const double el = seconds_since(t_start), sweep_el = seconds_since(t_sweep);
    const Row& r = rows.back();
    std::printf(
        "[%2zu/%zu] %8.3f tri/mm^2 (reached %.3f / %.3f): %7zu x %7zu faces | F %7.1f N, mean %.3f "
        "MPa, area %7.1f mm^2 "
        "| seq %.3g ms, par %.3g, warm %.3g, OBB %.3g, AABB %.3g, brute %s | %.0f s elapsed, ~%.0f "
        "s left\n",
        li + 1, o.densities.size(), dens, r.meshes.qc.density_per_mm2, r.meshes.qt.density_per_mm2,
        r.meshes.qc.faces, r.meshes.qt.faces, r.m.force, r.m.mean_p * 1e-6, r.m.area * 1e6,
        r.seq_cold, r.par_cold, r.seq_warm, r.obb, r.aabb,
        r.brute >= 0 ? (fmt(r.brute) + " ms").c_str() : r.brute_status.c_str(), el,
        sweep_el * (work_total - work_done) / std::max(work_done, 1e-9));
    std::fflush(stdout);
  }

  // 3. Errors against the finest level and the converged density.
  const Row& fin = rows.back();
  const double patch =
      std::sqrt(std::max(fin.m.area, 1e-12));  // COP error relative to the patch size
  for (Row& r : rows) {
    r.err_p = std::abs(r.m.mean_p - fin.m.mean_p) / std::max(fin.m.mean_p, 1e-30);
    r.err_area = std::abs(r.m.area - fin.m.area) / std::max(fin.m.area, 1e-30);
    r.err_cop = r.m.faces ? norm(r.m.cop - fin.m.cop) / patch : 1.0;
  }
  double converged = -1;
  for (std::size_t i = rows.size(); i-- > 0;) {
    const Row& r = rows[i];
    if (std::max({r.err_p, r.err_area, r.err_cop}) <= 0.01)
      converged = r.requested;
    else
      break;
  }
  const Row* at26 = nullptr;
  for (const Row& r : rows)
    if (!at26 || std::abs(std::log(r.requested / 2.6)) < std::abs(std::log(at26->requested / 2.6)))
      at26 = &r;

  // 4. CSV and markdown.
  {
    std::ofstream csv(o.out + "/harness.csv");
    csv << "density_requested,casting_faces,target_faces,casting_density,target_density,casting_q_"
           "p05,target_q_p05,"
           "casting_edge_cv,target_edge_cv,thickness_missed,contacting_faces,force_N,mean_pressure_"
           "MPa,max_pressure_MPa,"
           "contact_area_mm2,cop_x_mm,cop_y_mm,cop_z_mm,err_mean_pressure,err_area,err_cop,build_"
           "wide_ms,build_obb_ms,"
           "build_aabb_ms,seq_cold_ms,seq_warm_ms,par_cold_ms,par_threads,obb_ms,aabb_ms,wide_"
           "boxes_per_ray,obb_boxes_per_ray,"
           "aabb_boxes_per_ray,wide_tris_per_ray,obb_tris_per_ray,aabb_tris_per_ray,census_rays,"
           "obb_census_boxes_hit,"
           "obb_census_false_positives,aabb_census_boxes_hit,aabb_census_false_positives,brute_ms,"
           "brute_status,gpu_ms,gpu_status,"
           "gpu_build_ms\n";
    for (const Row& r : rows) {
      csv << fmt(r.requested, 6) << ',' << r.meshes.qc.faces << ',' << r.meshes.qt.faces << ','
          << fmt(r.meshes.qc.density_per_mm2, 6) << ',' << fmt(r.meshes.qt.density_per_mm2, 6)
          << ',' << fmt(r.meshes.qc.q_p05) << ',' << fmt(r.meshes.qt.q_p05) << ','
          << fmt(r.meshes.qc.edge_cv) << ',' << fmt(r.meshes.qt.edge_cv) << ','
          << r.meshes.thickness_missed << ',' << r.m.faces << ',' << fmt(r.m.force, 7) << ','
          << fmt(r.m.mean_p * 1e-6, 7) << ',' << fmt(r.m.max_p * 1e-6, 7) << ','
          << fmt(r.m.area * 1e6, 7) << ',' << fmt(r.m.cop.x * 1e3, 7) << ','
          << fmt(r.m.cop.y * 1e3, 7) << ',' << fmt(r.m.cop.z * 1e3, 7) << ',' << fmt(r.err_p) << ','
          << fmt(r.err_area) << ',' << fmt(r.err_cop) << ',' << fmt(r.build_wide) << ','
          << fmt(r.build_obb) << ',' << fmt(r.build_aabb) << ',' << fmt(r.seq_cold) << ','
          << fmt(r.seq_warm) << ',' << fmt(r.par_cold) << ',' << pol.thread_count() << ','
          << fmt(r.obb) << ',' << fmt(r.aabb) << ',' << fmt(r.wide_boxes) << ',' << fmt(r.obb_boxes)
          << ',' << fmt(r.aabb_boxes) << ',' << fmt(r.wide_tris) << ',' << fmt(r.obb_tris) << ','
          << fmt(r.aabb_tris) << ',' << r.census_rays << ',' << fmt(r.obb_census_hit) << ','
          << fmt(r.obb_census_fp) << ',' << fmt(r.aabb_census_hit) << ',' << fmt(r.aabb_census_fp)
          << ',' << (r.brute >= 0 ? fmt(r.brute) : "") << ',' << r.brute_status << ','
          << (r.gpu >= 0 ? fmt(r.gpu) : "") << ",\"" << r.gpu_status << "\","
          << (r.gpu_build >= 0 ? fmt(r.gpu_build) : "") << '\n';
    }
  }
  {
    std::ofstream md(o.out + "/harness.md");
    md << "# Mesh-density study (raycontact-harness" << (o.quick ? " --quick" : "") << ")\n\n"
       << "- geometry: " << src.name() << "\n- machine: " << machine_name()
       << "; parallel: " << pol.thread_count() << " threads\n"
       << "- pose: casting body moved " << fmt(delta * 1e3)
       << " mm along the compressive axis; force " << fmt(ref.force) << " N ("
       << fmt(load / (o.body_mass * 9.81), 3) << " x body weight of " << fmt(o.body_mass, 3)
       << " kg) at the finest density\n"
       << "- contact: " << (pressure_law_named(o.law) == PressureLaw::logarithmic ? "logarithmic law (Eq. 1)" : "linear law")
       << ", E = " << fmt(o.youngs * 1e-6) << " MPa, nu = " << fmt(o.nu)
       << ", lumped layers, thickness by bone rays, window +-10 mm\n"
       << "- converged density (mean pressure, area and COP within 1 % of the finest level, and "
          "stay so): "
       << (converged > 0 ? fmt(converged) + " triangles/mm^2" : std::string("not reached"))
       << " (paper: 2.6)\n"
       << "- COP error: distance to the finest level's COP divided by sqrt(contact area) at the "
          "finest level ("
       << fmt(patch * 1e3) << " mm)\n";
    if (at26 && at26->brute > 0)
      md << "- at " << fmt(at26->requested) << " triangles/mm^2: brute force " << fmt(at26->brute)
         << " ms vs sequential wide tree " << fmt(at26->seq_cold)
         << " ms = " << fmt(at26->brute / at26->seq_cold) << "x, vs the paper's OBB tree "
         << fmt(at26->obb) << " ms = " << fmt(at26->brute / at26->obb) << "x (paper: > 1000x)\n";
    md << "- GPU: " << rows.back().gpu_status
       << " (times per pose include the pose upload and the summaries' download); "
       << "times exclude tree builds (reported separately in the CSV)\n\n"
       << "| tri/mm^2 | casting faces | target faces | mean p (MPa) | area (mm^2) | err p | err "
          "area | err COP | seq (ms) | "
          "par (ms) | warm (ms) | OBB (ms) | AABB (ms) | brute (ms) | brute / seq | OBB / seq | "
          "FP/ray OBB | FP/ray AABB | GPU (ms) | seq / GPU |\n"
       << "|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|--"
          "-:|---:|---:|\n";
    for (const Row& r : rows) {
      md << "| " << fmt(r.requested, 3) << " | " << r.meshes.qc.faces << " | " << r.meshes.qt.faces
         << " | " << fmt(r.m.mean_p * 1e-6) << " | " << fmt(r.m.area * 1e6) << " | "
         << fmt(100 * r.err_p, 2) << " % | " << fmt(100 * r.err_area, 2) << " % | "
         << fmt(100 * r.err_cop, 2) << " % | " << fmt(r.seq_cold, 3) << " | " << fmt(r.par_cold, 3)
         << " | " << fmt(r.seq_warm, 3) << " | " << fmt(r.obb, 3) << " | " << fmt(r.aabb, 3)
         << " | " << (r.brute > 0 ? fmt(r.brute, 3) : r.brute_status) << " | "
         << (r.brute > 0 ? fmt(r.brute / r.seq_cold, 3) + "x" : "") << " | "
         << fmt(r.obb / r.seq_cold, 3) << "x | " << fmt(r.obb_census_fp, 3) << " | "
         << fmt(r.aabb_census_fp, 3) << " | " << (r.gpu > 0 ? fmt(r.gpu, 3) : "") << " | "
         << (r.gpu > 0 ? fmt(r.seq_cold / r.gpu, 3) + "x" : "") << " |\n";
    }
  }
  {
    std::ofstream sm(o.out + "/summary.csv");
    sm << "key,value\n"
       << "geometry,\"" << src.name() << "\"\nmachine,\"" << machine_name() << "\"\nmode,"
       << (o.quick ? "quick" : "full") << "\n"
       << "load_N," << fmt(load, 7) << "\nforce_at_finest_N," << fmt(ref.force, 7)
       << "\ndisplacement_mm," << fmt(delta * 1e3, 7) << "\n"
       << "converged_density," << (converged > 0 ? fmt(converged, 6) : "") << "\n"
       << "density_near_2.6," << (at26 ? fmt(at26->requested, 6) : "") << "\n"
       << "brute_over_seq_near_2.6,"
       << (at26 && at26->brute > 0 ? fmt(at26->brute / at26->seq_cold) : "") << "\n"
       << "brute_over_obb_near_2.6,"
       << (at26 && at26->brute > 0 ? fmt(at26->brute / at26->obb) : "") << "\n"
       << "seq_ms_at_finest," << fmt(fin.seq_cold) << "\npar_ms_at_finest," << fmt(fin.par_cold)
       << "\nobb_ms_at_finest," << fmt(fin.obb) << "\n";
  }
  std::printf(
      "converged density: %s triangles/mm^2 (paper: 2.6); wrote %s/harness.csv and harness.md "
      "(%.0f s)\n",
      converged > 0 ? fmt(converged).c_str() : "not reached", o.out.c_str(),
      seconds_since(t_start));

  // 5. Figures (Python + matplotlib).
  if (o.plots) {
    std::fflush(stdout);
    const std::string problem = raycontact::support::run_plot_script(RAYCONTACT_PLOT_SCRIPT, o.out);
    if (!problem.empty()) std::printf("figures not written: %s\n", problem.c_str());
  }
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "raycontact-harness: error: %s\n", e.what());
  return 1;
}
