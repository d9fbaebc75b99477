#pragma once
#include "detail/slab.hpp"
#include "ray.hpp"
#include "vec3.hpp"

namespace raycontact {

/// Oriented bounding box: centre, three orthonormal axes (rows of the world-to-box rotation)
/// and half-extents along them (half, not full, extents).
template <class T>
struct Obb {
  using Scalar = T;
  Vec3<T> center;
  Vec3<T> axis[3];
  Vec3<T> half;
};

/// Part of [t_min, t_max] where the ray is inside the box: the ray is rotated into the box frame
/// and slab-tested against +-half (Williams et al. 2005 style). Empty on miss or NaN.
template <class T>
[[nodiscard]] RAYCONTACT_HD RAYCONTACT_INLINE Interval<T> intersect(const Obb<T>& box, const Ray<T>& ray,
                                                                   T t_min, T t_max) {
  const Vec3<T> p = ray.origin - box.center;
  Interval<T> iv{t_min, t_max};
  for (int k = 0; k < 3; ++k) {
    const T o = dot(box.axis[k], p);
    const T d = dot(box.axis[k], ray.dir);
    const T h = box.half[k];
    detail::clip_slab(o, d, -h, h, iv.t0, iv.t1);
  }
  return iv;
}

}  // namespace raycontact
