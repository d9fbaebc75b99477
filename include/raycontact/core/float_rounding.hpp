#pragma once
#include "config.hpp"

namespace raycontact::detail {

/// A float no smaller (float_above) or no greater (float_below) than v: v moved outward by a
/// relative 2^-20 (8 float ulps, far more than the half-ulp rounding of the conversion) and by
/// 1e-30 before rounding; infinities stay infinite. Cheap enough for per-ray paths
/// (std::nextafter is an out-of-line libm call).
RAYCONTACT_HD RAYCONTACT_INLINE float float_above(double v) {
  return float((v >= 0 ? v * (1 + 0x1p-20) : v * (1 - 0x1p-20)) + 1e-30);
}
RAYCONTACT_HD RAYCONTACT_INLINE float float_below(double v) { return -float_above(-v); }

}  // namespace raycontact::detail
