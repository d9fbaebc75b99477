#pragma once
#include <limits>

#include "config.hpp"

namespace raycontact {

/// All tolerances of the library, per scalar type (like Eigen's NumTraits).
template <class T>
struct ScalarTraits;

template <>
struct ScalarTraits<float> {
  /// Relative padding added to every bounding-volume half-extent so that rounding in the
  /// ray-box test can never reject a ray that the ray-triangle test accepts.
  static constexpr float box_padding = 1e-5f;
  /// Absolute padding (metres-scale meshes: far below any feature size).
  static constexpr float box_padding_abs = 1e-9f;
  /// Barycentric slack of the ray-triangle test (closes cracks between neighbours).
  static constexpr float barycentric_eps = 1e-6f;
  /// Relative tolerance of the two-layer log-law Newton solve.
  static constexpr float newton_tol = 1e-6f;
  /// max |R^T R - I| a pose's rotation may have (check_pose): loose enough for poses written with
  /// a few decimals, tight enough to refuse a scaled or sheared matrix.
  static constexpr float pose_orthonormality = 1e-3f;
  /// |n . m| below which a contacting face's ray is too parallel to its hit plane for the contact
  /// stiffness (StiffnessAccumulator): the face is left out and counted as grazing.
  static constexpr float grazing_cosine = 1e-6f;
};

template <>
struct ScalarTraits<double> {
  static constexpr double box_padding = 1e-9;
  static constexpr double box_padding_abs = 1e-15;
  static constexpr double barycentric_eps = 1e-12;
  static constexpr double newton_tol = 1e-13;
  static constexpr double pose_orthonormality = 1e-3;
  static constexpr double grazing_cosine = 1e-6;
};

template <class T>
RAYCONTACT_HD constexpr T infinity() {
  return std::numeric_limits<T>::infinity();
}

}  // namespace raycontact
