#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "../core/error.hpp"
#include "../geometry/ray_triangle.hpp"
#include "../geometry/vec3.hpp"

namespace raycontact {

/// Indexed triangle mesh with welded vertices; per-face centroid, unit normal (right-hand rule on
/// the vertex order, zero for degenerate faces) and area. Length units are whatever the vertices
/// are in (the library's convention is metres).
template <class T>
class TriangleMesh {
 public:
  using Scalar = T;
  using Face = std::array<std::uint32_t, 3>;

  TriangleMesh() = default;
  /// Throws Error when a face index is out of range; coordinates are not checked here
  /// (see require_valid in mesh/require_valid.hpp).
  TriangleMesh(std::vector<Vec3<T>> vertices, std::vector<Face> faces)
      : vertices_(std::move(vertices)), faces_(std::move(faces)) {
    for (std::size_t f = 0; f < faces_.size(); ++f)
      for (int k = 0; k < 3; ++k)
        if (faces_[f][k] >= vertices_.size())
          throw Error("triangle " + std::to_string(f) + " references vertex " +
                      std::to_string(faces_[f][k]) + " but the mesh has " +
                      std::to_string(vertices_.size()) + " vertices");
    update_face_data();
  }

  /// From an N x 3 vertex matrix and an M x 3 face-index matrix (as libigl and most codes hold
  /// them).
  template <class DV, class DF>
  static TriangleMesh from_eigen(const Eigen::MatrixBase<DV>& V, const Eigen::MatrixBase<DF>& F) {
    std::vector<Vec3<T>> v(static_cast<std::size_t>(V.rows()));
    for (Eigen::Index i = 0; i < V.rows(); ++i)
      v[std::size_t(i)] = {T(V(i, 0)), T(V(i, 1)), T(V(i, 2))};
    std::vector<Face> f(static_cast<std::size_t>(F.rows()));
    for (Eigen::Index i = 0; i < F.rows(); ++i)
      for (int k = 0; k < 3; ++k) {
        if (F(i, k) < 0 || static_cast<std::uint64_t>(F(i, k)) > 0xffffffffull)
          throw Error("triangle " + std::to_string(i) + " has vertex index " +
                      std::to_string(static_cast<long long>(F(i, k))) +
                      " (indices are 0 to 2^32 - 1)");
        f[std::size_t(i)][std::size_t(k)] = static_cast<std::uint32_t>(F(i, k));
      }
    return TriangleMesh(std::move(v), std::move(f));
  }

  [[nodiscard]] std::size_t vertex_count() const { return vertices_.size(); }
  [[nodiscard]] std::size_t face_count() const { return faces_.size(); }
  [[nodiscard]] bool empty() const { return faces_.empty(); }
  [[nodiscard]] const std::vector<Vec3<T>>& vertices() const { return vertices_; }
  [[nodiscard]] const std::vector<Face>& faces() const { return faces_; }
  [[nodiscard]] const std::vector<Vec3<T>>& centroids() const { return centroids_; }
  [[nodiscard]] const std::vector<Vec3<T>>& normals() const { return normals_; }
  [[nodiscard]] const std::vector<T>& areas() const { return areas_; }

  [[nodiscard]] TriangleEdges<T> triangle(std::size_t f) const {
    const Face& i = faces_[f];
    return make_triangle_edges(vertices_[i[0]], vertices_[i[1]], vertices_[i[2]]);
  }

  /// Multiplies every coordinate by s (a length-unit change, e.g. 1e-3 for mm -> m).
  void scale(T s) {
    for (auto& v : vertices_) v = s * v;
    update_face_data();
  }
  /// Reverses the winding of every face (flips all normals).
  void flip_orientation() {
    for (auto& f : faces_) std::swap(f[1], f[2]);
    update_face_data();
  }
  /// Applies x -> R x + t to every vertex (R must be a rotation).
  void transform(const Eigen::Matrix<T, 3, 3>& R, const Eigen::Matrix<T, 3, 1>& t) {
    for (auto& v : vertices_) {
      const Eigen::Matrix<T, 3, 1> p = R * Eigen::Matrix<T, 3, 1>(v.x, v.y, v.z) + t;
      v = {p.x(), p.y(), p.z()};
    }
    update_face_data();
  }

 private:
  void update_face_data() {
    const std::size_t n = faces_.size();
    centroids_.resize(n);
    normals_.resize(n);
    areas_.resize(n);
    for (std::size_t f = 0; f < n; ++f) {
      const Vec3<T>& a = vertices_[faces_[f][0]];
      const Vec3<T>& b = vertices_[faces_[f][1]];
      const Vec3<T>& c = vertices_[faces_[f][2]];
      const Vec3<T> cr = cross(b - a, c - a);
      const T len = norm(cr);
      centroids_[f] = (T(1) / T(3)) * (a + b + c);
      areas_[f] = T(0.5) * len;
      // A face whose cross product underflows or is NaN gets a zero normal and zero area.
      normals_[f] = len > T(0) ? (T(1) / len) * cr : Vec3<T>{T(0), T(0), T(0)};
      if (!(areas_[f] > T(0))) areas_[f] = T(0);
    }
  }

  std::vector<Vec3<T>> vertices_;
  std::vector<Face> faces_;
  std::vector<Vec3<T>> centroids_;
  std::vector<Vec3<T>> normals_;
  std::vector<T> areas_;
};

}  // namespace raycontact
