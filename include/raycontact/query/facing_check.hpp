#pragma once
#include <cstddef>

#include "../mesh/triangle_mesh.hpp"
#include "../tree/tree.hpp"
#include "nearest_hit.hpp"
#include "nearest_hit_wide.hpp"

namespace raycontact {

/// Whether a mesh's normals face an opposing mesh (the casting-vs-target orientation check).
struct FacingReport {
  std::size_t faces_with_hit = 0;  // nearest hit of the normal line within +-max_distance
  std::size_t opposed = 0;  // hit face normal points against this face's normal: as contact needs
  std::size_t aligned = 0;  // normals point the same way: one of the two meshes is flipped
  std::size_t hits_in_front = 0;  // t > 0: the other surface lies along +normal (a gap)
  std::size_t hits_behind = 0;    // t < 0: behind (overlap, or normals pointing away)
};

/// For each face of `mesh` (in the other mesh's frame), the nearest hit of the line along its
/// normal in [-max_distance, max_distance]; counts the relative orientation of the two normals.
/// With outward normals on both cartilage surfaces, nearly all hits should be `opposed`.
template <class TreeT>
FacingReport check_facing(const TriangleMesh<typename TreeT::Scalar>& mesh, const TreeT& other,
                          typename TreeT::Scalar max_distance) {
  using T = typename TreeT::Scalar;
  FacingReport r;
  const auto view = other.view();
  for (std::size_t f = 0; f < mesh.face_count(); ++f) {
    if (!(mesh.areas()[f] > T(0))) continue;
    const Ray<T> ray{mesh.centroids()[f], mesh.normals()[f]};
    const RayHit<T> h = nearest_hit(view, ray, -max_distance, max_distance);
    if (!h.valid()) continue;
    ++r.faces_with_hit;
    const TriangleEdges<T> tri = triangle_of(view, std::uint32_t(h.face));
    if (dot(cross(tri.e1, tri.e2), ray.dir) < T(0))
      ++r.opposed;
    else
      ++r.aligned;
    if (h.t > T(0))
      ++r.hits_in_front;
    else
      ++r.hits_behind;
  }
  return r;
}

}  // namespace raycontact
