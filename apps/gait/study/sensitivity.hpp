#pragma once
/// Sensitivity of a study's outputs to its inputs (`study collect` writes sensitivity.csv):
/// - Spearman's rho (rank correlation of one input with the output, the others ignored: with
///   inputs that the sample happens to correlate, it credits an input with its neighbours' effect);
/// - partial rank correlation coefficients (PRCC; Marino et al. 2008, J Theor Biol 254:178): the
///   correlation of the residuals of an input's ranks and of the output's ranks, each regressed
///   (least squares with intercept) on the other inputs' ranks; the percentile-bootstrap 95 %
///   interval from resampled variants;
/// - for a Saltelli design (sampling = "saltelli": base matrices A and B and one matrix AB_i per
///   input, A with column i from B), the variance-based first-order index (Saltelli et al. 2010,
///   Comput Phys Commun 181:259, their estimator: mean(f_B (f_ABi - f_A)) / V) and total index
///   (Jansen 1999: mean((f_A - f_ABi)^2) / 2V), V the variance of f over A and B, with
///   percentile-bootstrap 95 % intervals from resampled base rows.
/// Bootstrap draws come from the study's counter-based generator (sampler.hpp): reproducible.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include <Eigen/Dense>

#include "sampler.hpp"

namespace gait::study {

/// Ranks 0..n-1, ties given their average rank.
inline std::vector<double> ranks(const std::vector<double>& v) {
  std::vector<std::size_t> o(v.size());
  for (std::size_t i = 0; i < o.size(); ++i) o[i] = i;
  std::sort(o.begin(), o.end(), [&](std::size_t x, std::size_t y) { return v[x] < v[y]; });
  std::vector<double> r(v.size());
  for (std::size_t i = 0; i < o.size();) {
    std::size_t j = i;
    while (j + 1 < o.size() && v[o[j + 1]] == v[o[i]]) ++j;
    for (std::size_t k = i; k <= j; ++k) r[o[k]] = 0.5 * double(i + j);
    i = j + 1;
  }
  return r;
}

/// Pearson's correlation (NaN when either side is constant).
template <class A, class B>
double pearson(const A& a, const B& b, std::size_t n) {
  double ma = 0, mb = 0;
  for (std::size_t i = 0; i < n; ++i) ma += a[i], mb += b[i];
  ma /= double(n), mb /= double(n);
  double sab = 0, saa = 0, sbb = 0;
  for (std::size_t i = 0; i < n; ++i) {
    sab += (a[i] - ma) * (b[i] - mb);
    saa += (a[i] - ma) * (a[i] - ma);
    sbb += (b[i] - mb) * (b[i] - mb);
  }
  return saa > 0 && sbb > 0 ? sab / std::sqrt(saa * sbb) : std::nan("");
}

/// Spearman's rank correlation (ties get their average rank; NaN when either side is constant).
inline double spearman(const std::vector<double>& a, const std::vector<double>& b) {
  return pearson(ranks(a), ranks(b), a.size());
}

/// PRCC of every input (columns of x: n rows, k inputs) with every output (columns of y: n rows,
/// m outputs): result(j, o). NaN where n <= k + 1 (no residual degrees of freedom) or a rank
/// column is constant.
inline Eigen::MatrixXd prcc(const Eigen::MatrixXd& x, const Eigen::MatrixXd& y) {
  const Eigen::Index n = x.rows(), k = x.cols(), m = y.cols();
  Eigen::MatrixXd out = Eigen::MatrixXd::Constant(k, m, std::nan(""));
  if (n <= k + 1) return out;
  const auto rank_columns = [n](const Eigen::MatrixXd& a) {
    Eigen::MatrixXd r(n, a.cols());
    for (Eigen::Index c = 0; c < a.cols(); ++c) {
      const std::vector<double> col(a.col(c).data(), a.col(c).data() + n);
      const std::vector<double> rc = ranks(col);
      for (Eigen::Index i = 0; i < n; ++i) r(i, c) = rc[std::size_t(i)];
    }
    return r;
  };
  const Eigen::MatrixXd rx = rank_columns(x), ry = rank_columns(y);
  for (Eigen::Index j = 0; j < k; ++j) {
    Eigen::MatrixXd z(n, k);  // intercept and the other inputs' ranks
    z.col(0).setOnes();
    for (Eigen::Index c = 0, col = 1; c < k; ++c)
      if (c != j) z.col(col++) = rx.col(c);
    const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(z);
    const Eigen::VectorXd ex = rx.col(j) - z * qr.solve(Eigen::VectorXd(rx.col(j)));
    const Eigen::MatrixXd ey = ry - z * qr.solve(ry);
    // A residual that is rounding noise (a constant output, an input the others determine)
    // has no correlation to report.
    const auto spread = [](const Eigen::VectorXd& v) { return (v.array() - v.mean()).matrix().norm(); };
    const double tiny = 1e-9;
    if (!(ex.norm() > tiny * spread(rx.col(j)))) continue;
    for (Eigen::Index o = 0; o < m; ++o) {
      const double sy = spread(ry.col(o));
      if (sy > 0 && ey.col(o).norm() > tiny * sy)
        out(j, o) = pearson(ex.data(), ey.col(o).data(), std::size_t(n));
    }
  }
  return out;
}

/// A coefficient with its percentile-bootstrap 95 % interval.
struct Estimate {
  double value = std::nan(""), low = std::nan(""), high = std::nan("");
};

/// The 2.5th and 97.5th percentiles of the finite values in v (NaN when fewer than 20).
inline std::pair<double, double> percentile_interval(std::vector<double> v) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double a) { return !std::isfinite(a); }), v.end());
  if (v.size() < 20) return {std::nan(""), std::nan("")};
  std::sort(v.begin(), v.end());
  const auto at = [&](double q) {
    const double p = q * double(v.size() - 1);
    const std::size_t i = std::size_t(p);
    const double f = p - double(i);
    return i + 1 < v.size() ? v[i] * (1 - f) + v[i + 1] * f : v[i];
  };
  return {at(0.025), at(0.975)};
}

/// Row indices of bootstrap resample b of n rows (stream 2^40 + b of `seed`).
inline std::vector<std::size_t> resample(std::uint64_t seed, std::size_t b, std::size_t n) {
  std::vector<std::size_t> r(n);
  for (std::size_t i = 0; i < n; ++i)
    r[i] = std::size_t(draw(seed, (std::uint64_t(1) << 40) + b, i) % n);
  return r;
}

inline constexpr std::size_t kBootstrap = 200;  // resamples per interval

/// PRCC estimates with bootstrap intervals: result[j][o].
inline std::vector<std::vector<Estimate>> prcc_estimates(const Eigen::MatrixXd& x,
                                                         const Eigen::MatrixXd& y,
                                                         std::uint64_t seed) {
  const Eigen::MatrixXd p = prcc(x, y);
  std::vector<std::vector<std::vector<double>>> boot(
      std::size_t(x.cols()), std::vector<std::vector<double>>(std::size_t(y.cols())));
  if (x.rows() > x.cols() + 1)
    for (std::size_t b = 0; b < kBootstrap; ++b) {
      const std::vector<std::size_t> r = resample(seed, b, std::size_t(x.rows()));
      Eigen::MatrixXd xb(x.rows(), x.cols()), yb(y.rows(), y.cols());
      for (std::size_t i = 0; i < r.size(); ++i)
        xb.row(Eigen::Index(i)) = x.row(Eigen::Index(r[i])), yb.row(Eigen::Index(i)) = y.row(Eigen::Index(r[i]));
      const Eigen::MatrixXd pb = prcc(xb, yb);
      for (Eigen::Index j = 0; j < pb.rows(); ++j)
        for (Eigen::Index o = 0; o < pb.cols(); ++o)
          boot[std::size_t(j)][std::size_t(o)].push_back(pb(j, o));
    }
  std::vector<std::vector<Estimate>> e(std::size_t(x.cols()), std::vector<Estimate>(std::size_t(y.cols())));
  for (std::size_t j = 0; j < e.size(); ++j)
    for (std::size_t o = 0; o < e[j].size(); ++o) {
      const auto [lo, hi] = percentile_interval(boot[j][o]);
      e[j][o] = {p(Eigen::Index(j), Eigen::Index(o)), lo, hi};
    }
  return e;
}

/// First-order and total Sobol indices of one output from a Saltelli design's values: fa, fb
/// (N each) and fab[i] (N each, input i from B).
struct SobolIndices {
  std::vector<Estimate> first, total;
};

inline SobolIndices sobol(const std::vector<double>& fa, const std::vector<double>& fb,
                          const std::vector<std::vector<double>>& fab, std::uint64_t seed) {
  const std::size_t n = fa.size(), k = fab.size();
  const auto indices = [&](const std::vector<std::size_t>& rows, std::vector<double>& s,
                           std::vector<double>& st) {
    double mean = 0;
    for (std::size_t r : rows) mean += fa[r] + fb[r];
    mean /= double(2 * rows.size());
    double var = 0;
    for (std::size_t r : rows)
      var += (fa[r] - mean) * (fa[r] - mean) + (fb[r] - mean) * (fb[r] - mean);
    var /= double(2 * rows.size() - 1);
    s.assign(k, std::nan("")), st.assign(k, std::nan(""));
    if (!(var > 0)) return;
    for (std::size_t i = 0; i < k; ++i) {
      double a = 0, b = 0;
      for (std::size_t r : rows) {
        a += fb[r] * (fab[i][r] - fa[r]);
        b += (fa[r] - fab[i][r]) * (fa[r] - fab[i][r]);
      }
      s[i] = a / double(rows.size()) / var;
      st[i] = b / double(rows.size()) / (2 * var);
    }
  };
  SobolIndices out;
  out.first.resize(k), out.total.resize(k);
  if (n < 2) return out;
  std::vector<std::size_t> all(n);
  for (std::size_t i = 0; i < n; ++i) all[i] = i;
  std::vector<double> s, st;
  indices(all, s, st);
  std::vector<std::vector<double>> bs(k), bst(k);
  for (std::size_t b = 0; b < kBootstrap; ++b) {
    std::vector<double> sb, stb;
    indices(resample(seed, b, n), sb, stb);
    for (std::size_t i = 0; i < k; ++i) bs[i].push_back(sb[i]), bst[i].push_back(stb[i]);
  }
  for (std::size_t i = 0; i < k; ++i) {
    const auto [l1, h1] = percentile_interval(bs[i]);
    const auto [l2, h2] = percentile_interval(bst[i]);
    out.first[i] = {s[i], l1, h1};
    out.total[i] = {st[i], l2, h2};
  }
  return out;
}

/// The fewest converged variants per input below which collect warns (few_variants): rank
/// coefficients from fewer are dominated by the sample's chance correlations.
inline constexpr std::size_t kVariantsPerInput = 10;

}  // namespace gait::study
