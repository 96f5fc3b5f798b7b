#include "core/gp/kernels.h"

#include "core/common/error.h"

namespace hgpt {
namespace {

struct ParamSpec {
  Kernel::Part part;
  double sign;    // +1: value = factor exp(p), -1: value = factor exp(-p)
  double factor;  // 0.5 for the a2/2, b2/2 rates of eq. 8, 9
  const char* name;
};

std::vector<ParamSpec> Specs(KernelType type) {
  using P = Kernel::Part;
  switch (type) {
    case KernelType::kLinear:
      return {{P::kLinearScale, 1, 1, "ln_theta0"}, {P::kNoise, -1, 1, "ln_gamma"}};
    case KernelType::kRbf:
      return {{P::kRbfScale, 1, 1, "ln_theta0"},
              {P::kRbfRate, 1, 1, "ln_theta1"},
              {P::kNoise, -1, 1, "ln_gamma"}};
    case KernelType::kLinearRbf:
      return {{P::kLinearScale, 1, 1, "ln_theta0"},
              {P::kRbfScale, 1, 1, "ln_theta1"},
              {P::kRbfRate, 1, 1, "ln_theta2"},
              {P::kNoise, -1, 1, "ln_gamma"}};
    case KernelType::kGpdmDynamics:
      return {{P::kRbfScale, 1, 1, "ln_alpha1"},
              {P::kRbfRate, 1, 0.5, "ln_alpha2"},
              {P::kLinearScale, 1, 1, "ln_alpha3"},
              {P::kNoise, -1, 1, "ln_alpha4"}};
    case KernelType::kGpdmObservation:
      return {{P::kRbfScale, 1, 1, "ln_beta1"},
              {P::kRbfRate, 1, 0.5, "ln_beta2"},
              {P::kNoise, -1, 1, "ln_beta3"}};
  }
  return {};
}

// Squared distances between the rows of a and b.
MatX SquaredDistances(const MatX& a, const MatX& b) {
  MatX d2(a.rows(), b.rows());
  for (Eigen::Index j = 0; j < b.rows(); ++j) {
    for (Eigen::Index i = 0; i < a.rows(); ++i) d2(i, j) = (a.row(i) - b.row(j)).squaredNorm();
  }
  return d2;
}

}  // namespace

std::string KernelTypeName(KernelType type) {
  switch (type) {
    case KernelType::kLinear: return "linear";
    case KernelType::kRbf: return "rbf";
    case KernelType::kLinearRbf: return "linear_rbf";
    case KernelType::kGpdmDynamics: return "gpdm_dynamics";
    case KernelType::kGpdmObservation: return "gpdm_observation";
  }
  return "unknown";
}

bool KernelTypeFromName(const std::string& name, KernelType* type) {
  for (KernelType t : {KernelType::kLinear, KernelType::kRbf, KernelType::kLinearRbf,
                       KernelType::kGpdmDynamics, KernelType::kGpdmObservation}) {
    if (KernelTypeName(t) == name) {
      *type = t;
      return true;
    }
  }
  return false;
}

int KernelNumParams(KernelType type) { return static_cast<int>(Specs(type).size()); }

Kernel::Kernel(KernelType type) : Kernel(type, VecX::Zero(KernelNumParams(type))) {}

Kernel::Kernel(KernelType type, const VecX& log_params) : type_(type) {
  for (const ParamSpec& s : Specs(type)) {
    parts_.push_back(s.part);
    signs_.push_back(s.sign);
  }
  SetLogParams(log_params);
}

void Kernel::SetLogParams(const VecX& log_params) {
  if (log_params.size() != static_cast<Eigen::Index>(parts_.size())) {
    throw OptionsError("kernel " + KernelTypeName(type_) + " needs " +
                       std::to_string(parts_.size()) + " log-parameters (got " +
                       std::to_string(log_params.size()) + ")");
  }
  if (!log_params.allFinite()) {
    throw OptionsError("kernel " + KernelTypeName(type_) + ": log-parameters must be finite");
  }
  log_params_ = log_params;
  Update();
}

std::string Kernel::ParamName(int i) const { return Specs(type_).at(i).name; }

void Kernel::Update() {
  rbf_scale_ = rbf_rate_ = linear_scale_ = noise_ = 0.0;
  const std::vector<ParamSpec> specs = Specs(type_);
  for (size_t i = 0; i < specs.size(); ++i) {
    const double v = specs[i].factor * std::exp(specs[i].sign * log_params_[i]);
    switch (specs[i].part) {
      case Part::kRbfScale: rbf_scale_ = v; break;
      case Part::kRbfRate: rbf_rate_ = v; break;
      case Part::kLinearScale: linear_scale_ = v; break;
      case Part::kNoise: noise_ = v; break;
    }
  }
}

void Kernel::CrossMatrix(const MatX& a, const MatX& b, MatX* k) const {
  k->setZero(a.rows(), b.rows());
  if (rbf_scale_ != 0.0) {
    *k = (rbf_scale_ * (-rbf_rate_ * SquaredDistances(a, b)).array().exp()).matrix();
  }
  if (linear_scale_ != 0.0) k->noalias() += linear_scale_ * a * b.transpose();
}

void Kernel::Matrix(const MatX& x, MatX* k) const {
  CrossMatrix(x, x, k);
  k->diagonal().array() += noise_;
}

void Kernel::CrossVector(const Eigen::Ref<const VecX>& x_star, const MatX& x,
                         Eigen::Ref<VecX> k) const {
  for (Eigen::Index i = 0; i < x.rows(); ++i) k[i] = Eval(x_star, x.row(i).transpose());
}

void Kernel::CrossVectorInputJacobian(const Eigen::Ref<const VecX>& x_star, const MatX& x,
                                      MatX* jacobian) const {
  jacobian->setZero(x.rows(), x.cols());
  for (Eigen::Index i = 0; i < x.rows(); ++i) {
    if (rbf_scale_ != 0.0) {
      const VecX diff = x_star - x.row(i).transpose();
      const double e = rbf_scale_ * std::exp(-rbf_rate_ * diff.squaredNorm());
      jacobian->row(i) += (-2.0 * rbf_rate_ * e) * diff.transpose();
    }
    if (linear_scale_ != 0.0) jacobian->row(i) += linear_scale_ * x.row(i);
  }
}

void Kernel::MatrixLogParamDerivative(const MatX& x, int i, MatX* dk) const {
  const Eigen::Index n = x.rows();
  const double sign = signs_.at(i);
  switch (parts_.at(i)) {
    case Part::kRbfScale:
      *dk = (sign * rbf_scale_ * (-rbf_rate_ * SquaredDistances(x, x)).array().exp()).matrix();
      break;
    case Part::kRbfRate: {
      const MatX d2 = SquaredDistances(x, x);
      *dk = (-sign * rbf_rate_ * rbf_scale_ * d2.array() * (-rbf_rate_ * d2.array()).exp())
                .matrix();
      break;
    }
    case Part::kLinearScale:
      *dk = sign * linear_scale_ * x * x.transpose();
      break;
    case Part::kNoise:
      *dk = sign * noise_ * MatX::Identity(n, n);
      break;
  }
}

VecX Kernel::LogParamGradient(const MatX& x, const MatX& g) const {
  VecX grad = VecX::Zero(NumParams());
  MatX d2, e;
  if (rbf_scale_ != 0.0) {
    d2 = SquaredDistances(x, x);
    e = (rbf_scale_ * (-rbf_rate_ * d2).array().exp()).matrix();  // RBF part of K
  }
  for (int i = 0; i < NumParams(); ++i) {
    switch (parts_[i]) {
      case Part::kRbfScale: grad[i] = signs_[i] * (g.array() * e.array()).sum(); break;
      case Part::kRbfRate:
        grad[i] = -signs_[i] * rbf_rate_ * (g.array() * e.array() * d2.array()).sum();
        break;
      case Part::kLinearScale:
        // sum_ij G_ij x_i^T x_j = tr(X^T G X)
        grad[i] = signs_[i] * linear_scale_ * (x.transpose() * g * x).trace();
        break;
      case Part::kNoise: grad[i] = signs_[i] * noise_ * g.trace(); break;
    }
  }
  return grad;
}

void Kernel::AddInputGradient(const MatX& x, const MatX& g, MatX* dx) const {
  // dL/dx_n = sum_j 2 G_nj dk(x_n, x_j)/dx_n for symmetric G (the diagonal
  // term of the linear part gives the same 2 G_nn s x_n).
  if (rbf_scale_ != 0.0) {
    const MatX m = (g.array() * (rbf_scale_ * (-rbf_rate_ * SquaredDistances(x, x)).array().exp()))
                       .matrix();
    const VecX row_sums = m.rowwise().sum();
    dx->noalias() += (-4.0 * rbf_rate_) * (row_sums.asDiagonal() * x - m * x);
  }
  if (linear_scale_ != 0.0) dx->noalias() += (2.0 * linear_scale_) * (g * x);
}

VecX Kernel::CrossLogParamGradient(const MatX& a, const MatX& b, const MatX& g) const {
  VecX grad = VecX::Zero(NumParams());
  MatX d2, e;
  if (rbf_scale_ != 0.0) {
    d2 = SquaredDistances(a, b);
    e = (rbf_scale_ * (-rbf_rate_ * d2).array().exp()).matrix();
  }
  for (int i = 0; i < NumParams(); ++i) {
    switch (parts_[i]) {
      case Part::kRbfScale: grad[i] = signs_[i] * (g.array() * e.array()).sum(); break;
      case Part::kRbfRate:
        grad[i] = -signs_[i] * rbf_rate_ * (g.array() * e.array() * d2.array()).sum();
        break;
      case Part::kLinearScale:
        // sum_ij G_ij a_i^T b_j = tr(A^T G B)
        grad[i] = signs_[i] * linear_scale_ * (a.transpose() * g * b).trace();
        break;
      case Part::kNoise: grad[i] = 0.0; break;
    }
  }
  return grad;
}

void Kernel::AddCrossInputGradient(const MatX& a, const MatX& b, const MatX& g, MatX* da,
                                   MatX* db) const {
  // K_ij = s exp(-r |a_i - b_j|^2) + l a_i^T b_j, so with M = G o E:
  // dL/da_i = -2r sum_j M_ij (a_i - b_j) + l sum_j G_ij b_j, and for b_j the
  // same with the signs of the difference swapped.
  if (rbf_scale_ != 0.0) {
    const MatX m = (g.array() * (rbf_scale_ * (-rbf_rate_ * SquaredDistances(a, b)).array().exp()))
                       .matrix();
    const VecX row_sums = m.rowwise().sum();
    const VecX col_sums = m.colwise().sum().transpose();
    da->noalias() += (-2.0 * rbf_rate_) * (row_sums.asDiagonal() * a - m * b);
    db->noalias() += (-2.0 * rbf_rate_) * (col_sums.asDiagonal() * b - m.transpose() * a);
  }
  if (linear_scale_ != 0.0) {
    da->noalias() += linear_scale_ * (g * b);
    db->noalias() += linear_scale_ * (g.transpose() * a);
  }
}

void Kernel::CrossMatrixParts(const MatX& a, const MatX& b, MatX* d2, MatX* e, MatX* k) const {
  k->setZero(a.rows(), b.rows());
  if (rbf_scale_ != 0.0) {
    *d2 = SquaredDistances(a, b);
    *e = (rbf_scale_ * (-rbf_rate_ * d2->array()).exp()).matrix();
    *k = *e;
  } else {
    d2->resize(0, 0);
    e->resize(0, 0);
  }
  if (linear_scale_ != 0.0) k->noalias() += linear_scale_ * a * b.transpose();
}

void Kernel::AddCrossGradient(const MatX& a, const MatX& b, const MatX& d2, const MatX& e,
                              const MatX& g, MatX* da, MatX* db, VecX* dlog) const {
  MatX m;
  if (rbf_scale_ != 0.0) {
    m = (g.array() * e.array()).matrix();
    const VecX row_sums = m.rowwise().sum();
    const VecX col_sums = m.colwise().sum().transpose();
    da->noalias() += (-2.0 * rbf_rate_) * (row_sums.asDiagonal() * a - m * b);
    db->noalias() += (-2.0 * rbf_rate_) * (col_sums.asDiagonal() * b - m.transpose() * a);
  }
  MatX gb;
  if (linear_scale_ != 0.0) {
    gb = g * b;
    da->noalias() += linear_scale_ * gb;
    db->noalias() += linear_scale_ * (g.transpose() * a);
  }
  for (int i = 0; i < NumParams(); ++i) {
    switch (parts_[i]) {
      case Part::kRbfScale: (*dlog)[i] += signs_[i] * m.sum(); break;
      case Part::kRbfRate: (*dlog)[i] += -signs_[i] * rbf_rate_ * (m.array() * d2.array()).sum(); break;
      case Part::kLinearScale: (*dlog)[i] += signs_[i] * linear_scale_ * (a.array() * gb.array()).sum(); break;
      case Part::kNoise: break;
    }
  }
}

VecX Kernel::NoiseLogParamGradient() const {
  VecX grad = VecX::Zero(NumParams());
  for (int i = 0; i < NumParams(); ++i) {
    if (parts_[i] == Part::kNoise) grad[i] = signs_[i] * noise_;
  }
  return grad;
}

}  // namespace hgpt
