#pragma once
/// The GPU study path (`study run --gpu`) as a module the gait program loads when asked:
/// libraycontact_gait_gpu.so (target raycontact_gait_gpu, gpu_module.cpp: GpuBatch on the CUDA
/// component). `cmake --build build` builds it wherever the CUDA component is built; the main job
/// (`--target raycontact_gait`) does not, so it never waits for nvcc. Linux (dlopen).
#include <dlfcn.h>
#include <unistd.h>

#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include <raycontact/core/error.hpp>

#include "lockstep.hpp"

namespace gait::study {

/// The module's file name and its one entry: sets `out` to the GPU's evaluator (GpuBatch; throws
/// raycontact::Error when no device can be used).
inline constexpr const char* kGpuModuleFile = "libraycontact_gait_gpu.so";
inline constexpr const char* kGpuModuleEntry = "raycontact_gait_make_gpu_batch";
using MakeGpuBatch = void (*)(std::unique_ptr<BatchEvaluator>& out);

/// The module's paths, in the order tried: $RAYCONTACT_GAIT_GPU_MODULE, then beside the running
/// executable (the build tree's bin/), then its ../lib/raycontact/ (an install).
inline std::vector<std::string> gpu_module_paths() {
  std::vector<std::string> p;
  if (const char* env = std::getenv("RAYCONTACT_GAIT_GPU_MODULE"); env && *env) p.emplace_back(env);
  std::string exe(4096, '\0');
  const ssize_t n = ::readlink("/proc/self/exe", exe.data(), exe.size() - 1);
  if (n > 0) {
    exe.resize(std::size_t(n));
    const std::string dir = exe.substr(0, exe.find_last_of('/'));
    p.push_back(dir + "/" + kGpuModuleFile);
    p.push_back(dir + "/../lib/raycontact/" + kGpuModuleFile);
  }
  return p;
}

/// Loads the module once (it stays loaded) and returns its entry; a clear error naming every path
/// tried and why each failed when it cannot.
inline MakeGpuBatch load_gpu_module() {
  static MakeGpuBatch entry = nullptr;
  if (entry) return entry;
  std::string why;
  for (const std::string& path : gpu_module_paths()) {
    if (::access(path.c_str(), F_OK) != 0) {
      why += "\n  " + path + ": no such file";
      continue;
    }
    void* h = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!h) {
      why += "\n  " + path + ": " + ::dlerror();
      continue;
    }
    if (void* f = ::dlsym(h, kGpuModuleEntry)) {
      entry = reinterpret_cast<MakeGpuBatch>(f);
      return entry;
    }
    why += "\n  " + path + ": no entry " + kGpuModuleEntry;
  }
  throw raycontact::Error(
      std::string("--gpu: the GPU study module ") + kGpuModuleFile +
      " could not be loaded (it is built with the CUDA component: configure where nvcc is, then "
      "`cmake --build BUILD --target raycontact_gait_gpu`; or set RAYCONTACT_GAIT_GPU_MODULE):" + why);
}

/// The GPU's evaluator, from the module.
inline std::unique_ptr<BatchEvaluator> make_gpu_batch() {
  std::unique_ptr<BatchEvaluator> e;
  load_gpu_module()(e);
  return e;
}

}  // namespace gait::study
