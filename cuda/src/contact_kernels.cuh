#pragma once
// The contact kernels of the CUDA back end: one thread per casting face (two per thread) runs the
// library's nearest_hit, intersect_face and face_contact, sums into ContactAccumulator<double>
// (contact/accumulator.hpp, the CPU's own accumulator), and blocks reduce with cub::BlockReduce;
// a second kernel reduces the block partials of each job in a fixed order: deterministic sums.
#include <cstdint>

#include <raycontact/contact/accumulator.hpp>
#include <raycontact/contact/detail/face_kernel.hpp>
#include <raycontact/contact/pose.hpp>
#include <raycontact/contact/stiffness_accumulator.hpp>
#include <raycontact/tree/tree.hpp>

#include "common.cuh"

namespace raycontact::cuda::detail {

constexpr int kThreads = 256;
constexpr int kMaxRegions = 4;
constexpr int kFacesPerThread = 2;

using Sums = ContactAccumulator<double>;

/// One pair as the kernel reads it: device pointers and plain parameters.
template <class T>
struct PairView {
  TreeView<Aabb<T>> tree;
  const Vec3<T>* centroid;
  const Vec3<T>* normal;
  const T* area;
  const std::int32_t* region;  // nullptr: one region
  std::int32_t nreg;
  std::uint32_t n;
  std::uint32_t blocks;  // this pair's blocks per job (a fixed function of n: results do not depend
                         // on batching)
  raycontact::detail::FaceKernelParams<T> k;
  Vec3<T> moment_point;
  const Vec3<T>* target_normal;  // per target face (the stiffness)
  std::int32_t* cache;  // n per slot
  T* f_depth;           // per-face outputs (job.fields)
  T* f_pressure;
  T* f_thickness;
  std::int32_t* f_face;
};

/// One evaluation: a pair at a pose, with a cache slot (~0u: none) and whether per-face fields are
/// written.
struct Job {
  std::uint32_t pair, pose, cache_slot, fields;
};

struct Counters {
  unsigned long long boxes_tested, boxes_hit, triangles_tested;
};

/// Enqueues the contact kernel (grid blocks x jobs) and the reduction on `s`: out[job * slots +
/// g] receives region g's sums, out[job * slots + nreg] the total (one region: slot 0 is both).
template <class T>
void launch_contact(const PairView<T>* pairs, const Job* jobs, std::uint32_t njobs,
                    std::uint32_t blocks, const PoseRows<T>* poses, Sums* partials,
                    std::int32_t slots, Counters* counters, Sums* out, cudaStream_t s);

/// The 6x6 contact stiffness's sums: the library's accumulator (row-major, double).
using StiffnessSums = StiffnessAccumulator<double>;

/// Enqueues the stiffness of each job from the per-face fields its contact pass wrote (jobs with
/// fields = 1): a kernel over faces (the same blocks as the contact's) and a fixed-order
/// reduction of the block partials into out[job].
template <class T>
void launch_stiffness(const PairView<T>* pairs, const Job* jobs, std::uint32_t njobs,
                      std::uint32_t blocks, const PoseRows<T>* poses, StiffnessSums* partials,
                      StiffnessSums* out, cudaStream_t s);

}  // namespace raycontact::cuda::detail
