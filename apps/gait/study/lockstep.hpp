#pragma once
/// Many variants in lockstep: each variant's cycle runs on its own host thread with its own
/// solver, and every contact evaluation is gathered, so that the evaluations of all running
/// variants go out together (one call of `EvaluateAll`: one GPU launch, or a loop on the host);
/// a variant that finishes leaves, and the next batch goes without it. The host threads do each
/// variant's soft tissue and linear algebra between two batches.
#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <exception>
#include <functional>
#include <memory>
#include <mutex>
#include <vector>

#include "../solver.hpp"

namespace gait::study {

/// One variant's evaluation request: its index, the tibia's and patella's poses, where to write.
struct ContactRequest {
  std::size_t variant;
  Pose tibia, patella;
  ForceState* out;
};

class Lockstep {
 public:
  /// Evaluates a batch (sorted by variant): fills each out's tf, pf and stiffness.
  using EvaluateAll = std::function<void(const std::vector<ContactRequest>&)>;

  Lockstep(std::size_t variants, EvaluateAll all) : all_(std::move(all)), active_(variants) {
    for (std::size_t v = 0; v < variants; ++v) backends_.emplace_back(new Backend(*this, v));
  }
  /// The backend variant v's solver uses.
  [[nodiscard]] ContactBackend* backend(std::size_t v) { return backends_[v].get(); }
  /// Variant v is done (finished or failed): later batches go without it.
  void leave() {
    std::unique_lock<std::mutex> lk(mu_);
    --active_;
    if (active_ > 0 && pending_.size() == active_) launch(lk);
  }
  [[nodiscard]] long launches() const { return launches_; }
  [[nodiscard]] long jobs() const { return jobs_; }
  /// Seconds spent inside EvaluateAll (the launches), summed over the batches: the rest of a
  /// lockstep's time is its variants' host work and the waits for the slowest of them.
  [[nodiscard]] double evaluate_seconds() const { return evaluate_seconds_; }

 private:
  struct Backend : ContactBackend {
    Backend(Lockstep& l, std::size_t v) : lock(l), variant(v) {}
    void evaluate(const Pose& tibia, const Pose& patella, ForceState& s) override {
      lock.request({variant, tibia, patella, &s});
    }
    Lockstep& lock;
    std::size_t variant;
  };

  void request(const ContactRequest& r) {
    std::unique_lock<std::mutex> lk(mu_);
    pending_.push_back(r);
    const long gen = generation_;
    if (pending_.size() == active_)
      launch(lk);
    else
      done_.wait(lk, [&] { return generation_ != gen; });
    if (error_) std::rethrow_exception(error_);
  }

  // Called with the lock held when every running variant waits; runs the batch unlocked (nobody
  // else can add to it: they all wait in it), then wakes them.
  void launch(std::unique_lock<std::mutex>& lk) {
    std::vector<ContactRequest> batch;
    batch.swap(pending_);
    std::sort(batch.begin(), batch.end(), [](const ContactRequest& a, const ContactRequest& b) {
      return a.variant < b.variant;
    });
    lk.unlock();
    std::exception_ptr err;
    const auto t0 = std::chrono::steady_clock::now();
    try {
      all_(batch);
    } catch (...) {
      err = std::current_exception();
    }
    const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    lk.lock();
    evaluate_seconds_ += dt;
    if (err) error_ = err;
    ++launches_;
    jobs_ += long(batch.size());
    ++generation_;
    done_.notify_all();
  }

  EvaluateAll all_;
  std::vector<std::unique_ptr<Backend>> backends_;
  std::mutex mu_;
  std::condition_variable done_;
  std::vector<ContactRequest> pending_;
  std::size_t active_;
  long generation_ = 0, launches_ = 0, jobs_ = 0;
  double evaluate_seconds_ = 0;
  std::exception_ptr error_;
};

/// The host's EvaluateAll: each request on its variant's own pairs and caches, with the per-face
/// fields the solver's Jacobian takes the stiffness from (as without a backend).
class HostBatch {
 public:
  explicit HostBatch(const std::vector<const Model*>& models)
      : models_(models), tf_(models.size()), pf_(models.size()) {}
  void operator()(const std::vector<ContactRequest>& batch) {
    jobs_.clear();
    for (const ContactRequest& r : batch) {
      const Model& m = *models_[r.variant];
      ForceState& s = *r.out;
      jobs_.push_back({&m.tf_pair, r.tibia, &s.tf_fields, &tf_[r.variant]});
      jobs_.push_back({&m.pf_pair, r.patella, &s.pf_fields, &pf_[r.variant]});
    }
    const std::vector<raycontact::ContactReport<double>> reports =
        raycontact::evaluate_batch(raycontact::seq, jobs_);  // one host thread per lockstep
    for (std::size_t i = 0; i < batch.size(); ++i) {
      batch[i].out->tf = reports[2 * i];
      batch[i].out->pf = reports[2 * i + 1];
    }
  }

 private:
  std::vector<const Model*> models_;
  std::vector<raycontact::ContactCache> tf_, pf_;
  std::vector<raycontact::ContactJob<double>> jobs_;
};

/// What run_lockstep takes to build a batch's EvaluateAll: a Batch (HostBatch, GpuBatch) made
/// from the batch's models and shared by the copies std::function makes.
template <class Batch>
auto make_batch() {
  return [](const std::vector<const Model*>& models) {
    return [b = std::make_shared<Batch>(models)](const std::vector<ContactRequest>& r) { (*b)(r); };
  };
}

}  // namespace gait::study
