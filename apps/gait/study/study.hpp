#pragma once
/// Studies of the gait cycle: a base knee and a manifest of varied parameters (manifest.hpp),
/// sampled once into a variants table at plan time; each variant is one cycle on a copy of the
/// base model with its values applied, written atomically into STUDY/runs/I/; collect joins the
/// runs into one table, long-format curves, bands and a rank-correlation sensitivity table.
/// A variant's result depends only on the base knee and its row of the table (no state is
/// carried between variants), so it is bit-identical alone, in a chunk, locally or on a cluster.
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "../output.hpp"
#include "../synthetic_model.hpp"
#include "lockstep.hpp"
#include "manifest.hpp"
#ifdef RAYCONTACT_GAIT_OSIM
#include "../opensim_model.hpp"
#endif

namespace gait::study {

namespace fs = std::filesystem;

/// The base knee of a study and where its frames come from.
struct Base {
  std::shared_ptr<const Model> model;
  std::function<GaitFrame(double)> frame;  // the base model's frame at % cycle
};

inline Base make_base(const Manifest& m) {
  Base b;
  if (m.model == "synthetic") {
    auto model = std::make_shared<const Model>(make_synthetic_model(m.density));
    b.model = model;
    b.frame = [model](double pc) { return normative_frame(pc, *model); };
    return b;
  }
#ifdef RAYCONTACT_GAIT_OSIM
  const std::string dir = m.data.empty() ? std::string(RAYCONTACT_KNEE_DIR) : m.data;
  auto leg = std::make_shared<const Leg>(dir + "/lenhart2015.osim");
  auto model = std::make_shared<const Model>(make_lenhart_model(*leg));
  auto measured = std::make_shared<const MeasuredGait>(read_measured_gait(dir, leg));
  b.model = model;
  // The demands come from the base model: the inverse dynamics was computed with its ligaments.
  b.frame = [measured, model](double pc) { return measured_frame(*measured, *model, pc); };
  return b;
#else
  throw raycontact::Error(m.path + ": model = \"real\" needs the gait built with pugixml");
#endif
}

/// Indices of what a parameter addresses: ligaments, muscles, contact pairs (0 TF, 1 PF), or {0}
/// for the load.
inline std::vector<std::size_t> matched(const Model& model, const Parameter& p) {
  std::vector<std::size_t> out;
  switch (p.target) {
    case Target::ligament:
      for (std::size_t i = 0; i < model.ligaments.size(); ++i)
        if (glob_match(p.match, model.ligaments[i].name)) out.push_back(i);
      break;
    case Target::muscle:
      for (std::size_t i = 0; i < model.muscles.size(); ++i)
        if (glob_match(p.match, model.muscles[i].name)) out.push_back(i);
      break;
    case Target::cartilage:
      if (glob_match(p.match, "tf")) out.push_back(0);
      if (glob_match(p.match, "pf")) out.push_back(1);
      break;
    case Target::load:
      out.push_back(0);
      break;
  }
  return out;
}

/// Each matched ligament's strain at the model pose (for the reference-strain offset).
inline double reference_strain(const Model& model, std::size_t ligament) {
  const Ligament& l = model.ligaments[ligament];
  return line_length(model, model.default_posture, Coordinates{}, l.path) / l.law.slack_length - 1;
}

/// Throws Error("MANIFEST:LINE: ...") for a pattern matching nothing or a sampled value that the
/// model cannot take (a scale <= 0; an offset that makes a slack length negative or infinite).
inline void check_against_model(const Manifest& m, const Model& model,
                                const std::vector<std::vector<double>>& values) {
  for (std::size_t j = 0; j < m.parameters.size(); ++j) {
    const Parameter& p = m.parameters[j];
    const std::vector<std::size_t> idx = matched(model, p);
    if (idx.empty())
      detail::fail_at(m.path, p.line,
                      "match '" + p.match + "' matches no " + target_name(p.target) + " of the " +
                          model.name + (p.target == Target::cartilage ? " (tf, pf)" : ""));
    double min_strain = INFINITY;
    if (p.property == Property::reference_strain_offset)
      for (std::size_t i : idx) min_strain = std::min(min_strain, reference_strain(model, i));
    for (std::size_t v = 0; v < values.size(); ++v) {
      const double x = values[v][j];
      const bool scale = kProperties[int(p.property)].scale;
      if (!std::isfinite(x) || (scale && !(x > 0)) || (!scale && !(1 + min_strain + x > 1e-3))) {
        char buf[200];
        std::snprintf(buf, sizeof buf, "variant %zu: %s = %.6g %s", v, p.name.c_str(), x,
                      scale ? "would make a stiffness, force, modulus or thickness <= 0"
                            : "would put a ligament's slack length beyond its length / 0.001");
        detail::fail_at(m.path, p.line, buf);
      }
    }
  }
}

/// A copy of the base model with one variant's values applied; `load_scale` gets the product of
/// the load parameters (1 without any).
inline Model apply(const Model& base, const Manifest& m, const std::vector<double>& values,
                   double& load_scale) {
  Model out = base;
  load_scale = 1;
  for (std::size_t j = 0; j < m.parameters.size(); ++j) {
    const Parameter& p = m.parameters[j];
    const double x = values[j];
    for (std::size_t i : matched(base, p)) switch (p.property) {
        case Property::stiffness_scale:
          out.ligaments[i].law.stiffness *= x;
          break;
        case Property::reference_strain_offset: {
          const double e = reference_strain(out, i);
          out.ligaments[i].law.slack_length *= (1 + e) / (1 + e + x);
          break;
        }
        case Property::max_force_scale:
          out.muscles[i].max_force *= x;
          break;
        case Property::modulus_scale:
        case Property::thickness_scale: {
          raycontact::ContactPair<double>& pair = i == 0 ? out.tf_pair : out.pf_pair;
          for (raycontact::Layer<double>* l : {&pair.casting_layer, &pair.target_layer})
            (p.property == Property::modulus_scale ? l->youngs_modulus : l->thickness) *= x;
          if (p.property == Property::thickness_scale) {
            for (double& h : pair.casting_thickness) h *= x;
            for (double& h : pair.target_thickness) h *= x;
          }
          break;
        }
        case Property::load_scale:
          load_scale *= x;
          break;
      }
  }
  return out;
}

/// The variants table: one row per variant, every sampled value (%.17g: parsed back exactly).
struct Variants {
  std::vector<std::string> names;
  std::vector<std::vector<double>> values;
};

inline std::string format17(double x) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", x);
  return b;
}

/// A file's bytes ("" when it cannot be read).
inline std::string file_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

inline void write_variants(const std::string& path, const Variants& v) {
  std::ofstream out(path);
  out << "variant";
  for (const auto& n : v.names) out << ',' << n;
  out << '\n';
  for (std::size_t i = 0; i < v.values.size(); ++i) {
    out << i;
    for (double x : v.values[i]) out << ',' << format17(x);
    out << '\n';
  }
  if (!out) throw raycontact::Error(path + ": write failed");
}

inline std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> f;
  std::stringstream s(line);
  std::string x;
  while (std::getline(s, x, ',')) f.push_back(x);
  return f;
}

inline Variants read_variants(const std::string& path, const Manifest& m) {
  std::ifstream in(path);
  if (!in) throw raycontact::Error(path + ": cannot open (run `raycontact-gait study plan` first)");
  Variants v;
  std::string line;
  std::getline(in, line);
  const std::vector<std::string> head = split_csv(line);
  if (head.empty() || head[0] != "variant" || head.size() != m.parameters.size() + 1)
    throw raycontact::Error(path + ": header does not match the study's manifest");
  v.names.assign(head.begin() + 1, head.end());
  for (int row = 2; std::getline(in, line); ++row) {
    const std::vector<std::string> f = split_csv(line);
    if (f.size() != head.size() || f[0] != std::to_string(v.values.size()))
      throw raycontact::Error(path + ":" + std::to_string(row) + ": malformed row");
    std::vector<double> x;
    for (std::size_t k = 1; k < f.size(); ++k) {
      char* end = nullptr;
      x.push_back(std::strtod(f[k].c_str(), &end));
      if (end == f[k].c_str() || *end || !std::isfinite(x.back()))
        throw raycontact::Error(path + ":" + std::to_string(row) + ": not a finite number");
    }
    v.values.push_back(std::move(x));
  }
  if (int(v.values.size()) != m.samples)
    throw raycontact::Error(path + ": " + std::to_string(v.values.size()) +
                            " variants, the manifest says " + std::to_string(m.samples));
  return v;
}

/// A study folder: its manifest copy and variants.
struct Study {
  std::string dir;
  Manifest manifest;
  Variants variants;
};

inline Study open_study(const std::string& dir) {
  Study s;
  s.dir = dir;
  s.manifest = read_manifest(dir + "/manifest.toml");
  s.variants = read_variants(dir + "/variants.csv", s.manifest);
  return s;
}

/// Minutes as Slurm's HH:MM.
inline std::string hhmm(int minutes) {
  char b[16];
  std::snprintf(b, sizeof b, "%02d:%02d", minutes / 60, minutes % 60);
  return b;
}

/// `raycontact-gait study plan`: checks the manifest against the base model, samples, and writes
/// DIR/manifest.toml, DIR/variants.csv, DIR/slurm.sbatch (an array of ceil(N / chunk) tasks,
/// at most `throttle` at once) and DIR/study.condor (HTCondor, one job per variant).
inline Study plan(const std::string& manifest_path, const std::string& dir, const std::string& gait,
                  int chunk = 1, int throttle = 0) {
  Study s;
  s.dir = fs::absolute(dir).lexically_normal().string();
  s.manifest = read_manifest(manifest_path);
  const Manifest& m = s.manifest;
  std::vector<Distribution> dist;
  for (const Parameter& p : m.parameters) {
    s.variants.names.push_back(p.name);
    dist.push_back(p.distribution);
  }
  s.variants.values = sample(dist, m.samples, m.seed, m.sampling);
  const Base base = make_base(m);
  check_against_model(m, *base.model, s.variants.values);
  if (chunk < 1) throw raycontact::Error("--chunk must be >= 1");
  // Planning again into a study folder is allowed only for the same variants and base knee: its
  // results would otherwise be taken for the new study's.
  if (fs::exists(s.dir + "/variants.csv")) {
    const std::string mine = s.dir + "/.variants.new";
    write_variants(mine, s.variants);
    const bool same = file_text(mine) == file_text(s.dir + "/variants.csv");
    const Manifest old = read_manifest(s.dir + "/manifest.toml");
    fs::remove(mine);
    if (!same || old.model != m.model || old.density != m.density || old.frames != m.frames ||
        old.data != m.data)
      throw raycontact::Error(s.dir +
                              ": already holds another study (other variants, knee or frames); "
                              "remove it or plan into another folder");
  }
  fs::create_directories(s.dir + "/runs");
  fs::create_directories(s.dir + "/logs");
  fs::copy_file(manifest_path, s.dir + "/manifest.toml", fs::copy_options::overwrite_existing);
  write_variants(s.dir + "/variants.csv", s.variants);
  const int tasks = (m.samples + chunk - 1) / chunk;
  const std::string exe = fs::absolute(gait).string();
  {
    std::ofstream o(s.dir + "/slurm.sbatch");
    o << "#!/bin/bash\n"
      << "# " << m.samples << " variants of " << m.path << " in " << tasks << " tasks of " << chunk
      << "; submit with: sbatch " << s.dir << "/slurm.sbatch\n"
      << "#SBATCH --job-name=gait-study\n"
      << "#SBATCH --array=0-" << tasks - 1 << (throttle > 0 ? "%" + std::to_string(throttle) : "")
      << "\n#SBATCH --ntasks=1\n#SBATCH --cpus-per-task=1\n#SBATCH --mem=1G\n"
      << "#SBATCH --time=" << hhmm(2 * chunk + 3) << ":00\n"
      << "#SBATCH --requeue\n#SBATCH --output=" << s.dir << "/logs/%A_%a.out\n"
      << "exec " << exe << " study run " << s.dir << " --chunk " << chunk << "\n";
  }
  {
    std::ofstream o(s.dir + "/study.condor");
    o << "# HTCondor: condor_submit " << s.dir << "/study.condor (one job per variant)\n"
      << "universe = vanilla\nexecutable = " << exe << "\narguments = study run " << s.dir
      << " --index $(Process)\nrequest_cpus = 1\nrequest_memory = 1GB\n"
      << "output = " << s.dir << "/logs/condor_$(Process).out\nerror = " << s.dir
      << "/logs/condor_$(Process).err\nlog = " << s.dir << "/logs/condor.log\n"
      << "queue " << m.samples << "\n";
  }
  return s;
}

/// What one variant's run reports (its row of the collected table, after its inputs).
inline const char* kOutputs[] = {
    "tf_peak1_bw", "tf_peak1_percent", "tf_peak2_bw",       "tf_peak2_percent",  "medial_share",
    "pf_peak_bw",  "pf_peak_percent",  "medial_mean_MPa_1", "medial_mean_MPa_2", "tf_max_MPa",
    "pf_max_MPa",  "frames_converged", "iterations"};
inline const char* kCurveColumns =
    "percent_cycle,tf_force_bw,tf_medial_bw,tf_lateral_bw,medial_share,pf_force_bw,tf_max_MPa,"
    "pf_max_MPa";

inline std::string format9(double x) {
  char b[40];
  std::snprintf(b, sizeof b, "%.9g", x);
  return b;
}

/// A variant ready to run: the base model with its values applied, and its load scale.
struct PreparedVariant {
  std::size_t index = 0;
  Model model;
  double load_scale = 1;
  std::string error;  // set when its values could not be applied
};

inline PreparedVariant prepare(const Study& s, const Base& base, std::size_t i) {
  PreparedVariant p;
  p.index = i;
  try {
    p.model = apply(*base.model, s.manifest, s.variants.values.at(i), p.load_scale);
  } catch (const std::exception& e) {
    p.error = e.what();
  }
  return p;
}

/// Runs a prepared variant into DIR/runs/i (a temporary folder renamed into place): gait.csv,
/// curve.csv, result.csv (status ok or not_converged), or error.txt. Contact through `backend`
/// when given (Lockstep), else the model's own pairs. Returns true when every frame converged.
inline bool run_variant(const Study& s, const Base& base, const PreparedVariant& pv,
                        ContactBackend* backend = nullptr,
                        const std::function<void()>& cycle_done = {}) {
  struct Once {  // cycle_done exactly once: after the cycle, or when it failed
    const std::function<void()>& f;
    bool called = false;
    void operator()() {
      if (!called && f) called = true, f();
    }
    ~Once() { (*this)(); }
  } done{cycle_done};
  const std::size_t i = pv.index;
  const std::string final_dir = s.dir + "/runs/" + std::to_string(i);
  const std::string tmp = s.dir + "/runs/.tmp-" + std::to_string(i) + "-" +
                          std::to_string(getpid()) + "-" +
                          std::to_string(std::hash<std::thread::id>{}(std::this_thread::get_id()));
  fs::remove_all(tmp);
  fs::create_directories(tmp);
  bool ok = false;
  try {
    if (!pv.error.empty()) throw raycontact::Error(pv.error);
    const Model& model = pv.model;
    const double load_scale = pv.load_scale;
    CycleSettings cs;
    cs.frames = s.manifest.frames;
    cs.progress = false;
    cs.backend = backend;
    cs.source = [&base, load_scale](double pc) {
      GaitFrame f = base.frame(pc);
      f.load.generalized *= load_scale;
      f.load.wrench *= load_scale;
      for (double& d : f.load.demand) d *= load_scale;
      f.grf_vertical_bw *= load_scale, f.grf_ap_bw *= load_scale, f.grf_ml_bw *= load_scale;
      f.flexion_moment *= load_scale, f.adduction_moment *= load_scale;
      f.rotation_moment *= load_scale;
      return f;
    };
    const CycleResult c = run_cycle(model, SolverOptions{}, cs);
    done();
    write_csv(tmp + "/gait.csv", model, c);
    const CycleFindings f = findings(c);
    double tf_max = 0, pf_max = 0;
    std::ofstream curve(tmp + "/curve.csv");
    curve << kCurveColumns << '\n';
    for (const FrameResult& fr : c.frames) {
      const auto& st = fr.state;
      const double med = magnitude(st.tf.regions[0].force), lat = magnitude(st.tf.regions[1].force);
      const double tfm =
          std::max(st.tf.regions[0].max_pressure, st.tf.regions[1].max_pressure) * 1e-6;
      if (fr.input.stance) tf_max = std::max(tf_max, tfm);
      pf_max = std::max(pf_max, st.pf.total.max_pressure * 1e-6);
      curve << format9(fr.input.percent) << ','
            << format9(magnitude(st.tf.total.force) / c.body_weight) << ','
            << format9(med / c.body_weight) << ',' << format9(lat / c.body_weight) << ','
            << format9(med + lat > 0 ? med / (med + lat) : 0) << ','
            << format9(magnitude(st.pf.total.force) / c.body_weight) << ',' << format9(tfm) << ','
            << format9(st.pf.total.max_pressure * 1e-6) << '\n';
    }
    ok = c.converged == int(c.frames.size());
    std::ofstream r(tmp + "/result.csv");
    r << "variant,status";
    for (const auto& n : s.variants.names) r << ',' << n;
    for (const char* o : kOutputs) r << ',' << o;
    r << '\n' << i << ',' << (ok ? "ok" : "not_converged");
    for (double x : s.variants.values[i]) r << ',' << format17(x);
    for (double x : {f.tf_peak1_bw, f.tf_peak1_percent, f.tf_peak2_bw, f.tf_peak2_percent,
                     f.medial_share, f.pf_peak_bw, f.pf_peak_percent, f.med_p_peak1, f.med_p_peak2,
                     tf_max, pf_max, double(c.converged), double(c.iterations)})
      r << ',' << format9(x);
    r << '\n';
    if (!r || !curve) throw raycontact::Error(tmp + ": write failed");
  } catch (const std::exception& e) {
    std::ofstream(tmp + "/error.txt") << e.what() << '\n';
  }
  fs::remove_all(final_dir);
  fs::rename(tmp, final_dir);  // atomic: a killed task leaves only a .tmp folder
  return ok;
}

inline bool run_variant(const Study& s, const Base& base, std::size_t i) {
  return run_variant(s, base, prepare(s, base, i));
}

/// A variant's state in the study folder.
enum class State { done, failed, missing };

inline State state_of(const Study& s, std::size_t i, std::string* reason = nullptr) {
  const std::string d = s.dir + "/runs/" + std::to_string(i);
  if (fs::exists(d + "/error.txt")) {
    if (reason) {
      std::ifstream in(d + "/error.txt");
      std::getline(in, *reason);
      *reason = "error: " + *reason;
    }
    return State::failed;
  }
  std::ifstream in(d + "/result.csv");
  std::string line;
  if (!in || !std::getline(in, line) || !std::getline(in, line)) return State::missing;
  const std::vector<std::string> f = split_csv(line);
  if (f.size() > 1 && f[1] == "ok") return State::done;
  if (reason) *reason = "not converged";
  return State::failed;
}

/// Runs the given variants, `jobs` at a time (threads; each variant on its own model copy).
/// Returns the number that failed.
inline int run_many(const Study& s, const std::vector<std::size_t>& which, int jobs,
                    bool progress) {
  if (which.empty()) return 0;
  const Base base = make_base(s.manifest);
  std::atomic<std::size_t> next{0};
  std::atomic<int> failed{0};
  std::mutex print;
  auto worker = [&] {
    for (std::size_t k; (k = next++) < which.size();) {
      const auto t0 = std::chrono::steady_clock::now();
      const bool ok = run_variant(s, base, which[k]);
      if (!ok) ++failed;
      if (progress) {
        std::lock_guard<std::mutex> lock(print);
        std::printf("study: variant %zu %s (%.2f s)\n", which[k], ok ? "done" : "FAILED",
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
        std::fflush(stdout);
      }
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < std::max(1, jobs); ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  return failed;
}

/// Runs the given variants in lockstep batches of `batch` (lockstep.hpp): a host thread per
/// variant, every contact evaluation of the batch's running variants gathered into one call of
/// the EvaluateAll that `make` builds from the batch's models (HostBatch, or GpuBatch). Returns
/// the number that failed; `launches` and `jobs` receive the batches' evaluation counts.
template <class MakeEvaluateAll>
int run_lockstep(const Study& s, const std::vector<std::size_t>& which, std::size_t batch,
                 MakeEvaluateAll make, bool progress, long* launches = nullptr,
                 long* jobs = nullptr) {
  if (which.empty()) return 0;
  const Base base = make_base(s.manifest);
  int failed = 0;
  for (std::size_t b0 = 0; b0 < which.size(); b0 += batch) {
    const auto t0 = std::chrono::steady_clock::now();
    std::vector<PreparedVariant> v;
    for (std::size_t k = b0; k < std::min(which.size(), b0 + batch); ++k)
      v.push_back(prepare(s, base, which[k]));
    std::vector<const Model*> models;
    for (const PreparedVariant& p : v) models.push_back(&p.model);
    Lockstep lock(v.size(), make(models));
    std::vector<char> ok(v.size(), 0);
    std::vector<std::thread> threads;
    for (std::size_t k = 0; k < v.size(); ++k)
      threads.emplace_back([&, k] {
        ok[k] = run_variant(s, base, v[k], lock.backend(k), [&lock] { lock.leave(); }) ? 1 : 0;
      });
    for (auto& t : threads) t.join();
    for (char o : ok) failed += o ? 0 : 1;
    if (launches) *launches += lock.launches();
    if (jobs) *jobs += lock.jobs();
    if (progress)
      std::printf("study: variants %zu-%zu in lockstep: %ld evaluation batches, %.2f s\n",
                  v.front().index, v.back().index, lock.launches(),
                  std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  return failed;
}

/// Spearman's rank correlation (ties get their average rank; NaN when either side is constant).
inline double spearman(const std::vector<double>& a, const std::vector<double>& b) {
  auto ranks = [](const std::vector<double>& v) {
    std::vector<std::size_t> o(v.size());
    for (std::size_t i = 0; i < o.size(); ++i) o[i] = i;
    std::sort(o.begin(), o.end(), [&](std::size_t x, std::size_t y) { return v[x] < v[y]; });
    std::vector<double> r(v.size());
    for (std::size_t i = 0; i < o.size();) {
      std::size_t j = i;
      while (j + 1 < o.size() && v[o[j + 1]] == v[o[i]]) ++j;
      for (std::size_t k = i; k <= j; ++k) r[o[k]] = 0.5 * double(i + j);
      i = j + 1;
    }
    return r;
  };
  const std::vector<double> ra = ranks(a), rb = ranks(b);
  const double n = double(a.size());
  double ma = 0, mb = 0;
  for (std::size_t i = 0; i < a.size(); ++i) ma += ra[i] / n, mb += rb[i] / n;
  double sab = 0, saa = 0, sbb = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    sab += (ra[i] - ma) * (rb[i] - mb);
    saa += (ra[i] - ma) * (ra[i] - ma);
    sbb += (rb[i] - mb) * (rb[i] - mb);
  }
  return saa > 0 && sbb > 0 ? sab / std::sqrt(saa * sbb) : std::nan("");
}

/// `raycontact-gait study collect`: DIR/table.csv (a row per finished variant: inputs, outputs, status),
/// DIR/curves.csv (variant, then curve.csv's columns, every frame of every finished variant),
/// DIR/sensitivity.csv (Spearman's rho of each input against each output over the converged
/// variants). Returns the variants not finished (missing) for the caller to report.
inline std::vector<std::size_t> collect(const Study& s) {
  std::ofstream table(s.dir + "/table.csv"), curves(s.dir + "/curves.csv");
  std::vector<std::size_t> missing;
  std::vector<std::vector<double>> in, out;  // converged variants
  bool header = false;
  curves << "variant," << kCurveColumns << '\n';
  for (std::size_t i = 0; i < s.variants.values.size(); ++i) {
    const State st = state_of(s, i);
    const std::string d = s.dir + "/runs/" + std::to_string(i);
    if (st == State::missing || !fs::exists(d + "/result.csv")) {
      missing.push_back(i);
      continue;
    }
    std::ifstream r(d + "/result.csv"), c(d + "/curve.csv");
    std::string h, row, line;
    std::getline(r, h);
    std::getline(r, row);
    if (!header) table << h << '\n', header = true;
    table << row << '\n';
    std::getline(c, line);  // header
    while (std::getline(c, line)) curves << i << ',' << line << '\n';
    if (st != State::done) continue;
    const std::vector<std::string> f = split_csv(row);
    const std::size_t np = s.variants.names.size();
    std::vector<double> o;
    for (std::size_t k = 2 + np; k < f.size(); ++k) o.push_back(std::strtod(f[k].c_str(), nullptr));
    in.push_back(s.variants.values[i]);
    out.push_back(std::move(o));
  }
  std::ofstream sens(s.dir + "/sensitivity.csv");
  sens << "input";
  for (const char* o : kOutputs) sens << ',' << o;
  sens << '\n';
  for (std::size_t j = 0; j < s.variants.names.size(); ++j) {
    sens << s.variants.names[j];
    for (std::size_t k = 0; k < std::size(kOutputs); ++k) {
      std::vector<double> a, b;
      for (std::size_t v = 0; v < in.size(); ++v) a.push_back(in[v][j]), b.push_back(out[v][k]);
      sens << ',' << (in.size() >= 3 ? format9(spearman(a, b)) : "nan");
    }
    sens << '\n';
  }
  if (!table || !curves || !sens) throw raycontact::Error(s.dir + ": writing the tables failed");
  return missing;
}

}  // namespace gait::study
