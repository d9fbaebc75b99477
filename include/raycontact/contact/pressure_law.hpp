#pragma once
#include <cmath>

#include "../core/config.hpp"
#include "../core/scalar_traits.hpp"

namespace raycontact {

/// Elastic-foundation laws: p = K d / h (linear) or p = -K ln(1 - d / h) (Eq. 1, Bei & Fregly
/// 2004), K the aggregate modulus, d the overlap depth (> 0 in contact), h the layer thickness.
enum class PressureLaw : int { linear = 0, logarithmic = 1 };

/// How two cartilage layers share an overlap: lumped (one layer of h = h_c + h_t with averaged E
/// and nu, as Bei & Fregly) or two_layer (two springs in series carrying the same pressure).
enum class LayerModel : int { lumped = 0, two_layer = 1 };

/// Pressure of one face, with what the law had to do to stay finite.
template <class T>
struct PressureResult {
  T pressure;
  bool beyond_thickness;  // d >= h (total thickness for two layers)
  bool extrapolated;      // log law continued linearly beyond d = log_limit * h
};

/// Single-layer law. Under the log law the pressure is infinite at d = h; beyond
/// d* = log_limit * h it is continued by its tangent at d* (finite, monotone, C1), and the face is
/// flagged. d <= 0 (no overlap) or NaN gives 0.
template <class T>
[[nodiscard]] RAYCONTACT_HD RAYCONTACT_INLINE PressureResult<T> single_layer_pressure(
    PressureLaw law, T d, T h, T k, T log_limit) {
  PressureResult<T> r{T(0), false, false};
  if (!(d > T(0))) return r;
  r.beyond_thickness = d >= h;
  if (law == PressureLaw::linear) {
    r.pressure = k * d / h;
    return r;
  }
  const T ds = log_limit * h;
  if (d < ds) {
    r.pressure = -k * std::log1p(-d / h);
    return r;
  }
  r.extrapolated = true;
  r.pressure = -k * std::log1p(-log_limit) + k / (h - ds) * (d - ds);
  return r;
}

namespace detail {
/// Total overlap of two log-law layers in series at pressure p: g(p) = sum h_i (1 - exp(-p / K_i)).
template <class T>
RAYCONTACT_HD RAYCONTACT_INLINE T series_overlap(T p, T hc, T kc, T ht, T kt) {
  return -hc * std::expm1(-p / kc) - ht * std::expm1(-p / kt);
}
/// g'(p): the series compliance at pressure p (1 / dp/dd).
template <class T>
RAYCONTACT_HD RAYCONTACT_INLINE T series_compliance(T p, T hc, T kc, T ht, T kt) {
  return hc / kc * std::exp(-p / kc) + ht / kt * std::exp(-p / kt);
}
}  // namespace detail

/// Two layers in series: the same pressure p compresses each layer by d_i with d_c + d_t = d.
/// Linear: closed form p = d / (h_c/K_c + h_t/K_t). Log: each layer's law inverts to
/// d_i = h_i (1 - exp(-p/K_i)); g(p) = d is solved by Newton from the linear estimate, which is a
/// lower bound because g is concave, so the iterates increase monotonically and never overshoot
/// (guarded by an iteration cap). Beyond d* = log_limit (h_c + h_t) the tangent continuation of
/// the single-layer law is used, as there.
template <class T>
[[nodiscard]] RAYCONTACT_HD PressureResult<T> two_layer_pressure(PressureLaw law, T d, T hc, T kc,
                                                                 T ht, T kt, T log_limit) {
  PressureResult<T> r{T(0), false, false};
  if (!(d > T(0))) return r;
  const T h = hc + ht;
  const T compliance = hc / kc + ht / kt;
  r.beyond_thickness = d >= h;
  if (law == PressureLaw::linear) {
    r.pressure = d / compliance;
    return r;
  }
  const T ds = log_limit * h;
  const T dd = d < ds ? d : ds;
  T p = dd / compliance;  // lower bound
  for (int it = 0; it < 100; ++it) {
    const T g = detail::series_overlap(p, hc, kc, ht, kt);
    const T step = (dd - g) / detail::series_compliance(p, hc, kc, ht, kt);
    if (!(step > T(0))) break;  // converged (or rounding made the residual non-positive)
    p += step;
    if (step <= ScalarTraits<T>::newton_tol * p) break;
  }
  if (d >= ds) {
    r.extrapolated = true;
    p += (d - ds) / detail::series_compliance(p, hc, kc, ht, kt);
  }
  r.pressure = p;
  return r;
}

/// dp/dd of single_layer_pressure at d (the same branches: 0 out of contact, K/h linear,
/// K/(h - d) on the log law, K/(h - d*) on its tangent continuation).
template <class T>
[[nodiscard]] RAYCONTACT_HD RAYCONTACT_INLINE T single_layer_slope(PressureLaw law, T d, T h, T k,
                                                                   T log_limit) {
  if (!(d > T(0))) return T(0);
  if (law == PressureLaw::linear) return k / h;
  const T ds = log_limit * h;
  return k / (h - (d < ds ? d : ds));
}

/// dp/dd of two_layer_pressure at d: 1 / (sum h_i / K_i) linear; 1 / g'(p) on the log law, g the
/// series overlap, p the pressure at min(d, d*) (constant beyond d*, the tangent continuation).
template <class T>
[[nodiscard]] RAYCONTACT_HD T two_layer_slope(PressureLaw law, T d, T hc, T kc, T ht, T kt,
                                              T log_limit) {
  if (!(d > T(0))) return T(0);
  if (law == PressureLaw::linear) return T(1) / (hc / kc + ht / kt);
  const T ds = log_limit * (hc + ht);
  const T p = two_layer_pressure(law, d < ds ? d : ds, hc, kc, ht, kt, log_limit).pressure;
  return T(1) / detail::series_compliance(p, hc, kc, ht, kt);
}

}  // namespace raycontact
