// hgptrack track: a video or 2-D points -> per-frame 3-D pose (BVH, JSON,
// CSV) and an overlay video, through the pipeline library's one frame path.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "app/commands.h"
#include "app/log.h"
#include "app/option_cli.h"
#include "app/progress_bar.h"
#include "core/common/error.h"
#include "core/common/version.h"
#include "core/tracking/model_set_io.h"
#include "pipeline/output_files.h"
#include "pipeline/points_sink.h"
#include "pipeline/settings_io.h"
#include "pipeline/trials.h"
#include "pipeline/video_pipeline.h"
#include "render/osmesa_context.h"
#include "vision/clip_background.h"
#include "vision/io/points_formats.h"
#include "vision/points_detector.h"
#include "vision/silhouette_detector.h"

namespace hgpt::app {
namespace {

// Set by SIGINT: the pipeline stops from the source and closes its outputs.
// The handler then gives SIGINT back its default action, so a second Ctrl-C
// ends the process at once (signal() is async-signal-safe).
std::atomic<bool> g_stop{false};
static_assert(std::atomic<bool>::is_always_lock_free);
extern "C" void OnInterrupt(int) {
  g_stop.store(true);
  std::signal(SIGINT, SIG_DFL);
}

struct TrackArgs {
  std::string video;
  std::string points;
  std::string points_format = "auto";    // docs/formats.md: Choosing the points format
  std::vector<int> points_image_size;    // W H for MediaPipe's normalised landmarks (a VIDEO gives it)
  std::string points_correction = "measured";  // other tools' keypoints: measured or none
  std::string save_points;               // the detections in our points schema
  std::string background;                // a clean plate of the scene (docs/detector.md: Background)
  std::string skeleton;                  // the user's ASF or BVH: the output's bone lengths
  bool no_overlay = false;
  int overlay_height_px = VideoTrackOptions::kDefaultOverlayHeightPx;
  std::string png;
  int64_t png_frame = 0;
  bool live = false;
  bool restart_on_new_target = true;
  std::string model;
  std::string output = "out/track";
  std::string tracker = "hierarchical";
  std::vector<double> view{0.0, 0.0};
  std::vector<double> target;  // X Y: the first target is the blob nearest that image point
  std::vector<double> principal_point;  // CX CY; empty: the image centre
  std::vector<int64_t> frame_range;     // FIRST LAST; empty: every frame
  bool stats = false;
  bool quiet = false;
  double bvh_unit_m = 0.01;
  std::string video_codec = "auto";
  std::string settings;     // settings file: defaults that explicit options override
  CLI::App* cmd = nullptr;  // to tell explicit options from defaults
  std::shared_ptr<SettingsFlags> flags;
};

void PrintStageStats(const VideoTrackResult& r) {
  std::printf("pipeline: %lld frames in %.2f s (%.1f frames/s), %llu dropped, %lld decode failures\n",
              static_cast<long long>(r.frames_written), r.wall_s, r.frames_written / std::max(1e-9, r.wall_s),
              static_cast<unsigned long long>(r.pipeline.num_dropped), static_cast<long long>(r.decode_failures));
  std::printf("detector:");
  for (const auto& [status, count] : r.detection_counts) std::printf(" %s %lld", status.c_str(), static_cast<long long>(count));
  std::printf("; ghosts found at %lld checks, repaired at %lld (docs/detector.md: Ghosts)\n",
              static_cast<long long>(r.ghosts.checks), static_cast<long long>(r.ghosts.repairs));
  std::printf("filter: mean ESS %.1f, resampled %lld of %lld frames, restarted %lld times for a new person\n",
              r.mean_ess, static_cast<long long>(r.resampled_frames), static_cast<long long>(r.frames_written),
              static_cast<long long>(r.tracker_restarts));
  for (const StageTiming& s : r.stages) {
    if (s.frames == 0) continue;
    std::printf("  %-8s %8.2f ms/frame  %8.1f frames/s\n", s.name.c_str(), s.total_ms / s.frames,
                1000.0 * s.frames / std::max(1e-9, s.total_ms));
  }
}

// The dynamics were learned at the models' rate. With dynamics_at_frame_time
// the tracker steps them by the frames' own times (docs/design.md: Frames at
// another rate than the models'): say so; without it, another rate plays them
// faster or slower than the person moves: warn.
void NoteFpsMismatch(const std::string& input, double fps, double model_fps, bool at_frame_time) {
  if (!(std::abs(fps - model_fps) > 0.01 * model_fps)) return;
  const std::string rates = input + " is at " + FormatNumber(fps) + " fps and the models at " + FormatNumber(model_fps);
  if (at_frame_time)
    Info(rates + " fps: the dynamics advance " + FormatNumber(model_fps / fps) + " model frames per video frame");
  else
    Warn(rates + " fps, and --dynamics-at-frame-time is off: the dynamics play at the wrong pace");
}

// Two of track's files at one path would overwrite each other (or an
// input): refused before any work, naming both roles.
void CheckOutputsDistinct(const TrackArgs& a) {
  const auto same = [](const std::string& x, const std::string& y) {
    std::error_code ec;
    const std::filesystem::path px = std::filesystem::weakly_canonical(x, ec);
    const std::filesystem::path py = std::filesystem::weakly_canonical(y, ec);
    return ec ? x == y : px == py;
  };
  const TrackFilePaths files = TrackFilePaths::WithPrefix(a.output);
  std::vector<std::pair<std::string, std::string>> taken{{files.bvh, "the BVH (-o)"},
                                                         {files.json, "the track JSON (-o)"},
                                                         {files.csv, "the track CSV (-o)"},
                                                         {files.jsonl, "the JSON Lines (-o)"}};
  if (!a.no_overlay && !a.video.empty()) taken.emplace_back(a.output + ".mp4", "the overlay video (-o)");
  if (!a.video.empty()) taken.emplace_back(a.video, "the input VIDEO");
  if (!a.points.empty()) taken.emplace_back(a.points, "the input --points");
  const std::vector<std::pair<std::string, std::string>> extra{{a.save_points, "--save-points"}, {a.png, "--png"}};
  for (size_t i = 0; i < extra.size(); ++i) {
    if (extra[i].first.empty()) continue;
    for (const auto& [path, role] : taken)
      if (same(extra[i].first, path))
        throw OptionsError(extra[i].second + " " + extra[i].first + " is also " + role + "; give it another path");
    taken.emplace_back(extra[i]);
  }
}

int RunTrack(const TrackArgs& a) {
  if (a.video.empty() && a.points.empty())
    throw InputError("", "track needs a VIDEO (file, image folder or camera:N), --points FILE, or both");
  CheckOutputsDistinct(a);
  // A video alone is tracked from the silhouette detector's output; given
  // points (hand-marked or another tool's) anchor eq. 23 on their pelvis.
  const bool detected = a.points.empty();
  ExplicitSettings given = a.flags->Explicit();
  if (a.cmd->count("--view") > 0) SetTypedView(&given, a.view[0], a.view[1]);
  if (a.target.size() == 2) SetTargetPoint(&given, a.target[0], a.target[1]);
  // No view typed in: track starts from the grid search and weighs views by
  // the image motion (docs/design.md: Finding the view without a prior); --view or a settings file change it.
  AppSettings resolved = ResolveSettings(TrackCommandDefaults(detected), a.settings, given);
  ApplyPrincipalPoint(a.principal_point, &resolved.tracker);
  const AppSettings& settings = resolved;

  HierarchicalModelSet loaded = LoadModelSet(a.model);
  // The BVH, the JSON joints and the overlay show the user's body.
  if (!a.skeleton.empty()) UseBoneLengthsOf(a.skeleton, &loaded);
  const HierarchicalModelSet& models = loaded;
  const std::string input = a.video.empty() ? a.points : a.video;
  std::unique_ptr<vision::FrameSource> source;
  std::unique_ptr<vision::Detector> detector;
  // A frame range wraps the source at once, so that a range past the end
  // fails before any work; a clip's background plate still comes from the
  // whole clip, the same scene (docs/formats.md: Frame ranges).
  if (!a.video.empty()) {
    source = vision::OpenFrameSource(a.video);
    ApplyFrameRange(a.frame_range, &source);
  }
  if (!a.points.empty()) {
    // Other tools' files hold neither a rate nor (OpenPose) an image size:
    // the video's, else the models' rate and --points-image-size.
    vision::ForeignPointsOptions foreign;
    foreign.fps = source && source->Info().fps > 0 ? source->Info().fps : models.fps;
    if (!a.points_image_size.empty()) {
      foreign.image_width = a.points_image_size[0];
      foreign.image_height = a.points_image_size[1];
    } else if (source) {
      foreign.image_width = source->Info().frame_size.width;
      foreign.image_height = source->Info().frame_size.height;
    }
    foreign.correct = a.points_correction == "measured";
    ThrowIfInvalid(foreign);
    ObservationSequence seq =
        vision::ReadPointsAs(a.points, vision::ParsePointsFormat(a.points_format), foreign);
    if (seq.frames.empty()) throw InputError(a.points, "no frames to track");
    if (!source) {
      source = std::make_unique<vision::PointsFrameSource>(seq, a.points);
      ApplyFrameRange(a.frame_range, &source);
    }
    detector = std::make_unique<vision::PointsDetector>(std::move(seq), a.points);
  } else {
    auto silhouette = std::make_unique<vision::SilhouetteDetector>(settings.detector);
    Info(vision::SeedBackgroundForSource(silhouette.get(), a.video, a.background, source->Info().frame_size));
    detector = std::move(silhouette);
  }

  VideoTrackOptions vo;
  vo.kind = a.tracker == "baseline" ? TrackerKind::kBaseline : TrackerKind::kHierarchical;
  vo.tracker = settings.tracker;
  vo.detector = settings.detector;
  vo.live = a.live;
  vo.restart_on_new_target = a.restart_on_new_target;
  vo.keep_frames = false;  // the sinks write as they go
  vo.snapshot_png = a.png;
  vo.overlay_height_px = a.overlay_height_px;
  vo.snapshot_frame = a.png_frame;
  MakeParentDirectories(a.output);
  if (!a.no_overlay && !a.video.empty()) vo.overlay_mp4 = a.output + ".mp4";
  vo.overlay_codec = ParseVideoCodec(a.video_codec);
  const double fps = source->Info().fps > 0 ? source->Info().fps : models.fps;
  NoteFpsMismatch(input, fps, models.fps, settings.tracker.dynamics_at_frame_time);
  const std::string name = TrackerKindName(vo.kind);
  TrackFileOptions file_options;
  file_options.bvh_unit_m = a.bvh_unit_m;
  file_options.hgptrack_version = BuildVersion();
  file_options.focal_px = EffectiveFocalPx(settings.tracker, source->Info().frame_size.width);
  file_options.image_width = source->Info().frame_size.width;
  file_options.image_height = source->Info().frame_size.height;
  file_options.principal_point_px = settings.tracker.principal_point_px;
  TrackFileSink files(TrackFilePaths::WithPrefix(a.output), models, fps, name, file_options);
  std::vector<FrameSink*> sinks{&files};
  std::unique_ptr<PointsFileSink> saved_points;
  if (!a.save_points.empty()) {
    const cv::Size size = source->Info().frame_size;
    saved_points = std::make_unique<PointsFileSink>(a.save_points, fps, size.width, size.height);
    sinks.push_back(saved_points.get());
  }

  ConfigureMallocForSoftwareRendering();
  std::signal(SIGINT, OnInterrupt);
  ProgressBar bar(a.quiet);
  VideoTrackResult r;
  try {
    RunVideoTrackingInto(*source, detector.get(), models, vo, sinks, &r, &g_stop, bar.Callback());
  } catch (...) {
    // A stage failed (a read error, a file that cannot be written): the sinks
    // were closed with the frames tracked before the error; report the error.
    bar.Finish();
    if (r.frames_written > 0)
      std::printf("tracked %lld frames of %s before the error -> %s.{bvh,json,jsonl,csv}\n",
                  static_cast<long long>(r.frames_written), input.c_str(), a.output.c_str());
    throw;
  }
  bar.Finish();
  if (r.frames_written == 0) throw InputError(input, "no frame could be read");
  std::printf("tracked %lld frames of %s with the %s tracker (%d particles) -> %s.{bvh,json,jsonl,csv%s}%s\n",
              static_cast<long long>(r.frames_written), input.c_str(), name.c_str(), vo.tracker.num_particles,
              a.output.c_str(), vo.overlay_mp4.empty() ? "" : ",mp4", g_stop.load() ? " (interrupted)" : "");
  if (!r.overlay_codec.empty()) std::printf("overlay video: %s (%s)\n", vo.overlay_mp4.c_str(), r.overlay_codec.c_str());
  if (a.stats) PrintStageStats(r);
  if (r.decode_failures > 0) Warn(DescribeMissingFrames(r, *source));
  if (const std::string ghosts = DescribeGhosts(r.ghosts); !ghosts.empty()) Warn(ghosts);
  // A truncated file decodes up to where it was cut and then looks like its
  // end: the outputs are valid for the frames read, but the run failed. The
  // stated count of some containers (MKV, WebM, variable frame rate) is
  // duration x fps, which can be a frame or two off: a shortfall that small
  // is only a warning.
  if (r.frames_short_of_count > 0) {
    const int64_t read = r.stated_frame_count - r.frames_short_of_count;
    const std::string what = "the video ends " + std::to_string(r.frames_short_of_count) +
                             " frames before its stated " + std::to_string(r.stated_frame_count);
    const int64_t tolerance = std::max<int64_t>(2, r.stated_frame_count / 100);
    if (r.frames_short_of_count > tolerance)
      throw InputError(input, "frame " + std::to_string(read) + ": " + what +
                                  " (truncated or damaged file); the outputs hold the frames read");
    Warn(input + ": " + what + " (an estimated count?)");
  }
  // Nobody in any frame: the outputs are the waiting placeholder only.
  if (!r.any_started && !g_stop.load()) {
    if (detected)
      throw InputError(input, "no frame showed a person (" + std::to_string(r.frames_written) +
                                  " frames; " +
                                  (vo.detector.clip_background || !a.background.empty()
                                       ? std::string("is someone in view, and the camera still?")
                                       : "the detector learns the background from the first " +
                                             std::to_string(vo.detector.warmup_frames) +
                                             ", so the video should start on the empty scene") +
                                  ")");
    throw InputError(a.points, "no frame has the " + std::to_string(vo.tracker.min_points_to_start) +
                                   " visible points the filter needs to start (" +
                                   std::to_string(r.frames_written) + " frames)");
  }
  return g_stop.load() ? 130 : 0;
}

}  // namespace

void RegisterTrackCommand(CLI::App& app, CommandRunner* run) {
  auto args = std::make_shared<TrackArgs>();
  CLI::App* cmd = app.add_subcommand(
      "track", "Estimate full-body 3-D pose from a video (detector + tracker) or from 2-D extremity observations");
  cmd->add_option("video", args->video, "video file, folder of images, or camera:N");
  cmd->add_option("--points", args->points,
                  "per-frame 2-D points: our JSON/CSV (hgptrack-points schema), an OpenPose --write_json folder or "
                  "MediaPipe Pose landmarks (--points-format); with a VIDEO, they replace the detector and are "
                  "drawn on it")
      ->check(CLI::ExistingPath);
  cmd->add_option("--points-format", args->points_format,
                  "format of --points: auto (a folder is OpenPose, MediaPipe is told by its content, else ours), "
                  "hgpt, openpose or mediapipe")
      ->check(CLI::IsMember({"auto", "hgpt", "openpose", "mediapipe"}))
      ->capture_default_str();
  cmd->add_option("--points-image-size", args->points_image_size,
                  "image WIDTH HEIGHT in pixels of --points from another tool (MediaPipe needs it to denormalise; "
                  "default: the VIDEO's)")
      ->expected(2)
      ->check(CLI::Range(1, 1000000));
  cmd->add_option("--points-correction", args->points_correction,
                  "other tools' keypoints to our points: measured (move nose, wrists and mid-hip to our head top, "
                  "hand tips and pelvis; docs/formats.md) or none (use them as they are)")
      ->check(CLI::IsMember({"measured", "none"}))
      ->capture_default_str();
  cmd->add_option("--save-points", args->save_points,
                  "write every frame's detections to FILE (.json or .csv, hgptrack-points schema) for --points");
  AddTargetAndBackgroundOptions(cmd, &args->target, &args->background);
  AddPrincipalPointOption(cmd, &args->principal_point);
  AddFrameRangeOption(cmd, &args->frame_range);
  cmd->add_option("--model", args->model, "model set file from `hgptrack train`")->required()->check(CLI::ExistingFile);
  cmd->add_option("--skeleton", args->skeleton,
                  "your subject's ASF or BVH: the output's bone lengths become theirs (the model's joint angles and axes)")
      ->check(CLI::ExistingFile);
  cmd->add_option("-o,--output", args->output,
                  "output prefix: writes PREFIX.bvh, PREFIX.json, PREFIX.jsonl, PREFIX.csv (as it goes; "
                  "`hgptrack recover PREFIX` finishes the files of a run that was killed) and PREFIX.mp4")
      ->capture_default_str();
  AddOutputFormatOptions(cmd, &args->bvh_unit_m, &args->video_codec);
  cmd->add_option("--tracker", args->tracker, "hierarchical (docs/design.md: The hierarchical model set) or baseline (conventional GPDM)")
      ->check(CLI::IsMember({"hierarchical", "baseline"}))
      ->capture_default_str();
  cmd->add_option("--view", args->view, "view prior THETA PHI in degrees (0 = front, 180 = back); without it the view is found (--auto-view)")
      ->expected(2)
      ->capture_default_str();
  // The defaults shown are those of --points; a VIDEO alone starts from the
  // detector-input defaults (pipeline/settings_io.h).
  args->flags = std::make_shared<SettingsFlags>(cmd, AppSettings{}, std::vector<std::string>{"tracker", "view_prior", "detector"});
  const TrackerOptions video = DetectorInputDefaults().tracker;
  CLI::Option* sigma = args->flags->OptionOf("tracker.sigma_px");
  sigma->description(sigma->get_description() + " (VIDEO: " + FormatNumber(video.likelihood.sigma_px) + ")");
  CLI::Option* height = args->flags->OptionOf("tracker.sigma_height_fraction");
  height->description(height->get_description() + " (VIDEO: " + FormatNumber(video.sigma_height_fraction) + ")");
  CLI::Option* anchor = args->flags->OptionOf("tracker.pelvis_anchor");
  anchor->description(anchor->get_description() + " (VIDEO: " + (video.pelvis_anchor ? "true" : "false") + ")");
  for (const char* key : {"view_prior.automatic", "view_prior.motion_cue"}) {
    CLI::Option* o = args->flags->OptionOf(key);
    o->description(o->get_description() + " (track: true; --view turns the automatic start off)");
  }
  cmd->add_flag("--no-overlay", args->no_overlay, "do not write the overlay video PREFIX.mp4");
  cmd->add_option("--overlay-height", args->overlay_height_px,
                  "height in pixels of the overlay video and --png for a taller input: its frame is downscaled and "
                  "the 3-D panel drawn at this height (bounds their cost at HD sizes); 0: the input's own size")
      ->check(CLI::Range(0, 100000))
      ->capture_default_str();
  cmd->add_option("--png", args->png, "save the overlay of --frame as a PNG");
  cmd->add_option("--frame", args->png_frame, "frame index for --png")->capture_default_str();
  cmd->add_flag("--live", args->live, "drop stale frames instead of falling behind (cameras)");
  cmd->add_flag("--restart-on-new-target", args->restart_on_new_target,
                "start the tracker afresh (its own view start) when the detector follows a new person; "
                "--restart-on-new-target=false keeps one track (docs/detector.md: A new person)")
      ->capture_default_str();
  cmd->add_flag("--stats", args->stats, "print per-stage time and throughput");
  cmd->add_option("--settings", args->settings,
                  "settings JSON (hgptrack gui's Save): tracker, view prior and detector options; explicit options win")
      ->check(CLI::ExistingFile);
  args->cmd = cmd;
  cmd->add_flag("-q,--quiet", args->quiet, "no progress bar (as --log-level warning)");
  cmd->callback([run, args] { *run = [args] { return RunTrack(*args); }; });
}

}  // namespace hgpt::app
