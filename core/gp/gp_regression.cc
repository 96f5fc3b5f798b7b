#include "core/gp/gp_regression.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include "core/common/error.h"
#include "core/gp/random.h"

namespace hgpt {
namespace {

constexpr double kLog2Pi = 1.8378770664093453;

bool IsRegressionKernelUsable(KernelType type) {
  return KernelNumParams(type) > 0;
}

// Initial log-parameters from the scales of the data (restart 0).
VecX DataDrivenLogParams(KernelType type, const MatX& inputs, const MatX& outputs) {
  const double out_var = std::max(outputs.array().square().mean(), 1e-12);
  const VecX in_mean = inputs.colwise().mean().transpose();
  const double in_var =
      std::max((inputs.rowwise() - in_mean.transpose()).array().square().sum() /
                   std::max<Eigen::Index>(inputs.rows(), 1),
               1e-12);
  const double mean_d2 = 2.0 * in_var;  // mean squared distance between points
  const double in_sq = std::max(inputs.array().square().sum() /
                                    std::max<Eigen::Index>(inputs.rows(), 1),
                                1e-12);
  const double noise_precision = 1.0 / (0.05 * out_var);
  switch (type) {
    case KernelType::kLinear:
      return (VecX(2) << std::log(out_var / in_sq), std::log(noise_precision)).finished();
    case KernelType::kRbf:
      return (VecX(3) << std::log(out_var), std::log(1.0 / mean_d2), std::log(noise_precision))
          .finished();
    case KernelType::kLinearRbf:
      return (VecX(4) << std::log(0.5 * out_var / in_sq), std::log(0.5 * out_var),
              std::log(1.0 / mean_d2), std::log(noise_precision))
          .finished();
    case KernelType::kGpdmDynamics:
      return (VecX(4) << std::log(out_var), std::log(2.0 / mean_d2),
              std::log(0.5 * out_var / in_sq), std::log(noise_precision))
          .finished();
    case KernelType::kGpdmObservation:
      return (VecX(3) << std::log(out_var), std::log(2.0 / mean_d2), std::log(noise_precision))
          .finished();
  }
  return VecX();
}

}  // namespace

bool GpRegressionOptions::Check(std::string* error) const {
  if (!IsRegressionKernelUsable(kernel)) {
    *error = "kernel is not a known kernel type";
    return false;
  }
  if (inducing_points < 0) {
    *error = "inducing_points must be >= 0 (got " + std::to_string(inducing_points) + ")";
    return false;
  }
  if (num_restarts < 1) {
    *error = "num_restarts must be >= 1 (got " + std::to_string(num_restarts) + ")";
    return false;
  }
  if (!(restart_spread >= 0.0) || !std::isfinite(restart_spread)) {
    *error = "restart_spread must be finite and >= 0 (got " + std::to_string(restart_spread) + ")";
    return false;
  }
  if (!(min_log_param < max_log_param)) {
    *error = "min_log_param must be < max_log_param (got " + std::to_string(min_log_param) +
             " and " + std::to_string(max_log_param) + ")";
    return false;
  }
  std::string sub;
  if (!minimize.Check(&sub)) {
    *error = "minimize." + sub;
    return false;
  }
  if (!jitter.Check(&sub)) {
    *error = "jitter." + sub;
    return false;
  }
  return true;
}

double GpNegLogLikelihood(KernelType type, const VecX& log_params, const MatX& inputs,
                          const MatX& outputs, const JitterOptions& jitter, VecX* grad) {
  const Kernel kernel(type, log_params);
  const double n = static_cast<double>(inputs.rows());
  const double q = static_cast<double>(outputs.cols());
  MatX c;
  kernel.Matrix(inputs, &c);  // C_N, eq. 11
  Eigen::LLT<MatX> llt;
  if (CholeskyWithJitter(c, jitter, &llt) < 0.0) {
    if (grad) grad->setZero(log_params.size());
    return std::numeric_limits<double>::infinity();
  }
  const MatX a = llt.solve(outputs);  // C_N^-1 X_2
  // -eq. 12 summed over the output columns.
  const double nll = 0.5 * q * LogDetFromFactor(llt) + 0.5 * (outputs.array() * a.array()).sum() +
                     0.5 * n * q * kLog2Pi;
  if (grad) {
    // dNLL/dC_N = 1/2 (q C_N^-1 - C_N^-1 X_2 X_2^T C_N^-1): eq. 13 negated.
    MatX g = InverseFromFactor(llt);
    g *= 0.5 * q;
    g.noalias() -= 0.5 * a * a.transpose();
    *grad = kernel.LogParamGradient(inputs, g);
  }
  return nll;
}

namespace {

MatX GatherInputRows(const MatX& m, const std::vector<int>& rows) {
  MatX out(static_cast<Eigen::Index>(rows.size()), m.cols());
  for (size_t i = 0; i < rows.size(); ++i) out.row(static_cast<Eigen::Index>(i)) = m.row(rows[i]);
  return out;
}

bool ValidInducing(const std::vector<int>& rows, Eigen::Index n) {
  for (size_t i = 0; i < rows.size(); ++i) {
    if (rows[i] < 0 || rows[i] >= n || (i > 0 && rows[i] <= rows[i - 1])) return false;
  }
  return true;
}

}  // namespace

double GpSparseNegLogLikelihood(KernelType type, const VecX& log_params, const MatX& inputs,
                                const MatX& outputs, const std::vector<int>& inducing,
                                const JitterOptions& jitter, VecX* grad) {
  if (inducing.empty() || !ValidInducing(inducing, inputs.rows()))
    throw std::invalid_argument("GpSparseNegLogLikelihood: inducing rows must be strictly increasing rows of inputs");
  const Kernel kernel(type, log_params);
  const double n = static_cast<double>(inputs.rows());
  const double q = static_cast<double>(outputs.cols());
  const MatX xu = GatherInputRows(inputs, inducing);
  MatX kuf, kuu, d2f, ef, d2u, eu;
  kernel.CrossMatrixParts(xu, inputs, &d2f, &ef, &kuf);
  kernel.CrossMatrixParts(xu, xu, &d2u, &eu, &kuu);
  DtcTerms dtc;
  if (!DtcEvaluate(kuf, kuu, kernel.noise_variance(), outputs, jitter, grad != nullptr, &dtc)) {
    if (grad) grad->setZero(log_params.size());
    return std::numeric_limits<double>::infinity();
  }
  if (grad) {
    // The inputs are data here: their gradient is computed and dropped.
    MatX da = MatX::Zero(xu.rows(), xu.cols()), db = MatX::Zero(inputs.rows(), inputs.cols());
    *grad = dtc.d_noise * kernel.NoiseLogParamGradient();
    kernel.AddCrossGradient(xu, inputs, d2f, ef, dtc.d_kuf, &da, &db, grad);
    kernel.AddCrossGradient(xu, xu, d2u, eu, dtc.d_kuu, &da, &da, grad);
  }
  return dtc.value + 0.5 * n * q * kLog2Pi;
}

GpRegression::GpRegression(const Kernel& kernel, const MatX& inputs, const MatX& outputs,
                           bool subtract_mean, const JitterOptions& jitter,
                           const std::vector<int>& inducing)
    : kernel_(kernel), inputs_(inputs), outputs_(outputs), inducing_(inducing) {
  if (inputs.rows() != outputs.rows() || inputs.rows() == 0) {
    throw std::invalid_argument("GpRegression: inputs and outputs need the same, non-zero rows");
  }
  output_mean_ = subtract_mean ? VecX(outputs.colwise().mean().transpose())
                               : VecX::Zero(outputs.cols());
  const MatX centred = outputs.rowwise() - output_mean_.transpose();
  inputs_t_ = inputs_.transpose();
  if (!inducing_.empty()) {
    if (!ValidInducing(inducing_, inputs.rows()))
      throw std::invalid_argument("GpRegression: inducing rows must be strictly increasing rows of inputs");
    // DTC (docs/design.md: Sparse approximation).
    const MatX xu = GatherInputRows(inputs_, inducing_);
    MatX kuf, kuu;
    kernel_.CrossMatrix(xu, inputs_, &kuf);
    kernel_.CrossMatrix(xu, xu, &kuu);
    Eigen::LLT<MatX> llt;
    jitter_ = CholeskyWithJitter(kuu, jitter, &llt);
    if (jitter_ < 0.0) throw std::runtime_error("GpRegression: K_uu is not positive definite");
    alpha_ = DtcMeanWeights(kuf, kuu, kernel_.noise_variance(), jitter_, centred);
    auto f = std::make_shared<DtcVarianceFactors>();
    if (!DtcPrepareVariance(kuf, kuu, kernel_.noise_variance(), jitter_, f.get()))
      throw std::runtime_error("GpRegression: the DTC factors failed");
    sparse_factors_ = std::move(f);
    support_t_ = xu.transpose();
    alpha_t_ = alpha_.transpose();
    return;
  }
  MatX c;
  kernel_.Matrix(inputs_, &c);
  auto llt = std::make_shared<Eigen::LLT<MatX>>();
  jitter_ = CholeskyWithJitter(c, jitter, llt.get());
  if (jitter_ < 0.0) throw std::runtime_error("GpRegression: C_N is not positive definite");
  alpha_ = llt->solve(centred);
  factor_ = std::move(llt);
  support_t_ = inputs_t_;
  alpha_t_ = alpha_.transpose();
}

GpRegression GpRegression::FromParts(const Kernel& kernel, const MatX& inputs,
                                     const MatX& outputs, const VecX& output_mean,
                                     const MatX& alpha, double jitter,
                                     const std::vector<int>& inducing) {
  GpRegression r;
  if (!ValidInducing(inducing, inputs.rows()))
    throw std::invalid_argument("GpRegression::FromParts: inducing rows must be strictly increasing rows of inputs");
  r.inducing_ = inducing;
  r.kernel_ = kernel;
  r.inputs_ = inputs;
  r.outputs_ = outputs;
  r.output_mean_ = output_mean;
  r.alpha_ = alpha;
  r.jitter_ = jitter;
  r.inputs_t_ = inputs.transpose();
  r.support_t_ = inducing.empty() ? r.inputs_t_ : MatX(GatherInputRows(inputs, inducing).transpose());
  r.alpha_t_ = alpha.transpose();
  return r;
}

void GpRegression::PredictMeanAnyDim(const Eigen::Ref<const VecX>& x, Eigen::Ref<VecX> out) const {
  out = output_mean_;
  for (Eigen::Index i = 0; i < support_t_.cols(); ++i) {
    out.noalias() += kernel_.Eval(x, support_t_.col(i)) * alpha_t_.col(i);
  }
}

LatentPoint GpRegression::PredictMean(const LatentPoint& x) const {
  LatentPoint out = output_mean_.head<3>();
  for (Eigen::Index i = 0; i < support_t_.cols(); ++i) {
    out.noalias() += kernel_.Eval(x, support_t_.col(i).head<3>()) * alpha_t_.col(i).head<3>();
  }
  return out;
}

void GpRegression::PrepareVariance() {
  if (HasVariance() || empty()) return;
  if (sparse()) {
    const MatX xu = support_t_.transpose();
    MatX kuf, kuu;
    kernel_.CrossMatrix(xu, inputs_, &kuf);
    kernel_.CrossMatrix(xu, xu, &kuu);
    auto f = std::make_shared<DtcVarianceFactors>();
    if (!DtcPrepareVariance(kuf, kuu, kernel_.noise_variance(), jitter_, f.get()))
      throw std::runtime_error("GpRegression: the DTC factors failed");
    sparse_factors_ = std::move(f);
    return;
  }
  MatX c;
  kernel_.Matrix(inputs_, &c);
  auto llt = std::make_shared<Eigen::LLT<MatX>>();
  if (!FactorWithJitter(c, jitter_, llt.get())) {
    throw std::runtime_error("GpRegression: C_N is not positive definite");
  }
  factor_ = std::move(llt);
}

double GpRegression::PredictVariance(const Eigen::Ref<const VecX>& x, VecX* workspace) const {
  if (sparse_factors_) {
    VecX k(support_t_.cols());
    for (Eigen::Index i = 0; i < support_t_.cols(); ++i) k[i] = kernel_.Eval(x, support_t_.col(i));
    return kernel_.PriorVariance(x) + DtcVarianceCorrection(*sparse_factors_, k, workspace);
  }
  if (!factor_) throw std::logic_error("GpRegression::PredictVariance needs PrepareVariance()");
  workspace->resize(NumTrain());
  kernel_.CrossVector(x, inputs_, *workspace);
  factor_->matrixL().solveInPlace(*workspace);
  return kernel_.PriorVariance(x) - workspace->squaredNorm();
}

GpRegressionFit FitGpRegression(const MatX& inputs, const MatX& outputs,
                                const GpRegressionOptions& options,
                                const ProgressCallback& progress) {
  ThrowIfInvalid(options);
  if (inputs.rows() != outputs.rows() || inputs.rows() < 2 || inputs.cols() < 1 ||
      outputs.cols() < 1) {
    throw std::invalid_argument("FitGpRegression: need >= 2 pairs with matching rows (got " +
                                std::to_string(inputs.rows()) + " and " +
                                std::to_string(outputs.rows()) + ")");
  }
  if (!inputs.allFinite() || !outputs.allFinite()) {
    throw std::invalid_argument("FitGpRegression: data contain non-finite values");
  }
  const auto start = std::chrono::steady_clock::now();
  const VecX mean = options.subtract_mean ? VecX(outputs.colwise().mean().transpose())
                                          : VecX::Zero(outputs.cols());
  const MatX centred = outputs.rowwise() - mean.transpose();
  const VecX base = DataDrivenLogParams(options.kernel, inputs, centred);
  // Soft box weight: comparable to the likelihood's own scale.
  const double box_weight = static_cast<double>(inputs.rows() * outputs.cols());
  const std::vector<int> inducing =
      options.inducing_points > 0 ? EvenlySpacedIndices(static_cast<int>(inputs.rows()), options.inducing_points)
                                  : std::vector<int>{};
  const auto nll = [&](const VecX& p, VecX* grad) {
    return inducing.empty() ? GpNegLogLikelihood(options.kernel, p, inputs, centred, options.jitter, grad)
                            : GpSparseNegLogLikelihood(options.kernel, p, inputs, centred, inducing,
                                                       options.jitter, grad);
  };

  GpRegressionFit fit;
  GpRandom random(options.seed, /*stream=*/0x67707265ull);
  for (int r = 0; r < options.num_restarts; ++r) {
    GpRestartSummary summary;
    summary.initial_log_params = base;
    if (r > 0) {
      for (Eigen::Index i = 0; i < base.size(); ++i) {
        summary.initial_log_params[i] += random.Uniform(-options.restart_spread,
                                                        options.restart_spread);
      }
    }
    const ObjectiveFunction objective = [&](const VecX& p, VecX* grad) {
      double value = nll(p, grad);
      for (Eigen::Index i = 0; i < p.size(); ++i) {
        const double over = std::max(0.0, p[i] - options.max_log_param) -
                            std::max(0.0, options.min_log_param - p[i]);
        value += 0.5 * box_weight * over * over;
        (*grad)[i] += box_weight * over;
      }
      return value;
    };
    try {
      const MinimizeResult m = Minimize(objective, summary.initial_log_params, options.minimize);
      summary.final_log_params = m.x;
      summary.iterations = m.iterations;
      summary.reason = m.reason;
      summary.message = m.message;
      summary.neg_log_likelihood = nll(m.x, nullptr);
    } catch (const std::runtime_error& e) {
      // Not finite at this start: record it and try the next restart.
      summary.final_log_params = summary.initial_log_params;
      summary.neg_log_likelihood = std::numeric_limits<double>::infinity();
      summary.reason = StopReason::kLineSearchFailed;
      summary.message = e.what();
    }
    fit.restarts.push_back(summary);
    if (summary.neg_log_likelihood < fit.restarts[fit.best_restart].neg_log_likelihood) {
      fit.best_restart = r;
    }
    Report(progress, {"gp regression restart", r + 1, options.num_restarts,
                      summary.neg_log_likelihood, "neg_log_likelihood"});
  }
  const GpRestartSummary& best = fit.restarts[fit.best_restart];
  if (!std::isfinite(best.neg_log_likelihood)) {
    throw std::runtime_error("FitGpRegression: no restart gave a finite likelihood");
  }
  fit.neg_log_likelihood = best.neg_log_likelihood;
  fit.model = GpRegression(Kernel(options.kernel, best.final_log_params), inputs, outputs,
                           options.subtract_mean, options.jitter, inducing);
  fit.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const auto num = [](double v) {
    char buf[40];
    std::snprintf(buf, sizeof(buf), "%.17g", v);
    return std::string(buf);
  };
  fit.model.set_training({
      {"kernel", KernelTypeName(options.kernel)},
      {"num_restarts", std::to_string(options.num_restarts)},
      {"seed", std::to_string(options.seed)},
      {"restart_spread", num(options.restart_spread)},
      {"subtract_mean", options.subtract_mean ? "1" : "0"},
      {"inducing_points", std::to_string(options.inducing_points)},
      {"log_param_box", num(options.min_log_param) + "," + num(options.max_log_param)},
      {"max_iterations", std::to_string(options.minimize.max_iterations)},
      {"best_restart", std::to_string(fit.best_restart)},
      {"neg_log_likelihood", num(fit.neg_log_likelihood)},
      {"iterations", std::to_string(best.iterations)},
      {"stop_reason", StopReasonName(best.reason)},
      {"time_s", num(fit.time_s)},
  });
  return fit;
}

}  // namespace hgpt
