// hgptrack gui: the tracking pipeline in a window with live tuning
// (docs/design.md: The product and its pipeline). With no VIDEO it renders its own demo clip.
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "app/commands.h"
#include "app/option_cli.h"
#include "app/gui/gui_app.h"
#include "pipeline/gui_worker.h"
#include "pipeline/settings_io.h"
#include "pipeline/trials.h"
#include "core/common/error.h"
#include "core/tracking/model_set_io.h"
#include "render/osmesa_context.h"

namespace hgpt::app {

namespace {

struct GuiArgs {
  std::string video;
  std::string model;
  std::string settings;
  std::string tracker = "hierarchical";
  std::string data;  // empty: DefaultDataDir(), the repository's assets/
  std::string trial = "07_01";
  std::vector<double> demo_view{90.0, 10.0};
  std::vector<double> view;
  std::vector<double> target;  // X Y: the first target is the blob nearest that image point
  std::string background;      // a clean plate of the video's scene (docs/detector.md: Background)
  std::string skeleton;        // the user's ASF or BVH: the bone lengths of the 3-D view and the overlay
  std::vector<double> click;   // screenshot mode: frame pixel U V clicked after --frames frames
  std::vector<int64_t> frame_range;  // FIRST LAST of the video, inclusive (docs/formats.md: Frame ranges)
  std::shared_ptr<SettingsFlags> flags;
  int width = 1600;
  int height = 900;
  std::string screenshot;
  int64_t frames = 10;
  CLI::App* cmd = nullptr;
};

int RunGui(const GuiArgs& a) {
  if (!a.screenshot.empty() && a.frames < 1) throw OptionsError("--frames must be >= 1 (got " + std::to_string(a.frames) + ")");
  if (!a.click.empty() && a.screenshot.empty()) throw OptionsError("--click needs --screenshot");
  if (!a.background.empty() && a.video.empty())
    throw OptionsError("--background needs a VIDEO (the demo clip renders its own empty scene)");
  if (!a.frame_range.empty() && a.video.empty()) throw OptionsError("--frame-range needs a VIDEO");
  if (a.frame_range.size() == 2 && a.frame_range[0] > a.frame_range[1])
    throw OptionsError("--frame-range: FIRST " + std::to_string(a.frame_range[0]) + " is after LAST " +
                       std::to_string(a.frame_range[1]));
  HierarchicalModelSet loaded = LoadModelSet(a.model);
  if (!a.skeleton.empty()) UseBoneLengthsOf(a.skeleton, &loaded);
  const HierarchicalModelSet& models = loaded;
  const TrackerKind kind = a.tracker == "baseline" ? TrackerKind::kBaseline : TrackerKind::kHierarchical;

  // Defaults < settings file < explicit command-line options. Both clips
  // track the detector's output; a video with no --view starts as `track`
  // does (the automatic start and the motion cue, docs/design.md: Finding the view without a prior), the
  // demo clip from its known camera.
  AppSettings settings = a.video.empty() ? DetectorInputDefaults() : TrackCommandDefaults(true);
  std::unique_ptr<GuiClip> clip;
  if (a.video.empty()) {
    DemoClipOptions demo;
    const std::string subject = a.trial.substr(0, a.trial.find('_'));
    demo.asf = DataFile(a.data, "mocap/cmu/" + subject + ".asf");
    demo.amc = DataFile(a.data, "mocap/cmu/" + a.trial + ".amc");
    demo.trial = a.trial;
    demo.view = {a.demo_view[0], a.demo_view[1]};
    demo.fps = models.fps;
    settings.tracker.initial_view = demo.view;  // the demo knows its camera
    settings.tracker.motion_cue.enabled = true;  // a static one, as `hgptrack demo`'s
    settings.tracker.focal_px = demo.FocalPx();
    clip = MakeDemoClip(demo);
  } else {
    clip = a.frame_range.size() == 2
               ? MakeVideoClip(a.video, a.background,
                               GuiFrameRange{static_cast<uint64_t>(a.frame_range[0]),
                                             static_cast<uint64_t>(a.frame_range[1])})
               : MakeVideoClip(a.video, a.background);
  }
  ExplicitSettings given = a.flags->Explicit();
  if (!a.view.empty()) SetTypedView(&given, a.view[0], a.view[1]);
  if (a.target.size() == 2) SetTargetPoint(&given, a.target[0], a.target[1]);
  settings = ResolveSettings(settings, a.settings, given);

  GuiControls controls;
  controls.settings = settings;
  const bool screenshot = !a.screenshot.empty();
  if (screenshot) {
    controls.realtime = false;  // as fast as possible, then hold at frame N
    controls.pause_after_frames = a.frames;
  }
  // A program-level choice (osmesa_context.h): llvmpipe is much slower with
  // glibc's default heap trimming; the demo clip renders with it.
  ConfigureMallocForSoftwareRendering();

  const std::string clip_name = clip->Description();
  GuiWorker worker(models, kind, std::move(clip), controls);
  GuiAppOptions app;
  app.window.width = a.width;
  app.window.height = a.height;
  app.window.title = "hgptrack gui - " + clip_name;
  app.settings_path = a.settings.empty() ? "hgptrack-settings.json" : a.settings;
  app.clip_name = clip_name;
  if (screenshot) {
    app.screenshot_frames = a.frames;
    app.screenshot_path = a.screenshot;
    if (a.click.size() == 2) app.screenshot_click_px = cv::Point2d(a.click[0], a.click[1]);
  }
  worker.Start(&gui::GuiWindow::Wake);
  const GuiAppResult shown = RunGuiApp(models, &worker, app);
  if (screenshot) {
    std::printf("screenshot after %lld frames (%d particles, sigma %.3g px): %s\n", static_cast<long long>(a.frames),
                settings.tracker.num_particles, settings.tracker.likelihood.sigma_px, a.screenshot.c_str());
    if (shown.clicked_px)
      std::printf("click: target point (%.1f, %.1f)\n", shown.clicked_px->x, shown.clicked_px->y);
    if (shown.have_frame) {
      std::printf("frame %llu: ", static_cast<unsigned long long>(shown.frame_index));
      if (shown.target_point_px) std::printf("target point (%.1f, %.1f), ", shown.target_point_px->x, shown.target_point_px->y);
      // A frame without a followed blob (no one, or no image: docs/formats.md:
      // Frames missing from the stream) has no position to give.
      if (shown.centroid_px) {
        std::printf("followed blob at (%.1f, %.1f): %s\n", shown.centroid_px->x, shown.centroid_px->y,
                    shown.target_reason.c_str());
      } else {
        std::printf("no blob followed (%s)\n",
                    shown.target_reason.empty() ? "no image" : shown.target_reason.c_str());
      }
    }
  }
  return 0;
}

}  // namespace

void RegisterGuiCommand(CLI::App& app, CommandRunner* run) {
  auto a = std::make_shared<GuiArgs>();
  CLI::App* cmd = app.add_subcommand(
      "gui",
      "The tracking pipeline in a window with live tuning: the video with detections and the\n"
      "reprojected skeleton, the 3-D skeleton, the latent space with the particles, the view\n"
      "sphere. With no VIDEO, renders a CMU trial of a subject the models did not see.");
  a->cmd = cmd;
  cmd->add_option("video", a->video, "video file, image folder or camera:<index> (omit for the demo clip)");
  cmd->add_option("--model", a->model, "model set file from `hgptrack train`")->required()->check(CLI::ExistingFile);
  cmd->add_option("--settings", a->settings,
                  "settings JSON (tracker, view prior, detector); also the file of the Save/Load buttons")
      ->check(CLI::ExistingFile);
  cmd->add_option("--tracker", a->tracker, "hierarchical (docs/design.md: The hierarchical model set) or baseline (conventional GPDM)")
      ->check(CLI::IsMember({"hierarchical", "baseline"}))
      ->capture_default_str();
  cmd->add_option("--view", a->view, "initial view THETA PHI in degrees (default: the demo's view, or 0 0)")
      ->expected(2);
  AddTargetAndBackgroundOptions(cmd, &a->target, &a->background, "; a click on the video chooses again");
  AddFrameRangeOption(cmd, &a->frame_range);
  cmd->add_option("--skeleton", a->skeleton,
                  "your subject's ASF or BVH: the 3-D view and the overlay get their bone lengths (the model's joint "
                  "angles and axes)")
      ->check(CLI::ExistingFile);
  a->flags = std::make_shared<SettingsFlags>(cmd, DetectorInputDefaults(),
                                             std::vector<std::string>{"tracker", "view_prior", "detector"});
  AddDataOption(cmd, &a->data, "demo: ");
  cmd->add_option("--trial", a->trial, "demo: CMU trial SUBJECT_TRIAL to render")->capture_default_str();
  cmd->add_option("--demo-view", a->demo_view, "demo: camera view THETA PHI relative to the walker, degrees")
      ->expected(2)
      ->capture_default_str();
  cmd->add_option("--width", a->width, "window width")->capture_default_str()->check(CLI::PositiveNumber);
  cmd->add_option("--height", a->height, "window height")->capture_default_str()->check(CLI::PositiveNumber);
  cmd->add_option("--screenshot", a->screenshot, "run --frames frames, save the window as this PNG and exit");
  cmd->add_option("--frames", a->frames, "frames to process before --screenshot")->capture_default_str();
  cmd->add_option("--click", a->click,
                  "with --screenshot: after --frames frames, click the video where frame pixel U V is drawn (the "
                  "blob nearest it becomes the target), then process --frames more frames before saving")
      ->expected(2)
      ->check(CLI::Range(-0.5, 1e6));
  cmd->callback([run, a] { *run = [a] { return RunGui(*a); }; });
}

}  // namespace hgpt::app
