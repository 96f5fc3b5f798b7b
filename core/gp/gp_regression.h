#pragma once
// GP regression r: R^q_in -> R^q_out between latent spaces (paper 3.2,
// eq. 10-13, prediction eq. 24). One covariance C_N (eq. 11) is shared by all
// output columns (eq. 10: a product over the q_out columns).

#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Cholesky>

#include "core/common/eigen_types.h"
#include "core/common/progress.h"
#include "core/gp/kernels.h"
#include "core/gp/linalg.h"
#include "core/gp/optimizer.h"
#include "core/gp/sparse.h"

namespace hgpt {

struct GpRegressionOptions {
  // Kernel of paper 4.1.2 (kLinear, kRbf or kLinearRbf; the GPDM kernels are
  // accepted too). docs/design.md section 3 uses RBF for r.
  KernelType kernel = KernelType::kRbf;
  // Initialisations tried (>= 1): the first from the data's scales, the others
  // drawn uniformly within +-restart_spread (log space) around it.
  int num_restarts = 4;
  // Seed of the restart draws; the same seed gives the same model.
  uint64_t seed = 1;
  // Half-width of the random restarts in log space (>= 0).
  double restart_spread = 1.5;
  // The paper's GP is zero-mean; true subtracts the output mean first and
  // adds it back in predictions.
  bool subtract_mean = false;
  // Soft box on every log-hyperparameter during fitting: a quadratic penalty
  // outside [min_log_param, max_log_param] keeps e.g. the noise precision of
  // a noise-free linear map from diverging (min < max).
  double min_log_param = -18.0;
  double max_log_param = 18.0;
  // Sparse approximation (docs/design.md: Sparse approximation): 0 = exact;
  // M > 0 fits and predicts with DTC on M inducing inputs, an evenly spaced
  // fixed subset of the training inputs (all of them when M >= N). >= 0.
  int inducing_points = 0;
  // L-BFGS settings for each restart.
  MinimizeOptions minimize;
  // Jitter ladder for C_N when it is not numerically positive definite.
  JitterOptions jitter;
  bool Check(std::string* error) const;
};

// Negative log marginal likelihood of paper eq. 12 summed over the columns of
// `outputs` (eq. 10), for kernel `type` at `log_params`; writes the gradient of
// eq. 13 (negated, w.r.t. the log-parameters) when grad != nullptr. Returns
// +inf when C_N cannot be factored even with jitter.
double GpNegLogLikelihood(KernelType type, const VecX& log_params, const MatX& inputs,
                          const MatX& outputs, const JitterOptions& jitter, VecX* grad);
// The same with the DTC covariance K_fu K_uu^-1 K_uf + I/gamma in place of
// C_N, the inducing inputs being the rows `inducing` of `inputs` (strictly
// increasing). With every row it equals GpNegLogLikelihood.
double GpSparseNegLogLikelihood(KernelType type, const VecX& log_params, const MatX& inputs,
                                const MatX& outputs, const std::vector<int>& inducing,
                                const JitterOptions& jitter, VecX* grad);

// A fitted GP regression. Immutable after construction; prediction functions
// are const, thread-safe and do not allocate.
class GpRegression {
 public:
  GpRegression() = default;
  // Builds the predictor for training pairs (inputs N x q_in, outputs
  // N x q_out): A = C_N^-1 (outputs - mean), paper eq. 24. Throws
  // std::runtime_error when C_N cannot be factored even with jitter.
  // With `inducing` (rows of inputs, strictly increasing; empty = exact) the
  // model is DTC and alpha = (s2 K_uu + K_uf K_fu)^-1 K_uf (outputs - mean)
  // holds M rows; predictions then cost O(M).
  GpRegression(const Kernel& kernel, const MatX& inputs, const MatX& outputs, bool subtract_mean,
               const JitterOptions& jitter = {}, const std::vector<int>& inducing = {});
  // Reassembles a model from stored parts (model_io); no factorisation.
  static GpRegression FromParts(const Kernel& kernel, const MatX& inputs, const MatX& outputs,
                                const VecX& output_mean, const MatX& alpha, double jitter,
                                const std::vector<int>& inducing = {});

  bool empty() const { return inputs_.rows() == 0; }
  int NumTrain() const { return static_cast<int>(inputs_.rows()); }
  int InputDim() const { return static_cast<int>(inputs_.cols()); }
  int OutputDim() const { return static_cast<int>(outputs_.cols()); }
  const Kernel& kernel() const { return kernel_; }
  const MatX& inputs() const { return inputs_; }
  const MatX& outputs() const { return outputs_; }
  // Zero unless subtract_mean was set.
  const VecX& output_mean() const { return output_mean_; }
  // A = C_N^-1 (outputs - mean), N x q_out (paper eq. 24); sparse: the DTC
  // weights, M x q_out.
  const MatX& alpha() const { return alpha_; }
  // Rows of inputs that are the inducing inputs; empty for an exact model.
  const std::vector<int>& inducing() const { return inducing_; }
  bool sparse() const { return !inducing_.empty(); }
  // Jitter added to the diagonal of C_N (sparse: of K_uu; 0 when none was needed).
  double jitter() const { return jitter_; }
  // How the model was fitted, as key=value text (FitGpRegression fills it;
  // model files store it under "train.").
  const std::vector<std::pair<std::string, std::string>>& training() const { return training_; }
  void set_training(std::vector<std::pair<std::string, std::string>> t) { training_ = std::move(t); }

  // Mean prediction x_out* = mean + C*^T C_N^-1 X_out = mean + A^T k(x*)
  // (paper eq. 24). `out` must have OutputDim() entries. No allocation.
  void PredictMeanAnyDim(const Eigen::Ref<const VecX>& x, Eigen::Ref<VecX> out) const;
  // Eq. 24 for 3-D latent spaces (InputDim() == OutputDim() == 3).
  LatentPoint PredictMean(const LatentPoint& x) const;

  // Factors C_N (+ the stored jitter) for the variance; call once after
  // loading, before sharing the model across threads. Fit() does it already.
  void PrepareVariance();
  bool HasVariance() const { return factor_ != nullptr || sparse_factors_ != nullptr; }
  // Frees the factor of PrepareVariance() (N^2 doubles; sparse: 2 M^2).
  void ReleaseVariance() {
    factor_.reset();
    sparse_factors_.reset();
  }
  // Predictive variance of one output column at x, including the noise:
  // k(x,x) + 1/gamma - k^T C_N^-1 k. `workspace` is resized to N on the first
  // call and then reused (no allocation). Needs PrepareVariance().
  double PredictVariance(const Eigen::Ref<const VecX>& x, VecX* workspace) const;

 private:
  Kernel kernel_{KernelType::kRbf};
  MatX inputs_;        // N x q_in
  MatX inputs_t_;      // q_in x N: contiguous columns for the prediction loop
  MatX support_t_;     // q_in x S: inputs_t_, or the inducing inputs
  MatX outputs_;       // N x q_out, as given (not centred)
  VecX output_mean_;   // q_out
  MatX alpha_;         // N x q_out
  MatX alpha_t_;       // q_out x N
  std::vector<int> inducing_;  // empty: exact
  double jitter_ = 0.0;
  std::vector<std::pair<std::string, std::string>> training_;
  std::shared_ptr<const Eigen::LLT<MatX>> factor_;
  std::shared_ptr<const DtcVarianceFactors> sparse_factors_;
};

struct GpRestartSummary {
  VecX initial_log_params;
  VecX final_log_params;
  double neg_log_likelihood = 0.0;  // eq. 12 negated, without the soft box
  int iterations = 0;
  StopReason reason = StopReason::kMaxIterations;
  std::string message;
};

struct GpRegressionFit {
  GpRegression model;
  double neg_log_likelihood = 0.0;  // of the chosen restart
  int best_restart = 0;
  std::vector<GpRestartSummary> restarts;
  double time_s = 0.0;
};

// Learns the hyperparameters by maximising eq. 12 with L-BFGS from several
// seeded initialisations and returns the best. inputs N x q_in, outputs
// N x q_out (same frames). Throws OptionsError for bad options and
// std::invalid_argument for mismatched or empty data. Reports one event per
// restart through `progress`.
GpRegressionFit FitGpRegression(const MatX& inputs, const MatX& outputs,
                                const GpRegressionOptions& options,
                                const ProgressCallback& progress = {});

}  // namespace hgpt
