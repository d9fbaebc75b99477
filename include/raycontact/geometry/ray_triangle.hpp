#pragma once
#include <cstdint>

#include "../core/scalar_traits.hpp"
#include "ray.hpp"
#include "vec3.hpp"

namespace raycontact {

/// Result of a ray query: signed ray parameter t, barycentrics (u, v) of the hit point
/// p = (1-u-v) a + u b + v c, and the target face index, or face = -1 for "no hit".
template <class T>
struct RayHit {
  T t;
  T u, v;
  std::int32_t face;

  RAYCONTACT_HD static constexpr RayHit none() { return {infinity<T>(), T(0), T(0), -1}; }
  RAYCONTACT_HD RAYCONTACT_INLINE bool valid() const { return face >= 0; }
};

/// The total order used to pick "the nearest" hit: smaller |t| first, ties by smaller face index.
/// Every query (tree, brute force, cached) selects the minimum of this order, which makes
/// results independent of traversal order and of the temporal-coherence cache.
template <class T>
[[nodiscard]] RAYCONTACT_HD RAYCONTACT_INLINE bool nearer(T t_a, std::int32_t face_a, T t_b,
                                                          std::int32_t face_b) {
  const T a = t_a < T(0) ? -t_a : t_a;
  const T b = t_b < T(0) ? -t_b : t_b;
  return a < b || (a == b && face_a < face_b);
}

/// A triangle stored as one vertex and two edges, the form the Moller-Trumbore test consumes.
template <class T>
struct TriangleEdges {
  Vec3<T> v0, e1, e2;
};

template <class T>
[[nodiscard]] RAYCONTACT_HD RAYCONTACT_INLINE TriangleEdges<T> make_triangle_edges(
    const Vec3<T>& a, const Vec3<T>& b, const Vec3<T>& c) {
  return {a, b - a, c - a};
}

/// Two-sided Moller-Trumbore line-triangle intersection (Moller & Trumbore 1997), t signed.
/// Returns face = -1 when the line misses, is parallel, t is outside [t_min, t_max], or any
/// input is NaN (every acceptance test is written so that NaN fails it). Barycentrics get a
/// slack of ScalarTraits<T>::barycentric_eps so that a ray through a shared edge hits both faces.
template <class T>
[[nodiscard]] RAYCONTACT_HD RAYCONTACT_INLINE RayHit<T> intersect(const TriangleEdges<T>& tri,
                                                                  const Ray<T>& ray, T t_min,
                                                                  T t_max, std::int32_t face) {
  constexpr T eps = ScalarTraits<T>::barycentric_eps;
  const Vec3<T> p = cross(ray.dir, tri.e2);
  const T det = dot(tri.e1, p);
  RayHit<T> miss = RayHit<T>::none();
  if (!(det != T(0))) return miss;  // parallel, degenerate or NaN
  const T inv = T(1) / det;
  const Vec3<T> s = ray.origin - tri.v0;
  const T u = dot(s, p) * inv;
  if (!(u >= -eps && u <= T(1) + eps)) return miss;
  const Vec3<T> q = cross(s, tri.e1);
  const T v = dot(ray.dir, q) * inv;
  if (!(v >= -eps && u + v <= T(1) + eps)) return miss;
  const T t = dot(tri.e2, q) * inv;
  if (!(t >= t_min && t <= t_max)) return miss;
  return {t, u, v, face};
}

}  // namespace raycontact
