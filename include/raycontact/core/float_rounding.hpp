#pragma once
#include <cstdint>
#include <cstring>
#include <limits>

#include "config.hpp"

namespace raycontact::detail {

/// Neighbour of a finite float toward +inf (up) or -inf (down), by bit arithmetic (std::nextafter
/// is an out-of-line libm call, too slow for a per-ray path).
RAYCONTACT_HD RAYCONTACT_INLINE float next_float_up(float f) {
  if (f != f || f == std::numeric_limits<float>::infinity()) return f;
  if (f == 0.0f) return std::numeric_limits<float>::denorm_min();
  std::uint32_t u;
  std::memcpy(&u, &f, 4);
  u = f > 0.0f ? u + 1 : u - 1;
  std::memcpy(&f, &u, 4);
  return f;
}
RAYCONTACT_HD RAYCONTACT_INLINE float next_float_down(float f) { return -next_float_up(-f); }

/// Largest float <= v and smallest float >= v: conservative conversions from double.
RAYCONTACT_HD RAYCONTACT_INLINE float round_down_f(double v) {
  const float f = float(v);
  return double(f) > v ? next_float_down(f) : f;
}
RAYCONTACT_HD RAYCONTACT_INLINE float round_up_f(double v) {
  const float f = float(v);
  return double(f) < v ? next_float_up(f) : f;
}

}  // namespace raycontact::detail
