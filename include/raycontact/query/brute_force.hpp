#pragma once
#include "../geometry/ray_triangle.hpp"
#include "../mesh/triangle_mesh.hpp"
#include "nearest_hit.hpp"

namespace raycontact {

/// Reference for nearest_hit: tests every face of the mesh (O(faces) per ray). Same triangle test
/// and the same order `nearer`, so a correct tree query returns exactly this hit.
template <class T>
[[nodiscard]] RayHit<T> nearest_hit_brute_force(const TriangleMesh<T>& mesh, const Ray<T>& ray,
                                                T t_min, T t_max, const QueryOptions& opt = {}) {
  RayHit<T> best = RayHit<T>::none();
  for (std::size_t f = 0; f < mesh.face_count(); ++f)
    detail::improve(mesh.triangle(f), ray, t_min, t_max, std::int32_t(f), opt, best);
  return best;
}

}  // namespace raycontact
