#pragma once
#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

#include "triangle_mesh.hpp"

namespace raycontact {

/// The edges used by exactly one face of a triangle list, as (min, max) vertex pairs in ascending
/// order (a closed surface has none). `skip` (nullable, one flag per face) leaves faces out.
inline std::vector<std::array<std::uint32_t, 2>> boundary_edges(
    const std::vector<std::array<std::uint32_t, 3>>& faces, const std::vector<char>* skip = nullptr) {
  std::vector<std::array<std::uint32_t, 2>> uses;
  uses.reserve(3 * faces.size());
  for (std::size_t i = 0; i < faces.size(); ++i) {
    if (skip && (*skip)[i]) continue;
    for (std::size_t k = 0; k < 3; ++k) {
      const std::uint32_t a = faces[i][k], b = faces[i][(k + 1) % 3];
      uses.push_back({std::min(a, b), std::max(a, b)});
    }
  }
  std::sort(uses.begin(), uses.end());
  std::vector<std::array<std::uint32_t, 2>> out;
  for (std::size_t i = 0; i < uses.size();) {
    std::size_t j = i;
    while (j < uses.size() && uses[j] == uses[i]) ++j;
    if (j - i == 1) out.push_back(uses[i]);
    i = j;
  }
  return out;
}

/// The boundary edges of a mesh (see above).
template <class T>
std::vector<std::array<std::uint32_t, 2>> boundary_edges(const TriangleMesh<T>& mesh) {
  return boundary_edges(mesh.faces());
}

}  // namespace raycontact
