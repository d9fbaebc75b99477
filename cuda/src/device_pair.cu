// The CUDA back end: device-resident pairs, the LBVH tree build, batched contact kernels with
// deterministic on-device reductions. See cuda/include/raycontact/cuda/device_pair.hpp.
#include <cuda_runtime.h>
#include <thrust/device_ptr.h>
#include <thrust/execution_policy.h>
#include <thrust/functional.h>
#include <thrust/reduce.h>
#include <thrust/sort.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <string>

#include <raycontact/core/error.hpp>
#include <raycontact/cuda/device_pair.hpp>
#include <raycontact/query/nearest_hit.hpp>

namespace raycontact::cuda {

namespace {

void check(cudaError_t e, const char* call) {
  if (e != cudaSuccess) throw Error(std::string("CUDA: ") + call + " failed: " + cudaGetErrorName(e) + ": " + cudaGetErrorString(e));
}
#define RC_CUDA(call) check((call), #call)
#define RC_LAUNCH(what) check(cudaGetLastError(), what)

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

constexpr int kThreads = 256;
constexpr int kFields = 19;  // doubles per Sums
constexpr int kMaxRegions = 4;
constexpr int kFacesPerThread = 2;

/// Partial sums of one region of one evaluation (doubles: exact counts up to 2^53).
struct Sums {
  double v[kFields];
  // 0 faces, 1 beyond, 2 extrap, 3 area, 4 pa, 5 p, 6 pmax, 7-9 force, 10-12 moment, 13-15 pac,
  // 16 faces_with_hit, 17 cache_seeds, 18 degenerate
};

template <class T>
struct PairView {
  TreeView<Aabb<T>> tree;
  const Vec3<T>* centroid;
  const Vec3<T>* normal;
  const T* area;
  const std::int32_t* region;  // nullptr: one region
  std::int32_t nreg;
  std::uint32_t n;
  std::uint32_t blocks;  // this pair's blocks per job (a fixed function of n: results do not depend on batching)
  FaceKernelParams<T> k;
  Vec3<T> moment_point;
  std::int32_t* cache;  // n per slot
  T* f_depth;           // per-face outputs (job.fields)
  T* f_pressure;
  T* f_thickness;
  std::int32_t* f_face;
};

struct Job {
  std::uint32_t pair, pose, cache_slot, fields;  // cache_slot ~0u: no cache
};

struct Counters {
  unsigned long long boxes_tested, boxes_hit, triangles_tested;
};

__device__ void block_reduce(double (&v)[kFields], double* shared /* [kThreads/32][kFields] */) {
  const int lane = threadIdx.x & 31, warp = threadIdx.x >> 5;
#pragma unroll
  for (int i = 0; i < kFields; ++i)
    for (int o = 16; o > 0; o >>= 1) {
      const double x = __shfl_down_sync(0xffffffffu, v[i], o);
      v[i] = i == 6 ? fmax(v[i], x) : v[i] + x;
    }
  if (lane == 0)
    for (int i = 0; i < kFields; ++i) shared[warp * kFields + i] = v[i];
  __syncthreads();
  if (warp == 0) {
    for (int i = 0; i < kFields; ++i) v[i] = lane < kThreads / 32 ? shared[lane * kFields + i] : 0.0;
#pragma unroll
    for (int i = 0; i < kFields; ++i)
      for (int o = 16; o > 0; o >>= 1) {
        const double x = __shfl_down_sync(0xffffffffu, v[i], o);
        v[i] = i == 6 ? fmax(v[i], x) : v[i] + x;
      }
  }
  __syncthreads();
}

/// One block covers faces blockIdx.x*256 + tid + k*gridDim.x*256 of job blockIdx.y. Each thread
/// sums its faces, then the block reduces; partials[(job*gridDim.x + block)*slots + region].
template <class T>
__global__ void __launch_bounds__(kThreads) contact_kernel(const PairView<T>* pairs, const Job* jobs, const T* poses,
                                                           Sums* partials, std::int32_t slots, Counters* counters) {
  __shared__ double shared[(kThreads / 32) * kFields];
  const Job job = jobs[blockIdx.y];
  const PairView<T>& P = pairs[job.pair];
  const T* m = poses + 12 * job.pose;
  const QueryOptions opt{P.k.facing_only};
  std::int32_t* cache = job.cache_slot != ~0u ? P.cache + std::size_t(job.cache_slot) * P.n : nullptr;
  // Per-thread sums: the total in registers; per region (only when there are several) in a small
  // local array.
  const std::int32_t nreg = P.nreg;
  double tot[kFields], racc[kMaxRegions][kFields];
  for (int i = 0; i < kFields; ++i) tot[i] = 0.0;
  if (nreg > 1)
    for (int g = 0; g < nreg; ++g)
      for (int i = 0; i < kFields; ++i) racc[g][i] = 0.0;
  QueryStats qs;
  const std::uint32_t stride = P.blocks * kThreads;
  for (std::uint32_t f = blockIdx.x * kThreads + threadIdx.x; blockIdx.x < P.blocks && f < P.n; f += stride) {
    if (!(P.area[f] > T(0))) {
      tot[18] += 1.0;
      if (cache) cache[f] = -1;
      if (job.fields) P.f_depth[f] = P.f_pressure[f] = P.f_thickness[f] = T(0), P.f_face[f] = -1;
      continue;
    }
    const Vec3<T> c0 = P.centroid[f], n0 = P.normal[f];
    // Same association as the host (Eigen): ((r0 x + r1 y) + r2 z) + t.
    const Vec3<T> c{m[0] * c0.x + m[1] * c0.y + m[2] * c0.z + m[9], m[3] * c0.x + m[4] * c0.y + m[5] * c0.z + m[10],
                    m[6] * c0.x + m[7] * c0.y + m[8] * c0.z + m[11]};
    const Vec3<T> nn{m[0] * n0.x + m[1] * n0.y + m[2] * n0.z, m[3] * n0.x + m[4] * n0.y + m[5] * n0.z,
                     m[6] * n0.x + m[7] * n0.y + m[8] * n0.z};
    const Ray<T> ray{c, nn};
    const std::int32_t cached = cache ? cache[f] : -1;
    const RayHit<T> seed = cached >= 0 ? intersect_face(P.tree, ray, P.k.t_min, P.k.t_max, cached, opt) : RayHit<T>::none();
    const RayHit<T> hit = nearest_hit(P.tree, ray, P.k.t_min, P.k.t_max, opt, seed, counters ? &qs : nullptr);
    const FaceContact<T> r = face_contact(hit, P.k, f, seed.valid());
    if (cache) cache[f] = r.target_face;
    if (job.fields) P.f_depth[f] = r.depth, P.f_pressure[f] = r.pressure, P.f_thickness[f] = r.thickness, P.f_face[f] = r.target_face;
    tot[16] += r.target_face >= 0 ? 1.0 : 0.0;
    tot[17] += r.seeded ? 1.0 : 0.0;
    if (!(r.pressure > T(0))) continue;
    const double a = double(P.area[f]), p = double(r.pressure);
    const double cx = double(c.x), cy = double(c.y), cz = double(c.z);
    const double fx = -p * a * double(nn.x), fy = -p * a * double(nn.y), fz = -p * a * double(nn.z);
    const double rx = cx - double(P.moment_point.x), ry = cy - double(P.moment_point.y), rz = cz - double(P.moment_point.z);
    const double mx = ry * fz - rz * fy, my = rz * fx - rx * fz, mz = rx * fy - ry * fx;
    auto add = [&](double* v) {
      v[0] += 1.0;
      v[1] += r.beyond_thickness ? 1.0 : 0.0;
      v[2] += r.extrapolated ? 1.0 : 0.0;
      v[3] += a;
      v[4] += p * a;
      v[5] += p;
      v[6] = fmax(v[6], p);
      v[7] += fx, v[8] += fy, v[9] += fz;
      v[10] += mx, v[11] += my, v[12] += mz;
      v[13] += p * a * cx, v[14] += p * a * cy, v[15] += p * a * cz;
    };
    add(tot);
    if (nreg > 1) add(racc[P.region ? P.region[f] : 0]);
  }
  if (counters) {
    atomicAdd(&counters->boxes_tested, (unsigned long long)qs.boxes_tested);
    atomicAdd(&counters->boxes_hit, (unsigned long long)qs.boxes_hit);
    atomicAdd(&counters->triangles_tested, (unsigned long long)qs.triangles_tested);
  }
  // Slots: region g at g, the total at nreg (with one region, region 0 is the total).
  Sums* out = partials + (std::size_t(blockIdx.y) * gridDim.x + blockIdx.x) * slots;
  for (int g = 0; g <= nreg; ++g) {
    double v[kFields];
    const bool total = g == nreg || nreg == 1;
    for (int i = 0; i < kFields; ++i) v[i] = total ? tot[i] : racc[g][i];
    block_reduce(v, shared);
    if (threadIdx.x == 0)
      for (int i = 0; i < kFields; ++i) out[g].v[i] = v[i];
  }
  for (int g = nreg + 1; g < slots; ++g)  // slots beyond this pair's (a batch of several pairs)
    if (threadIdx.x == 0)
      for (int i = 0; i < kFields; ++i) out[g].v[i] = 0.0;
}

/// Sums the block partials of each (job, slot) in a fixed order: deterministic totals.
__global__ void __launch_bounds__(kThreads) reduce_kernel(const Sums* partials, std::uint32_t blocks, std::int32_t slots, Sums* out) {
  __shared__ double shared[(kThreads / 32) * kFields];
  const std::uint32_t job = blockIdx.x;
  for (int s = 0; s < slots; ++s) {
    double v[kFields];
    for (int i = 0; i < kFields; ++i) v[i] = 0.0;
    for (std::uint32_t b = threadIdx.x; b < blocks; b += kThreads) {
      const Sums& x = partials[(std::size_t(job) * blocks + b) * slots + s];
      for (int i = 0; i < kFields; ++i) v[i] = i == 6 ? fmax(v[i], x.v[i]) : v[i] + x.v[i];
    }
    block_reduce(v, shared);
    if (threadIdx.x == 0)
      for (int i = 0; i < kFields; ++i) out[std::size_t(job) * slots + s].v[i] = v[i];
  }
}

// ---- LBVH build (Karras 2012) -------------------------------------------------------------

template <class T>
__device__ T round_down(double x);
template <class T>
__device__ T round_up(double x);
template <>
__device__ float round_down<float>(double x) { return __double2float_rd(x); }
template <>
__device__ float round_up<float>(double x) { return __double2float_ru(x); }
template <>
__device__ double round_down<double>(double x) { return x; }
template <>
__device__ double round_up<double>(double x) { return x; }

template <class T>
__global__ void leaf_kernel(const Vec3<T>* verts, const std::uint32_t* faces, std::uint32_t n, TriangleEdges<T>* edges,
                            Aabb<T>* boxes, double* cx, double* cy, double* cz) {
  const std::uint32_t f = blockIdx.x * blockDim.x + threadIdx.x;
  if (f >= n) return;
  const Vec3<T> a = verts[faces[3 * f]], b = verts[faces[3 * f + 1]], c = verts[faces[3 * f + 2]];
  edges[f] = make_triangle_edges(a, b, c);
  double lo[3], hi[3];
  for (int k = 0; k < 3; ++k) {
    lo[k] = fmin(fmin(double(a[k]), double(b[k])), double(c[k]));
    hi[k] = fmax(fmax(double(a[k]), double(b[k])), double(c[k]));
  }
  const double ext = fmax(fmax(hi[0] - lo[0], hi[1] - lo[1]), hi[2] - lo[2]);
  const double pad = double(ScalarTraits<T>::box_padding) * ext + double(ScalarTraits<T>::box_padding_abs);
  Aabb<T> box;
  box.lo = {round_down<T>(lo[0] - pad), round_down<T>(lo[1] - pad), round_down<T>(lo[2] - pad)};
  box.hi = {round_up<T>(hi[0] + pad), round_up<T>(hi[1] + pad), round_up<T>(hi[2] + pad)};
  boxes[f] = box;
  cx[f] = (double(a.x) + double(b.x) + double(c.x)) / 3.0;
  cy[f] = (double(a.y) + double(b.y) + double(c.y)) / 3.0;
  cz[f] = (double(a.z) + double(b.z) + double(c.z)) / 3.0;
}

__device__ std::uint32_t spread_bits(std::uint32_t x) {  // 10 bits -> every third of 30
  x = (x * 0x00010001u) & 0xFF0000FFu;
  x = (x * 0x00000101u) & 0x0F00F00Fu;
  x = (x * 0x00000011u) & 0xC30C30C3u;
  x = (x * 0x00000005u) & 0x49249249u;
  return x;
}

__global__ void morton_kernel(const double* cx, const double* cy, const double* cz, std::uint32_t n, const double* bounds,
                              unsigned long long* keys) {
  const std::uint32_t f = blockIdx.x * blockDim.x + threadIdx.x;
  if (f >= n) return;
  auto q = [&](double v, int k) {
    const double lo = bounds[k], ext = bounds[3 + k] - bounds[k];
    const double s = ext > 0 ? (v - lo) / ext : 0.5;
    return std::uint32_t(fmin(fmax(s * 1024.0, 0.0), 1023.0));
  };
  const std::uint32_t code = (spread_bits(q(cx[f], 0)) << 2) | (spread_bits(q(cy[f], 1)) << 1) | spread_bits(q(cz[f], 2));
  keys[f] = (static_cast<unsigned long long>(code) << 32) | f;
}

__device__ int delta(const unsigned long long* keys, std::int64_t n, std::int64_t i, std::int64_t j) {
  if (j < 0 || j >= n) return -1;
  return __clzll(keys[i] ^ keys[j]);  // keys are unique (face index in the low bits)
}

/// Internal node i in [0, n-2] (Karras 2012, Fig. 4); children: < n-1 internal, else leaf + (n-1).
__global__ void karras_kernel(const unsigned long long* keys, std::uint32_t n, std::uint32_t* left, std::uint32_t* right,
                              std::uint32_t* parent) {
  const std::int64_t i = blockIdx.x * std::int64_t(blockDim.x) + threadIdx.x;
  const std::int64_t nn = n;
  if (i >= nn - 1) return;
  const int d = delta(keys, nn, i, i + 1) - delta(keys, nn, i, i - 1) >= 0 ? 1 : -1;
  const int dmin = delta(keys, nn, i, i - d);
  std::int64_t lmax = 2;
  while (delta(keys, nn, i, i + lmax * d) > dmin) lmax *= 2;
  std::int64_t l = 0;
  for (std::int64_t t = lmax / 2; t >= 1; t /= 2)
    if (delta(keys, nn, i, i + (l + t) * d) > dmin) l += t;
  const std::int64_t j = i + l * d;
  const int dnode = delta(keys, nn, i, j);
  std::int64_t s = 0;
  for (std::int64_t div = 2;; div *= 2) {
    const std::int64_t t = (l + div - 1) / div;
    if (delta(keys, nn, i, i + (s + t) * d) > dnode) s += t;
    if (t <= 1) break;
  }
  const std::int64_t gamma = i + s * d + (d < 0 ? -1 : 0);
  const std::uint32_t lo = std::uint32_t(i < j ? i : j), hi = std::uint32_t(i < j ? j : i);
  const std::uint32_t L = lo == gamma ? std::uint32_t(gamma) + (n - 1) : std::uint32_t(gamma);
  const std::uint32_t R = hi == gamma + 1 ? std::uint32_t(gamma + 1) + (n - 1) : std::uint32_t(gamma + 1);
  left[i] = L;
  right[i] = R;
  parent[L] = std::uint32_t(i);
  parent[R] = std::uint32_t(i);
}

template <class T>
__device__ Aabb<T> load_box(const Aabb<T>* b) {
  Aabb<T> x;
  x.lo = {__ldcg(&b->lo.x), __ldcg(&b->lo.y), __ldcg(&b->lo.z)};
  x.hi = {__ldcg(&b->hi.x), __ldcg(&b->hi.y), __ldcg(&b->hi.z)};
  return x;
}

/// Bottom-up: the second child to arrive at a node computes its box and leaf count.
template <class T>
__global__ void refit_kernel(const unsigned long long* keys, const Aabb<T>* face_boxes, std::uint32_t n, const std::uint32_t* left,
                             const std::uint32_t* right, const std::uint32_t* parent, Aabb<T>* box, std::uint32_t* leaves,
                             unsigned int* arrived) {
  const std::uint32_t k = blockIdx.x * blockDim.x + threadIdx.x;
  if (k >= n) return;
  std::uint32_t node = k + (n - 1);
  box[node] = face_boxes[std::uint32_t(keys[k] & 0xffffffffu)];
  leaves[node] = 1;
  while (node != 0) {
    __threadfence();
    node = parent[node];
    if (atomicAdd(&arrived[node], 1u) == 0) return;  // the sibling finishes this node
    __threadfence();
    const std::uint32_t a = left[node], b = right[node];
    const Aabb<T> ba = load_box(box + a), bb = load_box(box + b);  // written by other threads: bypass L1
    Aabb<T> u;
    u.lo = {fmin(ba.lo.x, bb.lo.x), fmin(ba.lo.y, bb.lo.y), fmin(ba.lo.z, bb.lo.z)};
    u.hi = {fmax(ba.hi.x, bb.hi.x), fmax(ba.hi.y, bb.hi.y), fmax(ba.hi.z, bb.hi.z)};
    box[node] = u;
    leaves[node] = __ldcg(leaves + a) + __ldcg(leaves + b);
  }
}

/// Each node finds its depth-first pre-order position by walking to the root, and writes itself
/// (and, for leaves, its triangle) in the layout of Tree<Aabb<T>>.
template <class T>
__global__ void layout_kernel(const unsigned long long* keys, const TriangleEdges<T>* edges, std::uint32_t n,
                              const std::uint32_t* left, const std::uint32_t* right, const std::uint32_t* parent,
                              const Aabb<T>* box, const std::uint32_t* leaves, Node<Aabb<T>>* nodes, TriangleEdges<T>* tris,
                              std::uint32_t* face_ids, std::uint32_t* face_slots, unsigned int* max_depth) {
  const std::uint32_t x = blockIdx.x * blockDim.x + threadIdx.x;
  if (x >= 2 * n - 1) return;
  std::uint32_t pre = 0, depth = 1, c = x;
  while (c != 0) {  // node 0 is the root (internal, or the only leaf)
    const std::uint32_t p = parent[c];
    pre += c == left[p] ? 1u : 1u + (2u * leaves[left[p]] - 1u);
    ++depth;
    c = p;
  }
  atomicMax(max_depth, depth);
  Node<Aabb<T>> nd;
  nd.bv = box[x];
  if (x >= n - 1) {
    const std::uint32_t slot = x - (n - 1), face = std::uint32_t(keys[slot] & 0xffffffffu);
    nd.index = slot;
    nd.count = 1;
    tris[slot] = edges[face];
    face_ids[slot] = face;
    face_slots[face] = slot;
  } else {
    nd.index = pre + 1u + (2u * leaves[left[x]] - 1u);
    nd.count = 0;
  }
  nodes[pre] = nd;
}

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

bool device_available() {
  int n = 0;
  return cudaGetDeviceCount(&n) == cudaSuccess && n > 0;
}

std::string device_name() {
  int n = 0;
  const cudaError_t e = cudaGetDeviceCount(&n);
  if (e != cudaSuccess) return std::string("no CUDA device (") + cudaGetErrorString(e) + ")";
  if (n == 0) return "no CUDA device";
  cudaDeviceProp p{};
  if (cudaGetDeviceProperties(&p, 0) != cudaSuccess) return "unknown CUDA device";
  return p.name;
}

Policy::Policy() {
  cudaStream_t s = nullptr;
  RC_CUDA(cudaStreamCreateWithFlags(&s, cudaStreamNonBlocking));
  stream_ = s;
}
Policy::~Policy() {
  if (stream_) cudaStreamDestroy(static_cast<cudaStream_t>(stream_));
}
void Policy::synchronize() const { RC_CUDA(cudaStreamSynchronize(static_cast<cudaStream_t>(stream_))); }

template <class T>
struct DevicePair<T>::Impl {
  cudaStream_t stream = nullptr;
  std::uint32_t n = 0;
  std::int32_t nreg = 1;
  DeviceTreeInfo info;
  Buffer<Vec3<T>> centroid, normal;
  Buffer<T> area, casting_h, target_h, f_depth, f_pressure, f_thickness;
  Buffer<std::int32_t> region, cache, f_face;
  std::uint32_t cache_slots = 0;
  Buffer<Node<Aabb<T>>> nodes;
  Buffer<TriangleEdges<T>> tris;
  Buffer<std::uint32_t> face_ids, face_slots;
  FaceKernelParams<T> k{};
  Vec3<T> moment_point{};
  // per-call scratch
  Buffer<PairView<T>> view;
  Buffer<Job> jobs;
  Buffer<T> poses;
  Buffer<Sums> partials, sums;
  Buffer<Counters> counters;
  Pinned<T> h_poses;
  Pinned<Sums> h_sums;
  Pinned<Counters> h_counters;
  cudaGraphExec_t graph = nullptr;
  std::string graph_key;
  ~Impl() {
    if (graph) cudaGraphExecDestroy(graph);
  }

  PairView<T> make_view() const {
    PairView<T> v;
    std::memset(static_cast<void*>(&v), 0, sizeof v);  // padding too: the bytes are the graph's key
    v.tree = {nodes.p, std::uint32_t(nodes.n), tris.p, face_ids.p, face_slots.p, std::uint32_t(face_ids.n)};
    v.centroid = centroid.p;
    v.normal = normal.p;
    v.area = area.p;
    v.region = region.p;
    v.nreg = nreg;
    v.n = n;
    v.blocks = std::max(1u, (n + kThreads * kFacesPerThread - 1) / (kThreads * kFacesPerThread));
    v.k = k;
    v.k.casting_h = casting_h.p;
    v.k.target_h = target_h.p;
    v.moment_point = moment_point;
    v.cache = cache.p;
    v.f_depth = f_depth.p;
    v.f_pressure = f_pressure.p;
    v.f_thickness = f_thickness.p;
    v.f_face = f_face.p;
    return v;
  }
  void ensure_cache(std::uint32_t slots) {
    if (slots <= cache_slots) return;
    Buffer<std::int32_t> bigger;
    bigger.resize(std::size_t(slots) * n);
    RC_CUDA(cudaMemsetAsync(bigger.p, 0xff, bigger.n * sizeof(std::int32_t), stream));  // -1
    if (cache.p)
      RC_CUDA(cudaMemcpyAsync(bigger.p, cache.p, std::size_t(cache_slots) * n * sizeof(std::int32_t), cudaMemcpyDeviceToDevice, stream));
    std::swap(cache.p, bigger.p);
    std::swap(cache.n, bigger.n);
    cache_slots = slots;
  }
};

template <class T>
void DevicePair<T>::ImplDeleter::operator()(Impl* p) const {
  delete p;
}
template <class T>
DevicePair<T>::~DevicePair() = default;
template <class T>
DevicePair<T>::DevicePair(DevicePair&&) noexcept = default;
template <class T>
DevicePair<T>& DevicePair<T>::operator=(DevicePair&&) noexcept = default;

template <class T>
void DevicePair<T>::init(const Policy& policy, const HostPairData<T>& d) {
  impl_.reset(new Impl());
  Impl& m = *impl_;
  m.stream = static_cast<cudaStream_t>(policy.native_stream());
  const cudaStream_t s = m.stream;
  const TriangleMesh<T>& c = *d.casting;
  if (c.face_count() > 0xffffffffu / 2 || d.target->face_count() > 0x7fffffffu) throw Error("cuda: mesh too large");
  m.n = std::uint32_t(c.face_count());
  m.nreg = d.region_count;
  if (m.nreg > kMaxRegions) throw Error("cuda: at most " + std::to_string(kMaxRegions) + " regions per pair");
  m.k = d.params;
  m.moment_point = d.moment_point;
  m.centroid.upload(c.centroids().data(), c.face_count(), s);
  m.normal.upload(c.normals().data(), c.face_count(), s);
  m.area.upload(c.areas().data(), c.face_count(), s);
  if (!d.casting_thickness->empty()) m.casting_h.upload(d.casting_thickness->data(), d.casting_thickness->size(), s);
  if (!d.target_thickness->empty()) m.target_h.upload(d.target_thickness->data(), d.target_thickness->size(), s);
  if (!d.casting_region->empty()) m.region.upload(d.casting_region->data(), d.casting_region->size(), s);
  m.f_depth.resize(m.n), m.f_pressure.resize(m.n), m.f_thickness.resize(m.n), m.f_face.resize(m.n);

  const TriangleMesh<T>& t = *d.target;
  const std::uint32_t nt = std::uint32_t(t.face_count());
  if (nt == 0 || m.n == 0) throw Error("cuda: empty casting or target mesh");
  if (d.host_tree) {  // copy the host's binary AABB tree
    const auto t0 = std::chrono::steady_clock::now();
    const Tree<Aabb<T>>& h = *d.host_tree;
    m.nodes.upload(h.nodes.data(), h.nodes.size(), s);
    m.tris.upload(h.triangles.data(), h.triangles.size(), s);
    m.face_ids.upload(h.face_ids.data(), h.face_ids.size(), s);
    m.face_slots.upload(h.face_slots.data(), h.face_slots.size(), s);
    RC_CUDA(cudaStreamSynchronize(s));
    m.info = {h.nodes.size(), h.depth, ms_since(t0)};
    return;
  }
  // LBVH on the device.
  cudaEvent_t e0, e1;
  RC_CUDA(cudaEventCreate(&e0));
  RC_CUDA(cudaEventCreate(&e1));
  Buffer<Vec3<T>> verts;
  Buffer<std::uint32_t> faces;
  verts.upload(t.vertices().data(), t.vertex_count(), s);
  faces.upload(reinterpret_cast<const std::uint32_t*>(t.faces().data()), 3 * std::size_t(nt), s);
  RC_CUDA(cudaEventRecord(e0, s));
  Buffer<TriangleEdges<T>> edges;
  Buffer<Aabb<T>> face_boxes, box;
  Buffer<double> cx, cy, cz, bounds;
  Buffer<unsigned long long> keys;
  Buffer<std::uint32_t> left, right, parent, leaves;
  Buffer<unsigned int> arrived, max_depth;
  edges.resize(nt), face_boxes.resize(nt), cx.resize(nt), cy.resize(nt), cz.resize(nt), keys.resize(nt);
  const std::uint32_t nodes = 2 * nt - 1;
  box.resize(nodes), leaves.resize(nodes), parent.resize(nodes), arrived.resize(nodes);
  left.resize(std::max(1u, nt - 1)), right.resize(std::max(1u, nt - 1));
  bounds.resize(6), max_depth.resize(1);
  const unsigned g = (nt + kThreads - 1) / kThreads;
  leaf_kernel<T><<<g, kThreads, 0, s>>>(verts.p, faces.p, nt, edges.p, face_boxes.p, cx.p, cy.p, cz.p);
  RC_LAUNCH("leaf_kernel");
  double hb[6];
  {
    auto pol = thrust::cuda::par.on(s);
    double* arr[3] = {cx.p, cy.p, cz.p};
    for (int k = 0; k < 3; ++k) {
      thrust::device_ptr<double> p(arr[k]);
      hb[k] = thrust::reduce(pol, p, p + nt, INFINITY, thrust::minimum<double>());
      hb[3 + k] = thrust::reduce(pol, p, p + nt, -INFINITY, thrust::maximum<double>());
    }
  }
  bounds.upload(hb, 6, s);
  morton_kernel<<<g, kThreads, 0, s>>>(cx.p, cy.p, cz.p, nt, bounds.p, keys.p);
  RC_LAUNCH("morton_kernel");
  thrust::sort(thrust::cuda::par.on(s), thrust::device_ptr<unsigned long long>(keys.p),
               thrust::device_ptr<unsigned long long>(keys.p) + nt);
  if (nt > 1) {
    karras_kernel<<<(nt - 1 + kThreads - 1) / kThreads, kThreads, 0, s>>>(keys.p, nt, left.p, right.p, parent.p);
    RC_LAUNCH("karras_kernel");
  }
  RC_CUDA(cudaMemsetAsync(arrived.p, 0, nodes * sizeof(unsigned int), s));
  RC_CUDA(cudaMemsetAsync(max_depth.p, 0, sizeof(unsigned int), s));
  refit_kernel<T><<<g, kThreads, 0, s>>>(keys.p, face_boxes.p, nt, left.p, right.p, parent.p, box.p, leaves.p, arrived.p);
  RC_LAUNCH("refit_kernel");
  m.nodes.resize(nodes), m.tris.resize(nt), m.face_ids.resize(nt), m.face_slots.resize(nt);
  layout_kernel<T><<<(nodes + kThreads - 1) / kThreads, kThreads, 0, s>>>(keys.p, edges.p, nt, left.p, right.p, parent.p, box.p,
                                                                          leaves.p, m.nodes.p, m.tris.p, m.face_ids.p,
                                                                          m.face_slots.p, max_depth.p);
  RC_LAUNCH("layout_kernel");
  RC_CUDA(cudaEventRecord(e1, s));
  unsigned int depth = 0;
  RC_CUDA(cudaMemcpyAsync(&depth, max_depth.p, sizeof depth, cudaMemcpyDeviceToHost, s));
  RC_CUDA(cudaStreamSynchronize(s));
  float ms = 0;
  RC_CUDA(cudaEventElapsedTime(&ms, e0, e1));
  cudaEventDestroy(e0);
  cudaEventDestroy(e1);
  if (depth > max_tree_depth) throw Error("cuda: LBVH depth " + std::to_string(depth) + " exceeds the traversal limit");
  m.info = {nodes, depth, double(ms)};
}

namespace {
template <class T>
void pose_rows(const Pose<T>& pose, T* out) {
  const Eigen::Matrix<T, 4, 4> M = pose.matrix();
  if (!M.allFinite()) throw Error("cuda evaluate: the pose has NaN or Inf entries");
  const Eigen::Matrix<T, 3, 3> R = pose.linear();
  if (!((R.transpose() * R - Eigen::Matrix<T, 3, 3>::Identity()).cwiseAbs().maxCoeff() < T(1e-3)))
    throw Error("cuda evaluate: the pose's rotation part is not orthonormal");
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) out[3 * r + c] = M(r, c);
  out[9] = M(0, 3), out[10] = M(1, 3), out[11] = M(2, 3);
}

template <class T>
ContactSummary<T> finish(const Sums& s) {
  ContactSummary<T> out;
  out.contacting_faces = std::size_t(s.v[0]);
  out.faces_beyond_thickness = std::size_t(s.v[1]);
  out.faces_extrapolated = std::size_t(s.v[2]);
  out.contact_area = T(s.v[3]);
  out.force = {T(s.v[7]), T(s.v[8]), T(s.v[9])};
  out.moment = {T(s.v[10]), T(s.v[11]), T(s.v[12])};
  if (s.v[4] > 0) out.center_of_pressure = {T(s.v[13] / s.v[4]), T(s.v[14] / s.v[4]), T(s.v[15] / s.v[4])};
  if (s.v[3] > 0) out.mean_pressure_area_weighted = T(s.v[4] / s.v[3]);
  if (s.v[0] > 0) out.mean_pressure_per_face = T(s.v[5] / s.v[0]);
  out.max_pressure = T(s.v[6]);
  return out;
}

/// Runs jobs over one or more pairs (all on `lead`'s stream) and returns one report per job.
template <class T>
std::vector<ContactReport<T>> run_jobs(typename DevicePair<T>::Impl& lead, const std::vector<typename DevicePair<T>::Impl*>& pairs,
                                       const std::vector<Job>& jobs, const std::vector<Pose<T>>& poses, QueryStats* stats) {
  const cudaStream_t s = lead.stream;
  std::int32_t slots = 1;
  std::uint32_t blocks = 1;
  std::vector<PairView<T>> views;
  for (auto* p : pairs) {
    if (p->stream != s) throw Error("cuda evaluate_pairs: all pairs must use the same policy (stream)");
    slots = std::max(slots, p->nreg + 1);
    views.push_back(p->make_view());
    blocks = std::max(blocks, views.back().blocks);
  }
  const std::uint32_t nj = std::uint32_t(jobs.size());
  // The per-call work (pose copy, two kernels, sums copy) is one CUDA graph, captured again only
  // when what it reads changes (pairs' device pointers, jobs, sizes): a replay costs one launch.
  std::string key(reinterpret_cast<const char*>(views.data()), views.size() * sizeof(PairView<T>));
  key.append(reinterpret_cast<const char*>(jobs.data()), jobs.size() * sizeof(Job));
  key += std::to_string(poses.size()) + (stats ? "s" : "-");
  lead.h_poses.reserve(12 * poses.size());
  for (std::size_t i = 0; i < poses.size(); ++i) pose_rows(poses[i], lead.h_poses.p + 12 * i);
  if (key != lead.graph_key || !lead.graph) {
    if (lead.graph) cudaGraphExecDestroy(lead.graph), lead.graph = nullptr;
    lead.graph_key.clear();
    lead.view.upload(views.data(), views.size(), s);
    lead.jobs.upload(jobs.data(), jobs.size(), s);
    lead.poses.resize(12 * poses.size());
    lead.partials.resize(std::size_t(nj) * blocks * slots);
    lead.sums.resize(std::size_t(nj) * slots);
    lead.h_sums.reserve(std::size_t(nj) * slots);
    lead.counters.resize(1);
    lead.h_counters.reserve(1);
    RC_CUDA(cudaStreamSynchronize(s));  // the uploads above read pageable memory
    cudaGraph_t graph = nullptr;
    RC_CUDA(cudaStreamBeginCapture(s, cudaStreamCaptureModeThreadLocal));
    RC_CUDA(cudaMemcpyAsync(lead.poses.p, lead.h_poses.p, 12 * poses.size() * sizeof(T), cudaMemcpyHostToDevice, s));
    if (stats) RC_CUDA(cudaMemsetAsync(lead.counters.p, 0, sizeof(Counters), s));
    contact_kernel<T><<<dim3(blocks, nj), kThreads, 0, s>>>(lead.view.p, lead.jobs.p, lead.poses.p, lead.partials.p, slots,
                                                           stats ? lead.counters.p : nullptr);
    reduce_kernel<<<nj, kThreads, 0, s>>>(lead.partials.p, blocks, slots, lead.sums.p);
    RC_CUDA(cudaMemcpyAsync(lead.h_sums.p, lead.sums.p, std::size_t(nj) * slots * sizeof(Sums), cudaMemcpyDeviceToHost, s));
    if (stats) RC_CUDA(cudaMemcpyAsync(lead.h_counters.p, lead.counters.p, sizeof(Counters), cudaMemcpyDeviceToHost, s));
    RC_CUDA(cudaStreamEndCapture(s, &graph));
    RC_LAUNCH("contact_kernel / reduce_kernel capture");
    const cudaError_t e = cudaGraphInstantiate(&lead.graph, graph, 0);
    cudaGraphDestroy(graph);
    check(e, "cudaGraphInstantiate");
    lead.graph_key = key;
  }
  RC_CUDA(cudaGraphLaunch(lead.graph, s));
  RC_CUDA(cudaStreamSynchronize(s));
  if (stats) {
    const Counters& hc = *lead.h_counters.p;
    stats->boxes_tested += hc.boxes_tested, stats->boxes_hit += hc.boxes_hit, stats->triangles_tested += hc.triangles_tested;
    stats->triangles_exact += hc.triangles_tested;  // binary tree: every tested triangle is an exact test
  }
  std::vector<ContactReport<T>> out(nj);
  for (std::uint32_t j = 0; j < nj; ++j) {
    const auto* p = pairs[jobs[j].pair];
    const Sums& tot = lead.h_sums.p[std::size_t(j) * slots + p->nreg];
    ContactReport<T>& r = out[j];
    r.total = finish<T>(tot);
    r.faces_with_hit = std::size_t(tot.v[16]);
    r.cache_seeds = std::size_t(tot.v[17]);
    r.degenerate_faces_skipped = std::size_t(tot.v[18]);
    for (std::int32_t g = 0; g < p->nreg; ++g) r.regions.push_back(finish<T>(lead.h_sums.p[std::size_t(j) * slots + g]));
  }
  return out;
}
}  // namespace

template <class T>
ContactReport<T> DevicePair<T>::evaluate(const Pose<T>& pose, ContactFields<T>* fields, bool use_cache, QueryStats* stats) {
  Impl& m = *impl_;
  if (use_cache) m.ensure_cache(1);
  const std::vector<Job> jobs{{0u, 0u, use_cache ? 0u : ~0u, fields ? 1u : 0u}};
  auto r = run_jobs<T>(m, {&m}, jobs, {pose}, stats);
  if (fields) {
    fields->depth.resize(m.n), fields->pressure.resize(m.n), fields->thickness.resize(m.n), fields->target_face.resize(m.n);
    RC_CUDA(cudaMemcpyAsync(fields->depth.data(), m.f_depth.p, m.n * sizeof(T), cudaMemcpyDeviceToHost, m.stream));
    RC_CUDA(cudaMemcpyAsync(fields->pressure.data(), m.f_pressure.p, m.n * sizeof(T), cudaMemcpyDeviceToHost, m.stream));
    RC_CUDA(cudaMemcpyAsync(fields->thickness.data(), m.f_thickness.p, m.n * sizeof(T), cudaMemcpyDeviceToHost, m.stream));
    RC_CUDA(cudaMemcpyAsync(fields->target_face.data(), m.f_face.p, m.n * sizeof(std::int32_t), cudaMemcpyDeviceToHost, m.stream));
    RC_CUDA(cudaStreamSynchronize(m.stream));
  }
  return r[0];
}

template <class T>
std::vector<ContactReport<T>> DevicePair<T>::evaluate_batch(const std::vector<Pose<T>>& poses, bool use_cache) {
  Impl& m = *impl_;
  if (poses.empty()) return {};
  if (use_cache) m.ensure_cache(std::uint32_t(poses.size()));
  std::vector<Job> jobs;
  for (std::uint32_t i = 0; i < poses.size(); ++i) jobs.push_back({0u, i, use_cache ? i : ~0u, 0u});
  return run_jobs<T>(m, {&m}, jobs, poses, nullptr);
}

template <class T>
void DevicePair<T>::clear_cache() {
  Impl& m = *impl_;
  if (m.cache.p) RC_CUDA(cudaMemsetAsync(m.cache.p, 0xff, m.cache.n * sizeof(std::int32_t), m.stream));
}

template <class T>
const DeviceTreeInfo& DevicePair<T>::tree_info() const {
  return impl_->info;
}
template <class T>
std::size_t DevicePair<T>::casting_faces() const {
  return impl_->n;
}

template <class T>
std::vector<ContactReport<T>> evaluate_pairs(const std::vector<DevicePair<T>*>& pairs, const std::vector<Pose<T>>& poses, bool use_cache) {
  if (pairs.size() != poses.size()) throw Error("cuda evaluate_pairs: one pose per pair");
  if (pairs.empty()) return {};
  std::vector<typename DevicePair<T>::Impl*> impls;
  std::vector<Job> jobs;
  for (std::uint32_t i = 0; i < pairs.size(); ++i) {
    impls.push_back(pairs[i]->impl_.get());
    if (use_cache) impls.back()->ensure_cache(1);
    jobs.push_back({i, i, use_cache ? 0u : ~0u, 0u});
  }
  return run_jobs<T>(*impls[0], impls, jobs, poses, nullptr);
}

template class DevicePair<float>;
template class DevicePair<double>;
template std::vector<ContactReport<float>> evaluate_pairs(const std::vector<DevicePair<float>*>&, const std::vector<Pose<float>>&, bool);
template std::vector<ContactReport<double>> evaluate_pairs(const std::vector<DevicePair<double>*>&, const std::vector<Pose<double>>&,
                                                           bool);

}  // namespace raycontact::cuda
