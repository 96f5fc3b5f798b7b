// hgptrack train: mocap trials -> a hierarchical model set (full-body GPDM,
// per-view partial GPDMs and lifts on the view sphere; optionally the
// extremity-angle partial GPDM of docs/design.md: The hierarchical model set).
#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <limits>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "app/commands.h"
#include "app/log.h"
#include "app/progress_bar.h"
#include "pipeline/motion_manifest.h"
#include "pipeline/output_files.h"
#include "pipeline/trials.h"
#include "core/common/error.h"
#include "core/common/version.h"
#include "core/gp/linalg.h"
#include "core/tracking/model_set.h"
#include "core/tracking/model_set_io.h"
#include "render/osmesa_context.h"

namespace hgpt::app {
namespace {

struct TrainArgs {
  std::string asf;
  std::vector<std::string> amc;          // one unlabelled motion's trial files
  std::string label = HierarchicalModelSet::kDefaultMotionLabel;  // its label
  std::vector<std::string> motions;      // LABEL=TRIAL,TRIAL,...
  std::string manifest;
  std::string output = "models/walk.hgpm";
  double fps = 30.0;
  double grid_step = 5.0;
  double phi_min = -90.0;
  double phi_max = 90.0;
  int full_iterations = 400;
  int view_iterations = 150;
  double view_anchor_step = -1.0;  // -1: automatic (AutomaticAnchorStep); 0: no warm starts
  double checkpoint_seconds = 30.0;  // --resume loses at most this much work
  int view_refine_iterations = ModelSetOptions{}.view_refine_iterations;
  std::string view_init = "full";
  bool balanced = false;
  bool partial_angles = false;
  int partial_iterations = 400;
  int threads = 0;
  uint64_t seed = 1;
  bool quiet = false;
  bool resume = false;
  int inducing = -1;            // -1: train's sparse default (kTrainInducingPoints above kTrainSparseAboveFrames)
  double max_noise_precision = 1e4;  // 0: no bound
  double max_inverse_width = 100.0;  // 0: no bound
  double min_variance = 1e-3;        // 0: no bound
  double inducing_jitter = JitterOptions{}.inducing_relative;  // 0: no floor under K_uu
  double objective_tolerance = GpdmOptions{}.minimize.objective_tolerance;
  std::string json;  // summary file; empty: none
};

// train's sparse default (docs/design.md: Sparse approximation, "train's
// default"): this many inducing points for a motion of more than this many
// frames.
constexpr int kTrainSparseAboveFrames = 100;
constexpr int kTrainInducingPoints = 32;

// The anchor step when --view-anchor-step is not given: warm-started views
// (docs/design.md: Warm-started views) from a 30-degree grid when the grid
// is finer and a 30-degree grid fits its elevation range; else none (a
// 30-degree or coarser grid is all anchors anyway).
double AutomaticAnchorStep(const ModelSetOptions& options) {
  constexpr double kAnchorStepDeg = 30.0;
  if (!(options.grid.theta_step_deg < kAnchorStepDeg)) return 0.0;
  ModelSetOptions anchored = options;
  anchored.view_anchor_step_deg = kAnchorStepDeg;
  return anchored.Check(nullptr) ? kAnchorStepDeg : 0.0;
}

int RunTrain(const TrainArgs& a) {
  // A program-level choice (render/osmesa_context.h): each sparse GP
  // evaluation allocates and frees M x N temporaries; with glibc's default
  // thresholds the heap is returned to the OS and faulted back in each time.
  ConfigureMallocForSoftwareRendering();
  ModelSetOptions o;
  o.fps = a.fps;
  o.grid.theta_step_deg = a.grid_step;
  o.grid.phi_step_deg = a.grid_step;
  o.grid.phi_min_deg = a.phi_min;
  o.grid.phi_max_deg = a.phi_max;
  o.full_gpdm.minimize.max_iterations = a.full_iterations;
  o.view_gpdm.minimize.max_iterations = a.view_iterations;
  o.view_anchor_step_deg = a.view_anchor_step >= 0.0 ? a.view_anchor_step : AutomaticAnchorStep(o);
  o.view_refine_iterations = a.view_refine_iterations;
  o.checkpoint_seconds = a.checkpoint_seconds;
  o.full_gpdm.balanced = o.view_gpdm.balanced = a.balanced;
  o.full_gpdm.seed = o.view_gpdm.seed = o.lift.seed = a.seed;
  o.view_init = a.view_init == "pca" ? ViewLatentInit::kPca : ViewLatentInit::kFullLatent;
  o.max_threads = a.threads;
  if (a.inducing >= 0) {
    o.full_gpdm.inducing_points = o.view_gpdm.inducing_points = o.lift.inducing_points = a.inducing;
    o.sparse_above_frames = 0;
  } else {
    // 32 points above 100 frames tracked the held-out walk and jog better
    // than exact models or 64 points, at a third of the training time.
    o.sparse_above_frames = kTrainSparseAboveFrames;
    o.sparse_inducing_points = kTrainInducingPoints;
  }
  const double max_log_precision =
      a.max_noise_precision > 0.0 ? std::log(a.max_noise_precision) : std::numeric_limits<double>::infinity();
  o.full_gpdm.max_log_alpha4 = o.full_gpdm.max_log_beta3 = max_log_precision;
  o.view_gpdm.max_log_alpha4 = o.view_gpdm.max_log_beta3 = max_log_precision;
  for (GpdmOptions* g : {&o.full_gpdm, &o.view_gpdm}) {
    g->max_log_inverse_width =
        a.max_inverse_width > 0.0 ? std::log(a.max_inverse_width) : std::numeric_limits<double>::infinity();
    g->min_log_variance = a.min_variance > 0.0 ? std::log(a.min_variance) : -std::numeric_limits<double>::infinity();
    g->minimize.objective_tolerance = a.objective_tolerance;
    g->jitter.inducing_relative = a.inducing_jitter;
  }

  // One unlabelled list of trials, labelled groups, or a manifest.
  const int forms = !a.amc.empty() + !a.motions.empty() + !a.manifest.empty();
  if (forms != 1)
    throw InputError("", "give the trials one way: --amc FILE... (one motion), --motion LABEL=TRIAL,... "
                         "(repeatable) or --manifest FILE");
  MotionManifest manifest;
  std::string source = "the command line";
  if (!a.manifest.empty()) {
    manifest = ReadMotionManifest(a.manifest);
    source = a.manifest;
    if (!a.asf.empty()) manifest.asf = a.asf;
  } else {
    manifest.asf = a.asf;
    if (!a.amc.empty()) manifest.motions.push_back({a.label, a.amc});
    for (const std::string& m : a.motions) {
      MotionSpec spec;
      if (!ParseMotionSpec(m, "--motion", &spec))
        throw InputError("--motion", "'" + m + "' is not LABEL=TRIAL,TRIAL,... (for unlabelled files use --amc)");
      manifest.motions.push_back(std::move(spec));
    }
  }
  std::vector<std::string> notes;
  const std::vector<MotionGroup> groups = LoadMotionGroups(manifest, source, &notes);
  for (const std::string& n : notes) Info(n);
  std::vector<TrainingTrial> trials;
  for (const MotionGroup& g : groups) trials.insert(trials.end(), g.trials.begin(), g.trials.end());
  ProgressBar bar(a.quiet);
  const auto t0 = std::chrono::steady_clock::now();
  MakeParentDirectories(a.output);
  HierarchicalModelSet previous;
  const HierarchicalModelSet* resume = nullptr;
  if (a.resume && std::filesystem::exists(a.output)) {
    previous = LoadModelSet(a.output);
    resume = &previous;
    std::fprintf(stderr, "resuming %s: %d of %d views already trained (written by hgptrack %s)\n",
                 a.output.c_str(), previous.NumTrainedViews(), previous.grid().Size(),
                 previous.hgptrack_version.empty() ? "of unknown version" : previous.hgptrack_version.c_str());
  }
  // Each chunk of views is saved, so an interrupted run can resume.
  const HierarchicalModelSet set = TrainMotionSet(groups, o, bar.Callback(),
                                                  [&](const HierarchicalModelSet& partial) { SaveModelSet(partial, a.output); },
                                                  resume);
  PartialAnglesModel partial;
  if (a.partial_angles) {
    GpdmOptions po = o.full_gpdm;
    po.minimize.max_iterations = a.partial_iterations;
    po.progress_stage = "gpdm extremity angles";
    partial = TrainPartialAnglesModel(set, po, bar.Callback());
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  bar.Finish();
  ModelArchive archive = ModelSetToArchive(set);
  if (!partial.empty()) AddPartialAnglesRecord(partial, &archive);
  archive.Save(a.output);

  // One block per motion (docs/formats.md: Training summary).
  const auto gpdm_json = [](const GpdmModel& m) {
    const GpdmTrainingSummary& t = m.training();
    nlohmann::json j{{"data_dim", m.DataDim()},
                     {"initial_objective", t.initial_objective},
                     {"objective", t.objective},
                     {"iterations", t.iterations},
                     {"evaluations", t.evaluations},
                     {"stop", StopReasonName(t.reason)},
                     {"time_s", t.time_s},
                     {"smoothness", m.LatentSmoothness()},
                     {"gradient_norm", t.gradient_norm},
                     {"inducing_points", static_cast<int>(m.inducing_y().size())}};
    if (!t.message.empty()) j["message"] = t.message;
    return j;
  };
  nlohmann::json motions = nlohmann::json::array();
  for (int m = 0; m < set.NumMotions(); ++m) {
    const HierarchicalModelSet& motion = set.MotionModels(m);
    const GpdmTrainingSummary& f = motion.full.training();
    if (set.NumMotions() > 1) std::printf("motion               %s\n", motion.motion_label.c_str());
    std::printf("training frames      %d (%zu trial(s) at %.1f fps)\n", motion.NumFrames(), motion.trial_names.size(),
                motion.fps);
    std::printf("full-body GPDM       D=%d, objective %.6g -> %.6g, %d iterations (%s), %.2f s, smoothness %.4f\n",
                motion.full.DataDim(), f.initial_objective, f.objective, f.iterations, StopReasonName(f.reason).c_str(),
                f.time_s, motion.full.LatentSmoothness());
    {
      const VecX al = motion.full.dynamics_kernel().log_params().array().exp();
      const VecX be = motion.full.observation_kernel().log_params().array().exp();
      std::printf("                     |grad| %.3g, alpha %.3g %.3g %.3g %.3g, beta %.3g %.3g %.3g\n", f.gradient_norm,
                  al[0], al[1], al[2], al[3], be[0], be[1], be[2]);
    }
    if (!f.message.empty()) std::printf("                     line search: %s\n", f.message.c_str());
    double view_obj = 0.0, view_it = 0.0, view_smooth = 0.0, view_la4 = 0.0, view_lb3 = 0.0;
    double view_time = 0.0;  // GPDM + lift fitting, thread-seconds
    int stopped_at_limit = 0;
    for (const ViewModel& v : motion.views) {
      view_obj += v.gpdm.training().objective;
      view_it += v.gpdm.training().iterations;
      view_smooth += v.gpdm.LatentSmoothness();
      view_la4 += v.gpdm.dynamics_kernel().log_params()[3];
      view_lb3 += v.gpdm.observation_kernel().log_params()[2];
      stopped_at_limit += v.gpdm.training().reason == StopReason::kMaxIterations;
      view_time += v.gpdm.training().time_s;
      for (const auto& [k, val] : v.lift.training())
        if (k == "time_s") view_time += std::strtod(val.c_str(), nullptr);
    }
    const double nv = std::max<double>(1.0, motion.views.size());
    std::printf("view models          %zu, mean objective %.6g, mean %.1f iterations (%d at the limit), mean smoothness %.4f\n",
                motion.views.size(), view_obj / nv, view_it / nv, stopped_at_limit, view_smooth / nv);
    std::printf("                     mean ln alpha4 %.3g, mean ln beta3 %.3g, %.3f thread-s per view (GPDM + lift), "
                "inducing points %d\n",
                view_la4 / nv, view_lb3 / nv, view_time / nv,
                motion.views.empty() ? 0 : static_cast<int>(motion.views.front().gpdm.inducing_y().size()));
    nlohmann::json jt = nlohmann::json::array();
    for (size_t i = 0; i < motion.trial_names.size(); ++i)
      jt.push_back({{"name", motion.trial_names[i]},
                    {"frames", i < motion.sequence_lengths.size() ? motion.sequence_lengths[i] : 0}});
    motions.push_back({{"label", motion.motion_label},
                       {"trials", jt},
                       {"frames", motion.NumFrames()},
                       {"full_gpdm", gpdm_json(motion.full)},
                       {"views",
                        {{"count", motion.views.size()},
                         {"mean_objective", view_obj / nv},
                         {"mean_iterations", view_it / nv},
                         {"mean_smoothness", view_smooth / nv},
                         {"stopped_at_iteration_limit", stopped_at_limit},
                         {"mean_fit_time_s", view_time / nv}}}});
  }
  if (!partial.empty()) {
    const GpdmTrainingSummary& p = partial.gpdm.training();
    std::printf("extremity-angle GPDM D=%d, objective %.6g -> %.6g, %d iterations, %.2f s, smoothness %.4f (record %s)\n",
                partial.gpdm.DataDim(), p.initial_objective, p.objective, p.iterations, p.time_s,
                partial.gpdm.LatentSmoothness(), kPartialAnglesRecordName);
  }
  std::printf("total time           %.1f s\n", seconds);
  if (!a.json.empty()) {
    // docs/formats.md: Training summary. The top-level trials, frames,
    // full_gpdm and views describe motion 0 (as in a one-motion file);
    // "motions" has every motion.
    nlohmann::json doc;
    doc["format"] = "hgptrack-train";
    doc["version"] = 2;
    doc["hgptrack_version"] = BuildVersion();
    doc["trials"] = motions[0]["trials"];
    doc["fps"] = set.fps;
    doc["frames"] = set.NumFrames();
    doc["grid"] = {{"step_deg", a.grid_step}, {"phi_min_deg", a.phi_min}, {"phi_max_deg", a.phi_max},
                   {"view_anchor_step_deg", o.view_anchor_step_deg},
                   {"view_refine_iterations", o.view_anchor_step_deg > 0.0 ? a.view_refine_iterations : 0}};
    doc["full_gpdm"] = motions[0]["full_gpdm"];
    doc["views"] = motions[0]["views"];
    doc["motions"] = motions;
    if (!partial.empty()) doc["partial_angles_gpdm"] = gpdm_json(partial.gpdm);
    doc["time_s"] = seconds;
    doc["model_set"] = {{"path", a.output}, {"bytes", std::filesystem::file_size(a.output)}};
    WriteTextFile(a.json, doc.dump(1) + "\n");
  }
  std::printf("model set            %s (%.2f MB, hgptrack %s)\n", a.output.c_str(),
              std::filesystem::file_size(a.output) / 1048576.0, BuildVersion().c_str());
  return 0;
}

}  // namespace

void RegisterTrainCommand(CLI::App& app, CommandRunner* run) {
  auto args = std::make_shared<TrainArgs>();
  CLI::App* cmd = app.add_subcommand(
      "train", "Learn a hierarchical model set (full-body GPDM, per-view partial GPDMs and GP lifts) from mocap");
  cmd->add_option("--asf", args->asf, "ASF skeleton of the AMC trials (omit for BVH input)")->check(CLI::ExistingFile);
  cmd->add_option("--amc", args->amc, "AMC (with --asf) or BVH trials of one motion")->check(CLI::ExistingFile);
  cmd->add_option("--label", args->label, "label of the --amc motion (e.g. walk)")->capture_default_str();
  cmd->add_option("--motion", args->motions,
                  "a labelled motion LABEL=TRIAL,TRIAL,... (repeat for several motions); a trial is a file or a "
                  "name such as 35_01 looked for beside --asf as NAME.amc");
  cmd->add_option("--manifest", args->manifest,
                  "the motions and trials as JSON (docs/formats.md: Motion manifest)")
      ->check(CLI::ExistingFile);
  cmd->add_option("-o,--output", args->output, "model set file to write")->capture_default_str();
  cmd->add_option("--fps", args->fps, "training frame rate (CMU is 120 fps)")->capture_default_str();
  cmd->add_option("--grid-step", args->grid_step, "view-sphere spacing in degrees (docs/design.md: The hierarchical model set uses 5)")->capture_default_str();
  cmd->add_option("--phi-min", args->phi_min, "lowest elevation of the view sphere")->capture_default_str();
  cmd->add_option("--phi-max", args->phi_max, "highest elevation of the view sphere")->capture_default_str();
  cmd->add_option("--full-iterations", args->full_iterations, "L-BFGS iterations of the full-body GPDM")
      ->capture_default_str();
  cmd->add_option("--view-iterations", args->view_iterations, "L-BFGS iterations of each view GPDM")
      ->capture_default_str();
  cmd->add_option("--view-anchor-step", args->view_anchor_step,
                  "warm-started views: train the views of this coarser grid in full first, then start every view "
                  "from its nearest one (docs/design.md: Warm-started views); 0: every view from X_all; "
                  "default: 30 when the grid is finer and a 30-degree grid fits its elevations, else 0")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--view-refine-iterations", args->view_refine_iterations,
                  "L-BFGS iterations of a warm-started view GPDM (with --view-anchor-step)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--view-init", args->view_init, "start of each view latent space: full (X_all) or pca")
      ->check(CLI::IsMember({"full", "pca"}))
      ->capture_default_str();
  cmd->add_flag("--balanced", args->balanced, "balanced GPDM (dynamics weighted by D/q)");
  cmd->add_flag("--partial-angles", args->partial_angles,
                "also learn the extremity-angle partial GPDM (docs/design.md: The hierarchical model set) and store it as record partial_angles/gpdm");
  cmd->add_option("--partial-iterations", args->partial_iterations,
                  "L-BFGS iterations of the extremity-angle GPDM (with --partial-angles)")
      ->capture_default_str();
  cmd->add_option("--threads", args->threads, "training threads (0: all cores)")->capture_default_str();
  cmd->add_option("--seed", args->seed, "seed of every random choice")->capture_default_str();
  cmd->add_option("--checkpoint-seconds", args->checkpoint_seconds,
                  "save the views trained so far at most this often (for --resume; the end of each motion is "
                  "always saved); 0: after every 64 views")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_flag("--resume", args->resume,
                "continue an interrupted training: keep the views already in --output (same trials and settings)");
  cmd->add_option("--inducing", args->inducing,
                  "inducing points of every GPDM and lift (sparse DTC, docs/design.md: Sparse approximation); 0: exact; "
                  "default: exact up to 100 training frames per motion, else 32")
      ->check(CLI::Range(-1, 1 << 20));
  cmd->add_option("--max-noise-precision", args->max_noise_precision,
                  "soft upper bound on the GPDM noise precisions alpha4 and beta3 (docs/design.md: Convergence); 0: none")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--max-inverse-width", args->max_inverse_width,
                  "soft upper bound on the GPDM RBF inverse widths alpha2 and beta2, in X's unit scale "
                  "(docs/design.md: Convergence); 0: none")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--min-variance", args->min_variance,
                  "soft lower bound on the GPDM kernel variances alpha1, alpha3 and beta1 (docs/design.md: "
                  "Convergence); 0: none")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--inducing-jitter", args->inducing_jitter,
                  "floor under a sparse GPDM's K_uu, times its RBF variance (docs/design.md: Sparse approximation, "
                  "A floor under K_uu); 0: none, the ladder alone")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--objective-tolerance", args->objective_tolerance,
                  "L-BFGS stops when L changed by less than this fraction over 10 iterations")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--json", args->json, "also write the summary as JSON (docs/formats.md: Training summary)");
  cmd->add_flag("-q,--quiet", args->quiet, "no progress bar (as --log-level warning)");
  cmd->callback([run, args] { *run = [args] { return RunTrain(*args); }; });
}

}  // namespace hgpt::app
