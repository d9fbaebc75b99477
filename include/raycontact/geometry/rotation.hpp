#pragma once
#include <Eigen/Geometry>

namespace raycontact {

/// Rotation from body-fixed X-Y-Z angles in radians, OpenSim's convention for frame
/// orientations: R = Rx(a) Ry(b) Rz(c). Host-only (Eigen).
template <class T>
[[nodiscard]] Eigen::Matrix<T, 3, 3> rotation_xyz(T a, T b, T c) {
  using V = Eigen::Matrix<T, 3, 1>;
  return (Eigen::AngleAxis<T>(a, V::UnitX()) * Eigen::AngleAxis<T>(b, V::UnitY()) *
          Eigen::AngleAxis<T>(c, V::UnitZ()))
      .toRotationMatrix();
}

}  // namespace raycontact
