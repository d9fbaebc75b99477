#pragma once
/// The GPU's evaluator for Lockstep: each variant's two pairs uploaded when it joins (its own
/// materials, its own cache slots) and freed when it leaves, and every batch of requests as one
/// evaluate_pairs launch (the tibiofemoral and patellofemoral contact of every running variant,
/// with their 6x6 stiffness). Needs the CUDA component (raycontact::cuda): built into the GPU
/// study module (gpu_module.cpp), not into the gait program itself.
#include <map>
#include <memory>
#include <vector>

#include <raycontact/cuda/device_pair.hpp>

#include "lockstep.hpp"

namespace gait::study {

class GpuBatch : public BatchEvaluator {
 public:
  void add(std::size_t v, const Model& m) override {
    variants_[v] = {std::make_unique<raycontact::cuda::DevicePair<double>>(policy_, m.tf_pair),
                    std::make_unique<raycontact::cuda::DevicePair<double>>(policy_, m.pf_pair)};
  }
  void remove(std::size_t v) override { variants_.erase(v); }
  void evaluate(const std::vector<ContactRequest>& batch) override {
    const std::size_t n = batch.size();
    pairs_.resize(2 * n);
    poses_.resize(2 * n);
    for (std::size_t i = 0; i < n; ++i) {
      Variant& v = variants_.at(batch[i].variant);
      pairs_[i] = v.tf.get(), poses_[i] = batch[i].tibia;
      pairs_[n + i] = v.pf.get(), poses_[n + i] = batch[i].patella;
    }
    const auto r = raycontact::cuda::evaluate_pairs<double>(policy_, pairs_, poses_, true, &k_);
    for (std::size_t i = 0; i < n; ++i) {
      ForceState& s = *batch[i].out;
      s.tf = r[i];
      s.pf = r[n + i];
      s.tf_stiffness = k_[i].matrix;
      s.pf_stiffness = k_[n + i].matrix;
      s.has_stiffness = true;
    }
  }

 private:
  struct Variant {
    std::unique_ptr<raycontact::cuda::DevicePair<double>> tf, pf;
  };
  static bool require_device() {
    if (!raycontact::cuda::device_available())
      throw raycontact::Error("--gpu: " + raycontact::cuda::device_name());
    return true;
  }
  bool device_ = require_device();   // first: before the stream asks the driver for anything
  raycontact::cuda::Stream stream_;  // every variant's pairs on one stream, one launch per batch
  raycontact::cuda::Policy policy_{stream_};
  std::map<std::size_t, Variant> variants_;
  std::vector<raycontact::cuda::DevicePair<double>*> pairs_;
  std::vector<Pose> poses_;
  std::vector<raycontact::ContactStiffness<double>> k_;
};

}  // namespace gait::study
