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
/// and slab-tested against +-half (Williams et al. 2005 style). Empty on a miss.
template <class T>
[[nodiscard]] RAYCONTACT_HD RAYCONTACT_INLINE Interval<T> intersect(const Obb<T>& box,
                                                                    const Ray<T>& ray, T t_min,
                                                                    T t_max) {
  const Vec3<T> p = ray.origin - box.center;
  Interval<T> iv{t_min, t_max};
  detail::clip_slab(dot(box.axis[0], p), T(1) / dot(box.axis[0], ray.dir), -box.half.x, box.half.x,
                    iv.t0, iv.t1);
  detail::clip_slab(dot(box.axis[1], p), T(1) / dot(box.axis[1], ray.dir), -box.half.y, box.half.y,
                    iv.t0, iv.t1);
  detail::clip_slab(dot(box.axis[2], p), T(1) / dot(box.axis[2], ray.dir), -box.half.z, box.half.z,
                    iv.t0, iv.t1);
  return iv;
}

/// Per-ray state for repeated OBB tests (nothing to precompute: each box has its own frame).
template <class T>
struct ObbRay {
  Ray<T> ray;
  RAYCONTACT_HD explicit ObbRay(const Ray<T>& r) : ray(r) {}
  [[nodiscard]] RAYCONTACT_HD RAYCONTACT_INLINE Interval<T> operator()(const Obb<T>& box, T t_min,
                                                                       T t_max) const {
    return intersect(box, ray, t_min, t_max);
  }
};

}  // namespace raycontact
