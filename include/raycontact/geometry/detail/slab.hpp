#pragma once
#include "../../core/config.hpp"
#include "../../core/scalar_traits.hpp"

namespace raycontact::detail {

/// Clips [t0, t1] by the slab lo <= o + t d <= hi along one axis. A zero direction component
/// keeps the interval when lo <= o <= hi and empties it otherwise (no 0 * inf = NaN). NaN in o or
/// d empties the interval: comparisons with NaN are false, and a NaN bound makes !(t0 <= t1).
template <class T>
RAYCONTACT_HD RAYCONTACT_INLINE void clip_slab(T o, T d, T lo, T hi, T& t0, T& t1) {
  if (d == T(0)) {
    if (!(o >= lo && o <= hi)) {
      t0 = infinity<T>();
      t1 = -infinity<T>();
    }
    return;
  }
  const T inv = T(1) / d;
  T a = (lo - o) * inv;
  T b = (hi - o) * inv;
  if (a > b) {
    const T s = a;
    a = b;
    b = s;
  }
  if (!(a <= b)) {  // NaN
    t0 = infinity<T>();
    t1 = -infinity<T>();
    return;
  }
  t0 = a > t0 ? a : t0;
  t1 = b < t1 ? b : t1;
}

}  // namespace raycontact::detail
