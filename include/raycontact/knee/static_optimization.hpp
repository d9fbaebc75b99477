#pragma once
/// The muscle-sharing problem of static optimization: minimize sum_i w_i a_i^2 + sum_j r_j^2
/// subject to A a + diag(R) r = tau and lo <= a_i <= hi (a: muscle activations, A(j, i): muscle
/// i's generalized force on primary coordinate j at full activation, r_j: reserve actuator j of
/// strength R_j, tau: the moments the muscles must provide, w_i > 0 the muscle's cost weight).
/// The solver passes COMAK's weights (volume-weighted, against its reserves: solver.hpp
/// MuscleCost) or unit weights (the plain sum of squared activations).
/// Solved exactly through its dual: a(lambda) = clamp(A^T lambda / w, lo, hi), r = R lambda; the
/// dual gradient g(lambda) = A a(lambda) + R^2 lambda - tau is piecewise linear and monotone, and
/// a semismooth Newton method (Jacobian sum_F A_i A_i^T / w_i + R^2 over the free activations,
/// backtracking on |g|) finds its root in a few steps. R > 0 keeps the problem feasible and the
/// Jacobian regular. With w = 1 every operation is the unweighted one's (bit-identical).
#include <Eigen/Dense>

namespace raycontact::knee {

struct ActivationSolution {
  Eigen::VectorXd a, r, lambda;
  double residual = 0;  // max |A a + R r - tau|
};

inline ActivationSolution solve_activations(const Eigen::MatrixXd& A, const Eigen::VectorXd& tau,
                                            const Eigen::VectorXd& R, double lo, double hi,
                                            Eigen::VectorXd lambda = {},
                                            const Eigen::VectorXd& weight = {}) {
  const Eigen::Index m = A.rows(), n = A.cols();
  if (lambda.size() != m) lambda = Eigen::VectorXd::Zero(m);
  const bool weighted = weight.size() == n;  // empty: unit weights
  const Eigen::VectorXd r2 = R.cwiseAbs2();
  auto act = [&](const Eigen::VectorXd& l) {
    Eigen::VectorXd z = A.transpose() * l;
    if (weighted) z = z.cwiseQuotient(weight);
    return Eigen::VectorXd(z.cwiseMax(lo).cwiseMin(hi));
  };
  auto grad = [&](const Eigen::VectorXd& l, const Eigen::VectorXd& a) {
    return Eigen::VectorXd(A * a + r2.cwiseProduct(l) - tau);
  };
  ActivationSolution s;
  Eigen::VectorXd a = act(lambda), g = grad(lambda, a);
  const double tol = 1e-10 * (1 + tau.cwiseAbs().maxCoeff());
  for (int it = 0; it < 100 && g.cwiseAbs().maxCoeff() > tol; ++it) {
    Eigen::VectorXd z = A.transpose() * lambda;
    if (weighted) z = z.cwiseQuotient(weight);
    Eigen::MatrixXd h = r2.asDiagonal();
    for (Eigen::Index i = 0; i < n; ++i)
      if (z[i] > lo && z[i] < hi) {
        if (weighted)
          h.noalias() += A.col(i) * A.col(i).transpose() / weight[i];
        else
          h.noalias() += A.col(i) * A.col(i).transpose();
      }
    const Eigen::VectorXd step = -h.ldlt().solve(g);
    double t = 1;
    for (int k = 0; k < 40; ++k, t *= 0.5) {
      const Eigen::VectorXd l1 = lambda + t * step, a1 = act(l1), g1 = grad(l1, a1);
      if (g1.squaredNorm() < (1 - 1e-4 * t) * g.squaredNorm() || k == 39) {
        lambda = l1, a = a1, g = g1;
        break;
      }
    }
  }
  s.a = a;
  s.r = R.cwiseProduct(lambda);
  s.lambda = lambda;
  s.residual = g.cwiseAbs().maxCoeff();
  return s;
}

}  // namespace raycontact::knee
