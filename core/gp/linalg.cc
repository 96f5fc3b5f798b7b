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

double CholeskyWithJitter(const MatX& k, const JitterOptions& options, Eigen::LLT<MatX>* llt,
                          double floor) {
  if (!k.allFinite() || !(floor >= 0.0) || !std::isfinite(floor)) return -1.0;
  // The floor goes on first; the ladder's steps are relative to the diagonal
  // it raised, and are tried on top of it.
  MatX kf;
  if (floor > 0.0) {
    kf = k;
    kf.diagonal().array() += floor;
  }
  const MatX& base = floor > 0.0 ? kf : k;
  llt->compute(base);
  if (llt->info() == Eigen::Success) return floor;
  if (options.initial_relative <= 0.0 || k.rows() == 0) return -1.0;
  const double scale = std::max(base.diagonal().mean(), 1e-300);
  MatX kj;
  for (double rel = options.initial_relative; rel <= options.max_relative * (1 + 1e-12);
       rel *= 10.0) {
    const double jitter = rel * scale;
    // K + j I built afresh each time, exactly as a loader rebuilds it from the
    // recorded jitter, so factors (and variances) are bit-identical.
    kj = base;
    kj.diagonal().array() += jitter;
    llt->compute(kj);
    if (llt->info() != Eigen::Success) continue;
    if (floor == 0.0) return jitter;
    // On top of a floor the recorded jitter is the sum: refactor K with it in
    // one addition, as FactorWithJitter and a loader do.
    return FactorWithJitter(k, floor + jitter, llt) ? floor + jitter : -1.0;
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
