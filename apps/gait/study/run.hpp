#pragma once
/// `raycontact-gait study run` and `status`: one variant into STUDY/runs/I/ (atomically), many at
/// a time or in lockstep batches, and the state of each.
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

#include "variants.hpp"

namespace gait::study {

namespace fs = std::filesystem;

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
    auto scaled = [load_scale](GaitFrame f) {
      f.load.generalized *= load_scale;
      f.load.wrench *= load_scale;
      for (double& d : f.load.demand) d *= load_scale;
      f.grf_vertical_bw *= load_scale, f.grf_ap_bw *= load_scale, f.grf_ml_bw *= load_scale;
      f.flexion_moment *= load_scale, f.adduction_moment *= load_scale;
      f.rotation_moment *= load_scale;
      return f;
    };
    cs.source = [&base, scaled](double pc) { return scaled(base.frame(pc)); };
    if (base.frame_at)
      cs.source_at = [&base, scaled](double pc, const Coordinates& knee) {
        return scaled(base.frame_at(pc, knee));
      };
    cs.frame_dt = base.frame_dt;
    const CycleResult c = run_cycle(model, base.options, cs);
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

/// Runs the given variants in lockstep (lockstep.hpp) on `slots` host threads: each slot takes
/// the next unstarted variant, prepares it, joins the batch, runs its cycle, leaves, and takes
/// the next, so the batch stays full until the queue is empty. Every contact evaluation of the
/// running variants goes out in one call of the evaluator `make()` returns (HostBatch, GpuBatch).
/// Returns the number that failed; `launches` and `jobs` receive the evaluation batches' counts.
template <class MakeEvaluator>
int run_lockstep(const Study& s, const std::vector<std::size_t>& which, std::size_t slots,
                 MakeEvaluator make, bool progress, long* launches = nullptr,
                 long* jobs = nullptr) {
  if (which.empty()) return 0;
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  const Base base = make_base(s.manifest);
  const std::unique_ptr<BatchEvaluator> evaluator = make();
  Lockstep lock(*evaluator);
  std::atomic<std::size_t> next{0};
  std::atomic<int> failed{0};
  std::mutex prep_mu;
  double prepare_seconds = 0;
  std::vector<std::thread> threads;
  const std::size_t n = std::min(std::max<std::size_t>(slots, 1), which.size());
  for (std::size_t k = 0; k < n; ++k)
    threads.emplace_back([&] {
      for (std::size_t q; (q = next++) < which.size();) {
        const auto p0 = Clock::now();
        const PreparedVariant v = prepare(s, base, which[q]);
        {
          std::lock_guard<std::mutex> g(prep_mu);
          prepare_seconds += std::chrono::duration<double>(Clock::now() - p0).count();
        }
        bool ok = false;
        if (!v.error.empty()) {
          ok = run_variant(s, base, v);  // records the error; never joins the batch
        } else {
          try {
            Lockstep::Member m(lock, v.index, v.model);
            ok = run_variant(s, base, v, &m, [&m] { m.leave(); });
          } catch (const std::exception& e) {  // the evaluator could not take the variant
            std::fprintf(stderr, "raycontact-gait study: variant %zu: %s\n", v.index, e.what());
          }
        }
        if (!ok) ++failed;
      }
    });
  for (auto& t : threads) t.join();
  if (launches) *launches += lock.launches();
  if (jobs) *jobs += lock.jobs();
  if (progress)
    std::printf("study: %zu variants in lockstep on %zu slots: %ld evaluation batches (%ld "
                "evaluations, %.1f per batch), %.2f s: %.2f s in the batches' evaluations, %.2f s "
                "adding and removing variants, %.2f s preparing them (summed over the slots)\n",
                which.size(), n, lock.launches(), lock.jobs(),
                double(lock.jobs()) / double(std::max(1L, lock.launches())),
                std::chrono::duration<double>(Clock::now() - t0).count(), lock.evaluate_seconds(),
                lock.add_seconds(), prepare_seconds);
  return failed;
}

/// Spearman's rank correlation (ties get their average rank; NaN when either side is constant).

}  // namespace gait::study
