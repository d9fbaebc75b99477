#pragma once
#include <algorithm>
#include <cmath>
#include <vector>

#include "triangle_mesh.hpp"

namespace raycontact {

/// How uniform a mesh is: density reached and the spread of edge lengths and triangle shapes.
struct MeshQuality {
  std::size_t faces = 0;
  double area_mm2 = 0;
  double density_per_mm2 = 0;  // faces / area (metres assumed)
  double edge_mean_mm = 0;
  double edge_cv = 0;          // standard deviation / mean of edge lengths
  /// Radius ratio q = 2 r_in / r_circ (1 equilateral, 0 degenerate): minimum, 5th percentile, median.
  double q_min = 0, q_p05 = 0, q_median = 0;
  /// Smallest angle over all triangles, degrees.
  double min_angle_deg = 0;
};

template <class T>
MeshQuality mesh_quality(const TriangleMesh<T>& mesh) {
  MeshQuality m;
  m.faces = mesh.face_count();
  if (m.faces == 0) return m;
  std::vector<double> q;
  q.reserve(m.faces);
  double se = 0, se2 = 0, min_angle = 180;
  for (std::size_t f = 0; f < m.faces; ++f) {
    const auto& fc = mesh.faces()[f];
    const Vec3<double> a = cast<double>(mesh.vertices()[fc[0]]), b = cast<double>(mesh.vertices()[fc[1]]),
                       c = cast<double>(mesh.vertices()[fc[2]]);
    const double la = norm(b - c), lb = norm(c - a), lc = norm(a - b);
    se += la + lb + lc;
    se2 += la * la + lb * lb + lc * lc;
    const double area = 0.5 * norm(cross(b - a, c - a));
    m.area_mm2 += area * 1e6;
    const double s = 0.5 * (la + lb + lc);
    // r_in = area / s, r_circ = la lb lc / (4 area): q = 8 area^2 / (s la lb lc)
    q.push_back(area > 0 ? 8.0 * area * area / (s * la * lb * lc) : 0.0);
    auto angle = [](double opp, double x, double y) {
      const double cosine = std::max(-1.0, std::min(1.0, (x * x + y * y - opp * opp) / (2 * x * y)));
      return std::acos(cosine) * 180.0 / 3.14159265358979323846;
    };
    if (la > 0 && lb > 0 && lc > 0)
      min_angle = std::min({min_angle, angle(la, lb, lc), angle(lb, lc, la), angle(lc, la, lb)});
    else
      min_angle = 0;
  }
  const double ne = 3.0 * double(m.faces);
  m.edge_mean_mm = 1e3 * se / ne;
  const double var = std::max(0.0, se2 / ne - (se / ne) * (se / ne));
  m.edge_cv = se > 0 ? std::sqrt(var) / (se / ne) : 0;
  m.density_per_mm2 = m.area_mm2 > 0 ? double(m.faces) / m.area_mm2 : 0;
  std::sort(q.begin(), q.end());
  m.q_min = q.front();
  m.q_p05 = q[std::size_t(0.05 * double(q.size() - 1))];
  m.q_median = q[q.size() / 2];
  m.min_angle_deg = min_angle;
  return m;
}

}  // namespace raycontact
