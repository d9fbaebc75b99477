#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "../../geometry/vec3.hpp"

namespace raycontact::detail {

/// Closest point on triangle abc to p (Ericson, Real-Time Collision Detection, 5.1.5).
inline Vec3<double> closest_on_triangle(const Vec3<double>& p, const Vec3<double>& a,
                                        const Vec3<double>& b, const Vec3<double>& c) {
  const Vec3<double> ab = b - a, ac = c - a, ap = p - a;
  const double d1 = dot(ab, ap), d2 = dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Vec3<double> bp = p - b;
  const double d3 = dot(ab, bp), d4 = dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + (d1 / (d1 - d3)) * ab;
  const Vec3<double> cp = p - c;
  const double d5 = dot(ab, cp), d6 = dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + (d2 / (d2 - d6)) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
    return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
  const double denom = 1.0 / (va + vb + vc);
  return a + (vb * denom) * ab + (vc * denom) * ac;
}

inline Vec3<double> closest_on_segment(const Vec3<double>& p, const Vec3<double>& a,
                                       const Vec3<double>& b) {
  const Vec3<double> ab = b - a;
  const double l2 = dot(ab, ab);
  const double t = l2 > 0 ? std::max(0.0, std::min(1.0, dot(p - a, ab) / l2)) : 0.0;
  return a + t * ab;
}

/// Uniform grid over primitives (given by their bounding boxes) for exact closest-point queries:
/// rings of cells are searched outward until no unvisited cell can hold a nearer primitive.
class ClosestGrid {
 public:
  template <class BoxOf>
  void build(std::size_t count, const BoxOf& box_of, double cell) {
    lo_ = {INFINITY, INFINITY, INFINITY};
    Vec3<double> hi{-INFINITY, -INFINITY, -INFINITY};
    for (std::size_t i = 0; i < count; ++i) {
      Vec3<double> a, b;
      box_of(i, a, b);
      for (int k = 0; k < 3; ++k) lo_[k] = std::min(lo_[k], a[k]), hi[k] = std::max(hi[k], b[k]);
    }
    if (count == 0) lo_ = hi = {0, 0, 0};
    cell_ = cell > 0 ? cell : 1.0;
    for (;;) {
      std::size_t total = 1;
      for (int k = 0; k < 3; ++k) {
        n_[k] = std::max(1, int(std::ceil((hi[k] - lo_[k]) / cell_)) + 1);
        total *= std::size_t(n_[k]);
      }
      if (total <= (std::size_t(1) << 22)) break;
      cell_ *= 1.5;
    }
    start_.assign(std::size_t(n_[0]) * n_[1] * n_[2] + 1, 0);
    auto each_cell = [&](std::size_t i, auto&& f) {
      Vec3<double> a, b;
      box_of(i, a, b);
      int c0[3], c1[3];
      for (int k = 0; k < 3; ++k) c0[k] = index(a[k], k), c1[k] = index(b[k], k);
      for (int z = c0[2]; z <= c1[2]; ++z)
        for (int y = c0[1]; y <= c1[1]; ++y)
          for (int x = c0[0]; x <= c1[0]; ++x) f(flat(x, y, z));
    };
    for (std::size_t i = 0; i < count; ++i) each_cell(i, [&](std::size_t c) { ++start_[c + 1]; });
    for (std::size_t c = 1; c < start_.size(); ++c) start_[c] += start_[c - 1];
    items_.resize(start_.back());
    std::vector<std::uint32_t> fill(start_.begin(), start_.end() - 1);
    for (std::size_t i = 0; i < count; ++i)
      each_cell(i, [&](std::size_t c) { items_[fill[c]++] = std::uint32_t(i); });
    stamp_.assign(count, 0);
  }

  /// Nearest primitive to p: `closest(i, p)` returns the closest point of primitive i. Returns the
  /// point (and the primitive in *which), or p itself when the grid is empty.
  template <class Closest>
  Vec3<double> query(const Vec3<double>& p, const Closest& closest,
                     std::uint32_t* which = nullptr) {
    if (stamp_.empty()) return p;
    if (++tick_ == 0) std::fill(stamp_.begin(), stamp_.end(), 0), tick_ = 1;
    int c[3];
    for (int k = 0; k < 3; ++k) c[k] = index(p[k], k);
    double best = INFINITY;
    Vec3<double> best_q = p;
    const int rmax = std::max({n_[0], n_[1], n_[2]});
    for (int r = 0; r <= rmax; ++r) {
      for (int z = c[2] - r; z <= c[2] + r; ++z) {
        if (z < 0 || z >= n_[2]) continue;
        for (int y = c[1] - r; y <= c[1] + r; ++y) {
          if (y < 0 || y >= n_[1]) continue;
          const bool face_zy = std::abs(z - c[2]) == r || std::abs(y - c[1]) == r;
          for (int x = c[0] - r; x <= c[0] + r; x += (face_zy ? 1 : 2 * r)) {
            if (x >= 0 && x < n_[0]) {
              const std::size_t cell = flat(x, y, z);
              for (std::uint32_t k = start_[cell]; k < start_[cell + 1]; ++k) {
                const std::uint32_t i = items_[k];
                if (stamp_[i] == tick_) continue;
                stamp_[i] = tick_;
                const Vec3<double> q = closest(i, p);
                const double d = norm(q - p);
                if (d < best) best = d, best_q = q, which ? (void)(*which = i) : (void)0;
              }
            }
            if (r == 0) break;
          }
        }
      }
      if (best <= double(r) * cell_) break;  // every unvisited cell is at least r cells away
    }
    return best_q;
  }

 private:
  int index(double v, int k) const {
    return std::max(0, std::min(n_[k] - 1, int(std::floor((v - lo_[k]) / cell_))));
  }
  std::size_t flat(int x, int y, int z) const {
    return (std::size_t(z) * n_[1] + std::size_t(y)) * n_[0] + std::size_t(x);
  }
  Vec3<double> lo_{0, 0, 0};
  double cell_ = 1;
  int n_[3] = {1, 1, 1};
  std::vector<std::uint32_t> start_, items_, stamp_;
  std::uint32_t tick_ = 0;
};

}  // namespace raycontact::detail
