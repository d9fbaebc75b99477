#pragma once
/// OpenSim's muscle curves (Millard 2012): curves made of quintic Bezier sections, each a "corner"
/// between two points with given slopes (OpenSim's SmoothSegmentedFunction and
/// SmoothSegmentedFunctionFactory, OpenSim 4.x), linear beyond their ends. The three a
/// tendon-rigid Millard2012EquilibriumMuscle needs: the active fibre force-length curve, the
/// force-velocity curve and the passive fibre force-length curve, built from the same parameters
/// and by the same construction, so the values are OpenSim's to the accuracy of solving x(u) = x
/// (1e-14 here).
#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include <raycontact/core/error.hpp>

namespace raycontact::opensim {

/// A curve y(x) of quintic Bezier sections (x and y control points per section, x increasing
/// within and across sections), y0 + dydx0 (x - x0) below x0 and y1 + dydx1 (x - x1) above x1.
class SegmentedCurve {
 public:
  struct Section {
    std::array<double, 6> x, y;
  };
  SegmentedCurve() = default;
  SegmentedCurve(std::vector<Section> sections, double dydx0, double dydx1)
      : s_(std::move(sections)), dydx0_(dydx0), dydx1_(dydx1) {}

  [[nodiscard]] double value(double x) const { return eval(x, false); }
  /// dy/dx.
  [[nodiscard]] double slope(double x) const { return eval(x, true); }
  [[nodiscard]] double x0() const { return s_.front().x[0]; }
  [[nodiscard]] double x1() const { return s_.back().x[5]; }

  /// A quintic Bezier polynomial at u (order 0: value, 1: d/du).
  static double bezier(double u, const std::array<double, 6>& p, int order) {
    const double v = 1 - u;
    if (order == 0) {
      const double b[6] = {v * v * v * v * v, 5 * u * v * v * v * v, 10 * u * u * v * v * v,
                           10 * u * u * u * v * v, 5 * u * u * u * u * v, u * u * u * u * u};
      double s = 0;
      for (int i = 0; i < 6; ++i) s += b[i] * p[std::size_t(i)];
      return s;
    }
    const double b[5] = {v * v * v * v, 4 * u * v * v * v, 6 * u * u * v * v, 4 * u * u * u * v,
                         u * u * u * u};
    double s = 0;
    for (int i = 0; i < 5; ++i) s += b[i] * (p[std::size_t(i) + 1] - p[std::size_t(i)]);
    return 5 * s;
  }

 private:
  [[nodiscard]] double eval(double x, bool derivative) const {
    if (x <= x0()) return derivative ? dydx0_ : s_.front().y[0] + dydx0_ * (x - x0());
    if (x >= x1()) return derivative ? dydx1_ : s_.back().y[5] + dydx1_ * (x - x1());
    std::size_t k = 0;
    while (k + 1 < s_.size() && x > s_[k].x[5]) ++k;
    const Section& c = s_[k];
    // x(u) increases on [0, 1]: Newton from the linear guess, kept inside a bisection bracket.
    double lo = 0, hi = 1, u = (x - c.x[0]) / (c.x[5] - c.x[0]);
    for (int it = 0; it < 100; ++it) {
      const double f = bezier(u, c.x, 0) - x;
      if (f > 0) hi = u; else lo = u;
      if (std::abs(f) < 1e-15 * std::max(1.0, std::abs(x)) || hi - lo < 1e-16) break;
      const double d = bezier(u, c.x, 1);
      double next = d > 0 ? u - f / d : 0.5 * (lo + hi);
      if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
      u = next;
    }
    if (!derivative) return bezier(u, c.y, 0);
    return bezier(u, c.y, 1) / bezier(u, c.x, 1);
  }
  std::vector<Section> s_;
  double dydx0_ = 0, dydx1_ = 0;
};

namespace detail {
/// OpenSim's curviness scaling (SmoothSegmentedFunctionFactory::scaleCurviness).
inline double scale_curviness(double c) { return 0.1 + 0.8 * c; }

/// The control points of a C-shaped corner from (x0, y0) with slope dydx0 to (x1, y1) with slope
/// dydx1 (SegmentedQuinticBezierToolkit::calcQuinticBezierCornerControlPoints): the two inner
/// pairs of points on the tangent lines, `curviness` of the way to where the lines meet.
inline SegmentedCurve::Section corner(double x0, double y0, double dydx0, double x1, double y1,
                                      double dydx1, double curviness) {
  const double root_eps = 1.4901161193847656e-08;  // sqrt(machine epsilon)
  const double xc = std::abs(dydx0 - dydx1) > root_eps
                        ? (y1 - y0 - x1 * dydx1 + x0 * dydx0) / (dydx0 - dydx1)
                        : (x1 + x0) / 2;
  const double yc = (xc - x1) * dydx1 + y1;
  const double a = (xc - x0) * (xc - x0) + (yc - y0) * (yc - y0);
  const double b = (xc - x1) * (xc - x1) + (yc - y1) * (yc - y1);
  const double c = (x1 - x0) * (x1 - x0) + (y1 - y0) * (y1 - y0);
  if (!(c > a && c > b))
    throw Error("muscle curve: the points and slopes given do not make a C-shaped corner");
  const double x0m = x0 + curviness * (xc - x0), y0m = y0 + curviness * (yc - y0);
  const double x1m = x1 + curviness * (xc - x1), y1m = y1 + curviness * (yc - y1);
  return {{x0, x0m, x0m, x1m, x1m, x1}, {y0, y0m, y0m, y1m, y1m, y1}};
}
}  // namespace detail

/// OpenSim's ActiveForceLengthCurve (createFiberActiveForceLengthCurve): five corners through the
/// minimum active length x0, the transition x1, the optimum 1, the maximum x3, with the shallow
/// ascending slope `dydx` and minimum value `ylow`; curviness 1 as ActiveForceLengthCurve builds it.
inline SegmentedCurve active_force_length_curve(double x0 = 0.4441, double x1 = 0.73,
                                                double x3 = 1.8123, double dydx = 0.8616,
                                                double ylow = 0.1, double curviness = 1.0) {
  const double x2 = 1.0;
  if (!(x0 >= 0 && x1 > x0 && x2 > x1 && x3 > x2) || ylow < 0 || dydx < 0 || dydx >= (1 - ylow) / (x2 - x1))
    throw Error("ActiveForceLengthCurve: needs 0 <= min < transition < 1 < max, minimum_value >= 0 and "
                "0 <= shallow_ascending_slope < (1 - minimum_value) / (1 - transition)");
  const double c = detail::scale_curviness(curviness);
  const double dx = 0.05 * x2, xs = x2 - dx;
  const double y0 = 0, dydx0 = 0;
  const double y1 = 1 - dydx * (xs - x1);
  const double dydx01 = 1.25 * (y1 - y0) / (x1 - x0);
  const double x01 = x0 + 0.5 * (x1 - x0), y01 = y0 + 0.5 * (y1 - y0);
  const double x1s = x1 + 0.5 * (xs - x1), y1s = y1 + 0.5 * (1 - y1), dydx1s = dydx;
  const double y2 = 1, dydx2 = 0, y3 = 0, dydx3 = 0;
  const double x23 = (x2 + dx) + 0.5 * (x3 - (x2 + dx)), y23 = y2 + 0.5 * (y3 - y2);
  const double dydx23 = (y3 - y2) / ((x3 - dx) - (x2 + dx));
  return SegmentedCurve({detail::corner(x0, ylow, dydx0, x01, y01, dydx01, c),
                         detail::corner(x01, y01, dydx01, x1s, y1s, dydx1s, c),
                         detail::corner(x1s, y1s, dydx1s, x2, y2, dydx2, c),
                         detail::corner(x2, y2, dydx2, x23, y23, dydx23, c),
                         detail::corner(x23, y23, dydx23, x3, ylow, dydx3, c)},
                        0, 0);
}

/// OpenSim's ForceVelocityCurve (createFiberForceVelocityCurve) over the normalized fibre velocity
/// (-1: maximum shortening, 0: isometric, 1: maximum lengthening).
inline SegmentedCurve force_velocity_curve(double concentric_slope_at_vmax = 0,
                                           double concentric_slope_near_vmax = 0.25,
                                           double isometric_slope = 5,
                                           double eccentric_slope_at_vmax = 0,
                                           double eccentric_slope_near_vmax = 0.15,
                                           double max_eccentric_multiplier = 1.4,
                                           double concentric_curviness = 0.6,
                                           double eccentric_curviness = 0.9) {
  const double fmax = max_eccentric_multiplier;
  if (!(fmax > 1 && concentric_slope_at_vmax >= 0 && concentric_slope_at_vmax < 1 &&
        concentric_slope_near_vmax > concentric_slope_at_vmax && concentric_slope_near_vmax <= 1 &&
        isometric_slope > 1 && eccentric_slope_at_vmax >= 0 && eccentric_slope_at_vmax < fmax - 1 &&
        eccentric_slope_near_vmax >= eccentric_slope_at_vmax && eccentric_slope_near_vmax < fmax - 1))
    throw Error("ForceVelocityCurve: slopes or max_eccentric_velocity_force_multiplier out of range");
  const double cc = detail::scale_curviness(concentric_curviness);
  const double ce = detail::scale_curviness(eccentric_curviness);
  const double xc = -1, yc = 0, xnc = -0.9;
  const double ync = yc + 0.5 * concentric_slope_near_vmax * (xnc - xc) + 0.5 * concentric_slope_at_vmax * (xnc - xc);
  const double xi = 0, yi = 1, xe = 1, ye = fmax, xne = 0.9;
  const double yne = ye + 0.5 * eccentric_slope_near_vmax * (xne - xe) + 0.5 * eccentric_slope_at_vmax * (xne - xe);
  return SegmentedCurve(
      {detail::corner(xc, yc, concentric_slope_at_vmax, xnc, ync, concentric_slope_near_vmax, cc),
       detail::corner(xnc, ync, concentric_slope_near_vmax, xi, yi, isometric_slope, cc),
       detail::corner(xi, yi, isometric_slope, xne, yne, eccentric_slope_near_vmax, ce),
       detail::corner(xne, yne, eccentric_slope_near_vmax, xe, ye, eccentric_slope_at_vmax, ce)},
      concentric_slope_at_vmax, eccentric_slope_at_vmax);
}

/// OpenSim's FiberForceLengthCurve (createFiberForceLengthCurve), the passive fibre force over the
/// normalized fibre length: zero up to 1 + strain_at_zero_force, 1 at 1 + strain_at_one_norm_force.
/// Without the optional stiffnesses and curviness, OpenSim 4's: k_iso = 2 / (e1 - e0), k_low = 0.2,
/// curviness 0.75.
inline SegmentedCurve fiber_force_length_curve(double e0 = 0, double e1 = 0.7, double k_low = -1,
                                               double k_iso = -1, double curviness = -1) {
  if (k_low < 0 && k_iso < 0 && curviness < 0) {
    k_iso = 2.0 / (e1 - e0);
    k_low = 0.2;
    curviness = 0.75;
  }
  if (!(e1 > e0 && k_iso > 1 / (e1 - e0) && k_low > 0 && k_low < 1 / (e1 - e0) && curviness >= 0 &&
        curviness <= 1))
    throw Error("FiberForceLengthCurve: needs strain_at_one_norm_force > strain_at_zero_force, "
                "stiffness_at_one_norm_force > 1 / (e1 - e0), 0 < stiffness_at_low_force < 1 / (e1 - e0), "
                "curviness in [0, 1] (all three optional values set or none)");
  const double c = detail::scale_curviness(curviness);
  const double xz = 1 + e0, yz = 0, xi = 1 + e1, yi = 1;
  const double dx = std::min(0.1 * (1.0 / k_iso), 0.1 * (xi - xz));
  const double xl = xz + dx, xf = xz + 0.5 * (xl - xz), yl = k_low * (xl - xf);
  return SegmentedCurve({detail::corner(xz, yz, 0, xl, yl, k_low, c), detail::corner(xl, yl, k_low, xi, yi, k_iso, c)},
                        0, k_iso);
}

/// OpenSim's TendonForceLengthCurve (createTendonForceLengthCurve), the tendon force over the
/// normalized tendon length: 0 up to 1 (slack), 1 at 1 + strain_at_one_norm_force with slope
/// k_iso, linear from the toe's end (force norm_force_at_toe_end) on: two corners through the
/// midpoint of the toe and a "foot" on the x axis a tenth of the toe's length past slack. Without
/// the optional values, OpenSim 4's: k_iso = 1.375 / e0, toe end 2/3, curviness 0.5.
inline SegmentedCurve tendon_force_length_curve(double e0 = 0.049, double k_iso = -1, double f_toe = -1,
                                                double curviness = -1) {
  if (k_iso < 0 && f_toe < 0 && curviness < 0) {
    k_iso = 1.375 / e0;
    f_toe = 2.0 / 3.0;
    curviness = 0.5;
  }
  if (!(e0 > 0 && k_iso > 1 / e0 && f_toe > 0 && f_toe < 1 && curviness >= 0 && curviness <= 1))
    throw Error("TendonForceLengthCurve: needs strain_at_one_norm_force > 0, stiffness_at_one_norm_force > "
                "1 / strain_at_one_norm_force, 0 < norm_force_at_toe_end < 1, curviness in [0, 1] (all three "
                "optional values set or none)");
  const double c = detail::scale_curviness(curviness);
  const double x_iso = 1 + e0, y_iso = 1;
  const double y_toe = f_toe, x_toe = (y_toe - 1) / k_iso + x_iso;
  const double x_foot = 1 + (x_toe - 1) / 10, y_foot = 0;
  const double y_mid = 0.5 * y_toe, x_mid = (y_mid - y_iso) / k_iso + x_iso;
  const double dydx_mid = (y_mid - y_foot) / (x_mid - x_foot);
  const double x_ctrl = x_foot + 0.5 * (x_mid - x_foot), y_ctrl = y_foot + dydx_mid * (x_ctrl - x_foot);
  return SegmentedCurve({detail::corner(1, 0, 0, x_ctrl, y_ctrl, dydx_mid, c),
                         detail::corner(x_ctrl, y_ctrl, dydx_mid, x_toe, y_toe, k_iso, c)},
                        0, k_iso);
}

}  // namespace raycontact::opensim
