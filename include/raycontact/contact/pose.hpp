#pragma once
#include <cmath>
#include <string>

#include <Eigen/Geometry>

#include "../core/config.hpp"
#include "../core/error.hpp"
#include "../core/scalar_traits.hpp"
#include "../geometry/vec3.hpp"

namespace raycontact {

/// Rigid pose of the casting mesh in the target frame: x_target = pose * x_casting.
template <class T>
using Pose = Eigen::Transform<T, 3, Eigen::Isometry>;

/// Throws Error (prefixed by `who`) unless `pose` is finite with a proper rotation part
/// (orthonormal to ScalarTraits::pose_orthonormality, determinant +1: a mirror is refused): the
/// one check every back end (CPU, GPU, Python, joint-mechanics) runs before evaluating.
template <class T>
void check_pose(const Pose<T>& pose, const char* who) {
  if (!pose.matrix().allFinite())
    throw Error(std::string(who) + ": the pose has NaN or Inf entries");
  const Eigen::Matrix<T, 3, 3> R = pose.linear();
  const T err = (R.transpose() * R - Eigen::Matrix<T, 3, 3>::Identity()).cwiseAbs().maxCoeff();
  if (!(err < ScalarTraits<T>::pose_orthonormality))
    throw Error(std::string(who) +
                ": the pose's rotation part is not orthonormal (max |R^T R - I| = " +
                std::to_string(double(err)) + ")");
  if (!(R.determinant() > T(0)))
    throw Error(std::string(who) +
                ": the pose's rotation part has determinant -1: a reflection (mirror pose, e.g. a "
                "left knee's frame applied to a right knee's mesh), not a rotation");
}

/// A pose as 12 plain numbers (row-major rotation, then translation) that the host and the device
/// apply with the same association, so both round alike: rows x and y as ((r0 a + r1 b) + r2 c) +
/// t, row z as (r0 a + (r1 b + r2 c)) + t. That is the order of Eigen 3.4's vectorised (SSE2) 3x3
/// product on x86-64, which this library used before PoseRows existed: results are bit-identical
/// to those versions (the gait example converges through the same iterates).
template <class T>
struct PoseRows {
  T m[12];
  /// R x + t.
  [[nodiscard]] RAYCONTACT_HD RAYCONTACT_INLINE Vec3<T> point(const Vec3<T>& x) const {
    return {m[0] * x.x + m[1] * x.y + m[2] * x.z + m[9],
            m[3] * x.x + m[4] * x.y + m[5] * x.z + m[10],
            m[6] * x.x + (m[7] * x.y + m[8] * x.z) + m[11]};
  }
  /// R x.
  [[nodiscard]] RAYCONTACT_HD RAYCONTACT_INLINE Vec3<T> vector(const Vec3<T>& x) const {
    return {m[0] * x.x + m[1] * x.y + m[2] * x.z, m[3] * x.x + m[4] * x.y + m[5] * x.z,
            m[6] * x.x + (m[7] * x.y + m[8] * x.z)};
  }
};

/// The PoseRows of a pose (host).
template <class T>
[[nodiscard]] PoseRows<T> pose_rows(const Pose<T>& pose) {
  PoseRows<T> r;
  const Eigen::Matrix<T, 4, 4> M = pose.matrix();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r.m[3 * i + j] = M(i, j);
  r.m[9] = M(0, 3), r.m[10] = M(1, 3), r.m[11] = M(2, 3);
  return r;
}

}  // namespace raycontact
