#pragma once
#include "../../core/config.hpp"

namespace raycontact::detail {

/// Clips [t0, t1] by the slab lo <= o + t * d <= hi along one axis, given inv = 1 / d (+-inf
/// for d == 0), without branches (the selects compile to min/max). The one case that makes a NaN
/// bound, 0 * inf when d == 0 and o lies exactly on a slab plane, may come out as hit or miss;
/// both are safe because boxes are padded (ScalarTraits::box_padding): no triangle reaches a
/// box's boundary plane. NaN rays are rejected once per query by nearest_hit, so that NaN still
/// means "no hit".
template <class T>
RAYCONTACT_HD RAYCONTACT_INLINE void clip_slab(T o, T inv, T lo, T hi, T& t0, T& t1) {
  const T a = (lo - o) * inv;
  const T b = (hi - o) * inv;
  const T near = a < b ? a : b;
  const T far = a < b ? b : a;
  t0 = near > t0 ? near : t0;
  t1 = far < t1 ? far : t1;
}

}  // namespace raycontact::detail
