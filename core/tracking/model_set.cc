#include "core/tracking/model_set.h"
#include "core/common/check_option.h"

#include <tbb/global_control.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <mutex>
#include <stdexcept>

#include "core/common/error.h"
#include "core/common/parallel_for.h"

namespace hgpt {

ModelSetOptions::ModelSetOptions() {
  full_gpdm.progress_stage = "full-body gpdm";
  full_gpdm.minimize.max_iterations = 400;
  view_gpdm.progress_stage = "view gpdm";
  view_gpdm.minimize.max_iterations = 150;
  lift.kernel = KernelType::kRbf;
  lift.num_restarts = 2;
  lift.minimize.max_iterations = 200;
}

namespace {

// The coarser grid of the anchors (ModelSetOptions::view_anchor_step_deg).
ViewGridOptions AnchorGridOptions(const ModelSetOptions& options) {
  ViewGridOptions g = options.grid;
  g.theta_step_deg = g.phi_step_deg = options.view_anchor_step_deg;
  return g;
}

}  // namespace

bool ModelSetOptions::Check(std::string* error) const {
  const OptionFailure fail(error);
  if (!(fps > 0.0)) return fail("fps must be > 0 (got " + std::to_string(fps) + ")");
  if (max_threads < 0) return fail("max_threads must be >= 0 (got " + std::to_string(max_threads) + ")");
  if (sparse_above_frames < 0 || sparse_inducing_points <= 0)
    return fail("sparse_above_frames must be >= 0 and sparse_inducing_points > 0 (got " +
                std::to_string(sparse_above_frames) + ", " + std::to_string(sparse_inducing_points) + ")");
  if (checkpoint_views <= 0)
    return fail("checkpoint_views must be > 0 (got " + std::to_string(checkpoint_views) + ")");
  if (!(checkpoint_seconds >= 0.0) || !std::isfinite(checkpoint_seconds))
    return fail("checkpoint_seconds must be >= 0 (got " + std::to_string(checkpoint_seconds) + ")");
  std::string sub;
  if (!grid.Check(&sub)) return fail("grid: " + sub);
  if (!(view_anchor_step_deg >= 0.0) || !std::isfinite(view_anchor_step_deg))
    return fail("view_anchor_step_deg must be >= 0 (got " + std::to_string(view_anchor_step_deg) + ")");
  if (view_anchor_step_deg > 0.0) {
    if (!AnchorGridOptions(*this).Check(&sub)) return fail("view_anchor_step_deg: the anchor grid: " + sub);
    if (view_refine_iterations <= 0)
      return fail("view_refine_iterations must be > 0 (got " + std::to_string(view_refine_iterations) + ")");
  }
  if (!full_gpdm.Check(&sub)) return fail("full_gpdm: " + sub);
  if (!view_gpdm.Check(&sub)) return fail("view_gpdm: " + sub);
  if (!lift.Check(&sub)) return fail("lift: " + sub);
  if (full_gpdm.latent_dim != 3 || view_gpdm.latent_dim != 3)
    return fail("latent_dim must be 3 for the tracker (paper 3.1)");
  return true;
}

const HierarchicalModelSet& HierarchicalModelSet::MotionModels(int m) const {
  if (m == 0) return *this;
  if (m < 0 || m > static_cast<int>(other_motions.size()))
    throw std::out_of_range("MotionModels: motion " + std::to_string(m) + " of " + std::to_string(NumMotions()));
  return other_motions[m - 1];
}

std::vector<std::string> HierarchicalModelSet::MotionLabels() const {
  std::vector<std::string> labels{motion_label};
  for (const HierarchicalModelSet& m : other_motions) labels.push_back(m.motion_label);
  return labels;
}

int HierarchicalModelSet::FindMotion(const std::string& label) const {
  for (int m = 0; m < NumMotions(); ++m)
    if (MotionModels(m).motion_label == label) return m;
  return -1;
}

void HierarchicalModelSet::AddMotion(HierarchicalModelSet motion, const std::string& source) {
  if (motion.motion_label.empty()) throw InputError(source, "a motion needs a label");
  if (FindMotion(motion.motion_label) >= 0)
    throw InputError(source, "motion label '" + motion.motion_label + "' is used twice");
  if (!motion.other_motions.empty()) throw InputError(source, "motion '" + motion.motion_label + "' holds motions itself");
  if (!SameSkeleton(motion.skeleton, skeleton))
    throw InputError(source, "motion '" + motion.motion_label + "' is on another skeleton than motion '" +
                                 motion_label + "' (every motion of a set needs the same ASF or BVH skeleton)");
  if (motion.layout.names != layout.names)
    throw InputError(source, "motion '" + motion.motion_label + "' has other feature columns than motion '" +
                                 motion_label + "'");
  if (motion.fps != fps)
    throw InputError(source, "motion '" + motion.motion_label + "' is at " + std::to_string(motion.fps) +
                                 " fps, motion '" + motion_label + "' at " + std::to_string(fps));
  const ViewGridOptions& g = motion.grid_options;
  if (g.theta_step_deg != grid_options.theta_step_deg || g.theta_offset_deg != grid_options.theta_offset_deg ||
      g.phi_step_deg != grid_options.phi_step_deg || g.phi_min_deg != grid_options.phi_min_deg ||
      g.phi_max_deg != grid_options.phi_max_deg)
    throw InputError(source, "motion '" + motion.motion_label + "' has another view grid than motion '" +
                                 motion_label + "'");
  other_motions.push_back(std::move(motion));
}

int HierarchicalModelSet::NumTrainedViews() const {
  int n = 0;
  for (const ViewModel& v : views) n += v.gpdm.empty() ? 0 : 1;
  return n;
}

std::vector<int> HierarchicalModelSet::SequenceStarts() const {
  std::vector<int> starts;
  int s = 0;
  for (int len : sequence_lengths) {
    starts.push_back(s);
    s += len;
  }
  return starts;
}

int HierarchicalModelSet::NearestTrainingFrameY(const VecX& y) const {
  int best = 0;
  double best_d = std::numeric_limits<double>::infinity();
  for (int k = 0; k < y_all.rows(); ++k) {
    const double d = (y_all.row(k).transpose() - y).squaredNorm();
    if (d < best_d) {
      best_d = d;
      best = k;
    }
  }
  return best;
}

const RootMotion& HierarchicalModelSet::NextStep(int k) const {
  int start = 0;
  for (int len : sequence_lengths) {
    if (k < start + len) return k + 1 < start + len ? root[k + 1] : root[k];
    start += len;
  }
  throw std::out_of_range("NextStep: frame " + std::to_string(k) + " out of range");
}

double MeanLatentStep(const GpdmModel& model) {
  double sum = 0.0;
  int n = 0;
  for (size_t t = 0; t < model.in_index().size(); ++t) {
    sum += (model.latent().row(model.out_index()[t]) - model.latent().row(model.in_index()[t])).norm();
    ++n;
  }
  return n > 0 ? sum / n : 0.0;
}

std::vector<MatX> ViewTrainingSequences(const HierarchicalModelSet& set, const ViewAngles& view) {
  const MatX proj = ProjectExtremities(set.extremities, view, 1.0);
  std::vector<MatX> seqs;
  int start = 0;
  for (int len : set.sequence_lengths) {
    seqs.push_back(proj.middleRows(start, len));
    start += len;
  }
  return seqs;
}

HierarchicalModelSet TrainModelSet(const std::vector<TrainingTrial>& trials, const ModelSetOptions& options,
                                   const ProgressCallback& progress, const ModelSetCheckpoint& checkpoint,
                                   const HierarchicalModelSet* resume) {
  ThrowIfInvalid(options);
  if (trials.empty()) throw std::invalid_argument("TrainModelSet: no training trials");
  HierarchicalModelSet set;
  set.fps = options.fps;
  set.grid_options = options.grid;
  set.skeleton = trials.front().motion.skeleton;

  // Features of every trial at the training rate (docs/design.md 2).
  std::vector<MatX> y_seqs;
  std::vector<MatX> ext_seqs;
  int total = 0;
  for (const TrainingTrial& trial : trials) {
    if (trial.motion.skeleton.NumChannels() != set.skeleton.NumChannels())
      throw InputError(trial.name, "training trials must share one skeleton (channel counts differ)");
    const Motion sub = Subsample(trial.motion, options.fps);
    if (sub.NumFrames() < 4) throw InputError(trial.name, "too few frames at the training rate");
    FeatureSet f = ExtractFeatures(sub);
    ext_seqs.push_back(ExtremitiesInHeadingFrame(sub, f));
    y_seqs.push_back(f.y_all);
    set.trial_names.push_back(trial.name);
    set.sequence_lengths.push_back(sub.NumFrames());
    set.root.insert(set.root.end(), f.root.begin(), f.root.end());
    total += sub.NumFrames();
    if (set.layout.names.empty()) {
      set.layout.names = f.names;
      set.layout.channel_of_column = f.channel_of_column;
    }
  }
  // The sparse default (docs/design.md: Sparse approximation).
  GpdmOptions full_options = options.full_gpdm, view_options = options.view_gpdm;
  GpRegressionOptions lift_options = options.lift;
  if (options.sparse_above_frames > 0 && total > options.sparse_above_frames) {
    for (int* m : {&full_options.inducing_points, &view_options.inducing_points, &lift_options.inducing_points})
      if (*m == 0) *m = options.sparse_inducing_points;
  }
  set.y_all.resize(total, y_seqs.front().cols());
  set.extremities.resize(total, 15);
  for (size_t s = 0, row = 0; s < y_seqs.size(); row += y_seqs[s].rows(), ++s) {
    set.y_all.middleRows(row, y_seqs[s].rows()) = y_seqs[s];
    set.extremities.middleRows(row, ext_seqs[s].rows()) = ext_seqs[s];
  }

  const ViewGrid grid(options.grid);
  if (resume != nullptr) {
    const std::string what = "the model set to resume";
    if (resume->trial_names != set.trial_names || resume->y_all.rows() != set.y_all.rows() ||
        resume->y_all.cols() != set.y_all.cols() || resume->y_all != set.y_all)
      throw InputError(what, "was trained on other trials or another frame rate; cannot resume");
    const ViewGridOptions& g = resume->grid_options;
    if (g.theta_step_deg != options.grid.theta_step_deg || g.theta_offset_deg != options.grid.theta_offset_deg ||
        g.phi_step_deg != options.grid.phi_step_deg || g.phi_min_deg != options.grid.phi_min_deg ||
        g.phi_max_deg != options.grid.phi_max_deg || static_cast<int>(resume->views.size()) != grid.Size())
      throw InputError(what, "has another view grid; cannot resume");
    set.full = resume->full;
    set.full_mean_step = resume->full_mean_step;
    set.views = resume->views;
  } else {
    // Full-body GPDM (paper 3.1).
    set.full = TrainGpdm(y_seqs, full_options, progress);
    set.full_mean_step = MeanLatentStep(set.full);
    set.views.resize(grid.Size());
  }

  // Per-view partial models (paper 5.1), in parallel; each view's result
  // depends only on its own inputs, so the thread count changes nothing.
  std::vector<int> todo;
  for (int v = 0; v < grid.Size(); ++v) {
    if (set.views[v].gpdm.empty()) todo.push_back(v);
  }
  std::atomic<int> done{grid.Size() - static_cast<int>(todo.size())};
  std::mutex progress_mutex;
  std::exception_ptr failure;
  std::mutex failure_mutex;
  // One view's models at `view`; `start` (warm start, docs/design.md:
  // Warm-started views): begin at that model's latent points and kernel
  // parameters and run view_refine_iterations; `lift_seed` seeds r_V's restarts.
  const auto fit_view = [&](const ViewAngles& view, const ViewModel* start, uint64_t lift_seed, ViewModel* m) {
    GpdmOptions vo = view_options;
    if (start != nullptr) {
      vo.initial_latent = start->gpdm.latent();
      const VecX& a = start->gpdm.dynamics_kernel().log_params();  // ln alpha1..4
      const VecX& b = start->gpdm.observation_kernel().log_params();  // ln beta1..3
      vo.init_alpha1 = std::exp(a(0));
      vo.init_alpha2 = std::exp(a(1));
      vo.init_alpha3 = std::exp(a(2));
      vo.init_alpha4 = std::exp(a(3));
      vo.init_beta1 = std::exp(b(0));
      vo.init_beta2 = std::exp(b(1));
      vo.init_beta3 = std::exp(b(2));
      vo.minimize.max_iterations = options.view_refine_iterations;
    } else if (options.view_init == ViewLatentInit::kFullLatent) {
      vo.initial_latent = set.full.latent();
    }
    m->gpdm = TrainGpdm(ViewTrainingSequences(set, view), vo);
    GpRegressionOptions lo = lift_options;
    lo.seed = lift_seed;
    m->lift = FitGpRegression(m->gpdm.latent(), set.full.latent(), lo).model;
    m->mean_step = MeanLatentStep(m->gpdm);
    // The tracker uses the means only (eq. 21, 22, 24): keep O(N) per view.
    m->gpdm.ReleaseVariance();
    m->lift.ReleaseVariance();
  };
  const auto record_failure = [&] {
    std::lock_guard<std::mutex> lock(failure_mutex);
    if (!failure) failure = std::current_exception();
  };
  tbb::task_arena arena(options.max_threads > 0 ? options.max_threads : tbb::task_arena::automatic);

  // The anchors first, each as a view is trained without warm starts; every
  // view then depends on its nearest anchor only, so neither the order nor
  // the thread count changes a result.
  std::vector<ViewModel> anchors;
  std::unique_ptr<ViewGrid> anchor_grid;
  if (options.view_anchor_step_deg > 0.0 && !todo.empty()) {
    anchor_grid = std::make_unique<ViewGrid>(AnchorGridOptions(options));
    anchors.resize(static_cast<size_t>(anchor_grid->Size()));
    std::atomic<int> anchors_done{0};
    arena.execute([&] {
      ParallelFor(size_t{0}, anchors.size(), [&](size_t a) {
        try {
          // The seed a grid view at the same place would get (set below).
          const ViewAngles at = anchor_grid->View(static_cast<int>(a));
          fit_view(at, nullptr, options.lift.seed + static_cast<uint64_t>(grid.Nearest(at)), &anchors[a]);
        } catch (...) {
          record_failure();
        }
        const int d = ++anchors_done;
        if (progress) {
          std::lock_guard<std::mutex> lock(progress_mutex);
          progress({"anchor views", d, anchor_grid->Size(), 0.0, ""});
        }
      });
    });
    if (failure) std::rethrow_exception(failure);
  }

  auto train_view = [&](int v) {
    try {
      const ViewAngles view = grid.View(v);
      const uint64_t lift_seed = options.lift.seed + static_cast<uint64_t>(v);
      if (anchor_grid == nullptr) {
        fit_view(view, nullptr, lift_seed, &set.views[v]);
      } else {
        const int a = anchor_grid->Nearest(view);
        const ViewModel& anchor = anchors[static_cast<size_t>(a)];
        if (ViewDistanceDeg(view, anchor_grid->View(a)) < 1e-9 && grid.Nearest(anchor_grid->View(a)) == v)
          set.views[v] = anchor;  // the anchor is this view, trained in full
        else
          fit_view(view, &anchor, lift_seed, &set.views[v]);
      }
    } catch (...) {
      record_failure();
    }
    const int d = ++done;
    if (progress) {
      std::lock_guard<std::mutex> lock(progress_mutex);
      progress({"view models", d, grid.Size(), 0.0, ""});
    }
  };
  auto last_checkpoint = std::chrono::steady_clock::now();
  for (size_t begin = 0; begin < todo.size(); begin += options.checkpoint_views) {
    const size_t end = std::min(todo.size(), begin + static_cast<size_t>(options.checkpoint_views));
    arena.execute([&] {
      ParallelFor(begin, end, [&](size_t k) { train_view(todo[k]); });
    });
    if (failure) std::rethrow_exception(failure);
    const auto now = std::chrono::steady_clock::now();
    const bool due = end == todo.size() ||
                     std::chrono::duration<double>(now - last_checkpoint).count() >= options.checkpoint_seconds;
    if (checkpoint && due) {
      checkpoint(set);
      last_checkpoint = std::chrono::steady_clock::now();
    }
  }
  return set;
}

HierarchicalModelSet TrainMotionSet(const std::vector<MotionGroup>& groups, const ModelSetOptions& options,
                                    const ProgressCallback& progress, const ModelSetCheckpoint& checkpoint,
                                    const HierarchicalModelSet* resume) {
  if (groups.empty()) throw std::invalid_argument("TrainMotionSet: no motions");
  for (size_t g = 0; g < groups.size(); ++g) {
    const std::string where = "motion '" + groups[g].label + "'";
    if (groups[g].label.empty()) throw InputError("motion " + std::to_string(g + 1), "has an empty label");
    if (groups[g].trials.empty()) throw InputError(where, "has no trials");
    for (size_t h = 0; h < g; ++h)
      if (groups[h].label == groups[g].label) throw InputError(where, "is given twice");
  }
  HierarchicalModelSet set;
  for (size_t g = 0; g < groups.size(); ++g) {
    const HierarchicalModelSet* previous = nullptr;
    if (resume != nullptr) {
      const int m = resume->FindMotion(groups[g].label);
      if (m >= 0) previous = &resume->MotionModels(m);
    }
    // Progress names the motion when there are several.
    ProgressCallback named = progress;
    if (progress && groups.size() > 1) {
      named = [&progress, &groups, g](ProgressEvent e) {
        e.stage = groups[g].label + ": " + e.stage;
        progress(e);
      };
    }
    // The set so far plus the motion in training, for checkpoints.
    const auto with = [&](const HierarchicalModelSet& motion) {
      if (g == 0) return motion;
      HierarchicalModelSet partial = set;
      partial.other_motions.push_back(motion);
      return partial;
    };
    ModelSetCheckpoint save;
    if (checkpoint) save = [&](const HierarchicalModelSet& partial) { checkpoint(with(partial)); };
    // A complete earlier motion trains nothing more; a partial one resumes.
    HierarchicalModelSet motion = TrainModelSet(groups[g].trials, options, named, save, previous);
    motion.motion_label = groups[g].label;
    motion.other_motions.clear();
    if (g == 0) {
      set = std::move(motion);
    } else {
      set.AddMotion(std::move(motion), "motion '" + groups[g].label + "'");
    }
  }
  return set;
}

PartialAnglesModel TrainPartialAnglesModel(const HierarchicalModelSet& set, const GpdmOptions& options,
                                           const ProgressCallback& progress) {
  PartialAnglesModel model;
  model.y_all_columns = ExtremityAngleColumns(set.layout);
  std::vector<MatX> sequences;
  int row = 0;
  for (int length : set.sequence_lengths) {
    MatX seq(length, static_cast<Eigen::Index>(model.y_all_columns.size()));
    for (size_t j = 0; j < model.y_all_columns.size(); ++j)
      seq.col(static_cast<Eigen::Index>(j)) = set.y_all.block(row, model.y_all_columns[j], length, 1);
    sequences.push_back(std::move(seq));
    row += length;
  }
  if (row != set.NumFrames())
    throw std::invalid_argument("TrainPartialAnglesModel: sequence lengths do not add up to the training frames");
  model.gpdm = TrainGpdm(sequences, options, progress);
  return model;
}

}  // namespace hgpt
