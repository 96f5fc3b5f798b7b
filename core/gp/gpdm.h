#pragma once
// Gaussian Process Dynamical Model (paper 3.1, eq. 6-9; prediction eq. 19-22;
// the objective exactly as docs/design.md section 3 states it).
//
// Data: one or more sequences, each N_s x D (frames are rows). Latent points
// X: N x q, N = sum N_s, in the order of the sequences. Dynamics pairs
// (x(n-1) -> x(n)) exist only within a sequence.

#include <cstdint>
#include <limits>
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

struct GpdmOptions {
  // Latent dimension q (paper: 3). The LatentPoint functions need q = 3.
  int latent_dim = 3;
  // Balanced GPDM (Urtasun et al. 2006): the dynamics terms q/2 ln|K_X| +
  // 1/2 tr(K_X^-1 X_out X_out^T) are weighted by D/q; smoother trajectories.
  bool balanced = false;
  // A data column whose variance is <= this times the largest column variance
  // is treated as constant (e.g. CMU finger channels): kept out of the model
  // so its w_d cannot diverge, and predicted as its mean (>= 0).
  double constant_column_tolerance = 1e-10;
  // Initial hyperparameters (paper eq. 8, 9), natural values > 0. These are
  // Wang et al.'s GPDM defaults; the data are scaled to unit column variance
  // by the initial W and X is scaled to unit standard deviation.
  double init_alpha1 = 0.9;        // dynamics RBF variance
  double init_alpha2 = 1.0;        // dynamics RBF inverse width
  double init_alpha3 = 0.1;        // dynamics linear variance
  double init_alpha4 = 2.718281828459045;  // dynamics noise precision
  double init_beta1 = 1.0;         // observation RBF variance
  double init_beta2 = 1.0;         // observation RBF inverse width
  double init_beta3 = 2.718281828459045;   // observation noise precision
  // Standard deviation of Gaussian noise added to the (unit-scale) PCA
  // initialisation of X; 0 keeps PCA exactly (>= 0).
  double init_noise = 0.0;
  // Warm start: when not empty (N x q, the frames of all sequences in order),
  // X starts here instead of at PCA; e.g. per-view models start from the
  // full-body latent so neighbouring views and r_V stay aligned.
  MatX initial_latent;
  // Seed of init_noise; the same seed gives the same model.
  uint64_t seed = 1;
  // Sparse approximation (docs/design.md: Sparse approximation): 0 = exact;
  // M > 0 learns both mappings with DTC on M inducing inputs, a fixed evenly
  // spaced subset of the latent points (for the dynamics, of X_in). M >= N
  // is the exact model computed the sparse way. >= 0.
  int inducing_points = 0;
  // Soft upper bounds on the noise precisions, ln alpha4 and ln beta3
  // (docs/design.md: Convergence): beyond one, L gains N D/2 (excess)^2.
  // Without them alpha4 grows without end and L-BFGS stops at its
  // iteration limit. +inf disables a bound.
  double max_log_alpha4 = std::numeric_limits<double>::infinity();
  double max_log_beta3 = std::numeric_limits<double>::infinity();
  // The same soft box on the kernels' shape (docs/design.md: Convergence):
  // an upper bound on the RBF inverse widths ln alpha2 and ln beta2, a lower
  // bound on the variances ln alpha1, ln alpha3 and ln beta1. Without them
  // beta2 grows without end (an ever narrower observation RBF) and a
  // variance the data do not need falls forever under its 1/alpha prior,
  // so L has no minimum. -inf / +inf disables a bound.
  double max_log_inverse_width = std::numeric_limits<double>::infinity();
  double min_log_variance = -std::numeric_limits<double>::infinity();
  // L-BFGS settings of the joint optimisation of X, hyperparameters and W.
  MinimizeOptions minimize{/*max_iterations=*/1000, /*gradient_tolerance=*/1e-6,
                           /*objective_tolerance=*/1e-10, /*objective_window=*/10,
                           /*memory=*/10};
  // Jitter ladder for K_X and K_Y.
  JitterOptions jitter;
  // Stage name of the progress events.
  std::string progress_stage = "gpdm";
  bool Check(std::string* error) const;
};

// The GPDM objective L of docs/design.md section 3 (paper eq. 7, negated log of
// eq. 6) over the parameter vector p = [vec(X) (column-major N x q),
// ln alpha_1..4, ln beta_1..3, ln w_1..D], with analytic gradient.
class GpdmObjective {
 public:
  // y: N x D centred data (kept columns only); sequence_lengths sum to N,
  // each >= 2. dynamics_weight is 1 (standard) or D/q (balanced).
  // inducing_y / inducing_x (rows of X, strictly increasing; empty = exact):
  // the inducing inputs of the observation and of the dynamics mapping,
  // which then use DTC (docs/design.md: Sparse approximation).
  GpdmObjective(const MatX& y, const std::vector<int>& sequence_lengths, int latent_dim,
                double dynamics_weight, const JitterOptions& jitter = {},
                std::vector<int> inducing_y = {}, std::vector<int> inducing_x = {});

  int NumParams() const;
  int NumFrames() const { return static_cast<int>(y_.rows()); }
  int DataDim() const { return static_cast<int>(y_.cols()); }
  int LatentDim() const { return q_; }
  // Row indices of X_in = x(n-1) and X_out = x(n) within sequences, and of
  // each sequence's first frame (which gets the 1/2 x_1^T x_1 prior).
  const std::vector<int>& in_index() const { return in_index_; }
  const std::vector<int>& out_index() const { return out_index_; }
  const std::vector<int>& first_index() const { return first_index_; }
  const std::vector<int>& inducing_y() const { return inducing_y_; }
  const std::vector<int>& inducing_x() const { return inducing_x_; }

  VecX Pack(const MatX& x, const VecX& log_alpha, const VecX& log_beta, const VecX& log_w) const;
  void Unpack(const VecX& p, MatX* x, VecX* log_alpha, VecX* log_beta, VecX* log_w) const;

  // The soft box of GpdmOptions::max_log_alpha4 / max_log_beta3 (+inf: off).
  void SetNoiseBox(double max_log_alpha4, double max_log_beta3) {
    max_log_alpha4_ = max_log_alpha4;
    max_log_beta3_ = max_log_beta3;
  }

  // The soft box of GpdmOptions::max_log_inverse_width / min_log_variance.
  void SetShapeBox(double max_log_inverse_width, double min_log_variance) {
    max_log_inverse_width_ = max_log_inverse_width;
    min_log_variance_ = min_log_variance;
  }

  // L(p); writes dL/dp when grad != nullptr. Returns +inf (gradient zero)
  // when K_X or K_Y cannot be factored even with jitter.
  double Evaluate(const VecX& p, VecX* grad) const;

 private:
  MatX y_;
  int q_;
  double dynamics_weight_;
  JitterOptions jitter_;
  std::vector<int> in_index_, out_index_, first_index_;
  std::vector<int> inducing_y_, inducing_x_;
  double max_log_alpha4_ = std::numeric_limits<double>::infinity();
  double max_log_beta3_ = std::numeric_limits<double>::infinity();
  double max_log_inverse_width_ = std::numeric_limits<double>::infinity();
  double min_log_variance_ = -std::numeric_limits<double>::infinity();
};

struct GpdmTrainingSummary {
  double objective = 0.0;      // final L (docs/design.md 3)
  double initial_objective = 0.0;
  int iterations = 0;
  int evaluations = 0;
  double time_s = 0.0;
  StopReason reason = StopReason::kMaxIterations;
  std::string message;         // LBFGS++ message when the line search failed
  double gradient_norm = 0.0;  // |dL/dp| at the result (0 when unknown, e.g. old files)
  bool balanced = false;
  // The options the model was trained with, as key=value text (model files
  // store them under "train.").
  std::vector<std::pair<std::string, std::string>> options;
};

// A learned GPDM: everything a prediction needs. Prediction functions are
// const, thread-safe and do not allocate.
class GpdmModel {
 public:
  GpdmModel() = default;
  // Builds the model from learned values: factors K_X and K_Y (jitter only
  // when needed) and precomputes A_X = K_X^-1 X_out and A_Y = K_Y^-1 Y.
  // y_centred: N x D_kept. Throws std::runtime_error when a kernel matrix
  // cannot be factored.
  // With inducing_x / inducing_y (rows of latent; empty = exact) the
  // mappings are DTC and A_X, A_Y hold M_x and M_y rows:
  // A = (s2 K_uu + K_uf K_fu)^-1 K_uf T (docs/design.md: Sparse approximation).
  GpdmModel(const MatX& latent, const std::vector<int>& sequence_lengths,
            const Kernel& dynamics, const Kernel& observation, const VecX& log_w,
            const VecX& data_mean, const std::vector<int>& kept_columns,
            const MatX& y_centred, const JitterOptions& jitter = {},
            const std::vector<int>& inducing_x = {}, const std::vector<int>& inducing_y = {});
  // Reassembles a model from stored parts (model_io); no factorisation.
  static GpdmModel FromParts(const MatX& latent, const std::vector<int>& sequence_lengths,
                             const Kernel& dynamics, const Kernel& observation,
                             const VecX& log_w, const VecX& data_mean,
                             const std::vector<int>& kept_columns, const MatX& a_x,
                             const MatX& a_y, double jitter_x, double jitter_y,
                             const std::vector<int>& inducing_x = {},
                             const std::vector<int>& inducing_y = {});

  bool empty() const { return latent_.rows() == 0; }
  int NumFrames() const { return static_cast<int>(latent_.rows()); }
  int LatentDim() const { return static_cast<int>(latent_.cols()); }
  // Full data dimension, constant columns included.
  int DataDim() const { return static_cast<int>(data_mean_.size()); }
  int NumSequences() const { return static_cast<int>(sequence_lengths_.size()); }
  const std::vector<int>& sequence_lengths() const { return sequence_lengths_; }
  // Index of the first frame of sequence s.
  int SequenceStart(int s) const { return sequence_starts_.at(s); }

  // Training latent points, N x q (row n = frame n).
  const MatX& latent() const { return latent_; }
  // Latent point of training frame n (q = 3).
  LatentPoint TrainingLatent(int frame) const;
  // Training frame whose latent point is nearest to x (Euclidean; q = 3).
  int NearestTrainingFrame(const LatentPoint& x) const;

  const Kernel& dynamics_kernel() const { return dynamics_; }
  const Kernel& observation_kernel() const { return observation_; }
  // ln w_d of the kept columns (W = diag(w), docs/design.md 3).
  const VecX& log_w() const { return log_w_; }
  // Mean of every data column (constant columns predict exactly this).
  const VecX& data_mean() const { return data_mean_; }
  const std::vector<int>& kept_columns() const { return kept_columns_; }
  const std::vector<int>& constant_columns() const { return constant_columns_; }
  // Rows of X used as X_in and X_out (transitions within sequences).
  const std::vector<int>& in_index() const { return in_index_; }
  const std::vector<int>& out_index() const { return out_index_; }
  // A_X = K_X^-1 X_out (N_in x q) and A_Y = K_Y^-1 Y (N x D_kept, centred);
  // for a sparse model the DTC weights, M_x x q and M_y x D_kept.
  const MatX& a_x() const { return a_x_; }
  const MatX& a_y() const { return a_y_; }
  // Sparse models: the latent rows that are the inducing inputs of the
  // dynamics and of the observation mapping; empty for an exact model.
  const std::vector<int>& inducing_x() const { return inducing_x_; }
  const std::vector<int>& inducing_y() const { return inducing_y_; }
  bool sparse() const { return !inducing_y_.empty(); }
  // Jitter added to K_X / K_Y (sparse: to K_uu; 0 when none was needed).
  double jitter_x() const { return jitter_x_; }
  double jitter_y() const { return jitter_y_; }

  // Training record (filled by TrainGpdm and by the loader).
  const GpdmTrainingSummary& training() const { return training_; }
  void set_training(const GpdmTrainingSummary& t) { training_ = t; }

  // mu_X(x) = X_out^T K_X^-1 k_X(x) = A_X^T k_X(x), paper eq. 21 (q = 3).
  LatentPoint MeanDynamics(const LatentPoint& x) const;
  // Eq. 21 for any q; out has q entries.
  void MeanDynamicsAnyDim(const Eigen::Ref<const VecX>& x, Eigen::Ref<VecX> out) const;
  // mu_Y(x) = mean + Y^T K_Y^-1 k_Y(x) = mean + A_Y^T k_Y(x), paper eq. 22;
  // y has DataDim() entries (constant columns get their value). q = 3.
  void MeanObservation(const LatentPoint& x, Eigen::Ref<VecX> y) const;
  // Eq. 22 for any q.
  void MeanObservationAnyDim(const Eigen::Ref<const VecX>& x, Eigen::Ref<VecX> y) const;

  // Latent trajectory by eq. 19: row 0 = start, row n = mu_X(row n-1).
  MatX SimulateLatent(const Eigen::Ref<const VecX>& start, int num_frames) const;
  // mu_Y of every row of latent (eq. 20, 22): rows x DataDim().
  MatX Reconstruct(const MatX& latent) const;

  // Mean squared second difference over mean squared first difference of
  // the training latent path, within sequences: (2 sin(dt/2))^2 ~ dt^2 for a
  // circle traversed at dt radians per frame, ~6 for white noise.
  double LatentSmoothness() const;

  // Factors K_X and K_Y for the variances; call once after loading and before
  // sharing across threads (the trainer does it). Not needed for the means.
  void PrepareVariance();
  bool HasVariance() const { return factor_x_ != nullptr || sparse_x_ != nullptr; }
  // Frees the factors of PrepareVariance() (2 N^2 doubles): model sets of
  // thousands of views keep only what the means need.
  void ReleaseVariance() {
    factor_x_.reset();
    factor_y_.reset();
    sparse_x_.reset();
    sparse_y_.reset();
  }
  // Dynamics predictive variance k_X(x,x) + 1/a4 - k^T K_X^-1 k (the same for
  // every latent dimension). workspace is resized once, then reused.
  double DynamicsVariance(const Eigen::Ref<const VecX>& x, VecX* workspace) const;
  // Observation predictive variance in W-scaled units, k_Y(x,x) + 1/b3 -
  // k^T K_Y^-1 k; kept column d has variance value / w_d^2.
  double ObservationVariance(const Eigen::Ref<const VecX>& x, VecX* workspace) const;

 private:
  void BuildIndex();
  void ScatterObservation(Eigen::Ref<VecX> y) const;

  MatX latent_;                     // N x q
  MatX latent_t_;                   // q x N
  MatX x_in_t_;                     // q x N_in
  std::vector<int> sequence_lengths_, sequence_starts_;
  std::vector<int> in_index_, out_index_;
  Kernel dynamics_{KernelType::kGpdmDynamics};
  Kernel observation_{KernelType::kGpdmObservation};
  VecX log_w_;
  VecX data_mean_;
  std::vector<int> kept_columns_, constant_columns_;
  std::vector<int> inducing_x_, inducing_y_;  // empty: exact
  MatX dyn_support_t_;              // q x S_x: X_in, or X_u of the dynamics
  MatX obs_support_t_;              // q x S_y: X, or X_u of the observation
  MatX a_x_, a_x_t_;                // S_x x q, q x S_x
  MatX a_y_;                        // N x D_kept
  MatX a_y_t_;                      // D_kept x N
  double jitter_x_ = 0.0, jitter_y_ = 0.0;
  GpdmTrainingSummary training_;
  std::shared_ptr<const Eigen::LLT<MatX>> factor_x_, factor_y_;
  std::shared_ptr<const DtcVarianceFactors> sparse_x_, sparse_y_;
};

// Learns a GPDM from several sequences (each N_s x D, N_s >= 2): centres the
// data, drops constant columns, initialises X by PCA and minimises L jointly
// over X, ln alpha, ln beta and ln W with L-BFGS. Reports (iteration,
// objective) per iteration. Throws OptionsError for bad options and
// std::invalid_argument for bad data.
GpdmModel TrainGpdm(const std::vector<MatX>& sequences, const GpdmOptions& options,
                    const ProgressCallback& progress = {});
// One sequence.
GpdmModel TrainGpdm(const MatX& sequence, const GpdmOptions& options,
                    const ProgressCallback& progress = {});

}  // namespace hgpt
