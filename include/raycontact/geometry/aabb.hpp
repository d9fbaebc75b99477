#pragma once
#include "detail/slab.hpp"
#include "ray.hpp"
#include "vec3.hpp"

namespace raycontact {

/// Axis-aligned bounding box given by its lower and upper corners.
template <class T>
struct Aabb {
  using Scalar = T;
  Vec3<T> lo, hi;
};

/// Part of [t_min, t_max] where the ray is inside the box, given the ray's componentwise inverse
/// direction (computed once per ray: the slab test then needs no division). Empty on a miss.
template <class T>
[[nodiscard]] RAYCONTACT_HD RAYCONTACT_INLINE Interval<T> intersect(const Aabb<T>& box,
                                                                    const Vec3<T>& origin,
                                                                    const Vec3<T>& inv_dir, T t_min,
                                                                    T t_max) {
  Interval<T> iv{t_min, t_max};
  detail::clip_slab(origin.x, inv_dir.x, box.lo.x, box.hi.x, iv.t0, iv.t1);
  detail::clip_slab(origin.y, inv_dir.y, box.lo.y, box.hi.y, iv.t0, iv.t1);
  detail::clip_slab(origin.z, inv_dir.z, box.lo.z, box.hi.z, iv.t0, iv.t1);
  return iv;
}

/// Part of [t_min, t_max] where the ray is inside the box (slab test; empty on a miss).
template <class T>
[[nodiscard]] RAYCONTACT_HD RAYCONTACT_INLINE Interval<T> intersect(const Aabb<T>& box,
                                                                    const Ray<T>& ray, T t_min,
                                                                    T t_max) {
  return intersect(box, ray.origin, Vec3<T>{T(1) / ray.dir.x, T(1) / ray.dir.y, T(1) / ray.dir.z},
                   t_min, t_max);
}

/// Per-ray precomputation for repeated AABB tests (see BoxTesterOf in query/nearest_hit.hpp).
template <class T>
struct AabbRay {
  Vec3<T> origin, inv_dir;
  RAYCONTACT_HD explicit AabbRay(const Ray<T>& r)
      : origin(r.origin), inv_dir{T(1) / r.dir.x, T(1) / r.dir.y, T(1) / r.dir.z} {}
  [[nodiscard]] RAYCONTACT_HD RAYCONTACT_INLINE Interval<T> operator()(const Aabb<T>& box, T t_min,
                                                                       T t_max) const {
    return intersect(box, origin, inv_dir, t_min, t_max);
  }
};

}  // namespace raycontact
