// The contact kernels: see contact_kernels.cuh.
#include <cub/block/block_reduce.cuh>

#include <raycontact/query/nearest_hit.hpp>

#include "contact_kernels.cuh"

namespace raycontact::cuda::detail {

namespace {

struct MergeSums {
  __device__ Sums operator()(const Sums& a, const Sums& b) const {
    Sums r = a;
    r.merge(b);
    return r;
  }
};
// Warp reductions then a reduction of the warp totals: a fixed order for a fixed block size.
using BlockReduce = cub::BlockReduce<Sums, kThreads, cub::BLOCK_REDUCE_WARP_REDUCTIONS>;

/// One block covers faces blockIdx.x*256 + tid + k*blocks*256 of job blockIdx.y. Each thread
/// sums its faces, then the block reduces; partials[(job*gridDim.x + block)*slots + region].
template <class T>
__global__ void __launch_bounds__(kThreads)
    contact_kernel(const PairView<T>* pairs, const Job* jobs, const PoseRows<T>* poses,
                   Sums* partials, std::int32_t slots, Counters* counters) {
  __shared__ typename BlockReduce::TempStorage temp;
  const Job job = jobs[blockIdx.y];
  const PairView<T>& P = pairs[job.pair];
  const PoseRows<T> rows = poses[job.pose];
  const QueryOptions opt{P.k.facing_only};
  std::int32_t* cache =
      job.cache_slot != ~0u ? P.cache + std::size_t(job.cache_slot) * P.n : nullptr;
  // Per-thread sums: the total, and per region only when there are several.
  const std::int32_t nreg = P.nreg;
  Sums tot, racc[kMaxRegions];
  const Vec3<double> mp = cast<double>(P.moment_point);
  QueryStats qs;
  const std::uint32_t stride = P.blocks * kThreads;
  for (std::uint32_t f = blockIdx.x * kThreads + threadIdx.x; blockIdx.x < P.blocks && f < P.n;
       f += stride) {
    if (!(P.area[f] > T(0))) {
      tot.add_degenerate();
      if (cache) cache[f] = -1;
      if (job.fields) P.f_depth[f] = P.f_pressure[f] = P.f_thickness[f] = T(0), P.f_face[f] = -1;
      continue;
    }
    const Vec3<T> c = rows.point(P.centroid[f]), nn = rows.vector(P.normal[f]);
    const Ray<T> ray{c, nn};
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
    tot.add_face(r.target_face >= 0, r.seeded);
    if (!(r.pressure > T(0))) continue;
    const double a = double(P.area[f]), p = double(r.pressure), d = double(r.depth);
    tot.add_contact(a, p, d, cast<double>(c), cast<double>(nn), mp, r.beyond_thickness,
                    r.extrapolated);
    if (nreg > 1)
      racc[P.region ? P.region[f] : 0].add_contact(a, p, d, cast<double>(c), cast<double>(nn), mp,
                                                   r.beyond_thickness, r.extrapolated);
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
    const Sums block_sum = BlockReduce(temp).Reduce(total ? tot : racc[g], MergeSums{});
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
    const Sums total = BlockReduce(temp).Reduce(v, MergeSums{});
    if (threadIdx.x == 0) out[std::size_t(job) * slots + s] = total;
    __syncthreads();
  }
}

}  // namespace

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
