#pragma once
#include <cmath>
#include <functional>
#include <vector>

#include "../mesh/triangle_mesh.hpp"

namespace raycontact {

/// Height-field surface z = height(x, y) over [x0, x1] x [y0, y1] on an nx x ny grid of cells,
/// two triangles per cell. Normals point to +z (or -z with flip). Used for plates, sphere caps
/// and the synthetic geometry of tests and demos.
template <class T>
TriangleMesh<T> make_height_field(T x0, T x1, T y0, T y1, std::size_t nx, std::size_t ny,
                                  const std::function<T(T, T)>& height, bool flip = false) {
  std::vector<Vec3<T>> v;
  v.reserve((nx + 1) * (ny + 1));
  for (std::size_t j = 0; j <= ny; ++j)
    for (std::size_t i = 0; i <= nx; ++i) {
      const T x = x0 + (x1 - x0) * T(i) / T(nx), y = y0 + (y1 - y0) * T(j) / T(ny);
      v.push_back({x, y, height(x, y)});
    }
  std::vector<typename TriangleMesh<T>::Face> f;
  f.reserve(2 * nx * ny);
  auto id = [&](std::size_t i, std::size_t j) { return std::uint32_t(j * (nx + 1) + i); };
  for (std::size_t j = 0; j < ny; ++j)
    for (std::size_t i = 0; i < nx; ++i) {
      // alternate the diagonal so the mesh has no preferred direction
      const bool alt = (i + j) % 2 == 0;
      const std::uint32_t a = id(i, j), b = id(i + 1, j), c = id(i + 1, j + 1), d = id(i, j + 1);
      if (alt) {
        f.push_back(flip ? typename TriangleMesh<T>::Face{a, c, b}
                         : typename TriangleMesh<T>::Face{a, b, c});
        f.push_back(flip ? typename TriangleMesh<T>::Face{a, d, c}
                         : typename TriangleMesh<T>::Face{a, c, d});
      } else {
        f.push_back(flip ? typename TriangleMesh<T>::Face{a, d, b}
                         : typename TriangleMesh<T>::Face{a, b, d});
        f.push_back(flip ? typename TriangleMesh<T>::Face{b, d, c}
                         : typename TriangleMesh<T>::Face{b, c, d});
      }
    }
  return TriangleMesh<T>(std::move(v), std::move(f));
}

/// Lower cap of a sphere of radius r centred at (0, 0, zc), over |x|,|y| <= half_width
/// (half_width < r), with outward normals (pointing down and away from the centre).
template <class T>
TriangleMesh<T> make_sphere_cap(T r, T zc, T half_width, std::size_t n) {
  return make_height_field<T>(
      -half_width, half_width, -half_width, half_width, n, n,
      [=](T x, T y) { return zc - std::sqrt(std::max(T(0), r * r - x * x - y * y)); }, true);
}

}  // namespace raycontact
