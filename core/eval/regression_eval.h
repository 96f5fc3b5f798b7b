#pragma once
// Experiment E1 (paper 4.1.3, Fig. 2 and 3; docs/design.md section 5): how well a
// GP regression r: x_part -> x_all lifts partial latent points to the
// full-body latent space, for the three kernels of paper 4.1.2.
//
// Protocol: learn a full-body GPDM on y_all of one motion and a partial GPDM
// on the extremity-angle columns of the same frames; fit r per kernel by
// maximising the marginal likelihood (eq. 12, 13); generate partial latent
// frames with eq. 19 from a training latent point, lift them with r (eq. 24),
// reconstruct y_all with g_all (eq. 20, 22) and compare its extremity DOFs
// with the partial model's own reconstruction of the same frames (RMS over
// DOFs and frames, degrees).

#include <string>
#include <vector>

#include "core/common/eigen_types.h"
#include "core/common/progress.h"
#include "core/gp/gp_regression.h"
#include "core/gp/gpdm.h"
#include "core/gp/kernels.h"
#include "core/mocap/features.h"
#include "core/mocap/skeleton.h"

namespace hgpt {

// How the partial model's latent space starts before GPDM optimisation. The
// kernel ordering of E1 depends on how (non)linearly the two learned latent
// spaces are related (docs/design.md 5), which this controls.
enum class PartialLatentInit {
  kPca,             // PCA of the partial data (the paper's GPDM default)
  kPcaNoise,        // PCA plus Gaussian noise of std partial_init_noise
  kRandomRotation,  // PCA times a random 3-D rotation (a control: the GPDM
                    // objective and the linear kernel are rotation invariant)
  kRandom,          // i.i.d. Gaussian points of std partial_init_noise (no PCA)
};

// Stable names "pca", "pca_noise", "rotation", "random".
std::string PartialLatentInitName(PartialLatentInit init);
// Inverse of PartialLatentInitName; returns false for an unknown name.
bool PartialLatentInitFromName(const std::string& name, PartialLatentInit* init);

struct RegressionEvalOptions {
  // Training frame rate; the motion is subsampled to it (CMU is 120 fps).
  double fps = 30.0;
  // Training frames after subsampling: the first max_training_frames (0: all).
  int max_training_frames = 0;
  // Full-body GPDM on y_all (paper 3.1; PCA initialisation).
  GpdmOptions full_gpdm;
  // Partial GPDM on the extremity angles; its initial_latent and init_noise
  // are set from partial_init (leave them empty / 0 here).
  GpdmOptions partial_gpdm;
  // Start of the partial latent space.
  PartialLatentInit partial_init = PartialLatentInit::kPca;
  // Noise std for kPcaNoise and kRandom, in units of the unit-std PCA latent
  // (> 0 when used).
  double partial_init_noise = 0.5;
  // Seed of the rotation / noise of partial_init.
  uint64_t init_seed = 1;
  // Settings of r (paper 3.2); the kernel field is replaced by each of `kernels`.
  GpRegressionOptions regression;
  // Kernels compared (paper 4.1.2: linear, RBF, linear + RBF); not empty.
  std::vector<KernelType> kernels = {KernelType::kLinear, KernelType::kRbf, KernelType::kLinearRbf};
  // Training frame whose partial latent point starts the simulation (>= 0,
  // < the number of training frames).
  int start_frame = 0;
  // Simulated frames, the start included (paper: 30; >= 1).
  int num_frames = 30;
  // An extremity DOF is evaluated when its training std exceeds this
  // (degrees, >= 0): constant channels such as CMU's fingers only dilute the
  // average.
  double min_moving_std_deg = 1e-6;
  bool Check(std::string* error) const;
};

// One row of the E1 table: one kernel of r.
struct RegressionKernelResult {
  KernelType kernel = KernelType::kRbf;
  double rms_error_deg = 0.0;         // E1 error (paper Fig. 3)
  double paper_rms_error_deg = 0.0;   // the paper's figure for this kernel (walk)
  // RMS distance between r(x_part(i)) and x_all(i) over the training frames
  // (how well r fits the training correspondence, latent units).
  double training_lift_rms = 0.0;
  double neg_log_likelihood = 0.0;    // eq. 12 negated, at the chosen restart
  VecX log_params;                    // the learned kernel log-parameters
  double fit_time_s = 0.0;
  MatX predicted_full_latent;         // X_all* = r(X_part*), num_frames x 3 (eq. 24)
};

// Everything E1 learns and measures for one motion.
struct RegressionEvalResult {
  int num_training_frames = 0;
  double fps = 0.0;
  std::vector<int> extremity_columns;      // y_all columns of the partial data
  std::vector<int> evaluated_columns;      // the moving ones among them (y_all indices)
  std::vector<std::string> evaluated_names;  // their labels ("lfoot.rx", ...)
  GpdmModel full;                          // g_all, f_all
  GpdmModel partial;                       // g_part, f_part
  MatX simulated_partial_latent;           // X_part*, num_frames x 3 (eq. 19)
  MatX partial_reconstruction;             // mu_Y_part(X_part*), num_frames x P (eq. 20, 22)
  std::vector<RegressionKernelResult> rows;  // in options.kernels order
  // R^2 of the least-squares map X_part -> X_all on the training frames:
  // through the origin (what the zero-mean linear kernel can express) and
  // affine. Near 1: the two latent spaces are nearly linearly related.
  double linear_map_r2 = 0.0;
  double affine_map_r2 = 0.0;
  // The same R^2 (through the origin) between the two latent spaces before
  // GPDM optimisation (PCA of y_all vs the partial_init start): how related
  // the initialisations are, before the optimiser bends them.
  double initial_linear_map_r2 = 0.0;
  // RMS over the evaluated DOFs and training frames between the exact
  // correspondence's reconstructions, g_all(x_all(i)) vs g_part(x_part(i)):
  // the floor of the E1 error when r were perfect.
  double training_correspondence_error_deg = 0.0;
  // The E1 error of a lift that carries no information: the mean training
  // x_all for every simulated frame. The scale the kernels are judged on.
  double mean_latent_error_deg = 0.0;
  double time_s = 0.0;                     // whole experiment
};

// The E1 error: RMS angle difference (degrees, wrapped; paper 4.1.3) between
// the extremity DOFs of a full-body reconstruction y_all_star (F x D_all) and
// a partial reconstruction y_part_star (F x P). extremity_columns[j] is the
// y_all column of partial column j; evaluated_columns (a subset of
// extremity_columns) picks the DOFs averaged over. Throws
// std::invalid_argument when the shapes or columns do not fit.
double ExtremityErrorDeg(const MatX& y_all_star, const MatX& y_part_star,
                         const std::vector<int>& extremity_columns,
                         const std::vector<int>& evaluated_columns);

// E1's comparison for given latent trajectories (rows are frames): g_all of
// full_latent (eq. 20, 22) against g_part of partial_latent, over the
// evaluated extremity DOFs.
double LatentPairErrorDeg(const GpdmModel& full, const GpdmModel& partial, const MatX& full_latent,
                          const MatX& partial_latent, const std::vector<int>& extremity_columns,
                          const std::vector<int>& evaluated_columns);

// Lifts every row of x_part with r (paper eq. 24): rows x r.OutputDim().
MatX LiftLatent(const GpRegression& r, const MatX& x_part);

// Coefficient of determination of the least-squares fit target ~ source * B
// (+ an intercept when affine): 1 - SS_res / SS_tot, SS_tot about the
// column means of target, summed over target columns.
double LinearMapR2(const MatX& source, const MatX& target, bool affine);

// Runs E1 on one motion (any frame rate; subsampled to options.fps).
// Progress: the two GPDM trainings by iteration, then one event per kernel.
// Throws OptionsError for bad options and InputError (naming `motion_name`)
// when the motion is too short or lacks extremity DOFs.
RegressionEvalResult RunRegressionEval(const Motion& motion, const std::string& motion_name,
                                       const RegressionEvalOptions& options,
                                       const ProgressCallback& progress = {});

// The paper's E1 figure (Fig. 3, walk) for a kernel: linear 38.0, RBF 1.0,
// linear + RBF 39.2 degrees; NaN for other kernels.
double PaperRegressionErrorDeg(KernelType kernel);

}  // namespace hgpt
