#pragma once
/// How OpenSim prepares a kinematics table before a tool uses it (COMAKTool::extractKinematicsFromFile,
/// opensim-jam fb77705, on OpenSim 4's Storage and Signal): linear resampling at a time step,
/// padding by odd reflection about the end values, the zero-phase third-order Butterworth
/// low-pass (`lowpass_iir`: forward then backward, the first three samples of each pass copied, as
/// OpenSim's Signal::LowpassIIR), and the interpolating cubic spline whose derivatives give the
/// speeds and accelerations (`CubicSpline`: OpenSim's SimmSpline, the Forsythe-Malcolm-Moler
/// spline whose end third derivatives match the cubic through the four end samples).
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include <raycontact/core/constants.hpp>
#include <raycontact/core/error.hpp>

namespace raycontact::opensim {

/// Samples t0, t0 + dt, ... <= t1 (+ a nanosecond of slack) of a polyline (times increasing).
inline std::vector<double> resample_times(double t0, double t1, double dt) {
  if (!(dt > 0) || !std::isfinite(t0) || !std::isfinite(t1) || t1 < t0)
    throw Error("resample: time step " + std::to_string(dt) + " over [" + std::to_string(t0) +
                ", " + std::to_string(t1) + "] is not usable");
  std::vector<double> t;
  const double n = std::floor((t1 - t0) / dt + 1e-9);
  if (n > 1e7) throw Error("resample: more than 10^7 samples");
  for (int i = 0; i <= int(n); ++i) t.push_back(t0 + i * dt);
  return t;
}

/// Linear interpolation of (t, y) at `at` (clamped to the ends).
inline std::vector<double> interpolate_linear(const std::vector<double>& t, const std::vector<double>& y,
                                              const std::vector<double>& at) {
  std::vector<double> out;
  out.reserve(at.size());
  std::size_t k = 0;
  for (double x : at) {
    if (x <= t.front()) {
      out.push_back(y.front());
      continue;
    }
    if (x >= t.back()) {
      out.push_back(y.back());
      continue;
    }
    while (k + 1 < t.size() && t[k + 1] < x) ++k;
    while (k > 0 && t[k] > x) --k;
    const double w = (x - t[k]) / (t[k + 1] - t[k]);
    out.push_back((1 - w) * y[k] + w * y[k + 1]);
  }
  return out;
}

/// `pad` samples before and after, each the odd reflection about the end sample (2 y0 - y_j), so
/// value and slope continue across the ends; pad <= size - 1.
inline std::vector<double> pad_reflected(const std::vector<double>& y, std::size_t pad) {
  if (pad == 0) return y;
  if (y.size() < 2 || pad > y.size() - 1)
    throw Error("pad: " + std::to_string(pad) + " samples of padding need more than " +
                std::to_string(y.size()) + " samples");
  const std::size_t n = y.size();
  std::vector<double> s(n + 2 * pad);
  for (std::size_t i = 0; i < pad; ++i) s[i] = 2 * y[0] - y[pad - i];
  for (std::size_t i = 0; i < n; ++i) s[pad + i] = y[i];
  for (std::size_t i = 0; i < pad; ++i) s[pad + n + i] = 2 * y[n - 1] - y[n - 2 - i];
  return s;
}

/// Zero-phase low-pass: a third-order Butterworth (bilinear transform with pre-warping, cut-off
/// fc Hz at sample interval T s) run forward, then backward over the result (gain 1/2 at fc,
/// sixth order). As OpenSim's filter, each pass copies its first three samples unfiltered;
/// fc at or above 0.49 / T is lowered to 0.49 / T (OpenSim warns the same).
inline std::vector<double> lowpass_iir(const std::vector<double>& y, double T, double fc) {
  if (!(T > 0) || !(fc > 0)) throw Error("lowpass: sample interval and cut-off must be > 0");
  if (y.size() < 4) throw Error("lowpass: fewer than 4 samples");
  fc = std::min(fc, 0.49 / T);
  const double w = std::tan(2 * pi<double> * fc * T / 2), w2 = w * w, w3 = w2 * w;
  const double den = (w + 1) * (w2 + w + 1);
  const double a[4] = {w3 / den, 3 * w3 / den, 3 * w3 / den, w3 / den};
  const double b[4] = {1, (3 * w3 + 2 * w2 - 2 * w - 3) / den, (3 * w3 - 2 * w2 - 2 * w + 3) / den,
                       (w - 1) * (w2 - w + 1) / den};
  auto pass = [&](const std::vector<double>& x) {
    std::vector<double> f(x.begin(), x.begin() + 3);
    f.resize(x.size());
    for (std::size_t i = 3; i < x.size(); ++i)
      f[i] = a[0] * x[i] + a[1] * x[i - 1] + a[2] * x[i - 2] + a[3] * x[i - 3] - b[1] * f[i - 1] -
             b[2] * f[i - 2] - b[3] * f[i - 3];
    return std::vector<double>(f.rbegin(), f.rend());
  };
  return pass(pass(y));
}

/// The interpolating cubic spline of OpenSim's SimmSpline (Forsythe, Malcolm and Moler): on
/// [x_i, x_i+1], y_i + b_i d + c_i d^2 + e_i d^3; the end conditions match the third derivative of
/// the cubic through the four end samples (so a cubic is reproduced exactly). Outside the samples
/// it extends linearly, as SimmSpline does.
class CubicSpline {
 public:
  CubicSpline(std::vector<double> x, std::vector<double> y) : x_(std::move(x)), y_(std::move(y)) {
    const std::size_t n = x_.size();
    if (n != y_.size() || n < 2) throw Error("spline: needs at least 2 samples, as many x as y");
    for (std::size_t i = 0; i + 1 < n; ++i)
      if (!(x_[i + 1] > x_[i])) throw Error("spline: abscissae must increase");
    b_.assign(n, 0), c_.assign(n, 0), e_.assign(n, 0);
    if (n == 2) {
      b_[0] = b_[1] = (y_[1] - y_[0]) / (x_[1] - x_[0]);
      return;
    }
    // Tridiagonal system for sigma_i (= second derivative / 6): h = interval lengths.
    std::vector<double> h(n - 1), diag(n), rhs(n);
    for (std::size_t i = 0; i + 1 < n; ++i) h[i] = x_[i + 1] - x_[i];
    std::vector<double> slope(n - 1);
    for (std::size_t i = 0; i + 1 < n; ++i) slope[i] = (y_[i + 1] - y_[i]) / h[i];
    for (std::size_t i = 1; i + 1 < n; ++i) {
      diag[i] = 2 * (h[i - 1] + h[i]);
      rhs[i] = slope[i] - slope[i - 1];
    }
    diag[0] = -h[0];
    diag[n - 1] = -h[n - 2];
    rhs[0] = rhs[n - 1] = 0;
    if (n > 3) {  // third divided differences at both ends
      const double l0 = rhs[2] / (x_[3] - x_[1]) - rhs[1] / (x_[2] - x_[0]);
      const double l1 = rhs[n - 2] / (x_[n - 1] - x_[n - 3]) - rhs[n - 3] / (x_[n - 2] - x_[n - 4]);
      rhs[0] = l0 * h[0] * h[0] / (x_[3] - x_[0]);
      rhs[n - 1] = -l1 * h[n - 2] * h[n - 2] / (x_[n - 1] - x_[n - 4]);
    }
    // Off-diagonal entries are h[i] (row i, columns i-1 and i+1); Thomas algorithm.
    for (std::size_t i = 1; i < n; ++i) {
      const double m = h[i - 1] / diag[i - 1];
      diag[i] -= m * h[i - 1];
      rhs[i] -= m * rhs[i - 1];
    }
    std::vector<double> sigma(n);
    sigma[n - 1] = rhs[n - 1] / diag[n - 1];
    for (std::size_t j = n - 1; j-- > 0;) sigma[j] = (rhs[j] - h[j] * sigma[j + 1]) / diag[j];
    for (std::size_t i = 0; i + 1 < n; ++i) {
      b_[i] = slope[i] - h[i] * (sigma[i + 1] + 2 * sigma[i]);
      e_[i] = (sigma[i + 1] - sigma[i]) / h[i];
      c_[i] = 3 * sigma[i];
    }
    b_[n - 1] = slope[n - 2] + h[n - 2] * (sigma[n - 2] + 2 * sigma[n - 1]);
    c_[n - 1] = 3 * sigma[n - 1];
    e_[n - 1] = e_[n - 2];
  }
  /// Value (order 0), first or second derivative at x.
  [[nodiscard]] double operator()(double x, int order = 0) const {
    const std::size_t n = x_.size();
    if (x < x_.front() || x > x_.back()) {  // linear extension
      const std::size_t k = x < x_.front() ? 0 : n - 1;
      return order == 0 ? y_[k] + (x - x_[k]) * b_[k] : order == 1 ? b_[k] : 0.0;
    }
    std::size_t k = std::size_t(std::upper_bound(x_.begin(), x_.end(), x) - x_.begin());
    k = k == 0 ? 0 : std::min(k - 1, n - 2);
    const double d = x - x_[k];
    if (order == 0) return y_[k] + d * (b_[k] + d * (c_[k] + d * e_[k]));
    if (order == 1) return b_[k] + d * (2 * c_[k] + 3 * d * e_[k]);
    return 2 * c_[k] + 6 * d * e_[k];
  }

 private:
  std::vector<double> x_, y_, b_, c_, e_;
};

}  // namespace raycontact::opensim
