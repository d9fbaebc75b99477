#pragma once
#include <cmath>
#include <string>

#include "../core/config.hpp"
#include "../core/error.hpp"

namespace raycontact {

/// Elastic properties of one cartilage layer: Young's modulus in Pa, Poisson's ratio, and the
/// uniform thickness in metres (per-face thickness, if any, lives in the ContactPair).
/// Defaults: the Lenhart 2015 model's contact settings (E = 10 MPa, nu = 0.45, 3 mm).
template <class T>
struct Layer {
  T youngs_modulus = T(10e6);
  T poissons_ratio = T(0.45);
  T thickness = T(0.003);
};

/// Aggregate modulus (1 - nu) E / ((1 + nu)(1 - 2 nu)) of Eq. 1 (Bei & Fregly 2004), in Pa.
template <class T>
[[nodiscard]] RAYCONTACT_HD RAYCONTACT_INLINE T aggregate_modulus(T youngs_modulus,
                                                                  T poissons_ratio) {
  return (T(1) - poissons_ratio) * youngs_modulus /
         ((T(1) + poissons_ratio) * (T(1) - T(2) * poissons_ratio));
}

/// Throws Error naming the layer unless E > 0, -1 < nu < 0.5 and thickness > 0 (all finite).
template <class T>
void validate(const Layer<T>& l, const std::string& what) {
  if (!(std::isfinite(l.youngs_modulus) && l.youngs_modulus > T(0)))
    throw Error(what + ": Young's modulus must be a positive number of Pa, got " +
                std::to_string(double(l.youngs_modulus)));
  if (!(l.poissons_ratio > T(-1) && l.poissons_ratio < T(0.5)))
    throw Error(what + ": Poisson's ratio must be in (-1, 0.5), got " +
                std::to_string(double(l.poissons_ratio)) +
                " (0.5 is incompressible: the elastic-foundation modulus is infinite)");
  if (!(std::isfinite(l.thickness) && l.thickness > T(0)))
    throw Error(what + ": thickness must be a positive length in metres, got " +
                std::to_string(double(l.thickness)));
}

}  // namespace raycontact
