// hgptrack render-mocap: a mocap trial rendered off-screen to MP4 (and PNG)
// with per-frame ground truth for the tracker and detector experiments.
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include <chrono>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "app/commands.h"
#include "pipeline/video_writer.h"
#include "pipeline/output_files.h"
#include "app/progress_bar.h"
#include "pipeline/render_trial.h"
#include "core/common/error.h"
#include "core/mocap/asf_amc.h"
#include "render/osmesa_context.h"
#include "render/overlay.h"

namespace hgpt::app {
namespace {

struct RenderArgs {
  std::string asf;
  std::string amc;
  std::string output;
  std::string truth_json;
  std::string truth_csv;
  double fps = 30.0;
  std::string size = "640x480";
  std::vector<double> view{0.0, 10.0};
  double distance_m = 5.0;
  double fov_deg = 45.0;
  std::string camera = "static";
  std::string anchor = "start";
  std::string background = "plain";
  uint64_t seed = 1;
  std::vector<double> light{0.3, 1.0, 0.5};
  double ambient = 0.30;
  int msaa = 4;
  bool no_ground = false;
  int first = 0;
  int count = 0;
  int png_frame = -1;
  std::string png;
  bool overlay = false;
  bool quiet = false;
};

void ParseSize(const std::string& text, int* width, int* height) {
  const size_t x = text.find('x');
  try {
    size_t used_w = 0, used_h = 0;
    if (x == std::string::npos) throw std::invalid_argument("no x");
    *width = std::stoi(text.substr(0, x), &used_w);
    *height = std::stoi(text.substr(x + 1), &used_h);
    if (used_w != x || used_h != text.size() - x - 1) throw std::invalid_argument("trailing");
  } catch (const std::exception&) {
    throw OptionsError("--size must be WIDTHxHEIGHT, e.g. 640x480 (got '" + text + "')");
  }
  if (*width <= 0 || *height <= 0) throw OptionsError("--size must be positive (got '" + text + "')");
}

int RunRenderMocap(const RenderArgs& a) {
  if (a.output.empty() && a.png.empty())
    throw OptionsError("render-mocap needs -o OUT.mp4 and/or --frame K --png OUT.png");
  if (!a.png.empty() && a.png_frame < 0) throw OptionsError("--png needs --frame K (K >= 0)");
  RenderTrialOptions options;
  ParseSize(a.size, &options.rig.width, &options.rig.height);
  options.rig.mode = ParseCameraRigMode(a.camera);
  options.rig.view = {a.view[0], a.view[1]};
  options.rig.distance_m = a.distance_m;
  options.rig.vertical_fov_deg = a.fov_deg;
  options.renderer.background = ParseBackgroundKind(a.background);
  options.renderer.noise_seed = a.seed;
  options.renderer.light_direction = Vec3(a.light[0], a.light[1], a.light[2]);
  options.renderer.ambient = a.ambient;
  options.renderer.msaa_samples = a.msaa;
  options.renderer.draw_ground = !a.no_ground;
  options.anchor_at_path_middle = a.anchor == "middle";
  options.first_frame = a.first;
  options.max_frames = a.count;
  ThrowIfInvalid(options);

  // A program-level choice (osmesa_context.h): llvmpipe is 5x slower with
  // glibc's default heap trimming.
  ConfigureMallocForSoftwareRendering();
  const Skeleton skeleton = ReadAsf(a.asf);
  const Motion source = ReadAmc(a.amc, skeleton);
  std::vector<int> kept;
  const Motion motion = Subsample(source, a.fps, &kept);
  const int step = kept.size() > 1 ? kept[1] - kept[0] : 1;

  BodyRenderer renderer(options.renderer);
  std::unique_ptr<Mp4Writer> writer;
  if (!a.output.empty()) {
    MakeParentDirectories(a.output);
    // A tracking input (demo, tests): near-lossless.
    writer = std::make_unique<Mp4Writer>(a.output, motion.fps, VideoCodec::kAuto, Mp4Writer::kInputCrf);
  }
  bool png_written = false;
  const RenderedFrameSink sink = [&](const cv::Mat& image, const FrameTruth& t) {
    const cv::Mat shown = a.overlay ? WithTruthOverlay(image, t) : image;
    if (writer) writer->Write(shown);
    if (!a.png.empty() && static_cast<int>(t.frame) == a.png_frame) {
      MakeParentDirectories(a.png);
      if (!cv::imwrite(a.png, shown)) throw InputError(a.png, "cannot write PNG");
      png_written = true;
    }
  };

  ProgressBar bar(a.quiet);
  const auto t0 = std::chrono::steady_clock::now();
  TrialTruth truth = RenderMocapTrial(motion, step, options, &renderer, sink, bar.Callback());
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  bar.Finish();
  if (writer) writer->Close();
  if (!a.png.empty() && !png_written)
    throw OptionsError("--frame " + std::to_string(a.png_frame) + " is past the last rendered frame " +
                       std::to_string(truth.frames.size() - 1));
  truth.asf = a.asf;
  truth.amc = a.amc;
  WriteTruthFiles(truth, a.truth_json, a.truth_csv);

  std::printf("rendered %zu frames (%dx%d, %.3g fps, %s camera, view %.1f,%.1f) in %.1f s (%.1f frames/s)\n",
              truth.frames.size(), options.rig.width, options.rig.height, motion.fps, a.camera.c_str(),
              a.view[0], a.view[1], seconds, truth.frames.size() / seconds);
  if (!a.output.empty()) std::printf("  video: %s\n", a.output.c_str());
  if (!a.png.empty()) std::printf("  frame %d: %s\n", a.png_frame, a.png.c_str());
  if (!a.truth_json.empty()) std::printf("  truth: %s\n", a.truth_json.c_str());
  if (!a.truth_csv.empty())
    std::printf("  truth: %s (points), %s (3-D)\n", a.truth_csv.c_str(), Truth3dCsvPath(a.truth_csv).c_str());
  return 0;
}

}  // namespace

void RegisterRenderCommands(CLI::App& app, CommandRunner* run) {
  auto a = std::make_shared<RenderArgs>();
  CLI::App* cmd = app.add_subcommand(
      "render-mocap",
      "Render an ASF/AMC trial off-screen (OSMesa) to an MP4 with per-frame ground truth:\n"
      "3-D joints, joint angles, the true relative view, and the 2-D pixels of the head,\n"
      "hand tips, foot tips and pelvis (hgptrack-points schema, read by `track --points`)");
  cmd->add_option("--asf", a->asf, "skeleton file (.asf)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--amc", a->amc, "motion file (.amc, 120 fps)")->required()->check(CLI::ExistingFile);
  cmd->add_option("-o,--output", a->output, "output video (.mp4, 'mp4v')");
  cmd->add_option("--truth", a->truth_json, "ground truth JSON (points schema + 3-D truth)");
  cmd->add_option("--truth-csv", a->truth_csv, "ground truth CSV (points schema); 3-D truth goes to X.3d.csv");
  cmd->add_option("--fps", a->fps, "output frame rate (the 120 fps source is subsampled)")->capture_default_str();
  cmd->add_option("--size", a->size, "image size WIDTHxHEIGHT")->capture_default_str();
  cmd->add_option("--view", a->view, "camera view THETA,PHI in degrees relative to the heading (0 = front)")
      ->expected(2)
      ->delimiter(',')
      ->capture_default_str();
  cmd->add_option("--distance", a->distance_m, "pelvis-to-camera distance, metres")->capture_default_str();
  cmd->add_option("--fov", a->fov_deg, "vertical field of view, degrees")->capture_default_str();
  cmd->add_option("--camera", a->camera,
                  "static: placed at the view from the first frame; follow: keeps the view relative to the person")
      ->check(CLI::IsMember({"static", "follow"}))
      ->capture_default_str();
  cmd->add_option("--anchor", a->anchor,
                  "static camera relative to the start (first frame) or the middle of the walk (stays in view)")
      ->check(CLI::IsMember({"start", "middle"}))
      ->capture_default_str();
  cmd->add_option("--background", a->background, "plain, textured (checker) or noisy")
      ->check(CLI::IsMember({"plain", "textured", "noisy"}))
      ->capture_default_str();
  cmd->add_option("--seed", a->seed, "seed of the noisy background")->capture_default_str();
  cmd->add_option("--light", a->light, "direction toward the light X,Y,Z (world, +Y up)")
      ->expected(3)
      ->delimiter(',')
      ->capture_default_str();
  cmd->add_option("--ambient", a->ambient, "ambient light in [0, 1]")->capture_default_str();
  cmd->add_option("--msaa", a->msaa, "anti-aliasing samples: 0, 2 or 4")->capture_default_str();
  cmd->add_flag("--no-ground", a->no_ground, "do not draw the ground grid");
  cmd->add_option("--first", a->first, "first output-rate frame to render")->capture_default_str();
  cmd->add_option("--count", a->count, "number of frames to render (0: to the end)")->capture_default_str();
  cmd->add_option("--frame", a->png_frame, "frame (counted from --first) to save with --png");
  cmd->add_option("--png", a->png, "PNG snapshot of --frame");
  cmd->add_flag("--overlay", a->overlay, "draw the true 2-D points on the video and PNG (not for detector input)");
  cmd->add_flag("-q,--quiet", a->quiet, "no progress bar (as --log-level warning)");
  cmd->callback([run, a] { *run = [a] { return RunRenderMocap(*a); }; });
}

}  // namespace hgpt::app
