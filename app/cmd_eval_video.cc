// hgptrack eval video: a video tracked as `track VIDEO` tracks it (the same
// settings, defaults and frame path), scored against hand marks: PCK at 0.1
// body height, mean error in pixels and in body heights, pelvis error and
// view error, for the detector's points and for the reprojected estimate
// (pipeline/eval_video.h; docs/formats.md: Marks JSON, Video evaluation JSON).
#include <algorithm>
#include <atomic>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "app/commands.h"
#include "app/log.h"
#include "app/option_cli.h"
#include "app/progress_bar.h"
#include "core/common/error.h"
#include "core/common/number_format.h"
#include "core/common/version.h"
#include "core/tracking/model_set_io.h"
#include "pipeline/eval_video.h"
#include "pipeline/output_files.h"
#include "pipeline/settings_io.h"
#include "render/osmesa_context.h"
#include "vision/clip_background.h"
#include "vision/io/marks_io.h"
#include "vision/silhouette_detector.h"

namespace hgpt::app {
namespace {

std::atomic<bool> g_stop{false};
static_assert(std::atomic<bool>::is_always_lock_free);
extern "C" void OnEvalInterrupt(int) {
  g_stop.store(true);
  std::signal(SIGINT, SIG_DFL);
}

struct EvalVideoArgs {
  std::string video;
  std::string marks;
  std::string model;
  std::string output;   // the evaluation JSON; empty: not written
  std::string overlay;  // the overlay MP4 of the run; empty: none
  std::string tracker = "hierarchical";
  std::vector<double> view{0.0, 0.0};
  double pck_fraction = 0.1;
  bool restart_on_new_target = true;
  std::string background;       // a clean plate, as for `track`
  std::vector<double> target;   // X Y, as for `track`
  std::vector<double> principal_point;  // CX CY, as for `track`
  std::vector<int64_t> frame_range;     // FIRST LAST, as for `track`; marks outside it are left out
  std::string settings;
  bool quiet = false;
  CLI::App* cmd = nullptr;
  std::shared_ptr<SettingsFlags> flags;
};

// --frame-range scores the marked frames in the range; the others are left
// out, and said so. None left is an error naming the marks file.
void LeaveOutMarksOutsideRange(const std::vector<int64_t>& range, VideoMarks* marks) {
  const auto outside = [&](const FrameMarks& m) {
    return m.frame < static_cast<uint64_t>(range[0]) || m.frame > static_cast<uint64_t>(range[1]);
  };
  const size_t before = marks->frames.size();
  marks->frames.erase(std::remove_if(marks->frames.begin(), marks->frames.end(), outside), marks->frames.end());
  const std::string span = std::to_string(range[0]) + " to " + std::to_string(range[1]);
  if (marks->frames.empty())
    throw InputError(marks->path, "none of its " + std::to_string(before) + " marked frames is in --frame-range " + span);
  if (marks->frames.size() < before)
    Info(marks->path + ": " + std::to_string(before - marks->frames.size()) + " of its " + std::to_string(before) +
         " marked frames are outside --frame-range " + span + " and are not scored");
}

int RunEvalVideo(const EvalVideoArgs& a) {
  // The marks first: a bad marks file fails before the models load.
  VideoMarks marks = vision::ReadMarks(a.marks);
  // The settings `track VIDEO` resolves: detector-input defaults < settings
  // file < explicit options (pipeline/settings_io.h).
  ExplicitSettings given = a.flags->Explicit();
  const bool view_given = a.cmd->count("--view") > 0;
  if (view_given) SetTypedView(&given, a.view[0], a.view[1]);
  if (a.target.size() == 2) SetTargetPoint(&given, a.target[0], a.target[1]);
  // The run `track VIDEO` makes: with no --view, the automatic start and the
  // motion cue (docs/design.md: Finding the view without a prior).
  AppSettings resolved = ResolveSettings(TrackCommandDefaults(true), a.settings, given);
  ApplyPrincipalPoint(a.principal_point, &resolved.tracker);
  const AppSettings& settings = resolved;
  std::unique_ptr<vision::FrameSource> source = vision::OpenFrameSource(a.video);
  CheckMarksAgainstSource(marks, source->Info(), a.video);
  if (a.frame_range.size() == 2) LeaveOutMarksOutsideRange(a.frame_range, &marks);
  ApplyFrameRange(a.frame_range, &source);
  const HierarchicalModelSet models = LoadModelSet(a.model);

  EvalVideoOptions options;
  options.track.kind = a.tracker == "baseline" ? TrackerKind::kBaseline : TrackerKind::kHierarchical;
  options.track.restart_on_new_target = a.restart_on_new_target;
  options.track.tracker = settings.tracker;
  options.track.detector = settings.detector;
  options.track.overlay_mp4 = a.overlay;
  options.pck_fraction = a.pck_fraction;
  if (!a.overlay.empty()) MakeParentDirectories(a.overlay);
  vision::SilhouetteDetector detector(settings.detector);
  // The background `track` starts from: the plate, else the clip's own
  // (docs/detector.md: Background).
  Info(vision::SeedBackgroundForSource(&detector, a.video, a.background, source->Info().frame_size));

  ConfigureMallocForSoftwareRendering();
  std::signal(SIGINT, OnEvalInterrupt);
  ProgressBar bar(a.quiet);
  EvalVideoResult r;
  try {
    r = EvaluateVideo(*source, &detector, models, marks, options, {}, &g_stop, bar.Callback());
  } catch (...) {
    bar.Finish();
    throw;
  }
  bar.Finish();
  if (g_stop.load()) {
    Warn("interrupted after " + std::to_string(r.run.frames_written) + " frames; nothing scored");
    return 130;
  }
  if (r.run.decode_failures > 0)
    Warn(DescribeMissingFrames(r.run, *source) + "; the marks are matched by these frame numbers, not by a count of "
                                                 "the images read");
  if (const std::string ghosts = DescribeGhosts(r.run.ghosts); !ghosts.empty()) Warn(ghosts);
  std::printf("eval video: %s, %lld frames tracked (%s tracker, %d particles, view %s, %lld restarts for a new "
              "person), marks %s\n",
              a.video.c_str(), static_cast<long long>(r.run.frames_written), TrackerKindName(options.track.kind).c_str(),
              options.track.tracker.num_particles,
              view_given                              ? (FormatNumber(a.view[0]) + " " + FormatNumber(a.view[1]) + " given").c_str()
              : settings.tracker.auto_view.enabled ? "found automatically"
                                                   : "from the settings prior",
              static_cast<long long>(r.run.tracker_restarts), a.marks.c_str());
  std::printf("%s", FormatEvalVideoTable(r.score).c_str());
  if (!a.output.empty()) {
    EvalVideoInfo info;
    info.hgptrack_version = BuildVersion();
    info.video = a.video;
    info.marks = a.marks;
    info.model = a.model;
    info.tracker = TrackerKindName(options.track.kind);
    info.num_particles = options.track.tracker.num_particles;
    if (view_given) info.view_prior = ViewAngles{a.view[0], a.view[1]};
    info.frames_tracked = r.run.frames_written;
    if (a.frame_range.size() == 2)
      info.frame_range = std::make_pair(static_cast<uint64_t>(a.frame_range[0]), static_cast<uint64_t>(a.frame_range[1]));
    WriteTextFile(a.output, EvalVideoJson(r.score, info, marks.view).dump(1) + "\n");
    std::printf("  json: %s\n", a.output.c_str());
  }
  if (!a.overlay.empty()) std::printf("  overlay: %s\n", a.overlay.c_str());
  return 0;
}

}  // namespace

void RegisterEvalVideoCommand(CLI::App& eval, CommandRunner* run) {
  auto a = std::make_shared<EvalVideoArgs>();
  CLI::App* cmd = eval.add_subcommand(
      "video",
      "Track a video as `track VIDEO` does and score it against hand marks (hgptrack-marks JSON): PCK at 0.1 body\n"
      "height, mean error in pixels and body heights, pelvis error and view error, for the detector's points and\n"
      "the tracker's reprojected estimate (docs/formats.md: Marks JSON, Video evaluation JSON)");
  cmd->add_option("video", a->video, "video file or folder of images")->required();
  cmd->add_option("--marks", a->marks, "hand marks of the video (hgptrack-marks JSON)")->required();
  cmd->add_option("--model", a->model, "model set file from `hgptrack train`")->required()->check(CLI::ExistingFile);
  cmd->add_option("-o,--output", a->output, "write the evaluation JSON (hgptrack-eval-video) to FILE");
  cmd->add_option("--overlay", a->overlay, "also write the run's overlay video (MP4) to FILE");
  cmd->add_option("--tracker", a->tracker, "hierarchical (docs/design.md: The hierarchical model set) or baseline (conventional GPDM)")
      ->check(CLI::IsMember({"hierarchical", "baseline"}))
      ->capture_default_str();
  cmd->add_option("--view", a->view, "initial view THETA PHI in degrees (0 = front, 90 = left side, 180 = back)")
      ->expected(2);
  cmd->add_flag("--restart-on-new-target", a->restart_on_new_target,
                "start the tracker afresh when the detector follows a new person, as `track` does; "
                "--restart-on-new-target=false keeps one track")
      ->capture_default_str();
  AddTargetAndBackgroundOptions(cmd, &a->target, &a->background);
  AddPrincipalPointOption(cmd, &a->principal_point);
  AddFrameRangeOption(cmd, &a->frame_range);
  cmd->add_option("--pck-fraction", a->pck_fraction, "a point is correct within this fraction of the body height")
      ->check(CLI::Range(1e-6, 1.0))
      ->capture_default_str();
  a->flags = std::make_shared<SettingsFlags>(cmd, TrackCommandDefaults(true),
                                             std::vector<std::string>{"tracker", "view_prior", "detector"});
  cmd->add_option("--settings", a->settings, "settings JSON: tracker, view prior and detector options; explicit options win")
      ->check(CLI::ExistingFile);
  cmd->add_flag("-q,--quiet", a->quiet, "no progress bar (as --log-level warning)");
  a->cmd = cmd;
  cmd->callback([run, a] { *run = [a] { return RunEvalVideo(*a); }; });
}

}  // namespace hgpt::app
