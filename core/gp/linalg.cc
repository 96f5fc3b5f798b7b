#include "core/gp/linalg.h"

#include <cmath>

namespace hgpt {

bool JitterOptions::Check(std::string* error) const {
  if (!(initial_relative >= 0.0) || !std::isfinite(initial_relative)) {
    *error = "initial_relative must be finite and >= 0 (got " + std::to_string(initial_relative) +
             ")";
    return false;
  }
  if (!(max_relative >= initial_relative) || !std::isfinite(max_relative)) {
    *error = "max_relative must be finite and >= initial_relative (got " +
             std::to_string(max_relative) + ")";
    return false;
  }
  if (!(inducing_relative >= 0.0) || !std::isfinite(inducing_relative)) {
    *error = "inducing_relative must be finite and >= 0 (got " + std::to_string(inducing_relative) + ")";
    return false;
  }
  return true;
}

double CholeskyWithJitter(const MatX& k, const JitterOptions& options, Eigen::LLT<MatX>* llt) {
  if (!k.allFinite()) return -1.0;
  llt->compute(k);
  if (llt->info() == Eigen::Success) return 0.0;
  if (options.initial_relative <= 0.0 || k.rows() == 0) return -1.0;
  const double scale = std::max(k.diagonal().mean(), 1e-300);
  MatX kj;
  for (double rel = options.initial_relative; rel <= options.max_relative * (1 + 1e-12);
       rel *= 10.0) {
    const double jitter = rel * scale;
    // K + j I built afresh each time, exactly as a loader rebuilds it from the
    // recorded jitter, so factors (and variances) are bit-identical.
    kj = k;
    kj.diagonal().array() += jitter;
    llt->compute(kj);
    if (llt->info() == Eigen::Success) return jitter;
  }
  return -1.0;
}

bool FactorWithJitter(const MatX& k, double jitter, Eigen::LLT<MatX>* llt) {
  if (jitter == 0.0) {
    llt->compute(k);
  } else {
    MatX kj = k;
    kj.diagonal().array() += jitter;
    llt->compute(kj);
  }
  return llt->info() == Eigen::Success;
}

MatX InverseFromFactor(const Eigen::LLT<MatX>& llt) {
  const Eigen::Index n = llt.matrixLLT().rows();
  MatX inv = MatX::Identity(n, n);
  llt.solveInPlace(inv);
  return inv;
}

double LogDetFromFactor(const Eigen::LLT<MatX>& llt) {
  return 2.0 * llt.matrixLLT().diagonal().array().log().sum();
}

}  // namespace hgpt
