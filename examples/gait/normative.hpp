#pragma once
/// Normative level walking, written by the team as smooth periodic curves through knots read off
/// published group means (not measured data; shapes and peaks only):
/// - knee flexion, vertical and anterior-posterior ground reaction force, net knee flexion moment:
///   Winter DA (2009) Biomechanics and Motor Control of Human Movement, 4th ed., Wiley, ch. 4
///   and appendix (normal cadence);
/// - knee adduction moment: two stance peaks of about 0.4 N m/kg (Hurwitz DE et al. 1998,
///   J Biomech 31:423-430; Kutzner I et al. 2013, J Biomech 46:1354-1360);
/// - mediolateral ground reaction force: small, medially directed (Winter 2009).
/// Stance 0-62 % of the cycle, swing 62-100 %.
#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "model.hpp"

namespace gait {

/// Periodic Catmull-Rom spline through (x, y) knots on [0, 100), x increasing.
class PeriodicCurve {
 public:
  explicit PeriodicCurve(std::vector<std::pair<double, double>> knots) : k_(std::move(knots)) {}
  [[nodiscard]] double operator()(double x) const {
    x = std::fmod(std::fmod(x, 100.0) + 100.0, 100.0);
    const std::size_t n = k_.size();
    std::size_t i = 0;
    while (i + 1 < n && k_[i + 1].first <= x) ++i;
    auto at = [&](long j) {
      const long m = long(n);
      const long w = ((j % m) + m) % m;
      const double shift = 100.0 * double((j - w) / m);
      return std::pair<double, double>{k_[std::size_t(w)].first + shift, k_[std::size_t(w)].second};
    };
    const auto p0 = at(long(i) - 1), p1 = at(long(i)), p2 = at(long(i) + 1), p3 = at(long(i) + 2);
    const double t = (x - p1.first) / (p2.first - p1.first);
    // Cardinal spline with tangents from the neighbouring knots (non-uniform spacing).
    const double m1 = (p2.second - p0.second) / (p2.first - p0.first) * (p2.first - p1.first);
    const double m2 = (p3.second - p1.second) / (p3.first - p1.first) * (p2.first - p1.first);
    const double t2 = t * t, t3 = t2 * t;
    return (2 * t3 - 3 * t2 + 1) * p1.second + (t3 - 2 * t2 + t) * m1 +
           (-2 * t3 + 3 * t2) * p2.second + (t3 - t2) * m2;
  }

 private:
  std::vector<std::pair<double, double>> k_;
};

/// One frame of the built-in gait: prescribed flexion and the external load on the tibia as
/// generalized forces of the tibiofemoral coordinates (what inverse dynamics reports, sign
/// flipped: the load the knee's tissues must balance).
struct GaitFrame {
  double percent = 0;
  double flexion_deg = 0;
  bool stance = false;                                       // the foot on the ground
  double grf_vertical_bw = 0, grf_ap_bw = 0, grf_ml_bw = 0;  // on the foot, body weights
  double flexion_moment = 0;    // external flexion moment (N m/kg) = internal extensor moment
  double adduction_moment = 0;  // external adduction moment (N m/kg)
  double rotation_moment = 0;   // external internal-rotation moment (N m/kg)
  FrameLoad load;               // what the solver is given
};

inline GaitFrame normative_frame(double percent, const Model& m) {
  static const PeriodicCurve flexion({{0, 5},   {5, 10},  {10, 16}, {15, 19}, {20, 17}, {25, 13},
                                      {30, 9},  {35, 6},  {40, 5},  {45, 7},  {50, 12}, {55, 22},
                                      {60, 35}, {65, 50}, {70, 60}, {73, 62}, {76, 61}, {80, 55},
                                      {85, 40}, {90, 22}, {95, 9}});
  static const PeriodicCurve vertical({{0, 0.0},
                                       {2, 0.5},
                                       {5, 0.85},
                                       {10, 1.08},
                                       {13, 1.12},
                                       {17, 1.05},
                                       {22, 0.88},
                                       {28, 0.78},
                                       {33, 0.8},
                                       {38, 0.9},
                                       {43, 1.03},
                                       {48, 1.1},
                                       {52, 1.0},
                                       {56, 0.7},
                                       {59, 0.35},
                                       {62, 0.0},
                                       {70, 0.0},
                                       {90, 0.0}});
  static const PeriodicCurve ap({{0, 0.0},
                                 {3, -0.08},
                                 {8, -0.18},
                                 {12, -0.2},
                                 {17, -0.12},
                                 {25, -0.04},
                                 {32, 0.0},
                                 {40, 0.06},
                                 {47, 0.16},
                                 {52, 0.2},
                                 {56, 0.14},
                                 {60, 0.05},
                                 {62, 0.0},
                                 {70, 0.0},
                                 {90, 0.0}});
  static const PeriodicCurve ml({{0, 0.0},
                                 {5, -0.04},
                                 {15, -0.06},
                                 {30, -0.04},
                                 {50, -0.06},
                                 {60, -0.02},
                                 {62, 0.0},
                                 {70, 0.0},
                                 {90, 0.0}});
  static const PeriodicCurve moment({{0, -0.05},
                                     {2, -0.1},
                                     {5, 0.15},
                                     {10, 0.45},
                                     {14, 0.5},
                                     {20, 0.35},
                                     {30, 0.05},
                                     {40, -0.2},
                                     {45, -0.22},
                                     {50, -0.12},
                                     {55, 0.05},
                                     {60, 0.1},
                                     {65, 0.05},
                                     {70, 0.0},
                                     {80, -0.05},
                                     {90, -0.2},
                                     {95, -0.15}});
  static const PeriodicCurve adduction({{0, 0.0},
                                        {5, 0.2},
                                        {12, 0.4},
                                        {17, 0.42},
                                        {25, 0.3},
                                        {32, 0.25},
                                        {40, 0.32},
                                        {47, 0.35},
                                        {53, 0.25},
                                        {58, 0.1},
                                        {62, 0.0},
                                        {70, 0.0},
                                        {90, 0.0}});
  GaitFrame f;
  f.percent = percent;
  f.flexion_deg = flexion(percent);
  const bool stance = std::fmod(percent + 100.0, 100.0) < 62.0;  // loads (periodic)
  f.stance = stance && percent < 100;  // this cycle's stance (100 % is the next heel strike)
  f.grf_vertical_bw = stance ? std::max(0.0, vertical(percent)) : 0.0;
  f.grf_ap_bw = stance ? ap(percent) : 0.0;
  f.grf_ml_bw = stance ? ml(percent) : 0.0;
  f.flexion_moment = moment(percent);
  f.adduction_moment = stance ? std::max(0.0, adduction(percent)) : 0.0;
  // External generalized forces on the tibiofemoral coordinates.
  const double bw = m.body_mass * m.gravity;
  f.load.generalized << f.flexion_moment * m.body_mass, f.adduction_moment * m.body_mass,
      f.rotation_moment * m.body_mass, f.grf_ap_bw * bw, f.grf_vertical_bw * bw, f.grf_ml_bw * bw;
  f.load.plus.assign(m.primary.size(), m.default_posture);
  f.load.minus.assign(m.primary.size(), m.default_posture);
  f.load.demand.assign(m.primary.size(), 0.0);
  return f;
}

}  // namespace gait
