// libraycontact_gait_gpu.so: the GPU study path the gait program loads for `study run --gpu`
// (gpu_module.hpp says how and why it is a module).
#include "gpu_batch.hpp"
#include "gpu_module.hpp"

#include <type_traits>

extern "C" __attribute__((visibility("default"))) void raycontact_gait_make_gpu_batch(
    std::unique_ptr<gait::study::BatchEvaluator>& out) {
  out = std::make_unique<gait::study::GpuBatch>();
}

static_assert(std::is_same_v<decltype(&raycontact_gait_make_gpu_batch), gait::study::MakeGpuBatch>,
              "the entry's type is the one gpu_module.hpp loads");
