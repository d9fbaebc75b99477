#pragma once
/// The GPU's EvaluateAll for Lockstep: each variant's two pairs uploaded once (its own materials),
/// and every batch of requests as one evaluate_pairs launch (the tibiofemoral and patellofemoral
/// contact of every running variant, with their 6x6 stiffness, each pair in its own cache slot).
/// Needs the CUDA component (raycontact::cuda).
#include <memory>
#include <vector>

#include <raycontact/cuda/device_pair.hpp>

#include "lockstep.hpp"

namespace gait::study {

class GpuBatch {
 public:
  explicit GpuBatch(const std::vector<const Model*>& models) {
    if (!raycontact::cuda::device_available())
      throw raycontact::Error("raycontact-gait study --gpu: " + raycontact::cuda::device_name());
    for (const Model* m : models) {
      tf_.push_back(std::make_unique<raycontact::cuda::DevicePair<double>>(policy_, m->tf_pair));
      pf_.push_back(std::make_unique<raycontact::cuda::DevicePair<double>>(policy_, m->pf_pair));
    }
  }
  void operator()(const std::vector<ContactRequest>& batch) {
    const std::size_t n = batch.size();
    std::vector<raycontact::cuda::DevicePair<double>*> pairs(2 * n);
    std::vector<Pose> poses(2 * n);
    for (std::size_t i = 0; i < n; ++i) {
      pairs[i] = tf_[batch[i].variant].get(), poses[i] = batch[i].tibia;
      pairs[n + i] = pf_[batch[i].variant].get(), poses[n + i] = batch[i].patella;
    }
    std::vector<raycontact::ContactStiffness<double>> k;
    const auto r = raycontact::cuda::evaluate_pairs<double>(policy_, pairs, poses, true, &k);
    for (std::size_t i = 0; i < n; ++i) {
      ForceState& s = *batch[i].out;
      s.tf = r[i];
      s.pf = r[n + i];
      s.tf_stiffness = k[i].matrix;
      s.pf_stiffness = k[n + i].matrix;
      s.has_stiffness = true;
    }
  }
  [[nodiscard]] static std::string device() { return raycontact::cuda::device_name(); }

 private:
  raycontact::cuda::Stream stream_;  // every variant's pairs on one stream, one launch per batch
  raycontact::cuda::Policy policy_{stream_};
  std::vector<std::unique_ptr<raycontact::cuda::DevicePair<double>>> tf_, pf_;
};

}  // namespace gait::study
