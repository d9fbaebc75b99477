#pragma once
#include "vec3.hpp"

namespace raycontact {

/// A line through `origin` along `dir`; points are origin + t * dir with signed t, so one query
/// searches both directions (the paper casts "in both directions" from each casting face).
/// `dir` need not be unit length, but then t is not a distance.
template <class T>
struct Ray {
  Vec3<T> origin;
  Vec3<T> dir;
};

/// Parameter interval [t0, t1] of a ray inside a volume; empty when !(t0 <= t1) (NaN is empty).
template <class T>
struct Interval {
  T t0, t1;
  RAYCONTACT_HD RAYCONTACT_INLINE bool empty() const { return !(t0 <= t1); }
};

/// Smallest |t| inside a non-empty interval (0 when it straddles the origin).
template <class T>
[[nodiscard]] RAYCONTACT_HD RAYCONTACT_INLINE T min_abs(const Interval<T>& iv) {
  return iv.t0 > T(0) ? iv.t0 : (iv.t1 < T(0) ? -iv.t1 : T(0));
}

}  // namespace raycontact
