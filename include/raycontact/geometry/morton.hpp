#pragma once
/// Morton (Z-order) codes of points and the order they sort into: neighbours in space become
/// neighbours in the order, which is what makes consecutive casting faces' rays coherent packets
/// (query/nearest_hit_packet.hpp).

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <vector>

#include "vec3.hpp"

namespace raycontact {

namespace detail {
/// The low 21 bits of v spread to every third bit of a 63-bit word.
inline std::uint64_t spread_bits_3(std::uint64_t v) {
  v &= 0x1fffff;
  v = (v | v << 32) & 0x1f00000000ffffULL;
  v = (v | v << 16) & 0x1f0000ff0000ffULL;
  v = (v | v << 8) & 0x100f00f00f00f00fULL;
  v = (v | v << 4) & 0x10c30c30c30c30c3ULL;
  v = (v | v << 2) & 0x1249249249249249ULL;
  return v;
}
}  // namespace detail

/// 63-bit Morton code of p in the box [lo, hi] (21 bits per axis; outside or NaN clamps to the box).
template <class T>
[[nodiscard]] std::uint64_t morton_code(const Vec3<T>& p, const Vec3<T>& lo, const Vec3<T>& hi) {
  std::uint64_t c = 0;
  for (int a = 0; a < 3; ++a) {
    const double ext = double(hi[a]) - double(lo[a]);
    double x = ext > 0 ? (double(p[a]) - double(lo[a])) / ext : 0.0;
    x = std::isnan(x) ? 0.0 : std::min(1.0, std::max(0.0, x));
    c |= detail::spread_bits_3(std::uint64_t(x * double((1u << 21) - 1))) << (2 - a);
  }
  return c;
}

/// The indices of `points` in Morton order over their bounding box (ties keep index order).
template <class T>
[[nodiscard]] std::vector<std::uint32_t> morton_order(const std::vector<Vec3<T>>& points) {
  Vec3<T> lo{INFINITY, INFINITY, INFINITY}, hi{-INFINITY, -INFINITY, -INFINITY};
  for (const Vec3<T>& p : points)
    for (int a = 0; a < 3; ++a)
      if (std::isfinite(double(p[a]))) lo[a] = std::min(lo[a], p[a]), hi[a] = std::max(hi[a], p[a]);
  std::vector<std::uint64_t> code(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) code[i] = morton_code(points[i], lo, hi);
  std::vector<std::uint32_t> order(points.size());
  std::iota(order.begin(), order.end(), 0u);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::uint32_t a, std::uint32_t b) { return code[a] < code[b]; });
  return order;
}

}  // namespace raycontact
