#pragma once
#include "../core/config.hpp"
#include "../geometry/vec3.hpp"

namespace raycontact {

/// Eq. 2 of the paper with our sign convention: overlap depth d of a casting face with centre C
/// and outward unit normal n_c whose ray hits the target plane (point P, outward unit normal n_t):
///   d = -((P - C) . n_t) / (n_c . n_t).
/// Positive d means interpenetration. With outward normals on both meshes the target lies in
/// front of the casting face (along +n_c) while they are apart, so Eq. 2 as printed (which
/// assumes the opposite normal sense) changes sign. For P on the ray, P = C + t n_c, d = -t, which
/// is how the evaluation computes it; this form, with P held on its target triangle, is what a
/// pose derivative differentiates. Parallel planes (n_c . n_t = 0) give +-inf or NaN.
template <class T>
[[nodiscard]] RAYCONTACT_HD RAYCONTACT_INLINE T penetration_depth(const Vec3<T>& hit_point,
                                                                  const Vec3<T>& casting_center,
                                                                  const Vec3<T>& target_normal,
                                                                  const Vec3<T>& casting_normal) {
  return -dot(hit_point - casting_center, target_normal) / dot(casting_normal, target_normal);
}

}  // namespace raycontact
