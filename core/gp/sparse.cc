#include "core/gp/sparse.h"

#include <cmath>
#include <stdexcept>

namespace hgpt {

// Numerically, everything goes through V = L^-1 K_uf (L L^T = K_uu + j I)
// and A' = s2 I + V V^T = L^-1 A L^-T, as in stable GP codes: A itself would
// square the condition of K_uu, which is poor when inducing points of
// repeated cycles nearly coincide (measured: every line search failed on 16
// CMU trials before this form). In these terms ln|A| - ln|K_uu| = ln|A'|,
// tr(A^-1 K_uu) = tr(A'^-1), A^-1 = L^-T A'^-1 L^-1, K_uu^-1 = L^-T L^-1.
bool DtcEvaluate(const MatX& k_uf, const MatX& k_uu, double noise, const MatX& t,
                 const JitterOptions& jitter, bool gradient, DtcTerms* out, double uu_floor) {
  const Eigen::Index m = k_uf.rows();
  const Eigen::Index n = k_uf.cols();
  const double p = static_cast<double>(t.cols());
  if (!(noise > 0.0) || !std::isfinite(noise)) return false;
  Eigen::LLT<MatX> llt_uu;
  const double j = CholeskyWithJitter(k_uu, jitter, &llt_uu, uu_floor);
  if (j < 0.0) return false;
  out->jitter = j;
  const auto l = llt_uu.matrixL();
  const MatX v = l.solve(k_uf);  // M x N
  MatX a = v * v.transpose();
  a.diagonal().array() += noise;
  const Eigen::LLT<MatX> llt_a(a);
  if (llt_a.info() != Eigen::Success) return false;

  // ln|Q| = (N - M) ln s2 + ln|A'| (matrix determinant lemma).
  const double log_det_q = static_cast<double>(n - m) * std::log(noise) + LogDetFromFactor(llt_a);
  // Q^-1 T = (T - V^T A'^-1 V T) / s2 (Woodbury).
  const MatX vt = v * t;                 // M x P
  const MatX a_vt = llt_a.solve(vt);     // A'^-1 V T
  out->q_inv_t = t;
  out->q_inv_t.noalias() -= v.transpose() * a_vt;
  out->q_inv_t /= noise;
  out->t_q_inv_t = (t.array() * out->q_inv_t.array()).colwise().sum().transpose();
  out->value = 0.5 * p * log_det_q + 0.5 * out->t_q_inv_t.sum();
  if (!std::isfinite(out->value)) return false;
  if (!gradient) return true;

  // With G = dL/dQ = 1/2 (P Q^-1 - B B^T), B = Q^-1 T, E = K_uu^-1 K_uf B:
  //   dL/dK_uf = P A^-1 K_uf - E B^T          = L^-T (P A'^-1 V - (V B) B^T)
  //   dL/dK_uu = -1/2 (P (K_uu^-1 - s2 A^-1) - E E^T)
  //            = -1/2 L^-T (P (I - s2 A'^-1) - (V B)(V B)^T) L^-1
  //   dL/ds2   = 1/2 (P ((N - M)/s2 + tr(A'^-1)) - |B|^2)
  // (docs/design.md: Sparse approximation); no N x N matrix is formed.
  const MatX& b = out->q_inv_t;
  const MatX vb = v * b;  // M x P
  MatX inner = llt_a.solve(v);
  inner *= p;
  inner.noalias() -= vb * b.transpose();
  out->d_kuf = l.transpose().solve(inner);
  const MatX a_inv = InverseFromFactor(llt_a);
  MatX core = -noise * a_inv;
  core.diagonal().array() += 1.0;
  core *= p;
  core.noalias() -= vb * vb.transpose();
  // L^-T core L^-1, symmetrised against rounding.
  const MatX half = l.transpose().solve(core);               // L^-T core
  MatX d_kuu = l.transpose().solve(half.transpose());        // L^-T (L^-T core)^T = L^-T core^T L^-1
  out->d_kuu = -0.25 * (d_kuu + d_kuu.transpose());
  out->d_noise = 0.5 * (p * (static_cast<double>(n - m) / noise + a_inv.trace()) - b.squaredNorm());
  return true;
}

MatX DtcMeanWeights(const MatX& k_uf, const MatX& k_uu, double noise, double jitter_uu,
                    const MatX& t) {
  MatX k = k_uu;
  k.diagonal().array() += jitter_uu;
  const Eigen::LLT<MatX> llt_uu(k);
  if (llt_uu.info() != Eigen::Success) throw std::runtime_error("sparse GP: K_uu is not positive definite");
  const MatX v = llt_uu.matrixL().solve(k_uf);
  MatX a = v * v.transpose();
  a.diagonal().array() += noise;
  const Eigen::LLT<MatX> llt_a(a);
  if (llt_a.info() != Eigen::Success) {
    throw std::runtime_error("sparse GP: s2 I + V V^T is not positive definite");
  }
  // A^-1 K_uf T = L^-T A'^-1 V T.
  return llt_uu.matrixU().solve(llt_a.solve(v * t));
}

// The factors: k_uu of K_uu + j I and `a` of A' = s2 I + V V^T (see above).
bool DtcPrepareVariance(const MatX& k_uf, const MatX& k_uu, double noise, double jitter_uu,
                        DtcVarianceFactors* out) {
  MatX k = k_uu;
  k.diagonal().array() += jitter_uu;
  out->k_uu.compute(k);
  if (out->k_uu.info() != Eigen::Success) return false;
  const MatX v = out->k_uu.matrixL().solve(k_uf);
  MatX a = v * v.transpose();
  a.diagonal().array() += noise;
  out->a.compute(a);
  if (out->a.info() != Eigen::Success) return false;
  out->noise = noise;
  return true;
}

double DtcVarianceCorrection(const DtcVarianceFactors& f, const Eigen::Ref<const VecX>& k_u,
                             VecX* workspace) {
  // -k^T K_uu^-1 k + s2 k^T A^-1 k = -|L^-1 k|^2 + s2 |L_A'^-1 L^-1 k|^2.
  *workspace = k_u;
  f.k_uu.matrixL().solveInPlace(*workspace);
  const double q = workspace->squaredNorm();
  f.a.matrixL().solveInPlace(*workspace);
  return -q + f.noise * workspace->squaredNorm();
}

std::vector<int> EvenlySpacedIndices(int n, int m) {
  std::vector<int> idx;
  if (n <= 0 || m <= 0) return idx;
  if (m >= n) {
    for (int i = 0; i < n; ++i) idx.push_back(i);
    return idx;
  }
  for (int k = 0; k < m; ++k) {
    idx.push_back(static_cast<int>(((2.0 * k + 1.0) * n) / (2.0 * m)));
  }
  return idx;
}

}  // namespace hgpt
