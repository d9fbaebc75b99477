#pragma once
// Shared by the CUDA back end's translation units: the one CUDA-error boundary (tier 3 of the
// error rules: a failed call becomes a raycontact::Error naming it) and RAII device/pinned buffers.
#include <cuda_runtime.h>

#include <cstddef>
#include <string>

#include <raycontact/core/error.hpp>

namespace raycontact::cuda::detail {

inline void check(cudaError_t e, const char* call) {
  if (e != cudaSuccess)
    throw Error(std::string("CUDA: ") + call + " failed: " + cudaGetErrorName(e) + ": " +
                cudaGetErrorString(e));
}
#define RC_CUDA(call) ::raycontact::cuda::detail::check((call), #call)
#define RC_LAUNCH(what) ::raycontact::cuda::detail::check(cudaGetLastError(), what)

/// Device memory of `n` X (uninitialised; resize frees and reallocates).
template <class X>
struct Buffer {
  X* p = nullptr;
  std::size_t n = 0;
  Buffer() = default;
  Buffer(const Buffer&) = delete;
  Buffer& operator=(const Buffer&) = delete;
  ~Buffer() {
    if (p) cudaFree(p);
  }
  void resize(std::size_t count) {
    if (count == n) return;
    if (p) RC_CUDA(cudaFree(p));
    p = nullptr;
    n = count;
    if (count) RC_CUDA(cudaMalloc(&p, count * sizeof(X)));
  }
  void upload(const X* src, std::size_t count, cudaStream_t s) {
    resize(count);
    if (count) RC_CUDA(cudaMemcpyAsync(p, src, count * sizeof(X), cudaMemcpyHostToDevice, s));
  }
};

/// Pinned host memory for the per-call transfers (poses up, sums down).
template <class X>
struct Pinned {
  X* p = nullptr;
  std::size_t n = 0;
  Pinned() = default;
  Pinned(const Pinned&) = delete;
  Pinned& operator=(const Pinned&) = delete;
  ~Pinned() {
    if (p) cudaFreeHost(p);
  }
  void reserve(std::size_t count) {
    if (count <= n) return;
    if (p) RC_CUDA(cudaFreeHost(p));
    p = nullptr;
    RC_CUDA(cudaMallocHost(&p, count * sizeof(X)));
    n = count;
  }
};

}  // namespace raycontact::cuda::detail
