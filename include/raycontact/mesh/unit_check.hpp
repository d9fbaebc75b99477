#pragma once
#include <cmath>
#include <optional>
#include <sstream>
#include <string>

#include "../core/warning.hpp"
#include "../geometry/vec3.hpp"
#include "triangle_mesh.hpp"

namespace raycontact {

/// The span a joint's mesh (cartilage or bone) has in metres: a bounding-box diagonal outside
/// [kMeshDiagonalMin, kMeshDiagonalMax] m is implausible (a patellar cartilage is ~4 cm, a whole
/// femur ~0.5 m).
inline constexpr double kMeshDiagonalMin = 1e-3;
inline constexpr double kMeshDiagonalMax = 1.0;

/// Bounding-box diagonal of the finite vertices (0 for none).
template <class T>
[[nodiscard]] double bbox_diagonal(const TriangleMesh<T>& mesh) {
  Vec3<double> lo{INFINITY, INFINITY, INFINITY}, hi{-INFINITY, -INFINITY, -INFINITY};
  bool any = false;
  for (const auto& v : mesh.vertices()) {
    if (!is_finite(v)) continue;
    any = true;
    for (int k = 0; k < 3; ++k)
      lo[k] = std::min(lo[k], double(v[k])), hi[k] = std::max(hi[k], double(v[k]));
  }
  return any ? norm(hi - lo) : 0.0;
}

/// Warning "mesh_units" when `mesh` (taken as metres) is too large or too small for a joint,
/// with the unit it most likely was in: a diagonal of 1-1000 "m" is a millimetre file read as
/// metres; one of 1e-6-1e-3 m is a metre file scaled as millimetres (ReadOptions{1e-3}).
/// The same from a diagonal already measured (bbox_diagonal, MeshDiagnostics::bbox_diagonal).
[[nodiscard]] inline std::optional<Warning> mesh_unit_warning(double d, const std::string& name) {
  if (d == 0 || (d >= kMeshDiagonalMin && d <= kMeshDiagonalMax)) return std::nullopt;
  std::ostringstream s;
  s.precision(3);
  s << name << ": bounding-box diagonal " << d << " m is implausible for a joint (plausible "
    << kMeshDiagonalMin * 1e3 << " mm to " << kMeshDiagonalMax << " m)";
  if (d > kMeshDiagonalMax && d * 1e-3 <= kMeshDiagonalMax)
    s << ": the file looks like millimetres read as metres (read it with scale 1e-3: --units mm, "
         "ReadOptions{1e-3}, units='mm')";
  else if (d < kMeshDiagonalMin && d * 1e3 >= kMeshDiagonalMin)
    s << ": the file looks like metres scaled as millimetres (read it with scale 1: --units m, "
         "ReadOptions{1}, units='m')";
  else
    s << ": check the file's unit";
  return Warning{"mesh_units", s.str(), 1};
}

template <class T>
[[nodiscard]] std::optional<Warning> mesh_unit_warning(const TriangleMesh<T>& mesh,
                                                       const std::string& name) {
  return mesh_unit_warning(bbox_diagonal(mesh), name);
}

}  // namespace raycontact
