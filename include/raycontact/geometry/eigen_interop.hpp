#pragma once
// The one conversion between the library's two vector types at its boundary: poses, rotations and
// matrices are Eigen (Pose<T>, stiffness); points and vectors in configs, per-face data and
// reports are Vec3<T> (a device-safe POD that CUDA kernels share). Host-only.
#include <Eigen/Core>

#include "vec3.hpp"

namespace raycontact {

/// Vec3 -> Eigen column vector.
template <class T>
[[nodiscard]] Eigen::Matrix<T, 3, 1> to_eigen(const Vec3<T>& v) {
  return {v.x, v.y, v.z};
}

/// Eigen 3-vector (or any 3x1 expression) -> Vec3.
template <class Derived>
[[nodiscard]] Vec3<typename Derived::Scalar> to_vec3(const Eigen::MatrixBase<Derived>& e) {
  static_assert(Derived::RowsAtCompileTime == 3 && Derived::ColsAtCompileTime == 1,
                "to_vec3 takes a 3-vector");
  return {e.x(), e.y(), e.z()};
}

}  // namespace raycontact
