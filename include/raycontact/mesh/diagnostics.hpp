#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

#include "../core/constants.hpp"
#include "require_valid.hpp"
#include "../core/error.hpp"
#include "triangle_mesh.hpp"
#include "unit_check.hpp"

namespace raycontact {

/// What mesh-info reports: validity (counts of broken things) and quality (how uniform the
/// triangles are). Lengths in mesh units; density assumes the mesh is in metres.
struct MeshDiagnostics {
  std::size_t vertices = 0, faces = 0;
  double area = 0;                                   // sum of face areas
  double density_per_mm2 = 0;                        // faces / (area in mm^2), metres assumed
  double edge_min = 0, edge_mean = 0, edge_max = 0;  // over the three edges of every face
  double edge_cv = 0;  // standard deviation / mean of those edge lengths
  /// Radius ratio q = 2 r_in / r_circ (1 equilateral, 0 degenerate): minimum, 5th percentile,
  /// median.
  double q_min = 0, q_p05 = 0, q_median = 0;
  double min_angle_deg = 0;  // smallest angle over all triangles
  double bbox_diagonal = 0;
  std::size_t degenerate_faces = 0;  // zero area, or area < 1e-12 * (longest edge)^2 (slivers)
  std::size_t non_finite_vertices = 0;
  std::size_t unused_vertices = 0;
  std::size_t boundary_edges = 0;      // used by one face
  std::size_t non_manifold_edges = 0;  // used by three or more faces
  std::size_t inconsistent_edges = 0;  // two faces traverse the edge in the same direction
  std::size_t duplicate_faces = 0;     // same three vertices as an earlier face
  std::vector<std::string> warnings;   // e.g. implausible size for metres
};

/// Counts everything in MeshDiagnostics; never throws (it is meant for broken meshes).
template <class T>
MeshDiagnostics diagnose(const TriangleMesh<T>& mesh) {
  MeshDiagnostics d;
  d.vertices = mesh.vertex_count();
  d.faces = mesh.face_count();
  std::vector<char> used(mesh.vertex_count(), 0);
  for (const auto& v : mesh.vertices()) d.non_finite_vertices += is_finite(v) ? 0 : 1;
  d.bbox_diagonal = bbox_diagonal(mesh);
  struct EdgeUse {
    std::uint32_t count = 0;
    std::int32_t forward = 0;
  };
  std::unordered_map<std::uint64_t, EdgeUse> use;
  use.reserve(3 * mesh.face_count());
  std::unordered_map<std::uint64_t, std::uint32_t> seen_faces;
  double esum = 0, esum2 = 0, min_angle = 180;
  std::size_t ecount = 0;
  std::vector<double> q;
  q.reserve(mesh.face_count());
  d.edge_min = INFINITY;
  for (std::size_t f = 0; f < mesh.face_count(); ++f) {
    const auto& fc = mesh.faces()[f];
    double longest = 0, len3[3];
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = fc[std::size_t(k)], b = fc[std::size_t((k + 1) % 3)];
      used[a] = 1;
      const double len = double(norm(mesh.vertices()[a] - mesh.vertices()[b]));
      len3[k] = len;
      if (std::isfinite(len)) {
        esum += len, esum2 += len * len, ++ecount;
        d.edge_min = std::min(d.edge_min, len), d.edge_max = std::max(d.edge_max, len);
        longest = std::max(longest, len);
      }
      const std::uint64_t key = (std::uint64_t(std::min(a, b)) << 32) | std::max(a, b);
      EdgeUse& u = use[key];
      ++u.count;
      u.forward += a < b ? 1 : -1;
    }
    const double area = double(mesh.areas()[f]);
    d.area += area;
    if (!(area > 1e-12 * longest * longest)) ++d.degenerate_faces;
    // Shape: q = 8 A^2 / (s la lb lc) (r_in = A / s, r_circ = la lb lc / 4A); angles by the cosine
    // law.
    const double la = len3[1], lb = len3[2], lc = len3[0];  // opposite vertices 0, 1, 2
    const double half = 0.5 * (la + lb + lc);
    const double qf =
        area > 0 && la > 0 && lb > 0 && lc > 0 ? 8.0 * area * area / (half * la * lb * lc) : 0.0;
    q.push_back(std::isfinite(qf) ? qf : 0.0);
    auto angle = [](double opp, double x, double y) {
      const double cosine =
          std::max(-1.0, std::min(1.0, (x * x + y * y - opp * opp) / (2 * x * y)));
      return std::acos(cosine) * 180.0 / pi<double>;
    };
    if (la > 0 && lb > 0 && lc > 0 && std::isfinite(half))
      min_angle = std::min({min_angle, angle(la, lb, lc), angle(lb, lc, la), angle(lc, la, lb)});
    else
      min_angle = 0;
    std::array<std::uint32_t, 3> s = fc;
    std::sort(s.begin(), s.end());
    const std::uint64_t fkey =
        (std::uint64_t(s[0]) * 0x9E3779B97F4A7C15ull) ^ (std::uint64_t(s[1]) << 21) ^ s[2];
    if (!seen_faces.emplace(fkey, std::uint32_t(f)).second) {
      const auto& o = mesh.faces()[seen_faces[fkey]];
      std::array<std::uint32_t, 3> so = o;
      std::sort(so.begin(), so.end());
      if (so == s) ++d.duplicate_faces;
    }
  }
  for (const auto& [key, u] : use) {
    if (u.count == 1)
      ++d.boundary_edges;
    else if (u.count == 2 && u.forward != 0)
      ++d.inconsistent_edges;
    else if (u.count > 2)
      ++d.non_manifold_edges;
  }
  for (char c : used) d.unused_vertices += c ? 0 : 1;
  d.edge_mean = ecount ? esum / double(ecount) : 0;
  if (ecount == 0) d.edge_min = 0;
  if (ecount) {
    const double var = std::max(0.0, esum2 / double(ecount) - d.edge_mean * d.edge_mean);
    d.edge_cv = d.edge_mean > 0 ? std::sqrt(var) / d.edge_mean : 0;
  }
  if (!q.empty()) {
    std::sort(q.begin(), q.end());
    d.q_min = q.front();
    d.q_p05 = q[std::size_t(0.05 * double(q.size() - 1))];
    d.q_median = q[q.size() / 2];
    d.min_angle_deg = min_angle;
  }
  d.density_per_mm2 = d.area > 0 ? double(d.faces) / (d.area * 1e6) : 0;
  if (d.faces == 0) d.warnings.push_back("mesh has no faces");
  if (auto w = mesh_unit_warning(d.bbox_diagonal, "mesh")) d.warnings.push_back(w->message);
  if (d.non_finite_vertices)
    d.warnings.push_back(std::to_string(d.non_finite_vertices) +
                         " vertices have NaN/Inf coordinates");
  if (d.inconsistent_edges)
    d.warnings.push_back(std::to_string(d.inconsistent_edges) +
                         " edges join faces of opposite orientation");
  if (d.degenerate_faces)
    d.warnings.push_back(std::to_string(d.degenerate_faces) +
                         " degenerate (zero-area or sliver) faces");
  return d;
}

}  // namespace raycontact
