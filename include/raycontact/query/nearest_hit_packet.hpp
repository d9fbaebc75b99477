#pragma once
/// Packet traversal of a wide tree: K coherent rays (neighbouring casting faces) walk the tree
/// together, each node's four child boxes tested against all K rays at once (one float lane per
/// ray), and the leaf triangles tested per lane with the same conservative float pre-test as the
/// single-ray walk (query/nearest_hit_wide.hpp). Each lane keeps its own window and best hit, and
/// every hit is decided by the same exact test in T, so every lane returns exactly what
/// nearest_hit returns for its ray (the minimum of the order `nearer`), on every SIMD path.
///
/// SIMD: the lane arithmetic is written on GCC/Clang vector types; the traversal is compiled twice
/// (target("avx2") and target("avx2,avx512f,avx512vl,avx512bw,avx512dq") regions) and the path is
/// chosen at run time (execution/simd.hpp). The exact tests and the per-ray set-up (the only
/// arithmetic in T) are separate functions in the baseline target, so no path can change their
/// rounding (e.g. by contracting into FMA).

#include <cstddef>
#include <cstdint>
#include <limits>

#include "../core/config.hpp"
#include "../execution/simd.hpp"
#include "nearest_hit_wide.hpp"

#if defined(RAYCONTACT_SIMD_DISPATCH)
#include <immintrin.h>
#endif

#if (defined(__GNUC__) || defined(__clang__)) && !defined(__CUDACC__)
#define RAYCONTACT_PACKET_QUERIES 1
#endif

#if defined(RAYCONTACT_PACKET_QUERIES)
namespace raycontact {
namespace detail {

/// K float (and int) lanes as GCC/Clang vector types: K = 8 or 16.
template <int K>
struct PacketVec;
template <>
struct PacketVec<8> {
  typedef float F __attribute__((vector_size(32)));
  typedef std::int32_t I __attribute__((vector_size(32)));
};
template <>
struct PacketVec<16> {
  typedef float F __attribute__((vector_size(64)));
  typedef std::int32_t I __attribute__((vector_size(64)));
};

/// The exact test of one candidate triangle for one lane, in the baseline target (not inlined into
/// a SIMD path, so its rounding is the single-ray walk's on every path).
template <class T>
[[gnu::noinline]] bool packet_exact(const WideTreeView<T>& tree, std::int32_t face,
                                    const Ray<T>& ray, T lo, T hi, const QueryOptions& opt,
                                    RayHit<T>& best) {
  return improve(triangle_of(tree, std::uint32_t(face)), ray, lo, hi, face, opt, best);
}

/// One lane's state in T and its float box-test values, set up as WideTraversal::start does.
template <class T>
struct PacketLane {
  Ray<T> ray;
  T lo, hi, best_abs;
  RayHit<T> best;
  BlockRay br;
  float o_lo[3], o_hi[3], inv[3];
  float lo_f, hi_f, best_f;
  bool active;
};

/// Sets up one lane's state `s` for `ray` (baseline target: the arithmetic in T stays the
/// single-ray walk's); s.active is false where the ray has nothing to search (NaN, an empty tree,
/// an unbounded window that misses the tree's bounds).
template <class T>
[[gnu::noinline]] void packet_lane_start(const WideTreeView<T>& tree, const Ray<T>& ray,
                                         T t_min, T t_max, RayHit<T> seed, PacketLane<T>& s) {
  s.ray = ray;
  s.best = seed;
  s.active = false;
  if (tree.node_count == 0) return;
  if (!(is_finite(ray.origin) && is_finite(ray.dir))) return;  // NaN means no hit
  s.best_abs = seed.valid() ? (seed.t < T(0) ? -seed.t : seed.t) : infinity<T>();
  const SearchWindow<T> win = search_window(tree, ray, t_min, t_max, s.best_abs);
  if (win.empty) return;
  s.lo = win.lo, s.hi = win.hi;
  wide_ray_values(ray, win.w, s.o_lo, s.o_hi, s.inv);
  s.br = make_block_ray(ray, tree.coord_bound);
  s.lo_f = float_below(s.lo);
  s.hi_f = float_above(s.hi);
  s.best_f = float_above(s.best_abs);
  s.active = true;
}

}  // namespace detail
}  // namespace raycontact

// The traversal, once per SIMD code path (query/detail/packet_traversal.hpp). The baseline
// (SSE2) has none: 8 float lanes there are two registers, and packets measured 2.6x slower than
// the interleaved single-ray walk, which the baseline path runs instead (bench/NOTES.md v0.22).
#if defined(RAYCONTACT_SIMD_DISPATCH)
#if defined(__clang__)
#pragma clang attribute push(__attribute__((target("avx2"))), apply_to = function)
#else
#pragma GCC push_options
#pragma GCC target("avx2")
#endif
#define RAYCONTACT_PACKET_NS packet_avx2
#define RAYCONTACT_PACKET_ISA 1
#include "detail/packet_traversal.hpp"
#undef RAYCONTACT_PACKET_NS
#undef RAYCONTACT_PACKET_ISA
#if defined(__clang__)
#pragma clang attribute pop
#pragma clang attribute push(__attribute__((target("avx2,avx512f,avx512vl,avx512bw,avx512dq"))), \
                             apply_to = function)
#else
#pragma GCC pop_options
#pragma GCC push_options
#pragma GCC target("avx2,avx512f,avx512vl,avx512bw,avx512dq")
#endif
#define RAYCONTACT_PACKET_NS packet_avx512
#define RAYCONTACT_PACKET_ISA 2
#include "detail/packet_traversal.hpp"
#undef RAYCONTACT_PACKET_NS
#undef RAYCONTACT_PACKET_ISA
#if defined(__clang__)
#pragma clang attribute pop
#else
#pragma GCC pop_options
#endif
#endif  // RAYCONTACT_SIMD_DISPATCH
#endif  // RAYCONTACT_PACKET_QUERIES

namespace raycontact {

/// Default packet width of the packet queries (8 or 16; 16 is AVX-512 only, AVX2 runs packets of 8).
inline constexpr int packet_width = 8;

/// Nearest hits of n rays, K at a time as packets (rays i..i+K-1 walk the tree together: give
/// neighbouring casting faces' rays in order, e.g. ContactPair::casting_order). hits[i] gets
/// exactly nearest_hit(tree, rays[i], ...) (seeds may be nullptr) on every SIMD path (`path`,
/// default simd_path()). The baseline path (SSE2), and builds without x86 GCC/Clang target
/// attributes, run nearest_hits' interleaved single-ray walk instead: the same answers.
template <class T, int K = packet_width>
void nearest_hits_packet(const WideTreeView<T>& tree, const Ray<T>* rays, std::size_t n, T t_min,
                         T t_max, const RayHit<T>* seeds, RayHit<T>* hits,
                         const QueryOptions& opt = {}, QueryStats* stats = nullptr,
                         SimdPath path = simd_path()) {
  static_assert(K == 8 || K == 16, "packets are 8 or 16 rays");
#if defined(RAYCONTACT_PACKET_QUERIES) && defined(RAYCONTACT_SIMD_DISPATCH)
  if (path == SimdPath::avx512)
    return detail::packet_avx512::packet_hits<T, K>(tree, rays, n, t_min, t_max, seeds, hits, opt,
                                                    stats);
  if (path == SimdPath::avx2)  // 16 lanes would be two registers: packets of 8 there
    return detail::packet_avx2::packet_hits<T, 8>(tree, rays, n, t_min, t_max, seeds, hits, opt,
                                                  stats);
#endif
  (void)path;
  nearest_hits<T, 4>(tree, rays, n, t_min, t_max, seeds, hits, opt, stats);
}

}  // namespace raycontact
