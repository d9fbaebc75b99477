#pragma once
/// Many variants in lockstep on a batch that stays full: `slots` host threads each run one
/// variant's cycle at a time with its own solver, and every contact evaluation is gathered, so
/// that the evaluations of all running variants go out together (one BatchEvaluator::evaluate:
/// one GPU launch, or a loop on the host). A variant that finishes leaves, and its slot takes the
/// next unstarted variant from the queue (prepared while the others go on), so a batch waits for
/// its slowest member only at the study's end, not at the end of every group of `slots`. Each
/// variant's contact is computed from its own pairs and caches alone, so its results do not
/// depend on which variants share its batches (the tests compare them byte for byte).
#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <exception>
#include <map>
#include <memory>
#include <mutex>
#include <vector>

#include <raycontact/contact/evaluate_batch.hpp>

#include "../knee.hpp"

namespace gait::study {

/// One variant's evaluation request: its index, the tibia's and patella's poses, where to write.
struct ContactRequest {
  std::size_t variant;
  Pose tibia, patella;
  ForceState* out;
};

/// What evaluates a lockstep's batches: the host (HostBatch) or the GPU (GpuBatch). Lockstep
/// calls it from one thread at a time: add before a variant's first request, remove after its last.
class BatchEvaluator {
 public:
  virtual ~BatchEvaluator() = default;
  /// Variant `v` joins with its model (kept alive by the caller until remove): its pairs and caches.
  virtual void add(std::size_t v, const Model& m) = 0;
  virtual void remove(std::size_t v) = 0;
  /// Evaluates a batch (sorted by variant): fills each out's tf, pf and stiffness.
  virtual void evaluate(const std::vector<ContactRequest>& batch) = 0;
};

class Lockstep {
 public:
  explicit Lockstep(BatchEvaluator& evaluator) : evaluator_(evaluator) {}

  /// A running variant's contact backend: join() on construction, leave() when the cycle is done
  /// (or on destruction, whichever comes first).
  class Member : public ContactBackend {
   public:
    Member(Lockstep& l, std::size_t v, const Model& m) : lock_(l), variant_(v) { lock_.join(v, m); }
    ~Member() override { leave(); }
    Member(const Member&) = delete;
    Member& operator=(const Member&) = delete;
    void evaluate(const Pose& tibia, const Pose& patella, ForceState& s) override {
      lock_.request({variant_, tibia, patella, &s});
    }
    void leave() {
      if (!left_) left_ = true, lock_.leave(variant_);
    }

   private:
    Lockstep& lock_;
    std::size_t variant_;
    bool left_ = false;
  };

  [[nodiscard]] long launches() const { return launches_; }
  [[nodiscard]] long jobs() const { return jobs_; }
  /// Seconds inside BatchEvaluator::evaluate (the launches) and inside add/remove (uploads),
  /// summed: the rest of a study's time is its variants' host work and their waits.
  [[nodiscard]] double evaluate_seconds() const { return evaluate_seconds_; }
  [[nodiscard]] double add_seconds() const { return add_seconds_; }

 private:
  using Clock = std::chrono::steady_clock;
  static double since(Clock::time_point t0) {
    return std::chrono::duration<double>(Clock::now() - t0).count();
  }

  void join(std::size_t v, const Model& m) {
    {
      std::lock_guard<std::mutex> ev(evaluating_);  // not during a launch
      const auto t0 = Clock::now();
      evaluator_.add(v, m);
      add_seconds_ += since(t0);
    }
    std::lock_guard<std::mutex> lk(mu_);
    ++active_;
  }
  void leave(std::size_t v) {
    {
      std::lock_guard<std::mutex> ev(evaluating_);
      const auto t0 = Clock::now();
      evaluator_.remove(v);
      add_seconds_ += since(t0);
    }
    std::unique_lock<std::mutex> lk(mu_);
    --active_;
    if (active_ > 0 && pending_.size() == active_) launch(lk);
  }

  // Waits until the batch holding this request was evaluated: its own flag, not a batch count
  // (a variant that joins while a batch is in flight queues for the next one).
  void request(const ContactRequest& r) {
    std::unique_lock<std::mutex> lk(mu_);
    if (error_) std::rethrow_exception(error_);
    bool served = false;
    pending_.push_back({r, &served});
    if (pending_.size() == active_)
      launch(lk);
    else
      done_.wait(lk, [&] { return served; });
    if (error_) std::rethrow_exception(error_);
  }

  // Called with mu_ held when every running variant waits; runs the batch with mu_ released
  // (every running variant waits in it; one that joins meanwhile queues for the next batch),
  // then marks its requests served and wakes them.
  void launch(std::unique_lock<std::mutex>& lk) {
    std::vector<Pending> mine;
    mine.swap(pending_);
    std::sort(mine.begin(), mine.end(), [](const Pending& a, const Pending& b) {
      return a.request.variant < b.request.variant;
    });
    std::vector<ContactRequest> batch;
    for (const Pending& p : mine) batch.push_back(p.request);
    lk.unlock();
    std::exception_ptr err;
    double dt = 0;
    {
      std::lock_guard<std::mutex> ev(evaluating_);
      const auto t0 = Clock::now();
      try {
        evaluator_.evaluate(batch);
      } catch (...) {
        err = std::current_exception();
      }
      dt = since(t0);
    }
    lk.lock();
    evaluate_seconds_ += dt;
    if (err) error_ = err;  // a lost device: every later request fails with it too
    ++launches_;
    jobs_ += long(batch.size());
    for (const Pending& p : mine) *p.served = true;
    done_.notify_all();
  }

  BatchEvaluator& evaluator_;
  std::mutex mu_;          // pending_, active_, the counters
  std::mutex evaluating_;  // the evaluator: one launch, add or remove at a time
  std::condition_variable done_;
  struct Pending {
    ContactRequest request;
    bool* served;  // the requester's flag, set under mu_ when its batch was evaluated
  };
  std::vector<Pending> pending_;
  std::size_t active_ = 0;
  long launches_ = 0, jobs_ = 0;
  double evaluate_seconds_ = 0, add_seconds_ = 0;
  std::exception_ptr error_;
};

/// The host's evaluator: each request on its variant's own pairs and caches, with the per-face
/// fields the solver's Jacobian takes the stiffness from (as without a backend).
class HostBatch : public BatchEvaluator {
 public:
  void add(std::size_t v, const Model& m) override { variants_[v] = {&m, {}, {}}; }
  void remove(std::size_t v) override { variants_.erase(v); }
  void evaluate(const std::vector<ContactRequest>& batch) override {
    jobs_.clear();
    for (const ContactRequest& r : batch) {
      Variant& v = variants_.at(r.variant);
      ForceState& s = *r.out;
      jobs_.push_back({&v.model->tf_pair, r.tibia, &s.tf_fields, &v.tf});
      jobs_.push_back({&v.model->pf_pair, r.patella, &s.pf_fields, &v.pf});
    }
    const std::vector<raycontact::ContactReport<double>> reports =
        raycontact::evaluate_batch(raycontact::seq, jobs_);  // one host thread per lockstep
    for (std::size_t i = 0; i < batch.size(); ++i) {
      batch[i].out->tf = reports[2 * i];
      batch[i].out->pf = reports[2 * i + 1];
    }
  }

 private:
  struct Variant {
    const Model* model;
    raycontact::ContactCache tf, pf;
  };
  std::map<std::size_t, Variant> variants_;
  std::vector<raycontact::ContactJob<double>> jobs_;
};

}  // namespace gait::study
