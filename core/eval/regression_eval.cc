#include "core/eval/regression_eval.h"
#include "core/common/check_option.h"

#include <Eigen/QR>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/common/error.h"
#include "core/eval/metrics.h"
#include "core/gp/pca.h"
#include "core/gp/random.h"

namespace hgpt {

std::string PartialLatentInitName(PartialLatentInit init) {
  switch (init) {
    case PartialLatentInit::kPca:
      return "pca";
    case PartialLatentInit::kPcaNoise:
      return "pca_noise";
    case PartialLatentInit::kRandomRotation:
      return "rotation";
    case PartialLatentInit::kRandom:
      return "random";
  }
  return "?";
}

bool PartialLatentInitFromName(const std::string& name, PartialLatentInit* init) {
  for (PartialLatentInit i : {PartialLatentInit::kPca, PartialLatentInit::kPcaNoise,
                              PartialLatentInit::kRandomRotation, PartialLatentInit::kRandom}) {
    if (PartialLatentInitName(i) == name) {
      *init = i;
      return true;
    }
  }
  return false;
}

bool RegressionEvalOptions::Check(std::string* error) const {
  const OptionFailure fail(error);
  if (!(fps > 0.0)) return fail("fps must be > 0 (got " + std::to_string(fps) + ")");
  if (max_training_frames < 0)
    return fail("max_training_frames must be >= 0 (got " + std::to_string(max_training_frames) + ")");
  if (start_frame < 0) return fail("start_frame must be >= 0 (got " + std::to_string(start_frame) + ")");
  if (num_frames < 1) return fail("num_frames must be >= 1 (got " + std::to_string(num_frames) + ")");
  if (kernels.empty()) return fail("kernels must not be empty");
  if (!(min_moving_std_deg >= 0.0))
    return fail("min_moving_std_deg must be >= 0 (got " + std::to_string(min_moving_std_deg) + ")");
  const bool uses_noise =
      partial_init == PartialLatentInit::kPcaNoise || partial_init == PartialLatentInit::kRandom;
  if (uses_noise && !(partial_init_noise > 0.0))
    return fail("partial_init_noise must be > 0 for partial_init " + PartialLatentInitName(partial_init) +
                " (got " + std::to_string(partial_init_noise) + ")");
  if (partial_gpdm.initial_latent.size() > 0 || partial_gpdm.init_noise != 0.0)
    return fail("partial_gpdm.initial_latent / init_noise must be unset (choose partial_init)");
  std::string sub;
  if (!full_gpdm.Check(&sub)) return fail("full_gpdm." + sub);
  if (!partial_gpdm.Check(&sub)) return fail("partial_gpdm." + sub);
  if (full_gpdm.latent_dim != 3 || partial_gpdm.latent_dim != 3)
    return fail("full_gpdm.latent_dim and partial_gpdm.latent_dim must be 3 (paper 3.1)");
  for (KernelType k : kernels) {
    GpRegressionOptions r = regression;
    r.kernel = k;
    if (!r.Check(&sub)) return fail("regression." + sub);
  }
  return true;
}

double PaperRegressionErrorDeg(KernelType kernel) {
  switch (kernel) {
    case KernelType::kLinear:
      return 38.0;
    case KernelType::kRbf:
      return 1.0;
    case KernelType::kLinearRbf:
      return 39.2;
    default:
      return std::numeric_limits<double>::quiet_NaN();
  }
}

double ExtremityErrorDeg(const MatX& y_all_star, const MatX& y_part_star,
                         const std::vector<int>& extremity_columns,
                         const std::vector<int>& evaluated_columns) {
  if (y_all_star.rows() != y_part_star.rows())
    throw std::invalid_argument("ExtremityErrorDeg: frame counts differ");
  if (static_cast<size_t>(y_part_star.cols()) != extremity_columns.size())
    throw std::invalid_argument("ExtremityErrorDeg: the partial data has " + std::to_string(y_part_star.cols()) +
                                " columns but " + std::to_string(extremity_columns.size()) +
                                " extremity columns are named");
  if (evaluated_columns.empty()) throw std::invalid_argument("ExtremityErrorDeg: no evaluated columns");
  const Eigen::Index f = y_all_star.rows();
  const Eigen::Index e = static_cast<Eigen::Index>(evaluated_columns.size());
  MatX from_all(f, e), from_part(f, e);
  for (Eigen::Index k = 0; k < e; ++k) {
    const int c = evaluated_columns[k];
    const auto it = std::find(extremity_columns.begin(), extremity_columns.end(), c);
    if (it == extremity_columns.end() || c < 0 || c >= y_all_star.cols())
      throw std::invalid_argument("ExtremityErrorDeg: column " + std::to_string(c) + " is not an extremity column");
    from_all.col(k) = y_all_star.col(c);
    from_part.col(k) = y_part_star.col(it - extremity_columns.begin());
  }
  return RmsAngleErrorDeg(from_all, from_part);
}

double LatentPairErrorDeg(const GpdmModel& full, const GpdmModel& partial, const MatX& full_latent,
                          const MatX& partial_latent, const std::vector<int>& extremity_columns,
                          const std::vector<int>& evaluated_columns) {
  return ExtremityErrorDeg(full.Reconstruct(full_latent), partial.Reconstruct(partial_latent), extremity_columns,
                           evaluated_columns);
}

MatX LiftLatent(const GpRegression& r, const MatX& x_part) {
  if (x_part.cols() != r.InputDim())
    throw std::invalid_argument("LiftLatent: points have " + std::to_string(x_part.cols()) +
                                " dimensions, the regression takes " + std::to_string(r.InputDim()));
  MatX out(x_part.rows(), r.OutputDim());
  VecX y(r.OutputDim());
  for (Eigen::Index i = 0; i < x_part.rows(); ++i) {
    r.PredictMeanAnyDim(x_part.row(i).transpose(), y);
    out.row(i) = y.transpose();
  }
  return out;
}

double LinearMapR2(const MatX& source, const MatX& target, bool affine) {
  if (source.rows() != target.rows() || source.rows() < 2)
    throw std::invalid_argument("LinearMapR2: need >= 2 rows with matching counts");
  MatX a = source;
  if (affine) {
    a.conservativeResize(Eigen::NoChange, source.cols() + 1);
    a.col(source.cols()).setOnes();
  }
  const MatX b = a.colPivHouseholderQr().solve(target);
  const double ss_res = (target - a * b).squaredNorm();
  const double ss_tot = (target.rowwise() - target.colwise().mean()).squaredNorm();
  return ss_tot > 0.0 ? 1.0 - ss_res / ss_tot : 1.0;
}

namespace {

// The unit-std PCA start of a part's data (core/gp/pca.h) that the
// rotations and the noise are applied to. It divides by the column std where
// TrainGpdm multiplies by its weights W: the same start up to rounding.
MatX PcaLatent(const MatX& y, double constant_tolerance) {
  PcaLatentOptions options;
  options.constant_column_tolerance = constant_tolerance;
  options.scaling = PcaColumnScaling::kInverseStd;
  return PcaLatentStart(y, 3, options);
}

// A uniformly distributed rotation (QR of a Gaussian matrix, signs fixed).
Mat3 RandomRotation(GpRandom* random) {
  const Mat3 g = random->NormalMatrix(3, 3);
  const Eigen::HouseholderQR<Mat3> qr(g);
  Mat3 q = qr.householderQ();
  const Mat3 r = qr.matrixQR().template triangularView<Eigen::Upper>();
  for (int k = 0; k < 3; ++k)
    if (r(k, k) < 0.0) q.col(k) = -q.col(k);
  if (q.determinant() < 0.0) q.col(0) = -q.col(0);
  return q;
}

}  // namespace

RegressionEvalResult RunRegressionEval(const Motion& motion, const std::string& motion_name,
                                       const RegressionEvalOptions& options, const ProgressCallback& progress) {
  ThrowIfInvalid(options);
  const auto t0 = std::chrono::steady_clock::now();
  const Motion sub = Subsample(motion, options.fps);
  FeatureSet features = ExtractFeatures(sub);
  MatX y_all = features.y_all;
  if (options.max_training_frames > 0 && y_all.rows() > options.max_training_frames)
    y_all.conservativeResize(options.max_training_frames, Eigen::NoChange);
  const int n = static_cast<int>(y_all.rows());
  if (n < 8) throw InputError(motion_name, "E1 needs >= 8 frames at " + std::to_string(options.fps) + " fps (got " +
                                               std::to_string(n) + ")");
  if (options.start_frame >= n)
    throw InputError(motion_name, "start frame " + std::to_string(options.start_frame) + " is beyond the " +
                                      std::to_string(n) + " training frames");

  RegressionEvalResult result;
  result.num_training_frames = n;
  result.fps = sub.fps;
  try {
    result.extremity_columns = ExtremityAngleColumns(features);
  } catch (const InputError& e) {
    throw InputError(motion_name, e.what());
  }
  const std::vector<int>& ext = result.extremity_columns;
  MatX y_part(n, static_cast<Eigen::Index>(ext.size()));
  for (size_t j = 0; j < ext.size(); ++j) y_part.col(static_cast<Eigen::Index>(j)) = y_all.col(ext[j]);
  for (int j : MovingColumns(y_part, options.min_moving_std_deg)) {
    result.evaluated_columns.push_back(ext[j]);
    result.evaluated_names.push_back(features.names[ext[j]]);
  }
  if (result.evaluated_columns.empty()) throw InputError(motion_name, "no extremity DOF moves");

  // Models (paper 4.1.3 "動作モデル学習"): one GPDM per part, same frames.
  GpdmOptions full_options = options.full_gpdm;
  full_options.progress_stage = "gpdm full-body " + motion_name;
  result.full = TrainGpdm(y_all, full_options, progress);

  GpdmOptions partial_options = options.partial_gpdm;
  partial_options.progress_stage = "gpdm extremity angles " + motion_name;
  partial_options.seed = options.init_seed;
  GpRandom random(options.init_seed, /*stream=*/0x65316931ull);
  const MatX pca_part = PcaLatent(y_part, partial_options.constant_column_tolerance);
  MatX partial_start = pca_part;
  switch (options.partial_init) {
    case PartialLatentInit::kPca:
      break;
    case PartialLatentInit::kPcaNoise:
      partial_start += options.partial_init_noise * random.NormalMatrix(n, 3);
      break;
    case PartialLatentInit::kRandomRotation:
      partial_start = pca_part * RandomRotation(&random).transpose();
      break;
    case PartialLatentInit::kRandom:
      partial_start = options.partial_init_noise * random.NormalMatrix(n, 3);
      break;
  }
  // PCA itself is left to TrainGpdm (the same start up to rounding, recorded
  // as "pca").
  if (options.partial_init != PartialLatentInit::kPca) partial_options.initial_latent = partial_start;
  result.initial_linear_map_r2 =
      LinearMapR2(partial_start, PcaLatent(y_all, options.full_gpdm.constant_column_tolerance), false);
  result.partial = TrainGpdm(y_part, partial_options, progress);

  const MatX& x_all = result.full.latent();
  const MatX& x_part = result.partial.latent();
  result.linear_map_r2 = LinearMapR2(x_part, x_all, /*affine=*/false);
  result.affine_map_r2 = LinearMapR2(x_part, x_all, /*affine=*/true);
  result.training_correspondence_error_deg =
      LatentPairErrorDeg(result.full, result.partial, x_all, x_part, ext, result.evaluated_columns);

  // Simulation data (eq. 19) from a training latent point, and the partial
  // model's own reconstruction of it (eq. 20, 22): the reference.
  result.simulated_partial_latent =
      result.partial.SimulateLatent(x_part.row(options.start_frame).transpose(), options.num_frames);
  result.partial_reconstruction = result.partial.Reconstruct(result.simulated_partial_latent);
  const MatX mean_latent = x_all.colwise().mean().replicate(options.num_frames, 1);
  result.mean_latent_error_deg = ExtremityErrorDeg(result.full.Reconstruct(mean_latent), result.partial_reconstruction,
                                                   ext, result.evaluated_columns);

  const int num_kernels = static_cast<int>(options.kernels.size());
  for (int k = 0; k < num_kernels; ++k) {
    GpRegressionOptions ro = options.regression;
    ro.kernel = options.kernels[k];
    const GpRegressionFit fit = FitGpRegression(x_part, x_all, ro);
    RegressionKernelResult row;
    row.kernel = ro.kernel;
    row.paper_rms_error_deg = PaperRegressionErrorDeg(ro.kernel);
    row.neg_log_likelihood = fit.neg_log_likelihood;
    row.log_params = fit.model.kernel().log_params();
    row.fit_time_s = fit.time_s;
    row.training_lift_rms = std::sqrt((LiftLatent(fit.model, x_part) - x_all).rowwise().squaredNorm().mean());
    row.predicted_full_latent = LiftLatent(fit.model, result.simulated_partial_latent);
    row.rms_error_deg = ExtremityErrorDeg(result.full.Reconstruct(row.predicted_full_latent),
                                          result.partial_reconstruction, ext, result.evaluated_columns);
    Report(progress, {"E1 regression " + motion_name, k + 1, num_kernels, row.rms_error_deg, "rms_deg"});
    result.rows.push_back(std::move(row));
  }
  result.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

}  // namespace hgpt
