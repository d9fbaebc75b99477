#pragma once
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <unordered_map>
#include <vector>

#include "../../core/error.hpp"
#include "../read_options.hpp"
#include "../triangle_mesh.hpp"

namespace raycontact::detail {

struct PositionHash {
  std::size_t operator()(const std::array<double, 3>& p) const {
    std::uint64_t h = 1469598103934665603ull;
    for (double c : p) {
      if (c == 0.0) c = 0.0;  // -0 and +0 weld together
      std::uint64_t b;
      std::memcpy(&b, &c, sizeof b);
      h = (h ^ b) * 1099511628211ull;
    }
    return static_cast<std::size_t>(h);
  }
};

/// Turns a triangle soup (3 positions per face, in file units) into a welded TriangleMesh<T>:
/// positions are scaled, converted to T, and bit-identical positions merged.
template <class T>
TriangleMesh<T> weld_soup(const std::vector<std::array<double, 3>>& soup, const ReadOptions& opt,
                          const std::string& path) {
  std::unordered_map<std::array<double, 3>, std::uint32_t, PositionHash> index;
  index.reserve(soup.size() / 2 + 1);
  std::vector<Vec3<T>> vertices;
  std::vector<typename TriangleMesh<T>::Face> faces(soup.size() / 3);
  for (std::size_t i = 0; i < soup.size(); ++i) {
    std::array<double, 3> p{double(T(soup[i][0] * opt.scale)), double(T(soup[i][1] * opt.scale)),
                            double(T(soup[i][2] * opt.scale))};
    if (!opt.allow_non_finite &&
        !(std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2])))
      throw Error(path + ": triangle " + std::to_string(i / 3) +
                  " has a non-finite (NaN or Inf) coordinate");
    auto [it, inserted] = index.try_emplace(p, static_cast<std::uint32_t>(vertices.size()));
    if (inserted) vertices.push_back({T(p[0]), T(p[1]), T(p[2])});
    faces[i / 3][i % 3] = it->second;
  }
  return TriangleMesh<T>(std::move(vertices), std::move(faces));
}

/// Indexed input (OBJ, VTP): scales, converts and checks coordinates; indices already checked.
template <class T>
TriangleMesh<T> indexed_mesh(const std::vector<std::array<double, 3>>& points,
                             std::vector<typename TriangleMesh<T>::Face> faces,
                             const ReadOptions& opt, const std::string& path) {
  std::vector<Vec3<T>> vertices(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    vertices[i] = {T(points[i][0] * opt.scale), T(points[i][1] * opt.scale),
                   T(points[i][2] * opt.scale)};
    if (!opt.allow_non_finite && !is_finite(vertices[i]))
      throw Error(path + ": vertex " + std::to_string(i) +
                  " has a non-finite (NaN or Inf) coordinate");
  }
  return TriangleMesh<T>(std::move(vertices), std::move(faces));
}

}  // namespace raycontact::detail
