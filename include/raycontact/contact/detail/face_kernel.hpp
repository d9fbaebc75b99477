#pragma once
// The per-face contact kernel: plain data in and out, device-safe, shared by the CPU evaluation,
// the stiffness and the CUDA back end. Internal: users call evaluate() and contact_stiffness().
#include <cstdint>

#include "../../core/config.hpp"
#include "../../geometry/ray_triangle.hpp"
#include "../contact_pair.hpp"
#include "../layer.hpp"
#include "../pressure_law.hpp"

namespace raycontact::detail {

/// Everything the per-face kernel needs, as plain data (device-safe).
template <class T>
struct FaceKernelParams {
  PressureLaw law;
  LayerModel layers;
  T t_min, t_max;  // ray window: [-max_proximity, -min_proximity]
  T log_limit;
  bool facing_only;
  T k_casting, k_target, k_lumped;  // aggregate moduli, Pa
  const T* casting_h;               // per casting face, or nullptr: casting_h_uniform
  T casting_h_uniform;
  const T* target_h;  // per target face, or nullptr: target_h_uniform
  T target_h_uniform;
};

/// Result of one casting face.
template <class T>
struct FaceContact {
  T depth;
  T pressure;
  T thickness;
  std::int32_t target_face;
  bool beyond_thickness, extrapolated, seeded;
};

template <class T, class TreeKind>
FaceKernelParams<T> face_kernel_params(const ContactPair<T, TreeKind>& pair) {
  const ContactConfig<T>& c = pair.config;
  const T ec = pair.casting_layer.youngs_modulus, et = pair.target_layer.youngs_modulus;
  const T nc = pair.casting_layer.poissons_ratio, nt = pair.target_layer.poissons_ratio;
  return {c.law,
          c.layers,
          -c.max_proximity,
          -c.min_proximity,
          c.log_limit,
          c.facing_only,
          aggregate_modulus(ec, nc),
          aggregate_modulus(et, nt),
          aggregate_modulus(T(0.5) * (ec + et), T(0.5) * (nc + nt)),
          pair.casting_thickness.empty() ? nullptr : pair.casting_thickness.data(),
          pair.casting_layer.thickness,
          pair.target_thickness.empty() ? nullptr : pair.target_thickness.data(),
          pair.target_layer.thickness};
}

/// Thicknesses of casting face `casting_face` and target face `target_face` (per face or uniform).
template <class T>
RAYCONTACT_HD RAYCONTACT_INLINE void face_thicknesses(const FaceKernelParams<T>& k,
                                                      std::uint32_t casting_face,
                                                      std::int32_t target_face, T& hc, T& ht) {
  hc = k.casting_h ? k.casting_h[casting_face] : k.casting_h_uniform;
  ht = k.target_h ? k.target_h[target_face] : k.target_h_uniform;
}

/// dp/dd of the pair's law at depth d for a casting face and its hit target face (lumped or two
/// layers, as face_contact).
template <class T>
[[nodiscard]] RAYCONTACT_HD RAYCONTACT_INLINE T face_pressure_slope(const FaceKernelParams<T>& k,
                                                                    T d, std::uint32_t casting_face,
                                                                    std::int32_t target_face) {
  T hc, ht;
  face_thicknesses(k, casting_face, target_face, hc, ht);
  return k.layers == LayerModel::lumped
             ? single_layer_slope(k.law, d, hc + ht, k.k_lumped, k.log_limit)
             : two_layer_slope(k.law, d, hc, k.k_casting, ht, k.k_target, k.log_limit);
}

/// Depth, thickness and pressure of casting face `casting_face` given its nearest hit (Eq. 2 with
/// the sign convention of contact/depth.hpp: d = -t along the outward casting normal). Plain
/// data in and out: the per-face kernel a device back end shares.
template <class T>
[[nodiscard]] RAYCONTACT_HD RAYCONTACT_INLINE FaceContact<T> face_contact(
    const RayHit<T>& hit, const FaceKernelParams<T>& k, std::uint32_t casting_face, bool seeded) {
  FaceContact<T> r{T(0), T(0), T(0), -1, false, false, seeded};
  if (!hit.valid()) return r;
  r.target_face = hit.face;
  r.depth = -hit.t;
  T hc, ht;
  face_thicknesses(k, casting_face, hit.face, hc, ht);
  r.thickness = hc + ht;
  const PressureResult<T> p =
      k.layers == LayerModel::lumped
          ? single_layer_pressure(k.law, r.depth, hc + ht, k.k_lumped, k.log_limit)
          : two_layer_pressure(k.law, r.depth, hc, k.k_casting, ht, k.k_target, k.log_limit);
  r.pressure = p.pressure;
  r.beyond_thickness = p.beyond_thickness;
  r.extrapolated = p.extrapolated;
  return r;
}

}  // namespace raycontact::detail
