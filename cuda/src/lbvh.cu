// The LBVH builder: see lbvh.cuh.
#include <thrust/device_ptr.h>
#include <thrust/execution_policy.h>
#include <thrust/functional.h>
#include <thrust/reduce.h>
#include <thrust/sort.h>

#include <algorithm>
#include <cmath>
#include <string>

#include <raycontact/core/scalar_traits.hpp>

#include "contact_kernels.cuh"  // kThreads
#include "lbvh.cuh"

namespace raycontact::cuda::detail {

namespace {

template <class T>
__device__ T round_down(double x);
template <class T>
__device__ T round_up(double x);
template <>
__device__ float round_down<float>(double x) {
  return __double2float_rd(x);
}
template <>
__device__ float round_up<float>(double x) {
  return __double2float_ru(x);
}
template <>
__device__ double round_down<double>(double x) {
  return x;
}
template <>
__device__ double round_up<double>(double x) {
  return x;
}

template <class T>
__global__ void leaf_kernel(const Vec3<T>* verts, const std::uint32_t* faces, std::uint32_t n,
                            TriangleEdges<T>* edges, Aabb<T>* boxes, double* cx, double* cy,
                            double* cz) {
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
  const double pad =
      double(ScalarTraits<T>::box_padding) * ext + double(ScalarTraits<T>::box_padding_abs);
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

__global__ void morton_kernel(const double* cx, const double* cy, const double* cz, std::uint32_t n,
                              const double* bounds, unsigned long long* keys) {
  const std::uint32_t f = blockIdx.x * blockDim.x + threadIdx.x;
  if (f >= n) return;
  auto q = [&](double v, int k) {
    const double lo = bounds[k], ext = bounds[3 + k] - bounds[k];
    const double s = ext > 0 ? (v - lo) / ext : 0.5;
    return std::uint32_t(fmin(fmax(s * 1024.0, 0.0), 1023.0));
  };
  const std::uint32_t code =
      (spread_bits(q(cx[f], 0)) << 2) | (spread_bits(q(cy[f], 1)) << 1) | spread_bits(q(cz[f], 2));
  keys[f] = (static_cast<unsigned long long>(code) << 32) | f;
}

__device__ int delta(const unsigned long long* keys, std::int64_t n, std::int64_t i,
                     std::int64_t j) {
  if (j < 0 || j >= n) return -1;
  return __clzll(keys[i] ^ keys[j]);  // keys are unique (face index in the low bits)
}

/// Internal node i in [0, n-2] (Karras 2012, Fig. 4); children: < n-1 internal, else leaf + (n-1).
__global__ void karras_kernel(const unsigned long long* keys, std::uint32_t n, std::uint32_t* left,
                              std::uint32_t* right, std::uint32_t* parent) {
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
  const std::uint32_t R =
      hi == gamma + 1 ? std::uint32_t(gamma + 1) + (n - 1) : std::uint32_t(gamma + 1);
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
__global__ void refit_kernel(const unsigned long long* keys, const Aabb<T>* face_boxes,
                             std::uint32_t n, const std::uint32_t* left, const std::uint32_t* right,
                             const std::uint32_t* parent, Aabb<T>* box, std::uint32_t* leaves,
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
    const Aabb<T> ba = load_box(box + a),
                  bb = load_box(box + b);  // written by other threads: bypass L1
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
__global__ void layout_kernel(const unsigned long long* keys, const TriangleEdges<T>* edges,
                              std::uint32_t n, const std::uint32_t* left,
                              const std::uint32_t* right, const std::uint32_t* parent,
                              const Aabb<T>* box, const std::uint32_t* leaves, Node<Aabb<T>>* nodes,
                              TriangleEdges<T>* tris, std::uint32_t* face_ids,
                              std::uint32_t* face_slots, unsigned int* max_depth) {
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

}  // namespace

template <class T>
DeviceTreeInfo build_lbvh(const TriangleMesh<T>& t, cudaStream_t s, DeviceTree<T>& out) {
  const std::uint32_t nt = std::uint32_t(t.face_count());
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
  edges.resize(nt), face_boxes.resize(nt), cx.resize(nt), cy.resize(nt), cz.resize(nt),
      keys.resize(nt);
  const std::uint32_t nodes = 2 * nt - 1;
  box.resize(nodes), leaves.resize(nodes), parent.resize(nodes), arrived.resize(nodes);
  left.resize(std::max(1u, nt - 1)), right.resize(std::max(1u, nt - 1));
  bounds.resize(6), max_depth.resize(1);
  const unsigned g = (nt + kThreads - 1) / kThreads;
  leaf_kernel<T>
      <<<g, kThreads, 0, s>>>(verts.p, faces.p, nt, edges.p, face_boxes.p, cx.p, cy.p, cz.p);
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
    karras_kernel<<<(nt - 1 + kThreads - 1) / kThreads, kThreads, 0, s>>>(keys.p, nt, left.p,
                                                                          right.p, parent.p);
    RC_LAUNCH("karras_kernel");
  }
  RC_CUDA(cudaMemsetAsync(arrived.p, 0, nodes * sizeof(unsigned int), s));
  RC_CUDA(cudaMemsetAsync(max_depth.p, 0, sizeof(unsigned int), s));
  refit_kernel<T><<<g, kThreads, 0, s>>>(keys.p, face_boxes.p, nt, left.p, right.p, parent.p, box.p,
                                         leaves.p, arrived.p);
  RC_LAUNCH("refit_kernel");
  out.nodes.resize(nodes), out.tris.resize(nt), out.face_ids.resize(nt), out.face_slots.resize(nt);
  layout_kernel<T><<<(nodes + kThreads - 1) / kThreads, kThreads, 0, s>>>(
      keys.p, edges.p, nt, left.p, right.p, parent.p, box.p, leaves.p, out.nodes.p, out.tris.p,
      out.face_ids.p, out.face_slots.p, max_depth.p);
  RC_LAUNCH("layout_kernel");
  RC_CUDA(cudaEventRecord(e1, s));
  unsigned int depth = 0;
  RC_CUDA(cudaMemcpyAsync(&depth, max_depth.p, sizeof depth, cudaMemcpyDeviceToHost, s));
  RC_CUDA(cudaStreamSynchronize(s));
  float ms = 0;
  RC_CUDA(cudaEventElapsedTime(&ms, e0, e1));
  cudaEventDestroy(e0);
  cudaEventDestroy(e1);
  if (depth > max_tree_depth)
    throw Error("cuda: LBVH depth " + std::to_string(depth) + " exceeds the traversal limit");
  return {nodes, depth, double(ms)};
}

template DeviceTreeInfo build_lbvh<float>(const TriangleMesh<float>&, cudaStream_t,
                                          DeviceTree<float>&);
template DeviceTreeInfo build_lbvh<double>(const TriangleMesh<double>&, cudaStream_t,
                                           DeviceTree<double>&);

}  // namespace raycontact::cuda::detail
