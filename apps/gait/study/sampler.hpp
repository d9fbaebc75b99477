#pragma once
/// Portable sampling for studies: a counter-based generator (SplitMix64's finalizer over
/// (seed, stream, counter)), so draw k of stream s depends on nothing else, and its own
/// transforms to distributions (no std:: distributions: they differ between standard libraries).
/// Uniforms are exact integer arithmetic; the normal's inverse CDF is Acklam's rational
/// approximation (relative error below 1.2e-9) with sqrt and log only; lognormal adds exp.
/// Plain Monte Carlo or Latin hypercube (one stratified permutation per parameter).
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace gait::study {

/// The 64-bit finalizer of SplitMix64 (Steele, Lea, Flood 2014) over a key: a bijection with
/// good avalanche, used as a counter-based generator.
constexpr std::uint64_t mix64(std::uint64_t z) {
  z += 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

/// Draw `counter` of stream `stream` under `seed`: 64 random bits.
constexpr std::uint64_t draw(std::uint64_t seed, std::uint64_t stream, std::uint64_t counter) {
  return mix64(mix64(mix64(seed) ^ stream) ^ counter);
}

/// A uniform in the open interval (0, 1) from the top 53 bits: (k + 0.5) / 2^53, exact.
constexpr double to_unit(std::uint64_t bits) {
  return (double(bits >> 11) + 0.5) * (1.0 / 9007199254740992.0);
}

/// Inverse of the standard normal CDF at u in (0, 1) (P. J. Acklam's algorithm).
inline double normal_quantile(double u) {
  static constexpr double a[6] = {-3.969683028665376e+01, 2.209460984245205e+02,
                                  -2.759285104469687e+02, 1.383577518672690e+02,
                                  -3.066479806614716e+01, 2.506628277459239e+00};
  static constexpr double b[5] = {-5.447609879822406e+01, 1.615858368580409e+02,
                                  -1.556989798598866e+02, 6.680131188771972e+01,
                                  -1.328068155288572e+01};
  static constexpr double c[6] = {-7.784894002430293e-03, -3.223964580411365e-01,
                                  -2.400758277161838e+00, -2.549732539343734e+00,
                                  4.374664141464968e+00,  2.938163982698783e+00};
  static constexpr double d[4] = {7.784695709041462e-03, 3.224671290700398e-01,
                                  2.445134137142996e+00, 3.754408661907416e+00};
  constexpr double low = 0.02425, high = 1 - low;
  if (u < low) {
    const double q = std::sqrt(-2 * std::log(u));
    return (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
           ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1);
  }
  if (u > high) {
    const double q = std::sqrt(-2 * std::log(1 - u));
    return -(((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
           ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1);
  }
  const double q = u - 0.5, r = q * q;
  return (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
         (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1);
}

/// Standard normal CDF by the complementary error function (for truncation bounds).
inline double normal_cdf(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }

/// A distribution: uniform(min, max); normal(mean, sd) or lognormal (the log is normal(mean, sd),
/// so exp(mean) is the median), either truncated to [min, max] when those are given.
struct Distribution {
  enum Kind { uniform, normal, lognormal } kind = uniform;
  double mean = 0, sd = 1;
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();

  /// Normal and lognormal: the underlying normal's probabilities at min and max, {0, 1}
  /// untruncated.
  [[nodiscard]] std::pair<double, double> probability_range() const {
    const auto z_of = [&](double x) {
      return kind == normal ? (x - mean) / sd : (x > 0 ? (std::log(x) - mean) / sd : -INFINITY);
    };
    return {std::isfinite(min) ? normal_cdf(z_of(min)) : 0.0,
            std::isfinite(max) ? normal_cdf(z_of(max)) : 1.0};
  }

  /// The value at probability u in (0, 1): the inverse CDF (truncated: restricted to the
  /// bounds' probability range, so one u gives one value and stratification carries over).
  [[nodiscard]] double quantile(double u) const {
    if (kind == uniform) return min + (max - min) * u;
    const auto [lo, hi] = probability_range();
    const double z = normal_quantile(lo + (hi - lo) * u);
    double x = kind == normal ? mean + sd * z : std::exp(mean + sd * z);
    if (x < min) x = min;  // rounding at the bounds
    if (x > max) x = max;
    return x;
  }
};

/// saltelli: a design for Sobol indices (sensitivity.hpp): base matrices A and B (N Latin
/// hypercube rows each, from independent seeds), then AB_1..AB_k (A with column i from B), N rows
/// each: N (k + 2) variants in that order.
enum class Sampling { monte_carlo, latin_hypercube, saltelli };

/// The number of variants `samples` base rows give for k parameters.
inline std::size_t variant_count(Sampling how, std::size_t samples, std::size_t k) {
  return how == Sampling::saltelli ? samples * (k + 2) : samples;
}

/// values[i][j]: variant i, parameter j. Monte Carlo: u_ij = draw(seed, j, i). Latin hypercube:
/// stratum perm_j[i] of N (a Fisher-Yates permutation from stream 2^32 + j), jittered within it by
/// draw(seed, j, i).
inline std::vector<std::vector<double>> sample(const std::vector<Distribution>& dist, int n,
                                               std::uint64_t seed, Sampling how) {
  if (how == Sampling::saltelli) {
    const std::vector<std::vector<double>> a = sample(dist, n, seed, Sampling::latin_hypercube);
    const std::vector<std::vector<double>> b =
        sample(dist, n, mix64(seed ^ 0x5A17E111ull), Sampling::latin_hypercube);
    std::vector<std::vector<double>> v = a;
    v.insert(v.end(), b.begin(), b.end());
    for (std::size_t i = 0; i < dist.size(); ++i)
      for (std::size_t r = 0; r < a.size(); ++r) {
        v.push_back(a[r]);
        v.back()[i] = b[r][i];
      }
    return v;
  }
  std::vector<std::vector<double>> v(std::size_t(n), std::vector<double>(dist.size()));
  for (std::size_t j = 0; j < dist.size(); ++j) {
    std::vector<std::uint64_t> stratum(static_cast<std::size_t>(n));
    for (std::size_t i = 0; i < stratum.size(); ++i) stratum[i] = i;
    if (how == Sampling::latin_hypercube)
      for (std::size_t i = stratum.size(); i > 1; --i) {  // unbiased: rejection of the tail
        const std::uint64_t range = i, limit = ~std::uint64_t(0) - (~std::uint64_t(0) % range);
        std::uint64_t r, k = 0;
        do r = draw(seed, (std::uint64_t(1) << 32) + j, (std::uint64_t(i) << 8) + k++);
        while (r >= limit);
        std::swap(stratum[i - 1], stratum[r % range]);
      }
    for (std::size_t i = 0; i < std::size_t(n); ++i) {
      const double u = to_unit(draw(seed, j, i));
      const double p = how == Sampling::latin_hypercube ? (double(stratum[i]) + u) / n : u;
      v[i][j] = dist[j].quantile(p);
    }
  }
  return v;
}

}  // namespace gait::study
