#pragma once
// The hierarchical model set (paper sections 3 and 5.1, Fig. 7): a full-body
// GPDM on y_all, and for every view V of a view grid a partial GPDM on the
// 2-D extremity projections relative to the pelvis (weak perspective at
// S = 1, so in metres) plus the GP regression r_V: x_part -> x_all (RBF,
// paper 3.2). Every model is learned on the same training frames.

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/common/progress.h"
#include "core/geometry/view_sphere.h"
#include "core/gp/gp_regression.h"
#include "core/gp/gpdm.h"
#include "core/mocap/extremities.h"
#include "core/mocap/features.h"
#include "core/mocap/skeleton.h"

namespace hgpt {

// How each per-view latent space starts before optimisation.
enum class ViewLatentInit {
  kPca,         // PCA of the view's own 2-D data (the paper's GPDM default)
  kFullLatent,  // the learned full-body latent X_all: views start aligned,
                // so r_V starts near the identity and neighbours agree
};

struct ModelSetOptions {
  // Frame rate the training motions are subsampled to (CMU is 120 fps).
  double fps = 30.0;
  // The view sphere (paper 5.3.1: every 5 degrees).
  ViewGridOptions grid;
  // Full-body GPDM settings.
  GpdmOptions full_gpdm;
  // Per-view partial GPDM settings.
  GpdmOptions view_gpdm;
  // Start of every per-view latent space.
  ViewLatentInit view_init = ViewLatentInit::kFullLatent;
  // r_V: x_part -> x_all (paper: RBF).
  GpRegressionOptions lift;
  // The sparse default (docs/design.md: Sparse approximation): with more
  // than sparse_above_frames training frames (> 0; 0: never), every model
  // above whose inducing_points is 0 uses sparse_inducing_points (> 0).
  int sparse_above_frames = 400;
  int sparse_inducing_points = 64;
  // Threads for per-view training (0: all cores). Results do not depend on it.
  int max_threads = 0;
  // Views trained between two checkpoints (see TrainModelSet).
  int checkpoint_views = 64;
  // A chunk's checkpoint is skipped unless this many seconds (>= 0) passed
  // since the last one; the last chunk of a motion always checkpoints. Saving
  // a 5-degree sphere (hundreds of MB) after every 64 views cost minutes of a
  // single thread; the models do not depend on it.
  double checkpoint_seconds = 0.0;
  // Warm-started views (docs/design.md: Warm-started views). With
  // view_anchor_step_deg > 0 (it must divide 360 and the elevation range of
  // `grid`), the views of the coarser grid of that step, the anchors, are
  // trained first as every view is without it; every view of `grid` then
  // starts from its nearest anchor's latent points and kernel parameters and
  // runs view_refine_iterations (> 0) L-BFGS iterations. A view where an
  // anchor is takes the anchor's model. 0: every view starts from the
  // full-body latent and runs view_gpdm's iterations.
  double view_anchor_step_deg = 0.0;
  int view_refine_iterations = 40;
  ModelSetOptions();
  bool Check(std::string* error) const;
};

// One view's partial model.
struct ViewModel {
  GpdmModel gpdm;      // on 10-D projections (metres at S = 1)
  GpRegression lift;   // r_V: x_part -> x_all
  double mean_step = 0.0;  // mean latent step length of the training path
};

// A training trial: a motion and a label for messages.
struct TrainingTrial {
  std::string name;
  Motion motion;
};

class HierarchicalModelSet {
 public:
  // Everything about the training data that tracking and evaluation need.
  Skeleton skeleton;                 // the training skeleton (reconstruction)
  FeatureSet layout;                 // y_all column layout (names, channels)
  std::vector<std::string> trial_names;
  std::vector<int> sequence_lengths; // frames per training trial
  MatX y_all;                        // N x D training features (degrees)
  MatX extremities;                  // N x 15, heading frame, relative to the pelvis
  std::vector<RootMotion> root;      // N training root motions
  double fps = 30.0;
  // The hgptrack version that wrote the file it was loaded from (archive
  // header key hgptrack_version); empty for older files and for a set that
  // was trained in this process.
  std::string hgptrack_version;

  GpdmModel full;                    // full-body GPDM
  double full_mean_step = 0.0;       // mean latent step of the full model
  ViewGridOptions grid_options;
  std::vector<ViewModel> views;      // one per grid view (may be empty)

  // Several motions in one set (docs/design.md: Several motions): this
  // object is motion 0, labelled motion_label; other_motions hold the
  // others, each a complete set of its own trials on the same skeleton,
  // feature layout, frame rate and view grid (their own other_motions are
  // empty). A set trained on one motion has no other_motions.
  std::string motion_label = kDefaultMotionLabel;
  std::vector<HierarchicalModelSet> other_motions;
  static constexpr const char* kDefaultMotionLabel = "default";
  int NumMotions() const { return 1 + static_cast<int>(other_motions.size()); }
  // Motion m: *this for m = 0, else other_motions[m - 1]. Throws
  // std::out_of_range for another m.
  const HierarchicalModelSet& MotionModels(int m) const;
  std::vector<std::string> MotionLabels() const;
  // Index of the motion labelled `label`, or -1.
  int FindMotion(const std::string& label) const;
  // Adds `motion` (a single-motion set) as the next motion. Throws
  // InputError (naming `source`) when its label is empty or taken, or its
  // skeleton, layout, frame rate or grid differ from motion 0's.
  void AddMotion(HierarchicalModelSet motion, const std::string& source);

  ViewGrid grid() const { return ViewGrid(grid_options); }
  // Views whose models are learned (a checkpoint may hold fewer than the grid).
  int NumTrainedViews() const;
  // Every grid view has its models.
  bool Complete() const { return NumTrainedViews() == grid().Size() && static_cast<int>(views.size()) == grid().Size(); }
  int NumFrames() const { return static_cast<int>(y_all.rows()); }
  std::vector<int> SequenceStarts() const;
  // Training frame whose y_all is nearest to `y` (paper 5.2: the frame whose
  // root motion drives the view change).
  int NearestTrainingFrameY(const VecX& y) const;
  // Root motion from training frame k to the next one (within its sequence;
  // the last frame of a sequence repeats its own step).
  const RootMotion& NextStep(int k) const;
  // Pelvis height above the ground of the first training frame, metres (where
  // outputs stand the heading-frame pose); kDefaultPelvisHeightM with no root motion.
  double PelvisHeightM() const { return root.empty() ? kDefaultPelvisHeightM : root.front().height_m; }
  static constexpr double kDefaultPelvisHeightM = 0.95;
};

// Per-view training data: the projections of the training extremities for a
// view at S = 1 (N x 10, metres), split into the training sequences.
std::vector<MatX> ViewTrainingSequences(const HierarchicalModelSet& set, const ViewAngles& view);

// Called on the training thread after each chunk of views with the set so
// far (untrained views have empty models), e.g. to save a checkpoint.
using ModelSetCheckpoint = std::function<void(const HierarchicalModelSet& partial)>;

// Learns the full-body model and every per-view model (TBB over views, in
// chunks of options.checkpoint_views). Trials must share one skeleton.
// `resume`, when given, is a partial set from an earlier run on the same
// trials and settings: its full model and trained views are kept and only
// the missing views are learned (InputError when it does not match).
// Progress: one event per full-model iteration, then one per view.
HierarchicalModelSet TrainModelSet(const std::vector<TrainingTrial>& trials, const ModelSetOptions& options,
                                   const ProgressCallback& progress = {}, const ModelSetCheckpoint& checkpoint = {},
                                   const HierarchicalModelSet* resume = nullptr);

// The trials of one motion of a set, e.g. {"jog", {35_17, 35_18, ...}}.
struct MotionGroup {
  std::string label;
  std::vector<TrainingTrial> trials;
};

// TrainModelSet for every group, in order, as one set of several motions
// (motion 0 = groups[0]). Labels must be distinct and not empty, every group
// must have trials and all trials one skeleton (InputError otherwise).
// `checkpoint` gets the finished motions plus the one in training; `resume`
// (an earlier run's file) keeps every motion of the same label that is
// complete and resumes a partial one (InputError when its trials differ).
HierarchicalModelSet TrainMotionSet(const std::vector<MotionGroup>& groups, const ModelSetOptions& options,
                                    const ProgressCallback& progress = {}, const ModelSetCheckpoint& checkpoint = {},
                                    const HierarchicalModelSet* resume = nullptr);

// The extremity-angle partial GPDM of paper 4.1 (docs/design.md 5, E1): a GPDM on the
// joint angles of the extremity bones (ExtremityAngleColumns) of the set's
// training frames, same sequences. Optional beside a model set.
struct PartialAnglesModel {
  GpdmModel gpdm;                  // g_part, f_part over the extremity angles
  std::vector<int> y_all_columns;  // y_all column of each of its data columns
  bool empty() const { return gpdm.empty(); }
};

// Learns the extremity-angle partial GPDM (paper 3.1 on the data of 4.1) on
// the training frames of `set` (its y_all, layout and sequence lengths).
// Throws InputError when the layout has no extremity columns.
PartialAnglesModel TrainPartialAnglesModel(const HierarchicalModelSet& set, const GpdmOptions& options,
                                           const ProgressCallback& progress = {});

// Mean distance between consecutive training latent points (within sequences).
double MeanLatentStep(const GpdmModel& model);

}  // namespace hgpt
