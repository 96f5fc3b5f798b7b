#pragma once
// Covariance functions of the GP core (paper eq. 8, 9, 11 and section 4.1.2).
//
// Every kernel here is a sum of at most three parts and a noise term:
//   k(x, x') = s_rbf exp(-g |x - x'|^2) + s_lin x^T x' + s_noise delta(i, j)
// where delta(i, j) is 1 for the same training index (paper eq. 8, 9, 11), so
// it appears on the diagonal of K(X, X) and never in a cross vector k(x*, X).
// Hyperparameters are held and optimised as natural logarithms (positivity);
// each log-hyperparameter drives exactly one of s_rbf, g, s_lin, s_noise,
// either directly (theta) or inversely (a precision such as alpha_4, gamma).
//
// Points are the rows of the matrices (N x q), as in the paper's X.

#include <cmath>
#include <string>
#include <vector>

#include "core/common/eigen_types.h"

namespace hgpt {

enum class KernelType {
  // Paper 4.1.2 (1) + eq. 11: theta0 x^T x' + delta / gamma.
  // Log-parameters: [ln theta0, ln gamma].
  kLinear,
  // Paper 4.1.2 (2) + eq. 11: theta0 exp(-theta1 |x-x'|^2) + delta / gamma.
  // Log-parameters: [ln theta0, ln theta1, ln gamma].
  kRbf,
  // Paper 4.1.2 (3) + eq. 11: theta0 x^T x' + theta1 exp(-theta2 |x-x'|^2)
  // + delta / gamma. Log-parameters: [ln theta0, ln theta1, ln theta2, ln gamma].
  kLinearRbf,
  // GPDM dynamics, paper eq. 8: a1 exp(-a2/2 |x-x'|^2) + a3 x^T x' + delta / a4.
  // Log-parameters: [ln a1, ln a2, ln a3, ln a4].
  kGpdmDynamics,
  // GPDM observation, paper eq. 9: b1 exp(-b2/2 |x-x'|^2) + delta / b3.
  // Log-parameters: [ln b1, ln b2, ln b3].
  kGpdmObservation,
};

// Stable name used in model files ("linear", "rbf", "linear_rbf",
// "gpdm_dynamics", "gpdm_observation").
std::string KernelTypeName(KernelType type);
// Inverse of KernelTypeName; returns false for an unknown name.
bool KernelTypeFromName(const std::string& name, KernelType* type);
// Number of log-hyperparameters of a kernel type.
int KernelNumParams(KernelType type);

class Kernel {
 public:
  // The part of k driven by one log-hyperparameter.
  enum class Part { kRbfScale, kRbfRate, kLinearScale, kNoise };

  // A kernel with the given log-hyperparameters; throws OptionsError when the
  // count does not match the type or a value is not finite.
  Kernel(KernelType type, const VecX& log_params);
  // A kernel with every hyperparameter 1 (all log-parameters 0).
  explicit Kernel(KernelType type);

  KernelType type() const { return type_; }
  int NumParams() const { return static_cast<int>(log_params_.size()); }
  const VecX& log_params() const { return log_params_; }
  // Replaces the log-hyperparameters (same count; finite).
  void SetLogParams(const VecX& log_params);
  // Name of log-parameter i, e.g. "ln_alpha1", "ln_gamma".
  std::string ParamName(int i) const;

  // The coefficients of the common form (see the file comment).
  double rbf_scale() const { return rbf_scale_; }
  double rbf_rate() const { return rbf_rate_; }
  double linear_scale() const { return linear_scale_; }
  double noise_variance() const { return noise_; }

  // k(a, b) without the delta term (a, b distinct points). Inline and
  // allocation-free: the particle filter calls it millions of times.
  template <typename DerivedA, typename DerivedB>
  double Eval(const Eigen::MatrixBase<DerivedA>& a, const Eigen::MatrixBase<DerivedB>& b) const {
    double k = 0.0;
    if (rbf_scale_ != 0.0) k += rbf_scale_ * std::exp(-rbf_rate_ * (a - b).squaredNorm());
    if (linear_scale_ != 0.0) k += linear_scale_ * a.dot(b);
    return k;
  }
  // k(a, a) + noise: the prior variance of a new noisy observation at a.
  template <typename Derived>
  double PriorVariance(const Eigen::MatrixBase<Derived>& a) const {
    return rbf_scale_ + linear_scale_ * a.squaredNorm() + noise_;
  }

  // K(X, X) including the noise on the diagonal (paper eq. 11).
  void Matrix(const MatX& x, MatX* k) const;
  // Cross matrix K(A, B), no noise: (K)_ij = k(a_i, b_j).
  void CrossMatrix(const MatX& a, const MatX& b, MatX* k) const;
  // Cross vector k(x*, X) (paper eq. 21, 22, 25), written into a preallocated
  // vector of size X.rows(); no allocation.
  void CrossVector(const Eigen::Ref<const VecX>& x_star, const MatX& x,
                   Eigen::Ref<VecX> k) const;

  // Jacobian of the cross vector with respect to x*: row i is dk(x*, x_i)/dx*.
  void CrossVectorInputJacobian(const Eigen::Ref<const VecX>& x_star, const MatX& x,
                                MatX* jacobian) const;
  // dK(X, X)/d ln(param i), N x N.
  void MatrixLogParamDerivative(const MatX& x, int i, MatX* dk) const;
  // Chain rule through K(X, X): given G = dL/dK (symmetric N x N), returns
  // dL/d ln(params) = sum_ij G_ij dK_ij / d ln(param).
  VecX LogParamGradient(const MatX& x, const MatX& g) const;
  // Chain rule through K(X, X) to the inputs: given symmetric G = dL/dK,
  // adds dL/dX (N x q) into *dx.
  void AddInputGradient(const MatX& x, const MatX& g, MatX* dx) const;

  // Chain rule through a cross matrix K(A, B) (no noise; docs/design.md:
  // Sparse approximation): given G = dL/dK (A.rows() x B.rows()), returns
  // dL/d ln(params); the noise parameter gets 0.
  VecX CrossLogParamGradient(const MatX& a, const MatX& b, const MatX& g) const;
  // The same to the inputs: adds dL/dA into *da and dL/dB into *db.
  void AddCrossInputGradient(const MatX& a, const MatX& b, const MatX& g, MatX* da,
                             MatX* db) const;
  // K(A, B) with its parts kept for CrossGradient: d2 = squared distances, e
  // = the RBF part (both empty without one). One exp per entry.
  void CrossMatrixParts(const MatX& a, const MatX& b, MatX* d2, MatX* e, MatX* k) const;
  // AddCrossInputGradient and CrossLogParamGradient at once from the parts of
  // CrossMatrixParts (no exp recomputed): adds into *da, *db and *dlog.
  void AddCrossGradient(const MatX& a, const MatX& b, const MatX& d2, const MatX& e, const MatX& g,
                        MatX* da, MatX* db, VecX* dlog) const;
  // d noise_variance() / d ln(params): nonzero only at the noise parameter.
  VecX NoiseLogParamGradient() const;

 private:
  void Update();

  KernelType type_;
  VecX log_params_;
  std::vector<Part> parts_;    // part driven by each log-parameter
  std::vector<double> signs_;  // +1: value = exp(p); -1: value = exp(-p)
  double rbf_scale_ = 0.0;
  double rbf_rate_ = 0.0;
  double linear_scale_ = 0.0;
  double noise_ = 0.0;
};

}  // namespace hgpt
