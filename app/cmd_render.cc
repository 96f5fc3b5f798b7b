// hgptrack render-mocap: a mocap trial rendered off-screen to MP4 (and PNG)
// with per-frame ground truth for the tracker and detector experiments.
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include <chrono>
#include <cmath>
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
#include "vision/io/marks_io.h"

namespace hgpt::app {
namespace {

struct RenderArgs {
  std::string asf;
  std::string amc;
  std::string output;
  std::string truth_json;
  std::string truth_csv;
  std::string marks_out;
  int marks_every = 10;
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
  int empty_frames = 0;
  std::string second_asf;
  std::string second_amc;
  double second_depth_m = 1.0;
  double second_side_m = 0.0;
  int second_delay = 0;
  bool second_same_way = false;
  double light_drift = 0.0;
  double light_period_s = 8.0;
  double noise_sigma = 0.0;
  int crf = Mp4Writer::kInputCrf;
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
  options.second.depth_offset_m = a.second_depth_m;
  options.second.side_offset_m = a.second_side_m;
  options.second.delay_frames = a.second_delay;
  options.second.reverse = !a.second_same_way;
  CameraEffectsOptions effects;
  effects.light_drift = a.light_drift;
  effects.light_period_s = a.light_period_s;
  effects.noise_sigma = a.noise_sigma;
  effects.seed = a.seed;
  ThrowIfInvalid(effects);
  if (a.second_amc.empty() != a.second_asf.empty())
    throw OptionsError("--second-amc and --second-asf go together (the second walker's motion and skeleton)");

  // A program-level choice (osmesa_context.h): llvmpipe is 5x slower with
  // glibc's default heap trimming.
  ConfigureMallocForSoftwareRendering();
  const Skeleton skeleton = ReadAsf(a.asf);
  const Motion source = ReadAmc(a.amc, skeleton);
  std::vector<int> kept;
  const Motion motion = Subsample(source, a.fps, &kept);
  const int step = kept.size() > 1 ? kept[1] - kept[0] : 1;
  Motion second;
  if (!a.second_amc.empty()) {
    second = Subsample(ReadAmc(a.second_amc, ReadAsf(a.second_asf)), a.fps);
    options.second_motion = &second;
  }
  ThrowIfInvalid(options);

  BodyRenderer renderer(options.renderer);
  std::unique_ptr<Mp4Writer> writer;
  if (!a.output.empty()) {
    MakeParentDirectories(a.output);
    // A tracking input (demo, tests): near-lossless.
    writer = std::make_unique<Mp4Writer>(a.output, motion.fps, VideoCodec::kAuto, a.crf);
  }
  bool png_written = false;
  // The video frame of each rendered frame: after the empty opening.
  const uint64_t shift = static_cast<uint64_t>(a.empty_frames);
  auto camera_image = [&](const cv::Mat& rendered, uint64_t video_frame) {
    cv::Mat out = rendered.clone();
    if (effects.Any()) ApplyCameraEffects(effects, video_frame, motion.fps, &out);
    return out;
  };
  const RenderedFrameSink sink = [&](const cv::Mat& image, const FrameTruth& t) {
    if (t.frame == 0 && a.empty_frames > 0) {
      // The empty scene through the first frame's camera (static: every frame's).
      const cv::Mat empty = renderer.Render(BodyDrawList{}, t.camera);
      for (uint64_t i = 0; i < shift; ++i) {
        const cv::Mat shown = camera_image(empty, i);
        if (writer) writer->Write(shown);
        if (!a.png.empty() && static_cast<int>(i) == a.png_frame) {
          MakeParentDirectories(a.png);
          if (!cv::imwrite(a.png, shown)) throw InputError(a.png, "cannot write PNG");
          png_written = true;
        }
      }
    }
    const cv::Mat seen = camera_image(image, t.frame + shift);
    FrameTruth in_video = t;
    in_video.frame += shift;
    const cv::Mat shown = a.overlay ? WithTruthOverlay(seen, in_video) : seen;
    if (writer) writer->Write(shown);
    if (!a.png.empty() && static_cast<int>(t.frame + shift) == a.png_frame) {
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
                       std::to_string(truth.frames.size() + shift - 1));
  truth.asf = a.asf;
  truth.amc = a.amc;
  // Truth frames are video frames: after the empty opening.
  ShiftToVideoFrames(shift, &truth);
  WriteTruthFiles(truth, a.truth_json, a.truth_csv);
  if (!a.marks_out.empty()) WriteTextFile(a.marks_out, vision::FormatMarksJson(MarksFromTruth(truth, a.marks_every)));

  std::printf("rendered %zu frames (%dx%d, %.3g fps, %s camera, view %.1f,%.1f) in %.1f s (%.1f frames/s)\n",
              truth.frames.size(), options.rig.width, options.rig.height, motion.fps, a.camera.c_str(),
              a.view[0], a.view[1], seconds, truth.frames.size() / seconds);
  if (!a.output.empty()) std::printf("  video: %s\n", a.output.c_str());
  if (!a.png.empty()) std::printf("  frame %d: %s\n", a.png_frame, a.png.c_str());
  if (!a.truth_json.empty()) std::printf("  truth: %s\n", a.truth_json.c_str());
  if (!a.truth_csv.empty())
    std::printf("  truth: %s (points), %s (3-D)\n", a.truth_csv.c_str(), Truth3dCsvPath(a.truth_csv).c_str());
  if (!a.marks_out.empty()) std::printf("  marks: %s (every %d frames)\n", a.marks_out.c_str(), a.marks_every);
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
  cmd->add_option("--marks-out", a->marks_out,
                  "hand marks from the truth (hgptrack-marks JSON, for `eval video --marks`): every --marks-every "
                  "frames, the points inside the image, the range of the true views");
  cmd->add_option("--marks-every", a->marks_every, "frames between two marked frames of --marks-out")
      ->check(CLI::Range(1, 1000000))
      ->capture_default_str();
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
  cmd->add_option("--seed", a->seed, "seed of the noisy background and of --noise")->capture_default_str();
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
  cmd->add_option("--empty-frames", a->empty_frames,
                  "frames of the empty scene before the person (for a background model); the truth and marks count "
                  "video frames, so the person's first frame is this number (0: the person is in view from frame 0)")
      ->check(CLI::Range(0, 100000))
      ->capture_default_str();
  cmd->add_option("--second-asf", a->second_asf, "skeleton of a second walker (.asf), with --second-amc")
      ->check(CLI::ExistingFile);
  cmd->add_option("--second-amc", a->second_amc,
                  "motion of a second walker (.amc) in green and grey: it walks the other way along a line parallel "
                  "to the target's, centred on the target's path, through the clip; the truth stays the target's")
      ->check(CLI::ExistingFile);
  cmd->add_option("--second-depth", a->second_depth_m,
                  "the second walker's line, metres toward the camera from the target's (negative: behind the target)")
      ->capture_default_str();
  cmd->add_option("--second-side", a->second_side_m, "the second walker's path centre, metres to the image's right")
      ->capture_default_str();
  cmd->add_option("--second-delay", a->second_delay,
                  "output frames the second walker starts after the target (negative: before), which moves where "
                  "they cross")
      ->capture_default_str();
  cmd->add_flag("--second-same-way", a->second_same_way, "the second walker walks the target's way, not against it");
  cmd->add_option("--light-drift", a->light_drift,
                  "light that drifts over the clip: brightness 1 +- this, warmer when brighter, in [0, 0.9]")
      ->capture_default_str();
  cmd->add_option("--light-period", a->light_period_s, "seconds per cycle of --light-drift")->capture_default_str();
  cmd->add_option("--noise", a->noise_sigma,
                  "camera noise: Gaussian, SIGMA in 0-255 levels per pixel and channel (from --seed and the frame)")
      ->capture_default_str();
  cmd->add_option("--crf", a->crf,
                  "compression of -o: H.264 constant rate factor 0-51 (12: near-lossless; 35+: heavy, blocky)")
      ->check(CLI::Range(0, 51))
      ->capture_default_str();
  cmd->add_flag("--overlay", a->overlay, "draw the true 2-D points on the video and PNG (not for detector input)");
  cmd->add_flag("-q,--quiet", a->quiet, "no progress bar (as --log-level warning)");
  cmd->callback([run, a] { *run = [a] { return RunRenderMocap(*a); }; });
}

}  // namespace hgpt::app
