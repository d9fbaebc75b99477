#pragma once
#include "../geometry/ray_triangle.hpp"
#include "../mesh/triangle_mesh.hpp"
#include "nearest_hit.hpp"

namespace raycontact {

/// Reference for nearest_hit: tests every face of the mesh (O(faces) per ray). Same triangle test
/// and the same order `nearer`, so a correct tree query returns exactly this hit.
template <class T>
[[nodiscard]] RayHit<T> nearest_hit_brute_force(const TriangleMesh<T>& mesh, const Ray<T>& ray, T t_min, T t_max,
                                                const QueryOptions& opt = {}) {
  RayHit<T> best = RayHit<T>::none();
  for (std::size_t f = 0; f < mesh.face_count(); ++f) {
    const TriangleEdges<T> tri = mesh.triangle(f);
    const RayHit<T> h = intersect(tri, ray, t_min, t_max, std::int32_t(f));
    if (!h.valid() || !nearer(h.t, h.face, best.t, best.face)) continue;
    if (opt.facing_only && !detail::facing(tri, ray, h.t)) continue;
    best = h;
  }
  return best;
}

}  // namespace raycontact
