#pragma once
#include <cstdint>

#include "../core/config.hpp"
#include "../geometry/aabb.hpp"
#include "../geometry/obb.hpp"
#include "../geometry/ray_triangle.hpp"
#include "../tree/tree.hpp"

namespace raycontact {

/// Options of a nearest-hit query.
struct QueryOptions {
  /// Accept only target faces whose normal faces the ray's origin side, i.e. dot(n_target, dir) < 0
  /// for a hit in front (t > 0) and > 0 behind; with outward normals on both meshes, this keeps
  /// the surfaces that face each other and skips the far side of a closed target.
  bool facing_only = false;
};

/// Work counters of a query (accumulated, so one struct can sum a whole evaluation).
struct QueryStats {
  std::uint64_t boxes_tested = 0;
  std::uint64_t boxes_hit = 0;
  std::uint64_t triangles_tested = 0;
  /// Exact ray-triangle tests in T: all tested triangles on binary trees; on wide trees those
  /// that passed the float pre-test of their leaf block.
  std::uint64_t triangles_exact = 0;
};

namespace detail {
template <class BV>
struct BoxTesterOf;
template <class T>
struct BoxTesterOf<Aabb<T>> {
  using type = AabbRay<T>;
};
template <class T>
struct BoxTesterOf<Obb<T>> {
  using type = ObbRay<T>;
};

template <class T>
RAYCONTACT_HD RAYCONTACT_INLINE bool facing(const TriangleEdges<T>& tri, const Ray<T>& ray, T t) {
  const T s = dot(cross(tri.e1, tri.e2), ray.dir);
  return t >= T(0) ? s < T(0) : s > T(0);
}

/// The one acceptance rule of every query: replaces `best` by the hit of `tri` (face `face`) if
/// that hit lies in [lo, hi], passes the facing filter and comes first in the order `nearer`.
template <class T>
RAYCONTACT_HD RAYCONTACT_INLINE bool improve(const TriangleEdges<T>& tri, const Ray<T>& ray, T lo,
                                             T hi, std::int32_t face, const QueryOptions& opt,
                                             RayHit<T>& best) {
  const RayHit<T> h = intersect(tri, ray, lo, hi, face);
  if (!h.valid() || !nearer(h.t, h.face, best.t, best.face)) return false;
  if (opt.facing_only && !facing(tri, ray, h.t)) return false;
  best = h;
  return true;
}
}  // namespace detail

/// Tests one face of a tree (binary or wide view, by mesh face index), e.g. the face hit at the
/// previous time step: its hit in [t_min, t_max] that passes the facing filter, or none.
template <class View>
[[nodiscard]] RAYCONTACT_HD RAYCONTACT_INLINE RayHit<typename View::Scalar> intersect_face(
    const View& tree, const Ray<typename View::Scalar>& ray, typename View::Scalar t_min,
    typename View::Scalar t_max, std::int32_t face, const QueryOptions& opt = {}) {
  using T = typename View::Scalar;
  RayHit<T> best = RayHit<T>::none();
  if (face >= 0 && std::uint32_t(face) < tree.face_count)
    detail::improve(triangle_of(tree, std::uint32_t(face)), ray, t_min, t_max, face, opt, best);
  return best;
}

/// Nearest hit of the line origin + t dir, t in [t_min, t_max] (both signs), with the tree's
/// triangles: the minimum of the order `nearer` (smallest |t|, ties by smallest face index).
/// `seed` may be a valid hit found beforehand (the temporal-coherence cache); it bounds the search
/// from the start, and the result is the same as without it. Traversal: depth first, nearer child
/// first, and a node is skipped when its interval, clipped to the window and to |t| <= best |t|,
/// is empty. Returns face = -1 when nothing is hit; NaN rays hit nothing.
template <class BV>
[[nodiscard]] RAYCONTACT_HD RayHit<typename BV::Scalar> nearest_hit(
    const TreeView<BV>& tree, const Ray<typename BV::Scalar>& ray, typename BV::Scalar t_min,
    typename BV::Scalar t_max, const QueryOptions& opt = {},
    RayHit<typename BV::Scalar> seed = RayHit<typename BV::Scalar>::none(),
    QueryStats* stats = nullptr) {
  using T = typename BV::Scalar;
  RayHit<T> best = seed;
  if (tree.node_count == 0) return best;
  if (!(is_finite(ray.origin) && is_finite(ray.dir))) return best;  // NaN means no hit
  const typename detail::BoxTesterOf<BV>::type test(ray);
  T best_abs = best.valid() ? (best.t < T(0) ? -best.t : best.t) : infinity<T>();
  T lo = t_min > -best_abs ? t_min : -best_abs;
  T hi = t_max < best_abs ? t_max : best_abs;

  struct Entry {
    std::uint32_t node;
    T key;
  };
  Entry stack[max_tree_depth + 2];
  int top = 0;
  std::uint64_t boxes_tested = 1, boxes_hit = 0, tris_tested = 0;
  {
    const Interval<T> iv = test(tree.nodes[0].bv, lo, hi);
    if (!iv.empty()) stack[top++] = {0u, min_abs(iv)}, ++boxes_hit;
  }
  while (top > 0) {
    const Entry e = stack[--top];
    if (e.key > best_abs) continue;  // a nearer hit was found after this entry was pushed
    const Node<BV>& nd = tree.nodes[e.node];
    if (nd.is_leaf()) {
      for (std::uint32_t i = nd.index; i < nd.index + nd.count; ++i) {
        ++tris_tested;
        if (!detail::improve(tree.triangles[i], ray, lo, hi, std::int32_t(tree.face_ids[i]), opt,
                             best))
          continue;
        best_abs = best.t < T(0) ? -best.t : best.t;
        lo = t_min > -best_abs ? t_min : -best_abs;
        hi = t_max < best_abs ? t_max : best_abs;
      }
      continue;
    }
    const std::uint32_t l = e.node + 1, r = nd.index;
    const Interval<T> il = test(tree.nodes[l].bv, lo, hi);
    const Interval<T> ir = test(tree.nodes[r].bv, lo, hi);
    boxes_tested += 2;
    const bool hl = !il.empty(), hr = !ir.empty();
    boxes_hit += std::uint64_t(hl) + std::uint64_t(hr);
    const T kl = hl ? min_abs(il) : T(0), kr = hr ? min_abs(ir) : T(0);
    if (hl && hr) {
      // Push the farther child first so the nearer one is popped (and can tighten the bound) first.
      if (kl <= kr) {
        stack[top++] = {r, kr};
        stack[top++] = {l, kl};
      } else {
        stack[top++] = {l, kl};
        stack[top++] = {r, kr};
      }
    } else if (hl) {
      stack[top++] = {l, kl};
    } else if (hr) {
      stack[top++] = {r, kr};
    }
  }
  if (stats) {
    stats->boxes_tested += boxes_tested;
    stats->boxes_hit += boxes_hit;
    stats->triangles_tested += tris_tested;
    stats->triangles_exact += tris_tested;
  }
  return best;
}

}  // namespace raycontact
