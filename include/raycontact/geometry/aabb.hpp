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

/// Part of [t_min, t_max] where the ray is inside the box (slab test; empty on miss or NaN).
template <class T>
[[nodiscard]] RAYCONTACT_HD RAYCONTACT_INLINE Interval<T> intersect(const Aabb<T>& box, const Ray<T>& ray,
                                                                   T t_min, T t_max) {
  Interval<T> iv{t_min, t_max};
  detail::clip_slab(ray.origin.x, ray.dir.x, box.lo.x, box.hi.x, iv.t0, iv.t1);
  detail::clip_slab(ray.origin.y, ray.dir.y, box.lo.y, box.hi.y, iv.t0, iv.t1);
  detail::clip_slab(ray.origin.z, ray.dir.z, box.lo.z, box.hi.z, iv.t0, iv.t1);
  return iv;
}

}  // namespace raycontact
