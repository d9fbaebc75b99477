// The contact kernels: see contact_kernels.cuh.
#include <cub/block/block_reduce.cuh>

#include <raycontact/query/nearest_hit.hpp>

#include "contact_kernels.cuh"

namespace raycontact::cuda::detail {

namespace {

/// a + b for cub::BlockReduce, with the sums' own merge (Sums, StiffnessSums).
template <class S>
struct Merge {
  __device__ S operator()(const S& a, const S& b) const {
    S r = a;
    r.merge(b);
    return r;
  }
};
// Warp reductions then a reduction of the warp totals: a fixed order for a fixed block size.
using BlockReduce = cub::BlockReduce<Sums, kThreads, cub::BLOCK_REDUCE_WARP_REDUCTIONS>;

/// One block covers faces blockIdx.x*256 + tid + k*blocks*256 of job blockIdx.y. Each thread
/// sums its faces, then the block reduces; partials[(job*gridDim.x + block)*slots + region].
template <class T>
__global__ void __launch_bounds__(kThreads, 2)  // 2 blocks per SM: at most 128 registers
    contact_kernel(const PairView<T>* pairs, const Job* jobs, const PoseRows<T>* poses,
                   Sums* partials, std::int32_t slots, Counters* counters) {
  __shared__ typename BlockReduce::TempStorage temp;
  const Job job = jobs[blockIdx.y];
  const PairView<T>& P = pairs[job.pair];
  const PoseRows<T> rows = poses[job.pose];
  const QueryOptions opt{P.k.facing_only};
  std::int32_t* cache =
      job.cache_slot != ~0u ? P.cache + std::size_t(job.cache_slot) * P.n : nullptr;
  // Phase 1, the rays: each thread's (at most kFacesPerThread) faces, keeping only what the sums
  // need. Phase 2 sums them. Keeping the accumulators out of the traversal's live range keeps
  // the kernel at 128 registers (2 blocks per SM); summing inside the loop took 182.
  struct FaceResult {
    std::uint32_t face;
    T pressure, depth;
    bool degenerate, hit, seeded, beyond, extrapolated;
  };
  FaceResult res[kFacesPerThread];
  int count = 0;
  QueryStats qs;
  const std::uint32_t stride = P.blocks * kThreads;
  for (std::uint32_t f = blockIdx.x * kThreads + threadIdx.x;
       blockIdx.x < P.blocks && f < P.n && count < kFacesPerThread; f += stride) {
    FaceResult& fr = res[count++];
    fr = {f, T(0), T(0), false, false, false, false, false};
    if (!(P.area[f] > T(0))) {
      fr.degenerate = true;
      if (cache) cache[f] = -1;
      if (job.fields) P.f_depth[f] = P.f_pressure[f] = P.f_thickness[f] = T(0), P.f_face[f] = -1;
      continue;
    }
    const Ray<T> ray{rows.point(P.centroid[f]), rows.vector(P.normal[f])};
    const std::int32_t cached = cache ? cache[f] : -1;
    const RayHit<T> seed = cached >= 0
                               ? intersect_face(P.tree, ray, P.k.t_min, P.k.t_max, cached, opt)
                               : RayHit<T>::none();
    const RayHit<T> hit =
        nearest_hit(P.tree, ray, P.k.t_min, P.k.t_max, opt, seed, counters ? &qs : nullptr);
    const raycontact::detail::FaceContact<T> r =
        raycontact::detail::face_contact(hit, P.k, f, seed.valid());
    if (cache) cache[f] = r.target_face;
    if (job.fields)
      P.f_depth[f] = r.depth, P.f_pressure[f] = r.pressure, P.f_thickness[f] = r.thickness,
      P.f_face[f] = r.target_face;
    fr.pressure = r.pressure, fr.depth = r.depth, fr.hit = r.target_face >= 0, fr.seeded = r.seeded;
    fr.beyond = r.beyond_thickness, fr.extrapolated = r.extrapolated;
  }
  // Phase 2: per-thread sums in face order, the total and, with several regions, each region.
  const std::int32_t nreg = P.nreg;
  Sums tot, racc[kMaxRegions];
  const Vec3<double> mp = cast<double>(P.moment_point);
  for (int i = 0; i < count; ++i) {
    const FaceResult& fr = res[i];
    if (fr.degenerate) {
      tot.add_degenerate();
      continue;
    }
    tot.add_face(fr.hit, fr.seeded);
    if (!(fr.pressure > T(0))) continue;
    const Vec3<double> c = cast<double>(rows.point(P.centroid[fr.face]));
    const Vec3<double> nn = cast<double>(rows.vector(P.normal[fr.face]));
    const double a = double(P.area[fr.face]), p = double(fr.pressure), d = double(fr.depth);
    tot.add_contact(a, p, d, c, nn, mp, fr.beyond, fr.extrapolated);
    if (nreg > 1)
      racc[P.region ? P.region[fr.face] : 0].add_contact(a, p, d, c, nn, mp, fr.beyond,
                                                         fr.extrapolated);
  }
  if (counters) {
    atomicAdd(&counters->boxes_tested, (unsigned long long)qs.boxes_tested);
    atomicAdd(&counters->boxes_hit, (unsigned long long)qs.boxes_hit);
    atomicAdd(&counters->triangles_tested, (unsigned long long)qs.triangles_tested);
  }
  // Slots: region g at g, the total at nreg (with one region, region 0 is the total).
  Sums* out = partials + (std::size_t(blockIdx.y) * gridDim.x + blockIdx.x) * slots;
  for (int g = 0; g <= nreg; ++g) {
    const bool total = g == nreg || nreg == 1;
    const Sums block_sum = BlockReduce(temp).Reduce(total ? tot : racc[g], Merge<Sums>{});
    if (threadIdx.x == 0) out[g] = block_sum;
    __syncthreads();  // temp is reused
  }
  for (int g = nreg + 1; g < slots; ++g)  // slots beyond this pair's (a batch of several pairs)
    if (threadIdx.x == 0) out[g] = Sums{};
}

/// Sums the block partials of each (job, slot) in a fixed order: deterministic totals.
__global__ void __launch_bounds__(kThreads)
    reduce_kernel(const Sums* partials, std::uint32_t blocks, std::int32_t slots, Sums* out) {
  __shared__ typename BlockReduce::TempStorage temp;
  const std::uint32_t job = blockIdx.x;
  for (int s = 0; s < slots; ++s) {
    Sums v;
    for (std::uint32_t b = threadIdx.x; b < blocks; b += kThreads)
      v.merge(partials[(std::size_t(job) * blocks + b) * slots + s]);
    const Sums total = BlockReduce(temp).Reduce(v, Merge<Sums>{});
    if (threadIdx.x == 0) out[std::size_t(job) * slots + s] = total;
    __syncthreads();
  }
}

using StiffnessReduce = cub::BlockReduce<StiffnessSums, kThreads, cub::BLOCK_REDUCE_WARP_REDUCTIONS>;

/// One contacting face's stiffness terms, added to `acc`: the library's StiffnessAccumulator
/// (contact/stiffness_accumulator.hpp) on the face posed by PoseRows, in double.
template <class T>
__device__ void add_face_stiffness(const PairView<T>& P, const PoseRows<T>& rows, std::uint32_t f,
                                   StiffnessSums& acc) {
  const std::int32_t j = P.f_face[f];
  const double p = double(P.f_pressure[f]);
  if (j < 0 || !(p > 0)) return;
  const T d = P.f_depth[f];
  acc.add_contact(cast<double>(rows.vector(P.normal[f])), cast<double>(rows.point(P.centroid[f])),
                  cast<double>(P.target_normal[j]), cast<double>(P.moment_point), p,
                  double(raycontact::detail::face_pressure_slope(P.k, d, f, j)), double(P.area[f]),
                  double(d));
}

/// Each thread its faces (the contact kernel's assignment), then a block reduction;
/// partials[job * gridDim.x + block].
template <class T>
__global__ void __launch_bounds__(kThreads)
    stiffness_kernel(const PairView<T>* pairs, const Job* jobs, const PoseRows<T>* poses,
                     StiffnessSums* partials) {
  __shared__ typename StiffnessReduce::TempStorage temp;
  const Job job = jobs[blockIdx.y];
  const PairView<T>& P = pairs[job.pair];
  const PoseRows<T> rows = poses[job.pose];
  StiffnessSums acc;
  const std::uint32_t stride = P.blocks * kThreads;
  int count = 0;
  for (std::uint32_t f = blockIdx.x * kThreads + threadIdx.x;
       job.fields && blockIdx.x < P.blocks && f < P.n && count < kFacesPerThread;
       f += stride, ++count)
    add_face_stiffness(P, rows, f, acc);
  const StiffnessSums block_sum = StiffnessReduce(temp).Reduce(acc, Merge<StiffnessSums>{});
  if (threadIdx.x == 0) partials[std::size_t(blockIdx.y) * gridDim.x + blockIdx.x] = block_sum;
}

__global__ void __launch_bounds__(kThreads)
    reduce_stiffness_kernel(const StiffnessSums* partials, std::uint32_t blocks,
                            StiffnessSums* out) {
  __shared__ typename StiffnessReduce::TempStorage temp;
  StiffnessSums v;
  for (std::uint32_t b = threadIdx.x; b < blocks; b += kThreads)
    v.merge(partials[std::size_t(blockIdx.x) * blocks + b]);
  const StiffnessSums total = StiffnessReduce(temp).Reduce(v, Merge<StiffnessSums>{});
  if (threadIdx.x == 0) out[blockIdx.x] = total;
}

}  // namespace

template <class T>
void launch_stiffness(const PairView<T>* pairs, const Job* jobs, std::uint32_t njobs,
                      std::uint32_t blocks, const PoseRows<T>* poses, StiffnessSums* partials,
                      StiffnessSums* out, cudaStream_t s) {
  stiffness_kernel<T><<<dim3(blocks, njobs), kThreads, 0, s>>>(pairs, jobs, poses, partials);
  RC_LAUNCH("stiffness_kernel");
  reduce_stiffness_kernel<<<njobs, kThreads, 0, s>>>(partials, blocks, out);
  RC_LAUNCH("reduce_stiffness_kernel");
}

template void launch_stiffness<float>(const PairView<float>*, const Job*, std::uint32_t,
                                      std::uint32_t, const PoseRows<float>*, StiffnessSums*,
                                      StiffnessSums*, cudaStream_t);
template void launch_stiffness<double>(const PairView<double>*, const Job*, std::uint32_t,
                                       std::uint32_t, const PoseRows<double>*, StiffnessSums*,
                                       StiffnessSums*, cudaStream_t);

template <class T>
void launch_contact(const PairView<T>* pairs, const Job* jobs, std::uint32_t njobs,
                    std::uint32_t blocks, const PoseRows<T>* poses, Sums* partials,
                    std::int32_t slots, Counters* counters, Sums* out, cudaStream_t s) {
  contact_kernel<T>
      <<<dim3(blocks, njobs), kThreads, 0, s>>>(pairs, jobs, poses, partials, slots, counters);
  RC_LAUNCH("contact_kernel");
  reduce_kernel<<<njobs, kThreads, 0, s>>>(partials, blocks, slots, out);
  RC_LAUNCH("reduce_kernel");
}

template void launch_contact<float>(const PairView<float>*, const Job*, std::uint32_t,
                                    std::uint32_t, const PoseRows<float>*, Sums*, std::int32_t,
                                    Counters*, Sums*, cudaStream_t);
template void launch_contact<double>(const PairView<double>*, const Job*, std::uint32_t,
                                     std::uint32_t, const PoseRows<double>*, Sums*, std::int32_t,
                                     Counters*, Sums*, cudaStream_t);

}  // namespace raycontact::cuda::detail
