// hgptrack track: 2-D observations -> per-frame 3-D pose (BVH, JSON, CSV).
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "app/commands.h"
#include "app/output_files.h"
#include "app/progress_bar.h"
#include "app/settings_io.h"
#include "app/track_output.h"
#include "app/video_pipeline.h"
#include "render/osmesa_context.h"
#include "core/common/error.h"
#include "core/tracking/model_set_io.h"
#include "core/tracking/tracker.h"
#include "vision/io/points_io.h"

namespace hgpt::app {

void ApplyExplicitTrackerOptions(const CLI::App& cmd, const TrackerOptions& given, TrackerOptions* target);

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
  bool no_overlay = false;
  std::string png;
  int64_t png_frame = 0;
  bool live = false;
  std::string model;
  std::string output = "out/track";
  std::string tracker = "hierarchical";
  TrackerOptions options;
  std::vector<double> view{0.0, 0.0};
  bool stats = false;
  bool quiet = false;
  std::string settings;     // settings file: defaults that explicit options override
  CLI::App* cmd = nullptr;  // to tell explicit options from defaults
};

void PrintStageStats(const VideoTrackResult& r) {
  std::printf("pipeline: %zu frames in %.2f s (%.1f frames/s), %llu dropped, %lld decode failures\n", r.frames.size(),
              r.wall_s, r.frames.size() / std::max(1e-9, r.wall_s), static_cast<unsigned long long>(r.pipeline.num_dropped),
              static_cast<long long>(r.decode_failures));
  std::map<std::string, int> statuses;
  for (const TrackOutputFrame& f : r.frames) ++statuses[f.detection];
  std::printf("detector:");
  for (const auto& [status, count] : statuses) std::printf(" %s %d", status.c_str(), count);
  std::printf("\n");
  for (const StageTiming& s : r.stages) {
    if (s.frames == 0) continue;
    std::printf("  %-8s %8.2f ms/frame  %8.1f frames/s\n", s.name.c_str(), s.total_ms / s.frames,
                1000.0 * s.frames / std::max(1e-9, s.total_ms));
  }
}

// The dynamics were learned at the models' rate: another rate plays them
// faster or slower than the person moves.
void WarnOnFpsMismatch(const std::string& input, double fps, double model_fps) {
  if (std::abs(fps - model_fps) > 0.01 * model_fps)
    std::fprintf(stderr, "hgptrack: warning: %s is at %.3f fps but the models were trained at %.3f fps\n",
                 input.c_str(), fps, model_fps);
}

int RunTrackVideo(const TrackArgs& a, const vision::DetectorOptions& detector) {
  const HierarchicalModelSet models = LoadModelSet(a.model);
  std::unique_ptr<vision::FrameSource> source = vision::OpenFrameSource(a.video);
  VideoTrackOptions vo;
  vo.kind = a.tracker == "baseline" ? TrackerKind::kBaseline : TrackerKind::kHierarchical;
  vo.tracker = a.options;
  vo.detector = detector;
  vo.live = a.live;
  vo.snapshot_png = a.png;
  vo.snapshot_frame = a.png_frame;
  MakeParentDirectories(a.output);
  if (!a.no_overlay) vo.overlay_mp4 = a.output + ".mp4";
  ConfigureMallocForSoftwareRendering();
  std::signal(SIGINT, OnInterrupt);
  ProgressBar bar(a.quiet);
  const double fps = source->Info().fps > 0 ? source->Info().fps : models.fps;
  WarnOnFpsMismatch(a.video, fps, models.fps);
  const auto write_outputs = [&](const VideoTrackResult& r) {
    WriteTrackBvh(a.output + ".bvh", models, r.frames, fps);
    WriteTrackJson(a.output + ".json", models, r.frames, fps, TrackerKindName(vo.kind));
    WriteTrackCsv(a.output + ".csv", models, r.frames);
  };
  VideoTrackResult r;
  try {
    RunVideoTrackingInto(*source, models, vo, &r, &g_stop, bar.Callback());
  } catch (...) {
    // A stage failed (a read error, a file that cannot be written): keep
    // what was tracked before the error, then report the error. A failure
    // to write those outputs is said, but the first error is the one reported.
    bar.Finish();
    if (!r.frames.empty()) {
      try {
        write_outputs(r);
        std::printf("tracked %zu frames of %s before the error -> %s.{bvh,json,csv}\n", r.frames.size(),
                    a.video.c_str(), a.output.c_str());
      } catch (const std::exception& e) {
        std::fprintf(stderr, "hgptrack: also failed to write the frames tracked so far: %s\n", e.what());
      }
    }
    throw;
  }
  bar.Finish();
  if (r.frames.empty()) throw InputError(a.video, "no frame could be read");
  write_outputs(r);
  std::printf("tracked %zu frames of %s -> %s.{bvh,json,csv%s}%s\n", r.frames.size(), a.video.c_str(), a.output.c_str(),
              a.no_overlay ? "" : ",mp4", g_stop.load() ? " (interrupted)" : "");
  if (a.stats) PrintStageStats(r);
  if (r.decode_failures > 0)
    std::fprintf(stderr, "hgptrack: warning: %s: %lld frames could not be decoded (tracked as frames with no point seen)\n",
                 a.video.c_str(), static_cast<long long>(r.decode_failures));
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
      throw InputError(a.video, "frame " + std::to_string(read) + ": " + what +
                                    " (truncated or damaged file); the outputs hold the frames read");
    std::fprintf(stderr, "hgptrack: warning: %s: %s (an estimated count?)\n", a.video.c_str(), what.c_str());
  }
  // Nobody in any frame: the outputs are the waiting placeholder only.
  const bool any_started = std::any_of(r.frames.begin(), r.frames.end(),
                                       [](const TrackOutputFrame& f) { return f.estimate.started; });
  if (!any_started && !g_stop.load())
    throw InputError(a.video, "no frame showed a person (" + std::to_string(r.frames.size()) +
                                  " frames; the detector learns the background from the first " +
                                  std::to_string(vo.detector.warmup_frames) +
                                  ", so the video should start on the empty scene)");
  return g_stop.load() ? 130 : 0;
}

int RunTrack(TrackArgs a) {
  if (!a.video.empty() && !a.points.empty()) throw InputError(a.video, "give either a VIDEO or --points, not both");
  // Defaults (for detector input when tracking a video) < settings file <
  // options given on the command line.
  AppSettings settings = a.video.empty() ? AppSettings{} : DetectorInputDefaults();
  if (!a.settings.empty()) settings = LoadSettings(a.settings, settings);
  ApplyExplicitTrackerOptions(*a.cmd, a.options, &settings.tracker);
  if (a.settings.empty() || a.cmd->count("--view") > 0) settings.tracker.initial_view = {a.view[0], a.view[1]};
  a.options = settings.tracker;
  if (!a.video.empty()) return RunTrackVideo(a, settings.detector);
  if (a.points.empty()) throw InputError("", "track needs a VIDEO (file, image folder or camera:N) or --points FILE");
  const HierarchicalModelSet models = LoadModelSet(a.model);
  const ObservationSequence seq = vision::ReadPoints(a.points);
  if (seq.frames.empty()) throw InputError(a.points, "no frames to track");
  WarnOnFpsMismatch(a.points, seq.fps, models.fps);
  const TrackerKind kind = a.tracker == "baseline" ? TrackerKind::kBaseline : TrackerKind::kHierarchical;
  std::unique_ptr<Tracker> tracker = MakeTracker(kind, models, a.options);

  ProgressBar bar(a.quiet);
  std::vector<TrackOutputFrame> frames;
  const auto t0 = std::chrono::steady_clock::now();
  for (size_t i = 0; i < seq.frames.size(); ++i) {
    const auto s0 = std::chrono::steady_clock::now();
    TrackOutputFrame f;
    f.estimate = tracker->Step(seq.frames[i]);
    f.observation = seq.frames[i];
    f.step_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - s0).count();
    frames.push_back(f);
    bar.Update({"tracking", static_cast<int64_t>(i + 1), static_cast<int64_t>(seq.frames.size()), f.estimate.ess,
                "ess"});
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  bar.Finish();

  MakeParentDirectories(a.output);
  WriteTrackBvh(a.output + ".bvh", models, frames, seq.fps);
  WriteTrackJson(a.output + ".json", models, frames, seq.fps, TrackerKindName(kind));
  WriteTrackCsv(a.output + ".csv", models, frames);
  std::printf("tracked %zu frames with the %s tracker (%d particles) -> %s.{bvh,json,csv}\n", frames.size(),
              TrackerKindName(kind).c_str(), a.options.num_particles, a.output.c_str());
  if (a.stats) {
    double mean_ess = 0.0;
    int resampled = 0;
    for (const TrackOutputFrame& f : frames) {
      mean_ess += f.estimate.ess;
      resampled += f.estimate.resampled ? 1 : 0;
    }
    std::printf("filter: %.1f frames/s (%.3f ms/frame), mean ESS %.1f, resampled %d of %zu frames\n",
                frames.size() / seconds, 1000.0 * seconds / frames.size(), mean_ess / frames.size(), resampled,
                frames.size());
  }
  return 0;
}

}  // namespace

// Adds the tracker's options to a command (shared by track, eval and demo).
void AddTrackerOptions(CLI::App* cmd, TrackerOptions* o) {
  cmd->add_option("--particles", o->num_particles, "number of particles N")->capture_default_str();
  cmd->add_option("--seed", o->seed, "seed of every random draw")->capture_default_str();
  cmd->add_option("--latent-noise", o->latent_noise, "latent transition noise (x mean training step)")
      ->capture_default_str();
  cmd->add_option("--view-noise", o->view_noise_deg, "view random walk per frame, degrees")->capture_default_str();
  cmd->add_option("--scale-noise", o->scale_noise, "random walk of ln S per frame")->capture_default_str();
  cmd->add_option("--sigma", o->likelihood.sigma_px, "likelihood sigma of eq. 23, pixels")->capture_default_str();
  cmd->add_option("--view-spread", o->initial_view_spread_deg, "std of the initial view prior, degrees")
      ->capture_default_str();
  cmd->add_flag("--fixed-view", o->fixed_view, "keep the initial view (camera that follows the person)");
  cmd->add_option("--focal", o->focal_px, "camera focal length in pixels (translation part of the view change)")
      ->capture_default_str();
  cmd->add_option("--pelvis-anchor", o->pelvis_anchor,
                  "measure points from the observed pelvis (paper eq. 23); false: pelvis as one more point")
      ->capture_default_str();
  cmd->add_option("--threads", o->max_threads, "particle threads (0: all cores; results do not depend on it)")
      ->capture_default_str();
}

// Copies into *target each tracker option given explicitly on cmd's command
// line (the ones AddTrackerOptions adds), so a settings file can supply the rest.
void ApplyExplicitTrackerOptions(const CLI::App& cmd, const TrackerOptions& given, TrackerOptions* target) {
  auto given_on = [&cmd](const char* name) { return cmd.count(name) > 0; };
  if (given_on("--particles")) target->num_particles = given.num_particles;
  if (given_on("--seed")) target->seed = given.seed;
  if (given_on("--latent-noise")) target->latent_noise = given.latent_noise;
  if (given_on("--view-noise")) target->view_noise_deg = given.view_noise_deg;
  if (given_on("--scale-noise")) target->scale_noise = given.scale_noise;
  if (given_on("--sigma")) target->likelihood.sigma_px = given.likelihood.sigma_px;
  if (given_on("--view-spread")) target->initial_view_spread_deg = given.initial_view_spread_deg;
  if (given_on("--fixed-view")) target->fixed_view = given.fixed_view;
  if (given_on("--focal")) target->focal_px = given.focal_px;
  if (given_on("--threads")) target->max_threads = given.max_threads;
  if (given_on("--pelvis-anchor")) target->pelvis_anchor = given.pelvis_anchor;
}

void RegisterTrackCommand(CLI::App& app, CommandRunner* run) {
  auto args = std::make_shared<TrackArgs>();
  CLI::App* cmd = app.add_subcommand(
      "track", "Estimate full-body 3-D pose from a video (detector + tracker) or from 2-D extremity observations");
  cmd->add_option("video", args->video, "video file, folder of images, or camera:N");
  cmd->add_option("--points", args->points, "JSON/CSV file of per-frame 2-D points (hgptrack-points schema)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--model", args->model, "model set file from `hgptrack train`")->required()->check(CLI::ExistingFile);
  cmd->add_option("-o,--output", args->output, "output prefix: writes PREFIX.bvh, PREFIX.json, PREFIX.csv")
      ->capture_default_str();
  cmd->add_option("--tracker", args->tracker, "hierarchical (the paper's) or baseline (conventional GPDM)")
      ->check(CLI::IsMember({"hierarchical", "baseline"}))
      ->capture_default_str();
  cmd->add_option("--view", args->view, "initial view THETA PHI in degrees (0 = front, 180 = back)")
      ->expected(2)
      ->capture_default_str();
  AddTrackerOptions(cmd, &args->options);
  // The defaults shown are those of --points; a VIDEO starts from the
  // detector-input defaults (app/settings_io.h).
  const TrackerOptions video = DetectorInputDefaults().tracker;
  cmd->get_option("--sigma")->description("likelihood sigma of eq. 23, pixels (VIDEO: " +
                                          std::to_string(static_cast<int>(video.likelihood.sigma_px)) + ")");
  cmd->get_option("--pelvis-anchor")
      ->description(std::string("measure points from the observed pelvis (paper eq. 23); false: pelvis as one more "
                                "point (VIDEO: ") +
                    (video.pelvis_anchor ? "true" : "false") + ")");
  cmd->add_flag("--no-overlay", args->no_overlay, "do not write the overlay video PREFIX.mp4");
  cmd->add_option("--png", args->png, "save the overlay of --frame as a PNG");
  cmd->add_option("--frame", args->png_frame, "frame index for --png")->capture_default_str();
  cmd->add_flag("--live", args->live, "drop stale frames instead of falling behind (cameras)");
  cmd->add_flag("--stats", args->stats, "print per-stage time and throughput");
  cmd->add_option("--settings", args->settings,
                  "settings JSON (hgptrack gui's Save): tracker, view prior and detector options; explicit options win")
      ->check(CLI::ExistingFile);
  args->cmd = cmd;
  cmd->add_flag("-q,--quiet", args->quiet, "no progress bar");
  cmd->callback([run, args] { *run = [args] { return RunTrack(*args); }; });
}

}  // namespace hgpt::app
