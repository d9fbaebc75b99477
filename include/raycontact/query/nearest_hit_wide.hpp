#pragma once
#include <cmath>
#include <cstdint>
#include <limits>

#include "../core/config.hpp"
#include "../core/float_rounding.hpp"
#include "../geometry/ray_triangle.hpp"
#include "../tree/wide_tree.hpp"
#include "nearest_hit.hpp"

#if defined(__SSE2__) && !defined(__CUDA_ARCH__) && !defined(RAYCONTACT_NO_SIMD)
#include <emmintrin.h>
#define RAYCONTACT_WIDE_SSE 1
#endif

namespace raycontact {

namespace detail {

/// The ray in float for the four-lane box tests, made conservative by padding every box by e in
/// position: float rounding of the origin, of lo - o and of the product with 1/d moves a slab plane
/// by at most e = 4 eps_f (|o|_inf + W), W the largest |t| that can still hit the tree. The
/// padding is folded into two shifted origins: (lo - (o + e)) / d and (hi - (o - e)) / d are the
/// slab bounds of the box grown by e (for either sign of d), at no extra cost per node. A zero
/// direction component gives +-inf bounds: the padded slab then holds the ray or not, exactly.
struct WideRay {
#if defined(RAYCONTACT_WIDE_SSE)
  __m128 o_lo[3], o_hi[3], inv[3];
#else
  float o_lo[3], o_hi[3], inv[3];
#endif
};

/// The float values of a WideRay, one per axis (the packet queries hold them per lane).
template <class T>
RAYCONTACT_HD RAYCONTACT_INLINE void wide_ray_values(const Ray<T>& ray, T w, float o_lo[3],
                                                     float o_hi[3], float inv[3]) {
  const double big = double(
      std::max(std::abs(ray.origin.x), std::max(std::abs(ray.origin.y), std::abs(ray.origin.z))));
  const double e = 4.0 * double(std::numeric_limits<float>::epsilon()) * (big + double(w)) + 1e-30;
  for (int k = 0; k < 3; ++k) {
    // Converting to float moves these by at most half an ulp of |o| < e: padding 2e keeps >= e.
    o_lo[k] = float(double(ray.origin[k]) + 2 * e);
    o_hi[k] = float(double(ray.origin[k]) - 2 * e);
    inv[k] = float(T(1) / ray.dir[k]);
  }
}

template <class T>
RAYCONTACT_HD RAYCONTACT_INLINE WideRay make_wide_ray(const Ray<T>& ray, T w) {
  WideRay r;
  float o_lo[3], o_hi[3], inv[3];
  wide_ray_values(ray, w, o_lo, o_hi, inv);
  for (int k = 0; k < 3; ++k) {
#if defined(RAYCONTACT_WIDE_SSE)
    r.o_lo[k] = _mm_set1_ps(o_lo[k]), r.o_hi[k] = _mm_set1_ps(o_hi[k]), r.inv[k] = _mm_set1_ps(inv[k]);
#else
    r.o_lo[k] = o_lo[k], r.o_hi[k] = o_hi[k], r.inv[k] = inv[k];
#endif
  }
  return r;
}

/// Intervals of the ray in the four lanes' (padded) boxes, clipped to [lo, hi]; returns the lane
/// mask of non-empty intervals and their smallest |t| in key[].
RAYCONTACT_HD RAYCONTACT_INLINE int test_lanes(const WideNode& n, const WideRay& r, float lo,
                                               float hi, float key[4]) {
#if defined(RAYCONTACT_WIDE_SSE)
  __m128 t0 = _mm_set1_ps(lo), t1 = _mm_set1_ps(hi);
  for (int k = 0; k < 3; ++k) {
    const __m128 a = _mm_mul_ps(_mm_sub_ps(_mm_load_ps(n.lo[k]), r.o_lo[k]), r.inv[k]);
    const __m128 b = _mm_mul_ps(_mm_sub_ps(_mm_load_ps(n.hi[k]), r.o_hi[k]), r.inv[k]);
    // min/max return their second operand when one is NaN (0 * inf): keep t0/t1 then.
    t0 = _mm_max_ps(_mm_min_ps(a, b), t0);
    t1 = _mm_min_ps(_mm_max_ps(a, b), t1);
  }
  const int mask = _mm_movemask_ps(_mm_cmple_ps(t0, t1));
  // key = t0 > 0 ? t0 : (t1 < 0 ? -t1 : 0) = max(t0, -t1, 0) on a non-empty interval
  const __m128 k4 = _mm_max_ps(_mm_max_ps(t0, _mm_sub_ps(_mm_setzero_ps(), t1)), _mm_setzero_ps());
  _mm_storeu_ps(key, k4);
  return mask;
#else
  int mask = 0;
  for (int i = 0; i < 4; ++i) {
    float t0 = lo, t1 = hi;
    for (int k = 0; k < 3; ++k) {
      const float a = (n.lo[k][i] - r.o_lo[k]) * r.inv[k];
      const float b = (n.hi[k][i] - r.o_hi[k]) * r.inv[k];
      const float near = a < b ? a : b;
      const float far = a < b ? b : a;
      t0 = near > t0 ? near : t0;
      t1 = far < t1 ? far : t1;
    }
    if (t0 <= t1) mask |= 1 << i;
    const float m = t0 > -t1 ? t0 : -t1;
    key[i] = m > 0.0f ? m : 0.0f;
  }
  return mask;
#endif
}

/// The ray in float for the leaf blocks' triangle pre-test (block_candidates), with g, a bound on
/// how far rounding the origin and the vertices to float moves o - v0 (four times the first-order
/// bound u (|o|_inf + coord_bound), as block_candidates explains).
struct BlockRay {
#if defined(RAYCONTACT_WIDE_SSE)
  __m128 o[3], d[3];
#else
  float o[3], d[3];
#endif
  float dm;  // max |d_i|
  float g;   // 4 u (|o|_inf + coord_bound), u = 2^-24
};

template <class T>
RAYCONTACT_HD RAYCONTACT_INLINE BlockRay make_block_ray(const Ray<T>& ray, float coord_bound) {
  BlockRay r;
  float om = 0, dm = 0;
  for (int k = 0; k < 3; ++k) {
    const float o = float(ray.origin[k]), d = float(ray.dir[k]);
    om = std::max(om, std::abs(o));
    dm = std::max(dm, std::abs(d));
#if defined(RAYCONTACT_WIDE_SSE)
    r.o[k] = _mm_set1_ps(o), r.d[k] = _mm_set1_ps(d);
#else
    r.o[k] = o, r.d[k] = d;
#endif
  }
  r.dm = dm;
  r.g = 4.0f * 0x1p-24f * (om + coord_bound);
  return r;
}

/// Lane mask of the block's triangles that the exact Moller-Trumbore test in T (ray_triangle.hpp)
/// may accept for this ray: the same determinant and barycentric numerators in float, four lanes at
/// once, and a triangle is dropped only when its float values clear the acceptance bounds by more
/// than their worst-case rounding error. The t window is left to the exact test.
///
/// Error bounds (u = 2^-24; E1, E2, S: largest |component| of e1, e2, s = o - v0; dm of the
/// direction; g as in BlockRay). Rounding the inputs to float, the cross products and the dot
/// products, first order: |det err| <= 48 u dm E1 E2, |u-numerator err| <= 6 dm E2 (g/4 + 8 u S),
/// |v-numerator err| <= 6 dm E1 (g/4 + 8 u S). Used: four times these (192 u, g, 32 u; plus a
/// relative 1e-6 on |det|): twice as margin, and twice again so that a float exact test, whose own
/// rounding is no larger, is covered too. The adversarial test in tests/test_query.cpp still passes
/// with all of them divided by 8. A determinant within its error of 0, or any NaN or infinity,
/// keeps the triangle.
template <class T>
RAYCONTACT_HD RAYCONTACT_INLINE int block_candidates(const LeafBlock<T>& b, const BlockRay& r) {
  constexpr float u = 0x1p-24f;
  constexpr float c_det = 192 * u, c_s = 32 * u, floor = 1e-30f;
  constexpr float eps = float(ScalarTraits<T>::barycentric_eps);
  const int lanes = (1 << b.count) - 1;
#if defined(RAYCONTACT_WIDE_SSE)
  const __m128 sign = _mm_set1_ps(-0.0f);
  auto abs4 = [&](__m128 x) { return _mm_andnot_ps(sign, x); };
  auto mul = [](__m128 x, __m128 y) { return _mm_mul_ps(x, y); };
  auto sub = [](__m128 x, __m128 y) { return _mm_sub_ps(x, y); };
  auto add = [](__m128 x, __m128 y) { return _mm_add_ps(x, y); };
  __m128 e1[3], e2[3], s[3];
  for (int k = 0; k < 3; ++k) {
    e1[k] = _mm_load_ps(b.e1[k]);
    e2[k] = _mm_load_ps(b.e2[k]);
    s[k] = sub(r.o[k], _mm_load_ps(b.v0[k]));
  }
  const __m128 px = sub(mul(r.d[1], e2[2]), mul(r.d[2], e2[1]));
  const __m128 py = sub(mul(r.d[2], e2[0]), mul(r.d[0], e2[2]));
  const __m128 pz = sub(mul(r.d[0], e2[1]), mul(r.d[1], e2[0]));
  const __m128 det = add(add(mul(e1[0], px), mul(e1[1], py)), mul(e1[2], pz));
  const __m128 qx = sub(mul(s[1], e1[2]), mul(s[2], e1[1]));
  const __m128 qy = sub(mul(s[2], e1[0]), mul(s[0], e1[2]));
  const __m128 qz = sub(mul(s[0], e1[1]), mul(s[1], e1[0]));
  // numerators with the sign of det taken out: u = un / |det|, v = vn / |det|
  const __m128 dsign = _mm_and_ps(det, sign);
  const __m128 un = _mm_xor_ps(add(add(mul(s[0], px), mul(s[1], py)), mul(s[2], pz)), dsign);
  const __m128 vn = _mm_xor_ps(add(add(mul(r.d[0], qx), mul(r.d[1], qy)), mul(r.d[2], qz)), dsign);
  const __m128 E1 = _mm_max_ps(_mm_max_ps(abs4(e1[0]), abs4(e1[1])), abs4(e1[2]));
  const __m128 E2 = _mm_max_ps(_mm_max_ps(abs4(e2[0]), abs4(e2[1])), abs4(e2[2]));
  const __m128 S = _mm_max_ps(_mm_max_ps(abs4(s[0]), abs4(s[1])), abs4(s[2]));
  const __m128 dm = _mm_set1_ps(r.dm), fl = _mm_set1_ps(floor);
  const __m128 err_det = add(mul(_mm_set1_ps(c_det), mul(dm, mul(E1, E2))), fl);
  const __m128 spread =
      mul(_mm_set1_ps(6.0f), mul(dm, add(_mm_set1_ps(r.g), mul(_mm_set1_ps(c_s), S))));
  const __m128 err_u = add(mul(spread, E2), fl), err_v = add(mul(spread, E1), fl);
  const __m128 D = abs4(det);
  const __m128 hi_d = mul(add(D, err_det), _mm_set1_ps(1.0f + eps + 1e-6f));
  const __m128 lo_slack = mul(_mm_set1_ps(eps), hi_d);
  const __m128 out =
      _mm_or_ps(_mm_or_ps(_mm_cmplt_ps(un, _mm_sub_ps(_mm_setzero_ps(), add(err_u, lo_slack))),
                          _mm_cmpgt_ps(un, add(hi_d, err_u))),
                _mm_or_ps(_mm_cmplt_ps(vn, _mm_sub_ps(_mm_setzero_ps(), add(err_v, lo_slack))),
                          _mm_cmpgt_ps(add(un, vn), add(hi_d, add(err_u, err_v)))));
  // keep: |det| within its error of 0, or not clearly outside (NaN compares false: kept)
  const int keep = _mm_movemask_ps(
      _mm_or_ps(_mm_cmple_ps(D, err_det), _mm_xor_ps(out, _mm_castsi128_ps(_mm_set1_epi32(-1)))));
  return keep & lanes;
#else
  int keep = 0;
  for (int i = 0; i < 4; ++i) {
    float e1[3], e2[3], s[3];
    for (int k = 0; k < 3; ++k) e1[k] = b.e1[k][i], e2[k] = b.e2[k][i], s[k] = r.o[k] - b.v0[k][i];
    const float px = r.d[1] * e2[2] - r.d[2] * e2[1], py = r.d[2] * e2[0] - r.d[0] * e2[2],
                pz = r.d[0] * e2[1] - r.d[1] * e2[0];
    const float det = e1[0] * px + e1[1] * py + e1[2] * pz;
    const float qx = s[1] * e1[2] - s[2] * e1[1], qy = s[2] * e1[0] - s[0] * e1[2],
                qz = s[0] * e1[1] - s[1] * e1[0];
    const float sg = det < 0 ? -1.0f : 1.0f;
    const float un = sg * (s[0] * px + s[1] * py + s[2] * pz),
                vn = sg * (r.d[0] * qx + r.d[1] * qy + r.d[2] * qz);
    auto amax = [](const float* x) {
      const float a = x[0] < 0 ? -x[0] : x[0], b2 = x[1] < 0 ? -x[1] : x[1],
                  c = x[2] < 0 ? -x[2] : x[2];
      return a > b2 ? (a > c ? a : c) : (b2 > c ? b2 : c);
    };
    const float E1 = amax(e1), E2 = amax(e2), S = amax(s);
    const float err_det = c_det * (r.dm * (E1 * E2)) + floor;
    const float spread = 6.0f * (r.dm * (r.g + c_s * S));
    const float err_u = spread * E2 + floor, err_v = spread * E1 + floor;
    const float D = det < 0 ? -det : det;
    const float hi_d = (D + err_det) * (1.0f + eps + 1e-6f), lo_slack = eps * hi_d;
    const bool out = un < -(err_u + lo_slack) || un > hi_d + err_u || vn < -(err_v + lo_slack) ||
                     un + vn > hi_d + (err_u + err_v);
    if (D <= err_det || !out) keep |= 1 << i;
  }
  return keep & lanes;
#endif
}


/// Index of the lowest set bit of v (v != 0), on host and device.
RAYCONTACT_HD RAYCONTACT_INLINE int lowest_bit(unsigned v) {
#if defined(__CUDA_ARCH__)
  return __ffs(int(v)) - 1;
#else
  return __builtin_ctz(v);
#endif
}

/// The candidates of leaf lane i of wide node n for one ray: every triangle of the lane's leaf
/// blocks that the float pre-test (block_candidates) keeps, passed to on_face(mesh face index)
/// in block order for the exact test. Returns how many triangles were pre-tested. The one leaf
/// loop of the single-ray walk, its interleaved form and the packets' lanes.
template <class T, class OnFace>
RAYCONTACT_HD RAYCONTACT_INLINE std::uint32_t leaf_candidates(const WideTreeView<T>& tree,
                                                              const WideNode& n, int i,
                                                              const BlockRay& br,
                                                              OnFace&& on_face) {
  std::uint32_t tested = 0;
  const std::uint32_t end = n.child[i] + (n.count[i] + 3) / 4;
  for (std::uint32_t b = n.child[i]; b < end; ++b) {
    const LeafBlock<T>& blk = tree.blocks[b];
    tested += blk.count;
    for (int c = block_candidates<T>(blk, br); c != 0; c &= c - 1)
      on_face(blk.face[lowest_bit(unsigned(c))]);
  }
  return tested;
}

/// The part of [t_min, t_max] a wide-tree search still covers, given the best |t| so far: clipped
/// to |t| <= best_abs, and an unbounded window to the tree's bounds; w = the largest |t| searched
/// (what the float box tests' padding is computed for). empty: the ray misses the tree's bounds.
template <class T>
struct SearchWindow {
  T lo, hi, w;
  bool empty;
};
template <class T>
RAYCONTACT_HD RAYCONTACT_INLINE SearchWindow<T> search_window(const WideTreeView<T>& tree,
                                                             const Ray<T>& ray, T t_min, T t_max,
                                                             T best_abs) {
  SearchWindow<T> s;
  s.lo = t_min > -best_abs ? t_min : -best_abs;
  s.hi = t_max < best_abs ? t_max : best_abs;
  s.empty = false;
  s.w = std::max(std::abs(s.lo), std::abs(s.hi));
  if (!(s.w < infinity<T>())) {
    const Interval<T> root = intersect(tree.bounds, ray, s.lo, s.hi);
    if (root.empty()) {
      s.empty = true;
      return s;
    }
    s.lo = root.t0, s.hi = root.t1;
    s.w = std::max(std::abs(s.lo), std::abs(s.hi));
  }
  return s;
}

/// One nearest-hit traversal of a wide tree as a resumable state machine: step() visits one node.
/// nearest_hit runs one to completion; nearest_hits interleaves several, so that the CPU overlaps
/// their (otherwise serial) node-to-node latency chains. Same code, so the same answers.
template <class T>
class WideTraversal {
 public:
  RAYCONTACT_HD WideTraversal() {}
  RAYCONTACT_HD void start(const WideTreeView<T>& tree, const Ray<T>& ray, T t_min, T t_max,
                           const QueryOptions& opt, RayHit<T> seed) {
    tree_ = &tree;
    ray_ = ray;
    opt_ = opt;
    t_min_ = t_min;
    t_max_ = t_max;
    best_ = seed;
    top_ = 0;
    nodes_ = boxes_hit_ = tris_ = exact_ = 0;
    if (tree.node_count == 0) return;
    if (!(is_finite(ray.origin) && is_finite(ray.dir))) return;  // NaN means no hit
    best_abs_ = best_.valid() ? (best_.t < T(0) ? -best_.t : best_.t) : infinity<T>();
    const SearchWindow<T> win = search_window(tree, ray, t_min, t_max, best_abs_);
    if (win.empty) return;
    lo_ = win.lo, hi_ = win.hi;
    wr_ = make_wide_ray(ray, win.w);
    br_ = make_block_ray(ray, tree.coord_bound);
    lo_f_ = float_below(lo_);
    hi_f_ = float_above(hi_);
    best_f_ = float_above(best_abs_);
    stack_[top_++] = {0u, 0.0f};
  }
  [[nodiscard]] RAYCONTACT_HD bool done() const { return top_ == 0; }
  [[nodiscard]] RAYCONTACT_HD const RayHit<T>& result() const { return best_; }

  /// Pops one stack entry and, unless pruned, tests its four lanes.
  RAYCONTACT_HD RAYCONTACT_INLINE void step() {
    const Entry e = stack_[--top_];
    if (e.key > best_f_) return;
    const WideNode& n = tree_->nodes[e.node];
    ++nodes_;
    float key[4];
    const int mask = test_lanes(n, wr_, lo_f_, hi_f_, key);
    // Hit lanes: inner nodes are pushed (the nearer of two on top); leaf triangles are tested at
    // once (float pre-test of each block, then the exact test of its candidates), which tightens
    // the bound before the pushed nodes pop.
    const int first_push = top_;
    for (int bits = mask; bits != 0; bits &= bits - 1) {
      const int i = lowest_bit(unsigned(bits));
      ++boxes_hit_;
      if (n.count[i] == 0) {
        stack_[top_++] = {n.child[i], key[i]};
        continue;
      }
      tris_ += leaf_candidates(*tree_, n, i, br_, [&](std::int32_t face) {
        leaf_triangle(triangle_of(*tree_, std::uint32_t(face)), face);
      });
    }
    if (top_ - first_push == 2 && stack_[top_ - 1].key > stack_[top_ - 2].key) {
      const Entry t = stack_[top_ - 1];
      stack_[top_ - 1] = stack_[top_ - 2];
      stack_[top_ - 2] = t;
    }
  }

  RAYCONTACT_HD void add_stats(QueryStats* stats) const {
    if (!stats) return;
    stats->boxes_tested += 4 * nodes_;
    stats->boxes_hit += boxes_hit_;
    stats->triangles_tested += tris_;
    stats->triangles_exact += exact_;
  }

 private:
  struct Entry {
    std::uint32_t node;
    float key;
  };
  RAYCONTACT_HD RAYCONTACT_INLINE void leaf_triangle(const TriangleEdges<T>& tri,
                                                     std::int32_t face) {
    ++exact_;
    if (!improve(tri, ray_, lo_, hi_, face, opt_, best_)) return;
    best_abs_ = best_.t < T(0) ? -best_.t : best_.t;
    lo_ = t_min_ > -best_abs_ ? t_min_ : -best_abs_;
    hi_ = t_max_ < best_abs_ ? t_max_ : best_abs_;
    best_f_ = float_above(best_abs_);
    const float lf = float_below(lo_), hf = float_above(hi_);
    lo_f_ = lf > lo_f_ ? lf : lo_f_;
    hi_f_ = hf < hi_f_ ? hf : hi_f_;
  }

  const WideTreeView<T>* tree_ = nullptr;
  Ray<T> ray_;
  QueryOptions opt_;
  T t_min_, t_max_, lo_, hi_, best_abs_;
  RayHit<T> best_;
  WideRay wr_;
  BlockRay br_;
  float lo_f_, hi_f_, best_f_;
  int top_ = 0;
  std::uint32_t nodes_ = 0, boxes_hit_ = 0, tris_ = 0, exact_ = 0;
  Entry stack_[4 * max_tree_depth];
};

}  // namespace detail

/// Nearest hit on a 4-wide tree: same contract and same answer as nearest_hit on a binary tree
/// (see query/nearest_hit.hpp). Boxes are tested in float, four at a time, conservatively, and so
/// are the triangles of a leaf block; the triangles that pass are tested in T, so the result is
/// the exact minimum of the order `nearer`.
template <class T>
[[nodiscard]] RAYCONTACT_HD RayHit<T> nearest_hit(const WideTreeView<T>& tree, const Ray<T>& ray,
                                                  T t_min, T t_max, const QueryOptions& opt = {},
                                                  RayHit<T> seed = RayHit<T>::none(),
                                                  QueryStats* stats = nullptr) {
  detail::WideTraversal<T> tr;
  tr.start(tree, ray, t_min, t_max, opt, seed);
  while (!tr.done()) tr.step();
  tr.add_stats(stats);
  return tr.result();
}

/// Nearest hits of n rays (as nearest_hit, one by one), traversed `lanes` at a time in
/// interleaved steps; hits[i] gets ray i's answer. seeds may be nullptr.
template <class T, int Lanes = 4>
RAYCONTACT_HD void nearest_hits(const WideTreeView<T>& tree, const Ray<T>* rays, std::size_t n,
                                T t_min, T t_max, const RayHit<T>* seeds, RayHit<T>* hits,
                                const QueryOptions& opt = {}, QueryStats* stats = nullptr) {
  detail::WideTraversal<T> tr[Lanes];
  std::size_t slot_ray[Lanes];
  std::size_t next = 0;
  int active = 0;
  // Gives lane l the next ray that needs traversal; rays that finish at once (outside the tree)
  // are written straight away.
  auto refill = [&](int l) {
    slot_ray[l] = SIZE_MAX;
    while (next < n) {
      const std::size_t i = next++;
      tr[l].start(tree, rays[i], t_min, t_max, opt, seeds ? seeds[i] : RayHit<T>::none());
      if (tr[l].done()) {
        hits[i] = tr[l].result();
        tr[l].add_stats(stats);
        continue;
      }
      slot_ray[l] = i;
      ++active;
      return;
    }
  };
  for (int l = 0; l < Lanes; ++l) refill(l);
  while (active > 0) {
    for (int l = 0; l < Lanes; ++l) {
      if (slot_ray[l] == SIZE_MAX) continue;
      tr[l].step();
      if (!tr[l].done()) continue;
      hits[slot_ray[l]] = tr[l].result();
      tr[l].add_stats(stats);
      --active;
      refill(l);
    }
  }
}

}  // namespace raycontact
