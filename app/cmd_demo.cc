// hgptrack demo: the main job, with no camera and no downloaded video.
// Trains (or loads) a model set on one CMU walk, renders another trial the
// models never saw off-screen (OSMesa), runs the whole pipeline on that video
// (detector -> tracker -> overlay -> writers) and scores it against the
// rendered ground truth: joint-angle RMS error, view error, 2-D detection
// error, frames per second.
#include <nlohmann/json.hpp>
#include <opencv2/videoio.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "app/commands.h"
#include "app/log.h"
#include "app/option_cli.h"
#include "pipeline/output_files.h"
#include "app/progress_bar.h"
#include "pipeline/render_trial.h"
#include "pipeline/settings_io.h"
#include "pipeline/track_output.h"
#include "pipeline/motion_manifest.h"
#include "pipeline/trials.h"
#include "pipeline/scoring.h"
#include "pipeline/video_pipeline.h"
#include "pipeline/video_writer.h"
#include "core/common/error.h"
#include "core/common/version.h"
#include "core/eval/metrics.h"
#include "core/mocap/asf_amc.h"
#include "core/mocap/concatenate.h"
#include "core/mocap/features.h"
#include "core/tracking/model_set_io.h"
#include "render/osmesa_context.h"
#include "vision/video_source.h"

namespace hgpt::app {

namespace {

struct DemoArgs {
  std::string data;  // empty: DefaultDataDir(), the repository's assets/
  // What the models learn, LABEL=TRIAL,...; a walk and a jog of subject 35.
  std::vector<std::string> train{"walk=35_01", "jog=35_17"};
  // What is rendered and tracked, in order, LABEL=TRIAL (a bare TRIAL: the
  // label is not known and not scored): a walk that turns into a jog, from
  // trials the models never saw.
  std::vector<std::string> test{"walk=35_02", "jog=35_18"};
  int blend = 8;
  std::string model = "models/demo.hgpm";
  std::string output = "out/demo";
  std::vector<double> view{90.0, 10.0};
  double distance_m = 4.5;
  double grid_step = 15.0;
  int warmup_frames = 30;
  bool quick = false;
  bool retrain = false;
  bool quiet = false;
  std::string json;  // summary file; empty: none
  double bvh_unit_m = 0.01;
  std::string video_codec = "auto";
  std::shared_ptr<SettingsFlags> flags;
};

// The demo tracks the detector's output with 300 particles.
AppSettings DemoDefaults() {
  AppSettings s = DetectorInputDefaults();
  s.tracker.num_particles = 300;
  // The demo's camera is static, as `track --view` assumes: the motion cue
  // is on there too (docs/design.md: End to end: the demo).
  s.tracker.motion_cue.enabled = true;
  return s;
}

std::string SubjectAsf(const std::string& data, const std::string& trial) {
  return DataFile(data, "mocap/cmu/" + trial.substr(0, trial.find('_')) + ".asf");
}

// The --train or --test values as labelled groups; a bare trial list is one
// group labelled `bare_label`.
std::vector<MotionSpec> ParseDemoMotions(const std::vector<std::string>& values, const std::string& option,
                                         const std::string& bare_label) {
  std::vector<MotionSpec> out;
  for (const std::string& v : values) {
    MotionSpec spec;
    if (!ParseMotionSpec(v, option, &spec)) {
      if (!ParseMotionSpec(bare_label + "=" + v, option, &spec)) throw InputError(option, "bad value '" + v + "'");
    }
    out.push_back(std::move(spec));
  }
  if (out.empty()) throw InputError(option, "needs at least one value");
  return out;
}

// True when `models` holds exactly these motions with these trials.
bool HoldsMotions(const HierarchicalModelSet& models, const std::vector<MotionSpec>& specs) {
  if (models.NumMotions() != static_cast<int>(specs.size())) return false;
  for (size_t m = 0; m < specs.size(); ++m) {
    const HierarchicalModelSet& motion = models.MotionModels(static_cast<int>(m));
    if (motion.motion_label != specs[m].label || motion.trial_names != specs[m].trials) return false;
  }
  return true;
}

std::string Describe(const std::vector<MotionSpec>& specs) {
  std::string s;
  for (const MotionSpec& m : specs) {
    s += (s.empty() ? "" : ", ") + m.label + " (";
    for (size_t i = 0; i < m.trials.size(); ++i) s += (i ? " " : "") + m.trials[i];
    s += ")";
  }
  return s;
}

int RunDemo(DemoArgs a) {
  if (a.quick) a.grid_step = std::max(a.grid_step, 30.0);
  const std::vector<MotionSpec> train = ParseDemoMotions(a.train, "--train", HierarchicalModelSet::kDefaultMotionLabel);
  const std::vector<MotionSpec> test = ParseDemoMotions(a.test, "--test", "unlabelled");
  ConfigureMallocForSoftwareRendering();
  ProgressBar bar(a.quiet);

  // 1. Models: load, or learn and keep them for the next run.
  HierarchicalModelSet models;
  bool trained = false;
  bool cached = !a.retrain && std::filesystem::exists(a.model);
  if (cached) {
    models = LoadModelSet(a.model);
    if (!HoldsMotions(models, train)) {
      std::vector<MotionSpec> held;
      for (int m = 0; m < models.NumMotions(); ++m)
        held.push_back({models.MotionModels(m).motion_label, models.MotionModels(m).trial_names});
      std::printf("models      %s holds %s, not %s: training again\n", a.model.c_str(), Describe(held).c_str(),
                  Describe(train).c_str());
      cached = false;
    } else {
      std::printf("models      %s (%d views, %s)\n", a.model.c_str(), models.NumTrainedViews(), Describe(train).c_str());
    }
  }
  if (!cached) {
    ModelSetOptions mo;
    mo.grid.theta_step_deg = mo.grid.phi_step_deg = a.grid_step;
    mo.grid.phi_min_deg = -30.0;
    mo.grid.phi_max_deg = 60.0;
    if (a.quick) {
      mo.full_gpdm.minimize.max_iterations = 150;
      mo.view_gpdm.minimize.max_iterations = 60;
      mo.lift.num_restarts = 1;
    }
    std::vector<MotionGroup> groups;
    for (const MotionSpec& spec : train) {
      const std::string asf = SubjectAsf(a.data, spec.trials.front());
      std::vector<std::string> files;
      for (const std::string& t : spec.trials) files.push_back(DataFile(a.data, "mocap/cmu/" + t + ".amc"));
      groups.push_back({spec.label, LoadTrials(asf, files)});
    }
    MakeParentDirectories(a.model);
    models = TrainMotionSet(groups, mo, bar.Callback(), [&](const HierarchicalModelSet& p) { SaveModelSet(p, a.model); });
    bar.Finish();
    SaveModelSet(models, a.model);
    trained = true;
    std::printf("models      trained on %s: %d views every %.0f deg -> %s\n", Describe(train).c_str(),
                models.NumTrainedViews(), a.grid_step, a.model.c_str());
  }
  std::vector<std::string> trained_trials;
  for (int m = 0; m < models.NumMotions(); ++m)
    for (const std::string& t : models.MotionModels(m).trial_names) trained_trials.push_back(t);
  for (const MotionSpec& spec : test)
    for (const std::string& t : spec.trials)
      if (std::find(trained_trials.begin(), trained_trials.end(), t) != trained_trials.end())
        Warn("the test trial " + t + " is one of the training trials");

  // 2. Render the unseen trials one after the other (blended), after an
  // empty scene for the background model.
  std::vector<Motion> parts;
  std::vector<int> part_motion;  // the set's motion index of each part (-1: not labelled)
  int step = 1;
  for (const MotionSpec& spec : test) {
    for (const std::string& t : spec.trials) {
      const Skeleton skeleton = ReadAsf(SubjectAsf(a.data, t));
      std::vector<int> kept;
      parts.push_back(Subsample(ReadAmc(DataFile(a.data, "mocap/cmu/" + t + ".amc"), skeleton), models.fps, &kept));
      step = kept.size() > 1 ? kept[1] - kept[0] : 1;
      part_motion.push_back(models.FindMotion(spec.label));
    }
  }
  const ConcatenatedMotion joined = ConcatenateMotions(parts, parts.size() > 1 ? a.blend : 0);
  const Motion& motion = joined.motion;
  std::vector<int> true_motion;
  bool labelled = true;
  for (int p : joined.part_of_frame) {
    true_motion.push_back(part_motion[p]);
    labelled = labelled && part_motion[p] >= 0;
  }
  std::string test_name;
  for (const MotionSpec& spec : test)
    for (const std::string& t : spec.trials) test_name += (test_name.empty() ? "" : "+") + t;
  RenderTrialOptions ro;
  ro.rig.view = {a.view[0], a.view[1]};
  ro.rig.distance_m = a.distance_m;
  ro.anchor_at_path_middle = true;
  ro.renderer.msaa_samples = 2;
  BodyRenderer renderer(ro.renderer);
  MakeParentDirectories(a.output);
  const std::string input_video = a.output + "_input.mp4";
  // The detector's input: near-lossless, as a camera's own recording would be.
  Mp4Writer input(input_video, models.fps, ParseVideoCodec(a.video_codec), Mp4Writer::kInputCrf);
  cv::Size size;
  int rendered = 0;
  const TrialTruth truth = RenderMocapTrial(
      motion, step, ro, &renderer,
      [&](const cv::Mat& image, const FrameTruth& t) {
        if (rendered++ == 0) {
          const cv::Mat empty = renderer.Render(BodyDrawList{}, t.camera);
          for (int i = 0; i < a.warmup_frames; ++i) input.Write(empty);
          size = image.size();
        }
        input.Write(image);
      },
      bar.Callback());
  bar.Finish();
  input.Close();
  {
    // The truth file counts video frames, as render-mocap's does and as the
    // track files do (docs/formats.md: Render ground truth): the walk starts
    // after the empty opening. The scoring below pairs frames by position.
    TrialTruth in_video = truth;
    ShiftToVideoFrames(static_cast<uint64_t>(a.warmup_frames), &in_video);
    WriteTruthFiles(in_video, a.output + "_truth.json", "");
  }
  std::printf("video       %s: %d empty + %zu frames of %s, %dx%d, static camera at view (%.0f, %.0f), %.1f m\n",
              input_video.c_str(), a.warmup_frames, truth.frames.size(), test_name.c_str(), size.width, size.height,
              a.view[0], a.view[1], a.distance_m);

  // 3. The whole pipeline on the video file. The view is "given roughly"
  // (paper 5.3): the true start view is the prior, and the rendered camera's
  // focal length the focal, unless the command line says otherwise.
  AppSettings defaults = DemoDefaults();
  defaults.tracker.initial_view = truth.frames.front().view;
  defaults.tracker.initial_view_spread_deg = 15.0;
  defaults.tracker.focal_px = truth.frames.front().camera.Intrinsics()(0, 0);
  defaults.detector.warmup_frames = a.warmup_frames;
  AppSettings settings = ResolveSettings(defaults, "", a.flags->Explicit());
  if (a.quick) settings.tracker.num_particles = std::min(settings.tracker.num_particles, 100);
  std::unique_ptr<vision::FrameSource> source = vision::OpenFrameSource(input_video);
  VideoTrackOptions vo;
  vo.tracker = settings.tracker;
  vo.detector = settings.detector;
  vo.overlay_mp4 = a.output + ".mp4";
  vo.overlay_codec = ParseVideoCodec(a.video_codec);
  vo.snapshot_png = a.output + ".png";
  vo.snapshot_frame = a.warmup_frames + static_cast<int64_t>(truth.frames.size()) / 2;
  // The tracker starts on the first frame with a person: the files leave the
  // empty opening out, so they hold the walk only.
  const std::string name = TrackerKindName(vo.kind);
  const auto first = static_cast<uint64_t>(a.warmup_frames);
  TrackFileOptions file_options;
  file_options.bvh_unit_m = a.bvh_unit_m;
  file_options.hgptrack_version = BuildVersion();
  file_options.focal_px = settings.tracker.focal_px;
  file_options.image_width = source->Info().frame_size.width;
  file_options.image_height = source->Info().frame_size.height;
  TrackFileSink files(TrackFilePaths::WithPrefix(a.output), models, models.fps, name, file_options, first);
  VideoTrackResult r;
  RunVideoTrackingInto(*source, nullptr, models, vo, {&files}, &r, nullptr, bar.Callback());
  bar.Finish();
  std::vector<TrackOutputFrame> walk;
  for (TrackOutputFrame& f : r.frames)
    if (f.estimate.frame_index >= first) walk.push_back(std::move(f));
  if (walk.size() != truth.frames.size())
    throw InputError(input_video, "read back " + std::to_string(walk.size()) + " walk frames, rendered " +
                                      std::to_string(truth.frames.size()));

  // 4. Score against the truth.
  const TruthScore score =
      ScoreAgainstTruth(walk, truth, motion, step, models, labelled ? true_motion : std::vector<int>{});
  const double rms = score.angle_rms_deg;
  const double view_err = score.view_error_deg;
  const DetectionError& det = score.detection;
  double track_ms = 0.0;
  for (const StageTiming& s : r.stages) if (s.name == "track") track_ms = s.total_ms / std::max<int64_t>(1, s.frames);

  std::printf("\n%-40s %10s\n", "demo result (unseen trial)", "value");
  std::printf("%-40s %10.2f\n", "joint-angle RMS error [deg]", rms);
  std::printf("%-40s %10.1f\n", "MPJPE [mm]", 1000.0 * score.mpjpe_m);
  std::printf("%-40s %10.1f\n", "PA-MPJPE [mm]", 1000.0 * score.pa_mpjpe_m);
  std::printf("%-40s %10.1f\n", "MPJPE forgiving the mirror [mm]", 1000.0 * score.mirror_mpjpe_m);
  std::printf("%-40s %10.2f\n", "view error [deg]", view_err);
  if (labelled && models.NumMotions() > 1) {
    std::printf("%-40s %9.0f%%\n", "motion label right (all frames)", 100.0 * score.labels.accuracy);
    std::printf("%-40s %9.0f%%\n", "motion label right (15+ after a change)", 100.0 * score.labels.settled_accuracy);
    std::printf("%-40s %10.1f\n", "frames to follow a change of motion", score.labels.mean_frames_to_switch);
  }
  std::printf("%-40s %10.2f\n", "2-D detection error [px]", det.MeanPx());
  std::printf("%-40s %9.0f%%\n", "points detected (of those in view)",
              100.0 * det.Recall());
  std::printf("%-40s %10.1f\n", "pipeline frames per second", r.frames_written / std::max(1e-9, r.wall_s));
  std::printf("%-40s %10.1f\n", "particle filter frames per second", 1000.0 / std::max(1e-9, track_ms));
  std::printf("%-40s %10d\n", "particles", vo.tracker.num_particles);
  std::printf("\noutputs     %s.{bvh,json,jsonl,csv} (the estimate), %s.mp4 (overlay, %s), %s.png (one overlay frame),\n"
              "            %s_input.mp4 and %s_truth.json (the rendered input and its ground truth)\n",
              a.output.c_str(), a.output.c_str(), r.overlay_codec.c_str(), a.output.c_str(), a.output.c_str(),
              a.output.c_str());
  if (!a.json.empty()) {
    // docs/formats.md: Demo summary.
    nlohmann::json doc;
    doc["format"] = "hgptrack-demo";
    doc["version"] = 2;
    doc["hgptrack_version"] = BuildVersion();
    nlohmann::json jtrain = nlohmann::json::array(), jtest = nlohmann::json::array();
    for (const MotionSpec& m : train) jtrain.push_back({{"label", m.label}, {"trials", m.trials}});
    for (const MotionSpec& m : test) jtest.push_back({{"label", m.label}, {"trials", m.trials}});
    doc["train"] = jtrain;
    doc["test"] = jtest;
    doc["blend_frames"] = parts.size() > 1 ? a.blend : 0;
    doc["quick"] = a.quick;
    doc["camera"] = {{"theta_deg", a.view[0]}, {"phi_deg", a.view[1]}, {"distance_m", a.distance_m}};
    doc["models"] = {{"path", a.model}, {"views", models.NumTrainedViews()}, {"trained", trained}};
    doc["frames"] = {{"empty", a.warmup_frames}, {"tracked", walk.size()}};
    doc["particles"] = vo.tracker.num_particles;
    if (labelled && models.NumMotions() > 1)
      doc["motion_labels"] = {{"accuracy", score.labels.accuracy},
                              {"settled_accuracy", score.labels.settled_accuracy},
                              {"settle_frames", 15},
                              {"mean_frames_to_switch", score.labels.mean_frames_to_switch},
                              {"switches", score.labels.switches}};
    doc["results"] = {{"joint_angle_rms_deg", rms},
                      {"mpjpe_mm", 1000.0 * score.mpjpe_m},
                      {"pa_mpjpe_mm", 1000.0 * score.pa_mpjpe_m},
                      {"mirror_mpjpe_mm", 1000.0 * score.mirror_mpjpe_m},
                      {"view_error_deg", view_err},
                      {"detection_error_px", det.MeanPx()},
                      {"detection_recall", det.Recall()},
                      {"pipeline_fps", r.frames_written / std::max(1e-9, r.wall_s)},
                      {"filter_fps", 1000.0 / std::max(1e-9, track_ms)}};
    const std::string o = a.output;
    doc["outputs"] = {{"bvh", o + ".bvh"},   {"json", o + ".json"},        {"jsonl", o + ".jsonl"},
                      {"csv", o + ".csv"},   {"overlay_mp4", o + ".mp4"},  {"overlay_codec", r.overlay_codec},
                      {"png", o + ".png"},   {"input_mp4", input_video},   {"truth_json", o + "_truth.json"}};
    WriteTextFile(a.json, doc.dump(1) + "\n");
    std::printf("summary     %s\n", a.json.c_str());
  }
  return 0;
}

}  // namespace

void RegisterDemoCommand(CLI::App& app, CommandRunner* run) {
  auto args = std::make_shared<DemoArgs>();
  CLI::App* cmd = app.add_subcommand(
      "demo", "The main job, no camera needed: train/load models, render an unseen CMU trial, track it, score it");
  AddDataOption(cmd, &args->data);
  cmd->add_option("--train", args->train,
                  "motions the models learn, LABEL=TRIAL,... (repeat per motion; CMU trial names)")
      ->capture_default_str();
  cmd->add_option("--test", args->test,
                  "trials rendered and tracked one after the other, LABEL=TRIAL (not training trials)")
      ->capture_default_str();
  cmd->add_option("--blend", args->blend, "frames of blend between the test trials")->capture_default_str();
  cmd->add_option("--model", args->model, "model set: loaded when it exists, else trained and saved here")
      ->capture_default_str();
  cmd->add_flag("--retrain", args->retrain, "train even when --model exists");
  cmd->add_option("-o,--output", args->output, "output prefix")->capture_default_str();
  cmd->add_option("--view", args->view, "camera view THETA PHI (degrees) relative to the walker")
      ->expected(2)
      ->capture_default_str();
  cmd->add_option("--distance", args->distance_m, "camera distance from the middle of the walk, metres")
      ->capture_default_str();
  cmd->add_option("--grid-step", args->grid_step, "view-sphere spacing when training (degrees)")->capture_default_str();
  cmd->add_option("--warmup", args->warmup_frames, "empty frames before the walk (background model)")
      ->capture_default_str();
  cmd->add_flag("--quick", args->quick, "small settings (CI): coarse view grid, fewer iterations and particles");
  args->flags = std::make_shared<SettingsFlags>(cmd, DemoDefaults(), std::vector<std::string>{"tracker", "view_prior"});
  cmd->add_option("--json", args->json, "also write the summary as JSON (docs/formats.md: Demo summary)");
  AddOutputFormatOptions(cmd, &args->bvh_unit_m, &args->video_codec);
  cmd->add_flag("-q,--quiet", args->quiet, "no progress bar (as --log-level warning)");
  cmd->callback([run, args] { *run = [args] { return RunDemo(*args); }; });
}

}  // namespace hgpt::app
