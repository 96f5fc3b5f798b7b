#pragma once
// Cholesky with jitter added only when needed (reported), shared by GP
// regression and GPDM.

#include <Eigen/Cholesky>

#include <string>

#include "core/common/eigen_types.h"

namespace hgpt {

struct JitterOptions {
  // First jitter tried, relative to the mean of diag(K); 0 disables jitter.
  double initial_relative = 1e-10;
  // Largest jitter tried, relative to the mean of diag(K); each retry x10.
  double max_relative = 1e-3;
  // Sparse GPDMs only (docs/design.md: Sparse approximation, "A floor under
  // K_uu"): K_uu of both mappings always gets this times the kernel's RBF
  // variance on its diagonal, before any ladder step. Its inducing inputs are
  // latent points that move, and two of them meet where trials repeat a
  // pose: without a floor K_uu turns singular, the ladder's steps make L
  // jump, and the line search fails. 0 disables it (then DTC with M = N is
  // the exact model to rounding).
  double inducing_relative = 1e-8;
  bool Check(std::string* error) const;
};

// Factors K + (floor + j) I with the smallest j of the ladder 0, initial,
// 10 initial, ... <= max (times the mean of diag(K + floor I)) that makes
// K + floor I + j I factor; the factor returned is of K + (floor + j) I built
// in one addition, as a loader rebuilds it from the recorded jitter. Returns
// floor + j (0 when K itself is positive definite and there is no floor), or
// -1 when every try failed, K is not finite or the floor is negative or not
// finite. The floor is the sparse GPDM's (JitterOptions::inducing_relative).
double CholeskyWithJitter(const MatX& k, const JitterOptions& options, Eigen::LLT<MatX>* llt,
                          double floor = 0.0);

// Factors K + jitter I with a known jitter (a loaded model's); the result is
// bit-identical to the factor CholeskyWithJitter found. False on failure.
bool FactorWithJitter(const MatX& k, double jitter, Eigen::LLT<MatX>* llt);

// K^-1 from a factor (only where a gradient needs tr(K^-1 dK)).
MatX InverseFromFactor(const Eigen::LLT<MatX>& llt);

// ln|K| from a factor: 2 sum ln L_ii.
double LogDetFromFactor(const Eigen::LLT<MatX>& llt);

}  // namespace hgpt
