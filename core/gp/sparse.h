#pragma once
// The DTC sparse approximation shared by the GPDM (both mappings) and the GP
// regression lift (docs/design.md: Sparse approximation). M inducing inputs
// X_u replace the N x N covariance K_ff + s2 I by
//   Q = K_fu K_uu^-1 K_uf + s2 I,
// whose likelihood and gradient cost O(N M^2 + N M P) through the M x M
// matrix A = s2 K_uu + K_uf K_fu. With M = N and X_u = X, Q is the exact
// covariance, so the objective and the predictions equal the exact model's.

#include <vector>

#include "core/common/eigen_types.h"
#include "core/gp/linalg.h"

namespace hgpt {

// What one DTC evaluation hands back to the caller's chain rule.
struct DtcTerms {
  // P/2 ln|Q| + 1/2 tr(T^T Q^-1 T) (no 2 pi term).
  double value = 0.0;
  MatX d_kuf;            // d value / d K_uf, M x N
  MatX d_kuu;            // d value / d K_uu, M x M, symmetric
  double d_noise = 0.0;  // d value / d s2
  MatX q_inv_t;          // Q^-1 T, N x P: d value / d T
  VecX t_q_inv_t;        // t_p^T Q^-1 t_p per column p of T
  double jitter = 0.0;   // added to K_uu's diagonal: the floor plus any ladder step
};

// Evaluates the DTC terms for K_uf (M x N, noise-free), K_uu (M x M,
// noise-free), noise variance s2 > 0 and targets T (N x P). The floor
// `uu_floor` and any ladder step of `jitter` (CholeskyWithJitter) go on K_uu
// only, and consistently into A; d_kuu is the gradient with respect to K_uu
// before the floor (a caller whose floor depends on a hyperparameter adds
// tr(d_kuu) d floor). When
// `gradient` is false only value, q_inv_t, t_q_inv_t and jitter are filled.
// Returns false when K_uu or A cannot be factored.
bool DtcEvaluate(const MatX& k_uf, const MatX& k_uu, double noise, const MatX& t,
                 const JitterOptions& jitter, bool gradient, DtcTerms* out, double uu_floor = 0.0);

// The DTC prediction weights A^-1 K_uf T (M x P): the mean at x* is
// k(x*, X_u)^T times them (M = N, X_u = X: (K + s2 I)^-1 T). `jitter_uu` is
// the jitter DtcEvaluate used. Throws std::runtime_error when a factor fails.
MatX DtcMeanWeights(const MatX& k_uf, const MatX& k_uu, double noise, double jitter_uu,
                    const MatX& t);

// The factors the DTC predictive variance needs (M x M each).
struct DtcVarianceFactors {
  Eigen::LLT<MatX> k_uu;  // of K_uu + jitter
  Eigen::LLT<MatX> a;     // of A = s2 (K_uu + jitter) + K_uf K_fu
  double noise = 0.0;
};
// Factors for the variance; false when one fails.
bool DtcPrepareVariance(const MatX& k_uf, const MatX& k_uu, double noise, double jitter_uu,
                        DtcVarianceFactors* out);
// The variance term of a prediction at x* with cross vector k_u = k(x*, X_u):
// the caller adds k(x*, x*) + s2 (the prior of a noisy output), and this
// returns -k_u^T K_uu^-1 k_u + s2 k_u^T A^-1 k_u (Quinonero-Candela and
// Rasmussen's DTC predictive variance). workspace is reused.
double DtcVarianceCorrection(const DtcVarianceFactors& f, const Eigen::Ref<const VecX>& k_u,
                             VecX* workspace);

// M indices out of n, evenly spread (index floor((k + 1/2) n / M)), strictly
// increasing; all of 0..n-1 when m >= n. Deterministic (no seed).
std::vector<int> EvenlySpacedIndices(int n, int m);

}  // namespace hgpt
