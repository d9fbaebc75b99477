#pragma once
#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

#include "../mesh/triangle_mesh.hpp"

namespace raycontact {

/// One 1-to-4 midpoint subdivision: every edge gets its midpoint (shared by its faces), every
/// face becomes four with the same orientation. The surface is unchanged (flat pieces), the
/// density is multiplied by 4. The input's vertices keep their indices; midpoints follow.
template <class T>
TriangleMesh<T> subdivide_midpoint(const TriangleMesh<T>& mesh) {
  std::vector<std::array<std::uint32_t, 2>> edges;
  edges.reserve(3 * mesh.face_count());
  for (const auto& f : mesh.faces())
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = f[std::size_t(k)], b = f[std::size_t((k + 1) % 3)];
      edges.push_back({std::min(a, b), std::max(a, b)});
    }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  std::vector<Vec3<T>> v = mesh.vertices();
  const std::uint32_t first = std::uint32_t(v.size());
  for (const auto& e : edges) v.push_back(T(0.5) * (v[e[0]] + v[e[1]]));
  auto mid = [&](std::uint32_t a, std::uint32_t b) {
    const std::array<std::uint32_t, 2> k{std::min(a, b), std::max(a, b)};
    return first + std::uint32_t(std::lower_bound(edges.begin(), edges.end(), k) - edges.begin());
  };
  std::vector<typename TriangleMesh<T>::Face> f;
  f.reserve(4 * mesh.face_count());
  for (const auto& g : mesh.faces()) {
    const std::uint32_t ab = mid(g[0], g[1]), bc = mid(g[1], g[2]), ca = mid(g[2], g[0]);
    f.push_back({g[0], ab, ca});
    f.push_back({ab, g[1], bc});
    f.push_back({ca, bc, g[2]});
    f.push_back({ab, bc, ca});
  }
  return TriangleMesh<T>(std::move(v), std::move(f));
}

}  // namespace raycontact
