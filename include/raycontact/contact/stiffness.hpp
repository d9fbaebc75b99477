#pragma once
#include <cmath>
#include <cstddef>
#include <string>

#include <Eigen/Core>

#include "../core/error.hpp"
#include "evaluate.hpp"
#include "stiffness_accumulator.hpp"

namespace raycontact {

/// 6x6 contact stiffness of a pair at a pose: how the wrench on the casting body (force; moment
/// about config.moment_point, both in the target frame, as in ContactSummary) changes with a small
/// rigid motion of the casting body. Columns: a twist (v, w) in the target frame that moves a
/// casting point x to x + v + w x (x - moment_point); rows: (force, moment). Units: N/m, N,
/// N m/m, N m/rad. Analytic, from the per-face springs of the last evaluation: each contacting
/// face keeps its hit on the plane of its hit target triangle (the exact derivative wherever no
/// hit crosses a target edge), its depth changes with the face centroid and normal, its pressure
/// with the law's slope, and its force turns with the normal. Not symmetric in general: the force
/// follows the casting normal. Faces entering or leaving contact add nothing (zero pressure at
/// zero depth).
template <class SumScalar = double>
struct ContactStiffness {
  Eigen::Matrix<SumScalar, 6, 6> matrix = Eigen::Matrix<SumScalar, 6, 6>::Zero();
  std::size_t faces = 0;          // contacting faces that contributed
  std::size_t grazing_faces = 0;  // contacting faces whose ray is nearly parallel to the hit plane
                                  // (ScalarTraits::grazing_cosine): left out, counted
};

/// `fields` must come from evaluate() of the same pair at the same pose. Each contacting face's
/// terms are StiffnessAccumulator's (contact/stiffness_accumulator.hpp), as on the GPU.
template <class SumScalar = double, class T, class TreeKind>
ContactStiffness<SumScalar> contact_stiffness(const ContactPair<T, TreeKind>& pair,
                                              const Pose<T>& pose, const ContactFields<T>& fields) {
  using V = Eigen::Matrix<SumScalar, 3, 1>;
  const std::size_t n = pair.casting.face_count();
  if (fields.pressure.size() != n || fields.depth.size() != n || fields.target_face.size() != n)
    throw Error("contact_stiffness: fields hold " + std::to_string(fields.pressure.size()) +
                " faces for a casting mesh of " + std::to_string(n) +
                " (evaluate the pair at this pose first)");
  const detail::FaceKernelParams<T> k = detail::face_kernel_params(pair);
  const Eigen::Matrix<SumScalar, 3, 3> R = pose.linear().template cast<SumScalar>();
  const V tr = pose.translation().template cast<SumScalar>();
  auto vec = [](const Vec3<T>& a) { return V(SumScalar(a.x), SumScalar(a.y), SumScalar(a.z)); };
  auto plain = [](const V& a) { return Vec3<SumScalar>{a.x(), a.y(), a.z()}; };
  const Vec3<SumScalar> mp = cast<SumScalar>(pair.config.moment_point);
  StiffnessAccumulator<SumScalar> acc;
  for (std::size_t f = 0; f < n; ++f) {
    const std::int32_t j = fields.target_face[f];
    const SumScalar p = SumScalar(fields.pressure[f]);
    if (j < 0 || !(p > SumScalar(0))) continue;
    const T d = fields.depth[f];
    acc.add_contact(plain(R * vec(pair.casting.normals()[f])),
                    plain(R * vec(pair.casting.centroids()[f]) + tr),
                    cast<SumScalar>(pair.target.normals()[std::size_t(j)]), mp, p,
                    SumScalar(detail::face_pressure_slope(k, d, std::uint32_t(f), j)),
                    SumScalar(pair.casting.areas()[f]), SumScalar(d));
  }
  ContactStiffness<SumScalar> out;
  for (int r = 0; r < 6; ++r)
    for (int c = 0; c < 6; ++c) out.matrix(r, c) = acc(r, c);
  out.faces = std::size_t(acc.faces);
  out.grazing_faces = std::size_t(acc.grazing);
  return out;
}

/// The pose after the twist (v, w) of contact_stiffness: a rotation by |w| about w through the
/// moment point, then the translation v, applied to `pose` (first order: x -> x + v + w x (x -
/// mp)).
template <class T>
[[nodiscard]] Pose<T> apply_twist(const Pose<T>& pose, const Eigen::Matrix<T, 6, 1>& twist,
                                  const Vec3<T>& moment_point) {
  const Eigen::Matrix<T, 3, 1> mp(moment_point.x, moment_point.y, moment_point.z),
      w = twist.template tail<3>();
  Pose<T> delta = Pose<T>::Identity();
  const T angle = w.norm();
  if (angle > T(0)) delta.linear() = Eigen::AngleAxis<T>(angle, w / angle).toRotationMatrix();
  delta.translation() = mp + twist.template head<3>() - delta.linear() * mp;
  return delta * pose;
}

}  // namespace raycontact
