#include "core/gp/gpdm.h"
#include "core/common/check_option.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include "core/common/error.h"
#include "core/gp/pca.h"
#include "core/gp/random.h"

namespace hgpt {
namespace {

constexpr int kNumAlpha = 4;
constexpr int kNumBeta = 3;

bool Positive(double v) { return v > 0.0 && std::isfinite(v); }

MatX GatherRows(const MatX& m, const std::vector<int>& rows) {
  MatX out(static_cast<Eigen::Index>(rows.size()), m.cols());
  for (size_t i = 0; i < rows.size(); ++i) out.row(static_cast<Eigen::Index>(i)) = m.row(rows[i]);
  return out;
}

void TransitionIndex(const std::vector<int>& lengths, std::vector<int>* in,
                     std::vector<int>* out, std::vector<int>* first) {
  in->clear();
  out->clear();
  if (first) first->clear();
  int start = 0;
  for (int len : lengths) {
    if (first) first->push_back(start);
    for (int n = 1; n < len; ++n) {
      in->push_back(start + n - 1);
      out->push_back(start + n);
    }
    start += len;
  }
}

}  // namespace

bool GpdmOptions::Check(std::string* error) const {
  const OptionFailure fail(error);
  if (latent_dim < 1) return fail("latent_dim must be >= 1 (got " + std::to_string(latent_dim) + ")");
  if (!(constant_column_tolerance >= 0.0)) {
    return fail("constant_column_tolerance must be >= 0 (got " +
                std::to_string(constant_column_tolerance) + ")");
  }
  const double inits[] = {init_alpha1, init_alpha2, init_alpha3, init_alpha4,
                          init_beta1,  init_beta2,  init_beta3};
  const char* names[] = {"init_alpha1", "init_alpha2", "init_alpha3", "init_alpha4",
                         "init_beta1",  "init_beta2",  "init_beta3"};
  for (int i = 0; i < 7; ++i) {
    if (!Positive(inits[i])) {
      return fail(std::string(names[i]) + " must be > 0 (got " + std::to_string(inits[i]) + ")");
    }
  }
  if (std::isnan(max_log_alpha4) || std::isnan(max_log_beta3))
    return fail("max_log_alpha4 and max_log_beta3 must be numbers (+inf: no bound)");
  if (std::isnan(max_log_inverse_width) || std::isnan(min_log_variance))
    return fail("max_log_inverse_width and min_log_variance must be numbers (+-inf: no bound)");
  if (inducing_points < 0)
    return fail("inducing_points must be >= 0 (got " + std::to_string(inducing_points) + ")");
  if (!(init_noise >= 0.0) || !std::isfinite(init_noise)) {
    return fail("init_noise must be finite and >= 0 (got " + std::to_string(init_noise) + ")");
  }
  std::string sub;
  if (!minimize.Check(&sub)) return fail("minimize." + sub);
  if (!jitter.Check(&sub)) return fail("jitter." + sub);
  return true;
}

// ---------------------------------------------------------------------------
// Objective

GpdmObjective::GpdmObjective(const MatX& y, const std::vector<int>& sequence_lengths,
                             int latent_dim, double dynamics_weight, const JitterOptions& jitter,
                             std::vector<int> inducing_y, std::vector<int> inducing_x)
    : y_(y),
      q_(latent_dim),
      dynamics_weight_(dynamics_weight),
      jitter_(jitter),
      inducing_y_(std::move(inducing_y)),
      inducing_x_(std::move(inducing_x)) {
  int total = 0;
  for (int len : sequence_lengths) {
    if (len < 2) throw std::invalid_argument("GpdmObjective: every sequence needs >= 2 frames");
    total += len;
  }
  if (total != y.rows()) {
    throw std::invalid_argument("GpdmObjective: sequence lengths sum to " + std::to_string(total) +
                                " but the data have " + std::to_string(y.rows()) + " rows");
  }
  TransitionIndex(sequence_lengths, &in_index_, &out_index_, &first_index_);
  for (const std::vector<int>* idx : {&inducing_y_, &inducing_x_}) {
    for (size_t i = 0; i < idx->size(); ++i) {
      if ((*idx)[i] < 0 || (*idx)[i] >= total || (i > 0 && (*idx)[i] <= (*idx)[i - 1]))
        throw std::invalid_argument("GpdmObjective: inducing rows must be strictly increasing rows of X");
    }
  }
  if (inducing_y_.empty() != inducing_x_.empty())
    throw std::invalid_argument("GpdmObjective: give inducing rows for both mappings or neither");
}

int GpdmObjective::NumParams() const {
  return NumFrames() * q_ + kNumAlpha + kNumBeta + DataDim();
}

VecX GpdmObjective::Pack(const MatX& x, const VecX& log_alpha, const VecX& log_beta,
                         const VecX& log_w) const {
  VecX p(NumParams());
  const Eigen::Index nx = x.size();
  p.head(nx) = Eigen::Map<const VecX>(x.data(), nx);
  p.segment(nx, kNumAlpha) = log_alpha;
  p.segment(nx + kNumAlpha, kNumBeta) = log_beta;
  p.tail(DataDim()) = log_w;
  return p;
}

void GpdmObjective::Unpack(const VecX& p, MatX* x, VecX* log_alpha, VecX* log_beta,
                           VecX* log_w) const {
  const Eigen::Index nx = static_cast<Eigen::Index>(NumFrames()) * q_;
  *x = Eigen::Map<const MatX>(p.data(), NumFrames(), q_);
  *log_alpha = p.segment(nx, kNumAlpha);
  *log_beta = p.segment(nx + kNumAlpha, kNumBeta);
  *log_w = p.tail(DataDim());
}

double GpdmObjective::Evaluate(const VecX& p, VecX* grad) const {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const Eigen::Index n = NumFrames();
  const double d = DataDim();
  const double q = q_;
  const double lambda = dynamics_weight_;
  MatX x;
  VecX log_alpha, log_beta, log_w;
  Unpack(p, &x, &log_alpha, &log_beta, &log_w);
  const auto fail = [&] {
    if (grad) grad->setZero(NumParams());
    return kInf;
  };
  if (!p.allFinite()) return fail();
  const Kernel kx(KernelType::kGpdmDynamics, log_alpha);
  const Kernel ky(KernelType::kGpdmObservation, log_beta);
  const VecX w2 = (2.0 * log_w).array().exp();
  const MatX x_in = GatherRows(x, in_index_);
  const MatX x_out = GatherRows(x, out_index_);
  const bool sparse = !inducing_y_.empty();
  // Sparse only: the floor under each K_uu (docs/design.md: Sparse
  // approximation, A floor under K_uu).
  const double floor_y = jitter_.inducing_relative * ky.rbf_scale();
  const double floor_x = jitter_.inducing_relative * kx.rbf_scale();

  // Observation: D/2 ln|K_Y| + 1/2 tr(K_Y^-1 Y W^2 Y^T) - N ln|W| (sparse:
  // K_Y replaced by the DTC covariance Q_Y).
  // Dynamics: lambda (q/2 ln|K_X| + 1/2 tr(K_X^-1 X_out X_out^T)).
  double value = 0.0;
  VecX s;  // w_d^2 y_d^T K_Y^-1 y_d
  Eigen::LLT<MatX> llt_y, llt_x;
  MatX z_y, z_x;  // exact: K_Y^-1 Y, K_X^-1 X_out; sparse: Q_X^-1 X_out in z_x
  DtcTerms dtc_y, dtc_x;
  MatX xu_y, xu_x;
  // Sparse: kernel parts kept for the gradient (Kernel::CrossMatrixParts).
  MatX d2f_y, ef_y, d2u_y, eu_y, d2f_x, ef_x, d2u_x, eu_x;
  if (!sparse) {
    MatX k_y;
    ky.Matrix(x, &k_y);
    if (CholeskyWithJitter(k_y, jitter_, &llt_y) < 0.0) return fail();
    z_y = llt_y.solve(y_);
    s = (w2.array() * (y_.array() * z_y.array()).colwise().sum().transpose()).matrix();
    value += 0.5 * d * LogDetFromFactor(llt_y) + 0.5 * s.sum();
    MatX k_x;
    kx.Matrix(x_in, &k_x);
    if (CholeskyWithJitter(k_x, jitter_, &llt_x) < 0.0) return fail();
    z_x = llt_x.solve(x_out);
    value += lambda * (0.5 * q * LogDetFromFactor(llt_x) + 0.5 * (x_out.array() * z_x.array()).sum());
  } else {
    xu_y = GatherRows(x, inducing_y_);
    MatX kuf, kuu;
    ky.CrossMatrixParts(xu_y, x, &d2f_y, &ef_y, &kuf);
    ky.CrossMatrixParts(xu_y, xu_y, &d2u_y, &eu_y, &kuu);
    const MatX t = y_ * w2.array().sqrt().matrix().asDiagonal();  // Y W
    if (!DtcEvaluate(kuf, kuu, ky.noise_variance(), t, jitter_, grad != nullptr, &dtc_y, floor_y)) return fail();
    s = dtc_y.t_q_inv_t;
    value += dtc_y.value;
    xu_x = GatherRows(x, inducing_x_);
    kx.CrossMatrixParts(xu_x, x_in, &d2f_x, &ef_x, &kuf);
    kx.CrossMatrixParts(xu_x, xu_x, &d2u_x, &eu_x, &kuu);
    if (!DtcEvaluate(kuf, kuu, kx.noise_variance(), x_out, jitter_, grad != nullptr, &dtc_x, floor_x)) return fail();
    value += lambda * dtc_x.value;
  }
  value -= static_cast<double>(n) * log_w.sum();

  // Priors: 1/2 x_1^T x_1 per sequence, sum ln alpha_i + sum ln beta_i.
  for (int f : first_index_) value += 0.5 * x.row(f).squaredNorm();
  value += log_alpha.sum() + log_beta.sum();
  // Soft box on the noise precisions (docs/design.md: Convergence).
  const double box_weight = static_cast<double>(n) * d;
  // Excess of each log hyperparameter beyond its bounds (0 inside):
  // alpha = (RBF variance, inverse width, linear variance, noise precision),
  // beta = (RBF variance, inverse width, noise precision).
  const auto excess = [](double v, double lo, double hi) { return v > hi ? v - hi : (v < lo ? v - lo : 0.0); };
  const double free_lo = -std::numeric_limits<double>::infinity();
  const double free_hi = std::numeric_limits<double>::infinity();
  VecX out_alpha(kNumAlpha), out_beta(kNumBeta);
  out_alpha << excess(log_alpha[0], min_log_variance_, free_hi), excess(log_alpha[1], free_lo, max_log_inverse_width_),
      excess(log_alpha[2], min_log_variance_, free_hi), excess(log_alpha[3], free_lo, max_log_alpha4_);
  out_beta << excess(log_beta[0], min_log_variance_, free_hi), excess(log_beta[1], free_lo, max_log_inverse_width_),
      excess(log_beta[2], free_lo, max_log_beta3_);
  value += 0.5 * box_weight * (out_alpha.squaredNorm() + out_beta.squaredNorm());

  if (!std::isfinite(value)) return fail();
  if (!grad) return value;

  MatX dx = MatX::Zero(n, q_);
  MatX dx_in = MatX::Zero(x_in.rows(), q_);
  VecX g_alpha, g_beta;
  if (!sparse) {
    // dL/dK_Y = 1/2 (D K_Y^-1 - K_Y^-1 Y W^2 Y^T K_Y^-1).
    MatX g_y = InverseFromFactor(llt_y);
    g_y *= 0.5 * d;
    g_y.noalias() -= 0.5 * z_y * w2.asDiagonal() * z_y.transpose();
    // dL/dK_X = lambda/2 (q K_X^-1 - K_X^-1 X_out X_out^T K_X^-1).
    MatX g_x = InverseFromFactor(llt_x);
    g_x *= 0.5 * lambda * q;
    g_x.noalias() -= 0.5 * lambda * z_x * z_x.transpose();
    ky.AddInputGradient(x, g_y, &dx);
    kx.AddInputGradient(x_in, g_x, &dx_in);
    g_alpha = kx.LogParamGradient(x_in, g_x);
    g_beta = ky.LogParamGradient(x, g_y);
  } else {
    // Chain rule through K_uf = k(X_u, X) and K_uu = k(X_u, X_u), X_u rows of X.
    MatX dxu = MatX::Zero(xu_y.rows(), q_);
    g_beta = dtc_y.d_noise * ky.NoiseLogParamGradient();
    ky.AddCrossGradient(xu_y, x, d2f_y, ef_y, dtc_y.d_kuf, &dxu, &dx, &g_beta);
    ky.AddCrossGradient(xu_y, xu_y, d2u_y, eu_y, dtc_y.d_kuu, &dxu, &dxu, &g_beta);
    for (size_t i = 0; i < inducing_y_.size(); ++i) dx.row(inducing_y_[i]) += dxu.row(static_cast<Eigen::Index>(i));
    const MatX g_kuf = lambda * dtc_x.d_kuf;
    const MatX g_kuu = lambda * dtc_x.d_kuu;
    dxu = MatX::Zero(xu_x.rows(), q_);
    g_alpha = (lambda * dtc_x.d_noise) * kx.NoiseLogParamGradient();
    kx.AddCrossGradient(xu_x, x_in, d2f_x, ef_x, g_kuf, &dxu, &dx_in, &g_alpha);
    kx.AddCrossGradient(xu_x, xu_x, d2u_x, eu_x, g_kuu, &dxu, &dxu, &g_alpha);
    // The floor under K_uu is inducing_relative times the RBF variance (ln a1,
    // ln b1: parameter 0 of both kernels), so it adds tr(dL/dK_uu) floor.
    g_alpha[0] += g_kuu.trace() * jitter_.inducing_relative * kx.rbf_scale();
    g_beta[0] += dtc_y.d_kuu.trace() * jitter_.inducing_relative * ky.rbf_scale();
    for (size_t i = 0; i < inducing_x_.size(); ++i) dx.row(inducing_x_[i]) += dxu.row(static_cast<Eigen::Index>(i));
    z_x = dtc_x.q_inv_t;
  }
  for (size_t i = 0; i < in_index_.size(); ++i) {
    const Eigen::Index r = static_cast<Eigen::Index>(i);
    dx.row(in_index_[i]) += dx_in.row(r);
    dx.row(out_index_[i]) += lambda * z_x.row(r);  // d/dX_out of the trace term
  }
  for (int f : first_index_) dx.row(f) += x.row(f);

  g_alpha += VecX::Ones(kNumAlpha);
  g_beta += VecX::Ones(kNumBeta);
  g_alpha += box_weight * out_alpha;
  g_beta += box_weight * out_beta;
  const VecX g_w = s - VecX::Constant(DataDim(), double(n));
  *grad = Pack(dx, g_alpha, g_beta, g_w);
  return value;
}

// ---------------------------------------------------------------------------
// Model

void GpdmModel::BuildIndex() {
  sequence_starts_.clear();
  int start = 0;
  for (int len : sequence_lengths_) {
    sequence_starts_.push_back(start);
    start += len;
  }
  TransitionIndex(sequence_lengths_, &in_index_, &out_index_, nullptr);
  latent_t_ = latent_.transpose();
  x_in_t_ = GatherRows(latent_, in_index_).transpose();
  constant_columns_.clear();
  std::vector<bool> kept(static_cast<size_t>(data_mean_.size()), false);
  for (int c : kept_columns_) kept.at(static_cast<size_t>(c)) = true;
  for (size_t c = 0; c < kept.size(); ++c) {
    if (!kept[c]) constant_columns_.push_back(static_cast<int>(c));
  }
  a_x_t_ = a_x_.transpose();
  a_y_t_ = a_y_.transpose();
  if (inducing_y_.empty()) {
    dyn_support_t_ = x_in_t_;
    obs_support_t_ = latent_t_;
  } else {
    dyn_support_t_ = GatherRows(latent_, inducing_x_).transpose();
    obs_support_t_ = GatherRows(latent_, inducing_y_).transpose();
  }
}

GpdmModel::GpdmModel(const MatX& latent, const std::vector<int>& sequence_lengths,
                     const Kernel& dynamics, const Kernel& observation, const VecX& log_w,
                     const VecX& data_mean, const std::vector<int>& kept_columns,
                     const MatX& y_centred, const JitterOptions& jitter,
                     const std::vector<int>& inducing_x, const std::vector<int>& inducing_y)
    : latent_(latent),
      sequence_lengths_(sequence_lengths),
      dynamics_(dynamics),
      observation_(observation),
      log_w_(log_w),
      data_mean_(data_mean),
      kept_columns_(kept_columns),
      inducing_x_(inducing_x),
      inducing_y_(inducing_y) {
  if (y_centred.rows() != latent.rows() ||
      y_centred.cols() != static_cast<Eigen::Index>(kept_columns.size()) ||
      log_w.size() != y_centred.cols()) {
    throw std::invalid_argument("GpdmModel: inconsistent latent / data / W sizes");
  }
  std::vector<int> in, out;
  TransitionIndex(sequence_lengths_, &in, &out, nullptr);
  const MatX x_in = GatherRows(latent_, in);
  const MatX x_out = GatherRows(latent_, out);
  if (inducing_x_.empty() != inducing_y_.empty())
    throw std::invalid_argument("GpdmModel: give inducing rows for both mappings or neither");
  if (!inducing_y_.empty()) {
    // DTC (docs/design.md: Sparse approximation): A = (s2 K_uu + K_uf K_fu)^-1 K_uf T.
    for (int r : inducing_x_)
      if (r < 0 || r >= latent.rows()) throw std::invalid_argument("GpdmModel: inducing row out of range");
    for (int r : inducing_y_)
      if (r < 0 || r >= latent.rows()) throw std::invalid_argument("GpdmModel: inducing row out of range");
    const MatX xu_x = GatherRows(latent_, inducing_x_);
    const MatX xu_y = GatherRows(latent_, inducing_y_);
    MatX kuf, kuu;
    Eigen::LLT<MatX> llt;
    dynamics_.CrossMatrix(xu_x, x_in, &kuf);
    dynamics_.CrossMatrix(xu_x, xu_x, &kuu);
    jitter_x_ = CholeskyWithJitter(kuu, jitter, &llt, jitter.inducing_relative * dynamics_.rbf_scale());
    if (jitter_x_ < 0.0) throw std::runtime_error("GpdmModel: K_uu of the dynamics is not positive definite");
    a_x_ = DtcMeanWeights(kuf, kuu, dynamics_.noise_variance(), jitter_x_, x_out);
    auto fx = std::make_shared<DtcVarianceFactors>();
    if (!DtcPrepareVariance(kuf, kuu, dynamics_.noise_variance(), jitter_x_, fx.get()))
      throw std::runtime_error("GpdmModel: the dynamics DTC factors failed");
    observation_.CrossMatrix(xu_y, latent_, &kuf);
    observation_.CrossMatrix(xu_y, xu_y, &kuu);
    jitter_y_ = CholeskyWithJitter(kuu, jitter, &llt, jitter.inducing_relative * observation_.rbf_scale());
    if (jitter_y_ < 0.0) throw std::runtime_error("GpdmModel: K_uu of the observation is not positive definite");
    a_y_ = DtcMeanWeights(kuf, kuu, observation_.noise_variance(), jitter_y_, y_centred);
    auto fy = std::make_shared<DtcVarianceFactors>();
    if (!DtcPrepareVariance(kuf, kuu, observation_.noise_variance(), jitter_y_, fy.get()))
      throw std::runtime_error("GpdmModel: the observation DTC factors failed");
    sparse_x_ = std::move(fx);
    sparse_y_ = std::move(fy);
    BuildIndex();
    return;
  }
  MatX k;
  auto llt_x = std::make_shared<Eigen::LLT<MatX>>();
  dynamics_.Matrix(x_in, &k);
  jitter_x_ = CholeskyWithJitter(k, jitter, llt_x.get());
  if (jitter_x_ < 0.0) throw std::runtime_error("GpdmModel: K_X is not positive definite");
  auto llt_y = std::make_shared<Eigen::LLT<MatX>>();
  observation_.Matrix(latent_, &k);
  jitter_y_ = CholeskyWithJitter(k, jitter, llt_y.get());
  if (jitter_y_ < 0.0) throw std::runtime_error("GpdmModel: K_Y is not positive definite");
  a_x_ = llt_x->solve(x_out);      // A_X = K_X^-1 X_out (eq. 21)
  a_y_ = llt_y->solve(y_centred);  // A_Y = K_Y^-1 Y (eq. 22)
  factor_x_ = std::move(llt_x);
  factor_y_ = std::move(llt_y);
  BuildIndex();
}

GpdmModel GpdmModel::FromParts(const MatX& latent, const std::vector<int>& sequence_lengths,
                               const Kernel& dynamics, const Kernel& observation,
                               const VecX& log_w, const VecX& data_mean,
                               const std::vector<int>& kept_columns, const MatX& a_x,
                               const MatX& a_y, double jitter_x, double jitter_y,
                               const std::vector<int>& inducing_x,
                               const std::vector<int>& inducing_y) {
  GpdmModel m;
  m.inducing_x_ = inducing_x;
  m.inducing_y_ = inducing_y;
  m.latent_ = latent;
  m.sequence_lengths_ = sequence_lengths;
  m.dynamics_ = dynamics;
  m.observation_ = observation;
  m.log_w_ = log_w;
  m.data_mean_ = data_mean;
  m.kept_columns_ = kept_columns;
  m.a_x_ = a_x;
  m.a_y_ = a_y;
  m.jitter_x_ = jitter_x;
  m.jitter_y_ = jitter_y;
  m.BuildIndex();
  return m;
}

LatentPoint GpdmModel::TrainingLatent(int frame) const {
  return latent_t_.col(frame).head<3>();
}

int GpdmModel::NearestTrainingFrame(const LatentPoint& x) const {
  int best = -1;
  double best_d2 = std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < latent_t_.cols(); ++i) {
    const double d2 = (latent_t_.col(i).head<3>() - x).squaredNorm();
    if (d2 < best_d2) {
      best_d2 = d2;
      best = static_cast<int>(i);
    }
  }
  return best;
}

LatentPoint GpdmModel::MeanDynamics(const LatentPoint& x) const {
  LatentPoint out = LatentPoint::Zero();
  for (Eigen::Index i = 0; i < dyn_support_t_.cols(); ++i) {
    out.noalias() += dynamics_.Eval(x, dyn_support_t_.col(i).head<3>()) * a_x_t_.col(i).head<3>();
  }
  return out;
}

void GpdmModel::MeanDynamicsAnyDim(const Eigen::Ref<const VecX>& x, Eigen::Ref<VecX> out) const {
  out.setZero();
  for (Eigen::Index i = 0; i < dyn_support_t_.cols(); ++i) {
    out.noalias() += dynamics_.Eval(x, dyn_support_t_.col(i)) * a_x_t_.col(i);
  }
}

void GpdmModel::ScatterObservation(Eigen::Ref<VecX> y) const {
  // y.head(D_kept) holds A_Y^T k; spread it to the kept columns in place.
  // kept_columns_ is strictly increasing, so kept[j] >= j and walking j
  // downwards never overwrites an entry that is still to be read.
  for (Eigen::Index j = static_cast<Eigen::Index>(kept_columns_.size()) - 1; j >= 0; --j) {
    const int c = kept_columns_[static_cast<size_t>(j)];
    y[c] = data_mean_[c] + y[j];
  }
  for (int c : constant_columns_) y[c] = data_mean_[c];
}

void GpdmModel::MeanObservation(const LatentPoint& x, Eigen::Ref<VecX> y) const {
  const Eigen::Index d = a_y_t_.rows();
  y.head(d).setZero();
  for (Eigen::Index i = 0; i < obs_support_t_.cols(); ++i) {
    y.head(d).noalias() += observation_.Eval(x, obs_support_t_.col(i).head<3>()) * a_y_t_.col(i);
  }
  ScatterObservation(y);
}

void GpdmModel::MeanObservationAnyDim(const Eigen::Ref<const VecX>& x, Eigen::Ref<VecX> y) const {
  const Eigen::Index d = a_y_t_.rows();
  y.head(d).setZero();
  for (Eigen::Index i = 0; i < obs_support_t_.cols(); ++i) {
    y.head(d).noalias() += observation_.Eval(x, obs_support_t_.col(i)) * a_y_t_.col(i);
  }
  ScatterObservation(y);
}

MatX GpdmModel::SimulateLatent(const Eigen::Ref<const VecX>& start, int num_frames) const {
  MatX path(std::max(num_frames, 0), LatentDim());
  if (num_frames <= 0) return path;
  VecX current = start;
  VecX next(LatentDim());
  path.row(0) = current.transpose();
  for (int n = 1; n < num_frames; ++n) {
    MeanDynamicsAnyDim(current, next);  // eq. 19
    path.row(n) = next.transpose();
    current.swap(next);
  }
  return path;
}

MatX GpdmModel::Reconstruct(const MatX& latent) const {
  MatX y(latent.rows(), DataDim());
  VecX x(LatentDim()), row(DataDim());
  for (Eigen::Index n = 0; n < latent.rows(); ++n) {
    x = latent.row(n).transpose();
    MeanObservationAnyDim(x, row);  // eq. 20, 22
    y.row(n) = row.transpose();
  }
  return y;
}

double GpdmModel::LatentSmoothness() const {
  double sum1 = 0.0, sum2 = 0.0;
  int n1 = 0, n2 = 0;
  for (int s = 0; s < NumSequences(); ++s) {
    const int start = sequence_starts_[s];
    const int len = sequence_lengths_[s];
    for (int n = start + 1; n < start + len; ++n) {
      sum1 += (latent_.row(n) - latent_.row(n - 1)).squaredNorm();
      ++n1;
      if (n + 1 < start + len) {
        sum2 += (latent_.row(n + 1) - 2.0 * latent_.row(n) + latent_.row(n - 1)).squaredNorm();
        ++n2;
      }
    }
  }
  if (n1 == 0 || n2 == 0 || sum1 == 0.0) return 0.0;
  return (sum2 / n2) / (sum1 / n1);
}

void GpdmModel::PrepareVariance() {
  if (HasVariance() || empty()) return;
  if (sparse()) {
    MatX kuf, kuu;
    const MatX xu_x = dyn_support_t_.transpose();
    const MatX xu_y = obs_support_t_.transpose();
    auto fx = std::make_shared<DtcVarianceFactors>();
    dynamics_.CrossMatrix(xu_x, x_in_t_.transpose(), &kuf);
    dynamics_.CrossMatrix(xu_x, xu_x, &kuu);
    if (!DtcPrepareVariance(kuf, kuu, dynamics_.noise_variance(), jitter_x_, fx.get()))
      throw std::runtime_error("GpdmModel: the dynamics DTC factors failed");
    auto fy = std::make_shared<DtcVarianceFactors>();
    observation_.CrossMatrix(xu_y, latent_, &kuf);
    observation_.CrossMatrix(xu_y, xu_y, &kuu);
    if (!DtcPrepareVariance(kuf, kuu, observation_.noise_variance(), jitter_y_, fy.get()))
      throw std::runtime_error("GpdmModel: the observation DTC factors failed");
    sparse_x_ = std::move(fx);
    sparse_y_ = std::move(fy);
    return;
  }
  MatX k;
  auto llt_x = std::make_shared<Eigen::LLT<MatX>>();
  dynamics_.Matrix(x_in_t_.transpose(), &k);
  if (!FactorWithJitter(k, jitter_x_, llt_x.get())) {
    throw std::runtime_error("GpdmModel: K_X is not positive definite");
  }
  auto llt_y = std::make_shared<Eigen::LLT<MatX>>();
  observation_.Matrix(latent_, &k);
  if (!FactorWithJitter(k, jitter_y_, llt_y.get())) {
    throw std::runtime_error("GpdmModel: K_Y is not positive definite");
  }
  factor_x_ = std::move(llt_x);
  factor_y_ = std::move(llt_y);
}

double GpdmModel::DynamicsVariance(const Eigen::Ref<const VecX>& x, VecX* workspace) const {
  if (sparse_x_) {
    VecX k(dyn_support_t_.cols());
    for (Eigen::Index i = 0; i < dyn_support_t_.cols(); ++i) k[i] = dynamics_.Eval(x, dyn_support_t_.col(i));
    return dynamics_.PriorVariance(x) + DtcVarianceCorrection(*sparse_x_, k, workspace);
  }
  if (!factor_x_) throw std::logic_error("GpdmModel::DynamicsVariance needs PrepareVariance()");
  workspace->resize(x_in_t_.cols());
  for (Eigen::Index i = 0; i < x_in_t_.cols(); ++i) {
    (*workspace)[i] = dynamics_.Eval(x, x_in_t_.col(i));
  }
  factor_x_->matrixL().solveInPlace(*workspace);
  return dynamics_.PriorVariance(x) - workspace->squaredNorm();
}

double GpdmModel::ObservationVariance(const Eigen::Ref<const VecX>& x, VecX* workspace) const {
  if (sparse_y_) {
    VecX k(obs_support_t_.cols());
    for (Eigen::Index i = 0; i < obs_support_t_.cols(); ++i) k[i] = observation_.Eval(x, obs_support_t_.col(i));
    return observation_.PriorVariance(x) + DtcVarianceCorrection(*sparse_y_, k, workspace);
  }
  if (!factor_y_) throw std::logic_error("GpdmModel::ObservationVariance needs PrepareVariance()");
  workspace->resize(latent_t_.cols());
  for (Eigen::Index i = 0; i < latent_t_.cols(); ++i) {
    (*workspace)[i] = observation_.Eval(x, latent_t_.col(i));
  }
  factor_y_->matrixL().solveInPlace(*workspace);
  return observation_.PriorVariance(x) - workspace->squaredNorm();
}

// ---------------------------------------------------------------------------
// Training

GpdmModel TrainGpdm(const MatX& sequence, const GpdmOptions& options,
                    const ProgressCallback& progress) {
  return TrainGpdm(std::vector<MatX>{sequence}, options, progress);
}

GpdmModel TrainGpdm(const std::vector<MatX>& sequences, const GpdmOptions& options,
                    const ProgressCallback& progress) {
  ThrowIfInvalid(options);
  const auto start = std::chrono::steady_clock::now();
  if (sequences.empty()) throw std::invalid_argument("TrainGpdm: no sequences");
  const Eigen::Index d_full = sequences[0].cols();
  std::vector<int> lengths;
  Eigen::Index n = 0;
  for (const MatX& s : sequences) {
    if (s.cols() != d_full) throw std::invalid_argument("TrainGpdm: sequences differ in columns");
    if (s.rows() < 2) throw std::invalid_argument("TrainGpdm: every sequence needs >= 2 frames");
    if (!s.allFinite()) throw std::invalid_argument("TrainGpdm: data contain non-finite values");
    lengths.push_back(static_cast<int>(s.rows()));
    n += s.rows();
  }
  const int q = options.latent_dim;
  if (d_full < 1 || n <= q) {
    throw std::invalid_argument("TrainGpdm: need more frames than latent dimensions");
  }
  MatX y_all(n, d_full);
  {
    Eigen::Index r = 0;
    for (const MatX& s : sequences) {
      y_all.middleRows(r, s.rows()) = s;
      r += s.rows();
    }
  }

  // Centre; keep the columns that vary.
  const VaryingColumns columns = FindVaryingColumns(y_all, options.constant_column_tolerance);
  if (columns.kept.empty()) throw std::invalid_argument("TrainGpdm: every data column is constant");
  const VecX& mean = columns.mean;
  const std::vector<int>& kept = columns.kept;
  const MatX& y = columns.centred;
  const Eigen::Index d = y.cols();
  const VecX log_w = UnitVarianceLogWeights(columns);  // W Y has unit column variance

  // PCA of W Y (paper 3.1: X initialised by PCA), scaled to unit std.
  PcaLatentOptions pca_options;
  pca_options.constant_column_tolerance = options.constant_column_tolerance;
  pca_options.scaling = PcaColumnScaling::kGpdmWeights;
  MatX x = PcaLatentStart(y_all, q, pca_options);
  if (options.initial_latent.size() > 0) {
    if (options.initial_latent.rows() != n || options.initial_latent.cols() != q)
      throw std::invalid_argument("TrainGpdm: initial_latent is " + std::to_string(options.initial_latent.rows()) +
                                  " x " + std::to_string(options.initial_latent.cols()) + ", expected " +
                                  std::to_string(n) + " x " + std::to_string(q));
    if (!options.initial_latent.allFinite())
      throw std::invalid_argument("TrainGpdm: initial_latent contains non-finite values");
    x = options.initial_latent;
  }
  if (options.init_noise > 0.0) {
    GpRandom random(options.seed, /*stream=*/0x6770646dull);
    x += options.init_noise * random.NormalMatrix(n, q);
  }

  const double weight = options.balanced ? static_cast<double>(d) / q : 1.0;
  // Sparse: a fixed, evenly spaced subset of the frames (of X_in for the
  // dynamics), chosen once; docs/design.md: Sparse approximation says why.
  std::vector<int> inducing_y, inducing_x;
  if (options.inducing_points > 0) {
    std::vector<int> in, out;
    TransitionIndex(lengths, &in, &out, nullptr);
    inducing_y = EvenlySpacedIndices(static_cast<int>(n), options.inducing_points);
    for (int k : EvenlySpacedIndices(static_cast<int>(in.size()), options.inducing_points))
      inducing_x.push_back(in[static_cast<size_t>(k)]);
  }
  GpdmObjective objective(y, lengths, q, weight, options.jitter, inducing_y, inducing_x);
  objective.SetNoiseBox(options.max_log_alpha4, options.max_log_beta3);
  objective.SetShapeBox(options.max_log_inverse_width, options.min_log_variance);
  const VecX log_alpha = (VecX(4) << std::log(options.init_alpha1), std::log(options.init_alpha2),
                          std::log(options.init_alpha3), std::log(options.init_alpha4))
                             .finished();
  const VecX log_beta = (VecX(3) << std::log(options.init_beta1), std::log(options.init_beta2),
                         std::log(options.init_beta3))
                            .finished();
  const VecX p0 = objective.Pack(x, log_alpha, log_beta, log_w);

  GpdmTrainingSummary summary;
  summary.balanced = options.balanced;
  {
    const auto num = [](double v) {
      char buf[40];
      std::snprintf(buf, sizeof(buf), "%.17g", v);
      return std::string(buf);
    };
    summary.options = {
        {"latent_dim", std::to_string(options.latent_dim)},
        {"balanced", options.balanced ? "1" : "0"},
        {"constant_column_tolerance", num(options.constant_column_tolerance)},
        {"init_alpha", num(options.init_alpha1) + "," + num(options.init_alpha2) + "," +
                           num(options.init_alpha3) + "," + num(options.init_alpha4)},
        {"init_beta", num(options.init_beta1) + "," + num(options.init_beta2) + "," +
                          num(options.init_beta3)},
        {"init_noise", num(options.init_noise)},
        {"initial_latent", options.initial_latent.size() > 0 ? "given" : "pca"},
        {"seed", std::to_string(options.seed)},
        {"inducing_points", std::to_string(options.inducing_points)},
        {"max_log_noise_precision", num(options.max_log_alpha4) + "," + num(options.max_log_beta3)},
        {"max_log_inverse_width", num(options.max_log_inverse_width)},
        {"min_log_variance", num(options.min_log_variance)},
        {"max_iterations", std::to_string(options.minimize.max_iterations)},
        {"gradient_tolerance", num(options.minimize.gradient_tolerance)},
        {"objective_tolerance", num(options.minimize.objective_tolerance)},
        {"objective_window", std::to_string(options.minimize.objective_window)},
        {"memory", std::to_string(options.minimize.memory)},
        {"jitter", num(options.jitter.initial_relative) + "," + num(options.jitter.max_relative)},
        {"inducing_jitter", num(options.jitter.inducing_relative)},
    };
  }
  summary.initial_objective = objective.Evaluate(p0, nullptr);
  const int max_it = options.minimize.max_iterations;
  const MinimizeResult result = Minimize(
      [&](const VecX& p, VecX* g) { return objective.Evaluate(p, g); }, p0, options.minimize,
      [&](int it, double value) {
        Report(progress, {options.progress_stage, it, max_it, value, "objective"});
      });
  summary.objective = result.objective;
  summary.iterations = result.iterations;
  summary.evaluations = result.evaluations;
  summary.reason = result.reason;
  summary.message = result.message;
  summary.gradient_norm = result.gradient_norm;

  MatX x_final;
  VecX la, lb, lw;
  objective.Unpack(result.x, &x_final, &la, &lb, &lw);
  GpdmModel model(x_final, lengths, Kernel(KernelType::kGpdmDynamics, la),
                  Kernel(KernelType::kGpdmObservation, lb), lw, mean, kept, y, options.jitter,
                  inducing_x, inducing_y);
  summary.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  model.set_training(summary);
  return model;
}

}  // namespace hgpt
