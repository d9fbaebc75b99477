#pragma once
/// Normative level walking, written by the team as smooth periodic curves through knots read off
/// published group means (not measured data; shapes and peaks only):
/// - knee flexion, vertical and anterior-posterior ground reaction force, net knee flexion moment:
///   Winter DA (2009) Biomechanics and Motor Control of Human Movement, 4th ed., Wiley, ch. 4
///   and appendix (normal cadence);
/// - knee adduction moment: two stance peaks of about 0.4 N m/kg (Hurwitz DE et al. 1998,
///   J Biomech 31:423-430; Kutzner I et al. 2013, J Biomech 46:1354-1360);
/// - mediolateral ground reaction force: small, medially directed (Winter 2009);
/// - hip flexion and ankle angles, net hip flexion and ankle moments: Winter 2009 as above; hip
///   adduction angle and net hip abduction moment: Kadaba MP et al. (1990) J Orthop Res 8:383-392
///   (two stance peaks of about 0.9 N m/kg; Winter 2009 gives the same shape).
/// Stance 0-62 % of the cycle, swing 62-100 %.
#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include <raycontact/core/constants.hpp>
#include "knee.hpp"
#include "synthetic_model.hpp"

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
  // Hip and ankle (Winter 2009; Kadaba et al. 1990). Net moments in the coordinates' sense: hip
  // extensor (negative flexion) moment at loading, flexor before toe-off; abductor (negative
  // adduction) moment through stance; plantarflexor (negative dorsiflexion) moment to push-off.
  static const PeriodicCurve hip_flexion({{0, 30},
                                          {10, 27},
                                          {20, 19},
                                          {30, 10},
                                          {40, 1},
                                          {50, -8},
                                          {55, -10},
                                          {60, -6},
                                          {65, 2},
                                          {70, 12},
                                          {75, 20},
                                          {80, 26},
                                          {88, 30},
                                          {95, 30}});
  static const PeriodicCurve hip_adduction({{0, 1},
                                            {10, 6},
                                            {20, 7},
                                            {30, 5},
                                            {40, 4},
                                            {50, 3},
                                            {57, 0},
                                            {63, -5},
                                            {70, -6},
                                            {80, -3},
                                            {90, 0}});
  static const PeriodicCurve ankle({{0, 0},
                                    {7, -6},
                                    {15, -1},
                                    {30, 6},
                                    {45, 10},
                                    {52, 6},
                                    {58, -5},
                                    {63, -16},
                                    {70, -14},
                                    {80, -4},
                                    {90, 0}});
  static const PeriodicCurve hip_moment({{0, -0.2},
                                         {5, -0.8},
                                         {10, -0.7},
                                         {20, -0.4},
                                         {30, -0.1},
                                         {40, 0.3},
                                         {50, 0.7},
                                         {55, 0.75},
                                         {60, 0.5},
                                         {70, 0.3},
                                         {80, 0.0},
                                         {90, -0.35},
                                         {95, -0.3}});
  static const PeriodicCurve abduction({{0, 0.0},
                                        {5, -0.5},
                                        {12, -0.9},
                                        {20, -0.85},
                                        {30, -0.65},
                                        {40, -0.7},
                                        {48, -0.9},
                                        {55, -0.6},
                                        {60, -0.15},
                                        {64, 0.0},
                                        {70, 0.0},
                                        {90, 0.0}});
  static const PeriodicCurve ankle_moment({{0, 0.0},
                                           {3, 0.1},
                                           {8, -0.05},
                                           {15, -0.3},
                                           {25, -0.55},
                                           {35, -0.8},
                                           {45, -1.25},
                                           {50, -1.5},
                                           {55, -1.3},
                                           {60, -0.5},
                                           {64, 0.0},
                                           {70, 0.0},
                                           {90, 0.0}});
  GaitFrame f;
  f.percent = percent;
  f.time_s = percent / 100 * kNormativeCycleSeconds;
  f.flexion_deg = flexion(percent);
  const bool stance = std::fmod(percent + 100.0, 100.0) < 62.0;  // loads (periodic)
  f.stance = stance && percent < 100;  // this cycle's stance (100 % is the next heel strike)
  f.grf_vertical_bw = stance ? std::max(0.0, vertical(percent)) : 0.0;
  f.grf_ap_bw = stance ? ap(percent) : 0.0;
  f.grf_ml_bw = stance ? ml(percent) : 0.0;
  f.flexion_moment = moment(percent);
  f.adduction_moment = stance ? std::max(0.0, adduction(percent)) : 0.0;
  f.hip_flexion_deg = hip_flexion(percent);
  f.hip_adduction_deg = hip_adduction(percent);
  f.ankle_dorsiflexion_deg = ankle(percent);
  f.hip_flexion_demand = hip_moment(percent);
  f.hip_adduction_demand = abduction(percent);
  f.ankle_demand = ankle_moment(percent);
  // External generalized forces on the tibiofemoral coordinates: the knee moments as the
  // normative curves give them (in the knee's frame), the ground reaction's components (ground
  // frame: x anterior, y up, z lateral) turned into the femur frame, in which the knee's
  // translations are expressed: F_femur = R^T F_ground with R the femur's orientation in ground
  // (synthetic_hip_rotation, as synthetic_posture poses the leg).
  constexpr double deg = raycontact::pi<double> / 180;
  const double bw = m.body_mass * m.gravity;
  const Eigen::Matrix3d femur = synthetic_hip_rotation(f.hip_flexion_deg * deg, f.hip_adduction_deg * deg);
  const Vec3 grf = femur.transpose() * Vec3(f.grf_ap_bw, f.grf_vertical_bw, f.grf_ml_bw) * bw;
  f.load.generalized << f.flexion_moment * m.body_mass, f.adduction_moment * m.body_mass,
      f.rotation_moment * m.body_mass, grf.x(), grf.y(), grf.z();
  // The leg's posture, and the demands at the model's primary coordinates (kSyntheticPrimary).
  const std::vector<double> angle{f.hip_flexion_deg * deg, f.hip_adduction_deg * deg,
                                  f.ankle_dorsiflexion_deg * deg};
  const double demand[3] = {f.hip_flexion_demand, f.hip_adduction_demand, f.ankle_demand};
  f.load.posture = synthetic_posture(angle);
  for (const std::string& c : m.primary) {
    const auto it = std::find(kSyntheticPrimary.begin(), kSyntheticPrimary.end(), c);
    if (it == kSyntheticPrimary.end())
      throw raycontact::Error("gait: the normative gait has no curve for coordinate " + c);
    const auto j = std::size_t(it - kSyntheticPrimary.begin());
    std::vector<double> plus = angle, minus = angle;
    plus[j] += f.load.h;
    minus[j] -= f.load.h;
    f.load.plus.push_back(synthetic_posture(plus));
    f.load.minus.push_back(synthetic_posture(minus));
    f.load.demand.push_back(demand[j] * m.body_mass);
  }
  return f;
}

/// The cycle settings of the built-in gait on `m` (which must outlive them): frames from
/// normative_frame.
inline CycleSettings normative_cycle(const Model& m) {
  CycleSettings cs;
  cs.source = [&m](double percent) { return normative_frame(percent, m); };
  return cs;
}

}  // namespace gait
