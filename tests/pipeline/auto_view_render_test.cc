// The automatic view start (docs/design.md: Finding the view without a
// prior) on rendered video, tracked as `track` runs it (TrackCommandDefaults,
// the clip's own background), with no --view:
// - a walker rendered at eight azimuths, seen from 10 degrees above: the view
//   the start settles on, and left- from right-walking side views;
// - the elevation prior (docs/design.md: The elevation prior) on the case it
//   is for, a walker rendered from behind and above, (180, 30), whose
//   front/back mirror (0, -30) fits the detected points as well; without the
//   prior the filter settled there at every seed of scripts/auto_view_eval.sh.
#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/geometry/view_sphere.h"
#include "core/mocap/asf_amc.h"
#include "core/tracking/model_set.h"
#include "pipeline/render_trial.h"
#include "pipeline/settings_io.h"
#include "pipeline/video_pipeline.h"
#include "pipeline/video_writer.h"
#include "tests/test_data.h"
#include "vision/clip_background.h"
#include "vision/silhouette_detector.h"
#include "vision/video_source.h"

namespace hgpt::pipeline {
namespace {

namespace fs = std::filesystem;

const Motion& Walk(const std::string& trial) {
  static const Skeleton skeleton = ReadAsf(testing::DataPath("mocap/cmu/35.asf"));
  static std::map<std::string, Motion> walks;
  auto it = walks.find(trial);
  if (it == walks.end()) it = walks.emplace(trial, ReadAmc(testing::DataPath("mocap/cmu/" + trial + ".amc"), skeleton)).first;
  return it->second;
}

// The model set of `train --asf 35.asf --amc 35_01.amc --grid-step 30`, the
// g30 of the docs' figures, with train's defaults (app/cmd_train.cc): a
// 30-degree grid over every elevation, 400 and 150 iterations, sparse GPs
// above 100 frames with 32 inducing points, the noise precisions boxed
// below 1e4, the inverse widths below 100 and the variances above 1e-3.
const HierarchicalModelSet& G30Models() {
  static const HierarchicalModelSet models = [] {
    ModelSetOptions mo;
    mo.grid.theta_step_deg = 30.0;
    mo.grid.phi_step_deg = 30.0;
    mo.sparse_above_frames = 100;
    mo.sparse_inducing_points = 32;
    for (GpdmOptions* g : {&mo.full_gpdm, &mo.view_gpdm}) {
      g->max_log_alpha4 = g->max_log_beta3 = std::log(1e4);
      g->max_log_inverse_width = std::log(100.0);
      g->min_log_variance = std::log(1e-3);
    }
    return TrainModelSet({{"35_01", Walk("35_01")}}, mo);
  }();
  return models;
}

// A 30-degree grid with the mirror's elevation in it, trained with short
// optimisations: the set the elevation prior's bounds were measured on.
const HierarchicalModelSet& ShortModels() {
  static const HierarchicalModelSet models = [] {
    ModelSetOptions mo;
    mo.grid.theta_step_deg = 30.0;
    mo.grid.phi_step_deg = 30.0;
    mo.grid.phi_min_deg = -30.0;
    mo.grid.phi_max_deg = 30.0;
    mo.full_gpdm.minimize.max_iterations = 80;
    mo.view_gpdm.minimize.max_iterations = 40;
    mo.lift.num_restarts = 1;
    mo.lift.minimize.max_iterations = 40;
    return TrainModelSet({{"35_01", Walk("35_01")}}, mo);
  }();
  return models;
}


struct Clip {
  std::string mp4;
  TrialTruth truth;  // truth.frames[i] is video frame empty_frames + i
  int empty_frames = 0;
  std::string plate;  // a PNG of the empty scene (`track --background`)
};

// 90 frames of `trial` as `render-mocap --view THETA,PHI --anchor middle
// --empty-frames E` renders them (E frames of the empty scene first), written
// to an MP4 as the video a user would track.
Clip Render(const std::string& trial, const ViewAngles& view, int empty_frames = 0) {
  const fs::path dir = fs::temp_directory_path() / "hgpt_tests" / ("auto_view_render." + std::to_string(getpid()));
  fs::create_directories(dir);
  RenderTrialOptions ro;
  ro.rig.view = view;
  ro.anchor_at_path_middle = true;
  ro.max_frames = 90;
  BodyRenderer renderer(ro.renderer);
  std::vector<cv::Mat> frames;
  Clip clip;
  clip.empty_frames = empty_frames;
  clip.truth = RenderMocapTrial(Subsample(Walk(trial), 30.0), 4, ro, &renderer,
                                [&](const cv::Mat& image, const FrameTruth&) { frames.push_back(image.clone()); });
  const cv::Mat empty = renderer.Render(BodyDrawList{}, clip.truth.frames.front().camera);
  char name[96];
  std::snprintf(name, sizeof name, "%s_T%03.0f_P%02.0f_E%d.mp4", trial.c_str(), view.theta_deg, view.phi_deg,
                empty_frames);
  clip.mp4 = (dir / name).string();
  clip.plate = clip.mp4 + ".plate.png";
  if (!cv::imwrite(clip.plate, empty)) throw std::runtime_error("cannot write " + clip.plate);
  // render-mocap's writer and quality (H.264 at its input CRF where FFmpeg
  // has it): OpenCV's 'mp4v' at its default bit rate blurs the outline
  // enough to move the detected feet.
  Mp4Writer writer(clip.mp4, 30.0, VideoCodec::kAuto, Mp4Writer::kInputCrf);
  for (int i = 0; i < empty_frames; ++i) writer.Write(empty);
  for (const cv::Mat& f : frames) writer.Write(f);
  writer.Close();
  return clip;
}

// The run `track CLIP --model M [--background PLATE]` makes (no --view),
// after `adjust`.
VideoTrackResult Track(const Clip& clip, const HierarchicalModelSet& models, bool with_plate,
                       const std::function<void(VideoTrackOptions*)>& adjust = {}) {
  const AppSettings settings = TrackCommandDefaults(true);
  VideoTrackOptions o;
  o.tracker = settings.tracker;
  o.detector = settings.detector;
  if (adjust) adjust(&o);
  vision::SilhouetteDetector detector(o.detector);
  vision::VideoFileSource source(clip.mp4);
  vision::SeedBackgroundForSource(&detector, clip.mp4, with_plate ? clip.plate : "", source.Info().frame_size);
  VideoTrackResult r;
  RunVideoTrackingInto(source, &detector, models, o, {}, &r);
  EXPECT_EQ(r.frames.size(), clip.truth.frames.size() + static_cast<size_t>(clip.empty_frames));
  return r;
}

// The view error of walk frame i (video frame empty_frames + i).
double ViewError(const Clip& clip, const VideoTrackResult& r, size_t i) {
  return ViewDistanceDeg(r.frames.at(i + static_cast<size_t>(clip.empty_frames)).estimate.view,
                         clip.truth.frames.at(i).view);
}

// The mean view error over the later half of the walk's frames (frames n/2
// on), as `eval video` reports late_mean_error_deg.
double LaterHalfViewError(const Clip& clip, const VideoTrackResult& r) {
  const size_t n = clip.truth.frames.size();
  double sum = 0.0;
  int count = 0;
  for (size_t i = n / 2; i < n; ++i) {
    sum += ViewError(clip, r, i);
    ++count;
  }
  return count > 0 ? sum / count : 180.0;
}

const Clip& BackAbove() {
  static const Clip clip = Render("35_01", {180.0, 30.0});
  return clip;
}

// The second half's mean view error of a `track` run on BackAbove().
// `cut_rules`: a blob cut by the border gives no pelvis, nor feet when the
// bottom cuts it (docs/detector.md: A body cut by the image border).
double SecondHalfViewError(bool prior, bool cut_rules) {
  const Clip& clip = BackAbove();
  const VideoTrackResult r = Track(clip, ShortModels(), false, [&](VideoTrackOptions* o) {
    if (!prior) o->tracker.auto_view.elevation_sigma_deg = 0.0;
    o->detector.no_pelvis_when_cut = cut_rules;
    o->detector.no_feet_when_cut_below = cut_rules;
  });
  return LaterHalfViewError(clip, r);
}

TEST(AutomaticStart, FindsTheViewOfAWalkerRenderedAtEightAzimuths) {
  // 35_02, a walk the models were not trained on, at (theta, 10) for the
  // eight azimuths 0, 45, ..., 315, 90 frames after a second of the empty
  // scene, with a clean plate (`--background`): the test is of the start,
  // and a walker who stays in the middle of the picture would otherwise be
  // a ghost in the clip's own background (docs/detector.md: Ghosts). Each
  // frame is scored against its own true view. The bounds are the goals of
  // docs/design.md: Finding the view without a prior, 10 degrees for the
  // sides and obliques and 20 for the front and back, on the mean over the
  // later half of the walk and on its last frame. Measured (later half /
  // last): 0: 5.9 / 10.7; 45: 6.6 / 5.2; 90: 7.1 / 0.4; 135: 5.2 / 5.4;
  // 180: 11.6 / 11.9; 225: 7.5 / 3.0; 270: 4.4 / 3.5; 315: 7.7 / 4.8.
  std::printf("  view       later-half view error   last frame   last theta\n");
  for (int k = 0; k < 8; ++k) {
    const double theta = 45.0 * k;
    SCOPED_TRACE("theta " + std::to_string(theta));
    const Clip clip = Render("35_02", {theta, 10.0}, 30);
    const VideoTrackResult r = Track(clip, G30Models(), true);
    const size_t n = clip.truth.frames.size();
    ASSERT_EQ(r.frames.size(), n + 30);
    const double late = LaterHalfViewError(clip, r);
    const double last_error = ViewError(clip, r, n - 1);
    std::printf("  (%3.0f, 10)  %10.1f deg          %6.1f deg   %6.1f\n", theta, late, last_error,
                r.frames.back().estimate.view.theta_deg);
    const bool front_or_back = theta == 0.0 || theta == 180.0;
    EXPECT_LT(late, front_or_back ? 20.0 : 10.0);
    EXPECT_LT(last_error, front_or_back ? 20.0 : 10.0);
    if (theta == 90.0 || theta == 270.0) {
      // Walking to the left or to the right: every frame of the later half
      // nearer the true view than its mirror 360 - theta.
      for (size_t i = n / 2; i < n; ++i) {
        const ViewAngles truth = clip.truth.frames[i].view;
        const ViewAngles mirror{360.0 - truth.theta_deg, truth.phi_deg};
        const ViewAngles estimate = r.frames[i + 30].estimate.view;
        EXPECT_LT(ViewDistanceDeg(estimate, truth), ViewDistanceDeg(estimate, mirror)) << "walk frame " << i;
      }
    }
  }
}

TEST(ElevationPrior, KeepsARenderedWalkerSeenFromBehindAndAboveOffItsMirror) {
  // The render starts with the walker cut by the image border. A start on
  // that cut body's pelvis settled on the front/back mirror, which the
  // elevation prior corrects; a cut body reporting no pelvis
  // (docs/detector.md: A body cut by the image border) avoids that start.
  const double both = SecondHalfViewError(true, true);
  const double prior_only = SecondHalfViewError(true, false);
  const double cut_only = SecondHalfViewError(false, true);
  const double neither = SecondHalfViewError(false, false);
  std::printf("second-half view error: %.1f deg with the elevation prior and the cut rules, %.1f with the prior "
              "alone, %.1f with the cut rules alone, %.1f with neither\n",
              both, prior_only, cut_only, neither);
  // Measured 7.7, 6.5, 8.2 and 155.0 degrees in that order, on the clip as
  // render-mocap writes it (H.264). The clip written with OpenCV's 'mp4v'
  // gave 13.2, 11.7, 9.3 and 140.2 at the same code (7.1, 6.0, 4.3 and 146.4
  // when these bounds were set, at an earlier build). The
  // bounds: the goal of 20 degrees for front and back views, and the
  // mirror's neighbourhood.
  EXPECT_LT(both, 20.0);
  EXPECT_LT(prior_only, 20.0);
  EXPECT_LT(cut_only, 20.0);
  EXPECT_GT(neither, 90.0);
}

}  // namespace
}  // namespace hgpt::pipeline
