#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "../core/error.hpp"
#include "../mesh/triangle_mesh.hpp"

namespace raycontact {

/// A patch meshed by mesh_rows: vertices (double, the point function's units) and faces.
struct RowPatch {
  std::vector<Vec3<double>> vertices;
  std::vector<std::array<std::uint32_t, 3>> faces;
};

/// Near-uniform triangulation of a parametric patch `point(u, v)`, u, v in [0, 1], with target edge
/// length `edge` (same units as the points). The patch is swept as rows: the curve
/// u -> point(u, v_j) at each row parameter v_j. Rows are spaced edge * sqrt(3) / 2 apart by
/// arc length along the middle line u = 1/2, each row is divided into segments of length close to
/// `edge` by arc length, and neighbouring rows are joined by the shorter diagonal. For patches
/// whose row spacing is the same along every row (surfaces of revolution swept along their
/// generator, separable height fields) this gives near-equilateral triangles everywhere; rows
/// whose extent shrinks to zero (an elliptical outline's tips) are allowed. Faces are ordered so
/// that their normal is d/du x d/dv; `flip` reverses them.
template <class PointFn>
RowPatch mesh_rows(const PointFn& point, double edge, bool flip = false) {
  if (!(edge > 0) || !std::isfinite(edge))
    throw Error("mesh_rows: edge length must be positive and finite");
  RowPatch out;
  // Arc length along v at u = 1/2, sampled finely, to place the rows.
  constexpr int kv = 2048;
  std::vector<double> sv(kv + 1, 0.0);
  Vec3<double> prev = point(0.5, 0.0);
  for (int i = 1; i <= kv; ++i) {
    const Vec3<double> p = point(0.5, double(i) / kv);
    sv[i] = sv[i - 1] + norm(p - prev);
    prev = p;
  }
  const double row_step = edge * std::sqrt(3.0) / 2.0;
  const int gaps = std::max(1, int(std::lround(sv[kv] / row_step)));
  if (gaps > 1000000)
    throw Error("mesh_rows: more than 10^6 rows requested (edge too small for the patch)");
  auto invert = [](const std::vector<double>& s,
                   double target) {  // parameter in [0,1] where arc length = target
    const auto it = std::lower_bound(s.begin(), s.end(), target);
    if (it == s.begin()) return 0.0;
    if (it == s.end()) return 1.0;
    const std::size_t i = std::size_t(it - s.begin());
    const double w = s[i] - s[i - 1] > 0 ? (target - s[i - 1]) / (s[i] - s[i - 1]) : 0.0;
    return (double(i - 1) + w) / double(s.size() - 1);
  };
  std::vector<std::uint32_t> row_begin;
  std::vector<std::uint32_t> row_count;
  for (int j = 0; j <= gaps; ++j) {
    const double v = j == gaps ? 1.0 : invert(sv, sv[kv] * double(j) / gaps);
    // Row arc length with enough samples for the inversion to be accurate to ~1e-3 edge.
    int ku = 64;
    std::vector<double> su;
    for (int pass = 0; pass < 2; ++pass) {
      su.assign(std::size_t(ku) + 1, 0.0);
      Vec3<double> q = point(0.0, v);
      for (int i = 1; i <= ku; ++i) {
        const Vec3<double> p = point(double(i) / ku, v);
        su[std::size_t(i)] = su[std::size_t(i) - 1] + norm(p - q);
        q = p;
      }
      const int want = std::min(1 << 22, std::max(64, 8 * int(su.back() / edge + 1)));
      if (want <= ku) break;
      ku = want;
    }
    const double length = su.back();
    const int segs = int(std::lround(length / edge));
    row_begin.push_back(std::uint32_t(out.vertices.size()));
    row_count.push_back(std::uint32_t(segs + 1));
    for (int i = 0; i <= segs; ++i) {
      const double u = segs == 0 ? 0.5 : (i == segs ? 1.0 : invert(su, length * double(i) / segs));
      out.vertices.push_back(point(u, v));
    }
  }
  auto emit = [&](std::uint32_t a, std::uint32_t b, std::uint32_t c) {
    if (flip) std::swap(b, c);
    out.faces.push_back({a, b, c});
  };
  for (int j = 0; j < gaps; ++j) {
    const std::uint32_t a0 = row_begin[std::size_t(j)], b0 = row_begin[std::size_t(j) + 1];
    const std::uint32_t n = row_count[std::size_t(j)] - 1, m = row_count[std::size_t(j) + 1] - 1;
    std::uint32_t i = 0, k = 0;
    while (i < n || k < m) {
      bool advance_a;
      if (i == n)
        advance_a = false;
      else if (k == m)
        advance_a = true;
      else
        advance_a = norm(out.vertices[a0 + i + 1] - out.vertices[b0 + k]) <=
                    norm(out.vertices[a0 + i] - out.vertices[b0 + k + 1]);
      if (advance_a) {  // (a_i, a_i+1, b_k): counter-clockwise in (u, v)
        emit(a0 + i, a0 + i + 1, b0 + k);
        ++i;
      } else {  // (a_i, b_k+1, b_k)
        emit(a0 + i, b0 + k + 1, b0 + k);
        ++k;
      }
    }
  }
  return out;
}

}  // namespace raycontact
