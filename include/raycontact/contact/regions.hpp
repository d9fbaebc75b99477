#pragma once
#include <cstdint>
#include <vector>

#include "../geometry/vec3.hpp"
#include "../mesh/triangle_mesh.hpp"

namespace raycontact {

/// Region labels from a plane through `point` with normal `normal` (casting frame): faces whose
/// centre lies on the negative side get 0, the others 1. E.g. a sagittal plane between the
/// plateaus splits a tibia into medial and lateral (which label is medial depends on the side).
template <class T>
std::vector<std::int32_t> plane_regions(const TriangleMesh<T>& mesh, const Vec3<T>& point,
                                        const Vec3<T>& normal) {
  std::vector<std::int32_t> r(mesh.face_count());
  for (std::size_t f = 0; f < mesh.face_count(); ++f)
    r[f] = dot(mesh.centroids()[f] - point, normal) < T(0) ? 0 : 1;
  return r;
}

}  // namespace raycontact
