// The elevation prior of the automatic view start (docs/design.md: The
// elevation prior) on the case it is for: a walker rendered from behind and
// above, (180, 30), tracked from the video with no --view, as `track` runs
// it (TrackCommandDefaults, the clip's own background). Its front/back
// mirror (0, -30) fits the detected points as well; without the prior the
// filter settled there at every seed of scripts/auto_view_eval.sh.
#include <gtest/gtest.h>
#include <opencv2/videoio.hpp>

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/geometry/view_sphere.h"
#include "core/mocap/asf_amc.h"
#include "core/tracking/model_set.h"
#include "pipeline/render_trial.h"
#include "pipeline/settings_io.h"
#include "pipeline/video_pipeline.h"
#include "tests/test_data.h"
#include "vision/clip_background.h"
#include "vision/silhouette_detector.h"
#include "vision/video_source.h"

namespace hgpt::pipeline {
namespace {

namespace fs = std::filesystem;

struct Scene {
  HierarchicalModelSet models;
  std::string mp4;
  TrialTruth truth;
};

const Scene& TheScene() {
  static const Scene scene = [] {
    Scene s;
    const fs::path dir = fs::temp_directory_path() / "hgpt_tests" / ("elevation_prior." + std::to_string(getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    const Skeleton skeleton = ReadAsf(testing::DataPath("mocap/cmu/35.asf"));
    const Motion walk = ReadAmc(testing::DataPath("mocap/cmu/35_01.amc"), skeleton);
    ModelSetOptions mo;  // a 30-degree grid with the mirror's elevation in it
    mo.grid.theta_step_deg = 30.0;
    mo.grid.phi_step_deg = 30.0;
    mo.grid.phi_min_deg = -30.0;
    mo.grid.phi_max_deg = 30.0;
    mo.full_gpdm.minimize.max_iterations = 80;
    mo.view_gpdm.minimize.max_iterations = 40;
    mo.lift.num_restarts = 1;
    mo.lift.minimize.max_iterations = 40;
    s.models = TrainModelSet({{"35_01", walk}}, mo);
    // As `render-mocap --view 180,30 --anchor middle` renders it.
    RenderTrialOptions ro;
    ro.rig.view = {180.0, 30.0};
    ro.anchor_at_path_middle = true;
    ro.max_frames = 90;
    BodyRenderer renderer(ro.renderer);
    std::vector<cv::Mat> frames;
    s.truth = RenderMocapTrial(Subsample(walk, 30.0), 4, ro, &renderer,
                               [&](const cv::Mat& image, const FrameTruth&) { frames.push_back(image.clone()); });
    s.mp4 = (dir / "back_above.mp4").string();
    cv::VideoWriter writer(s.mp4, cv::VideoWriter::fourcc('m', 'p', '4', 'v'), 30.0, frames.front().size());
    if (!writer.isOpened()) throw std::runtime_error("cannot write " + s.mp4);
    for (const cv::Mat& f : frames) writer.write(f);
    return s;
  }();
  return scene;
}

// The second half's mean view error of a `track`-like run.
// `cut_rules`: a blob cut by the border gives no pelvis, nor feet when the
// bottom cuts it (docs/detector.md: A body cut by the image border).
double SecondHalfViewError(bool prior, bool cut_rules) {
  const Scene& s = TheScene();
  const AppSettings settings = TrackCommandDefaults(true);
  VideoTrackOptions o;
  o.tracker = settings.tracker;
  o.detector = settings.detector;
  if (!prior) o.tracker.auto_view.elevation_sigma_deg = 0.0;
  o.detector.no_pelvis_when_cut = cut_rules;
  o.detector.no_feet_when_cut_below = cut_rules;
  vision::SilhouetteDetector detector(o.detector);
  vision::VideoFileSource source(s.mp4);
  vision::SeedBackgroundForSource(&detector, s.mp4, "", source.Info().frame_size);
  VideoTrackResult r;
  RunVideoTrackingInto(source, &detector, s.models, o, {}, &r);
  const size_t n = std::min(r.frames.size(), s.truth.frames.size());
  EXPECT_EQ(n, 90u);
  double sum = 0.0;
  int count = 0;
  for (size_t i = n / 2; i < n; ++i) {
    sum += ViewDistanceDeg(r.frames[i].estimate.view, s.truth.frames[i].view);
    ++count;
  }
  return count > 0 ? sum / count : 180.0;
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
  // Measured 7.1, 6.0, 4.3 and 146.4 degrees in that order (before the
  // vertical rate and the feet rule 7.8, 5.9, 3.9 and 141.4; before the cut
  // rules, the prior alone gave 12.1 and neither 144.9). The bounds: the goal
  // of 20 degrees for front and back views, and the mirror's neighbourhood.
  EXPECT_LT(both, 20.0);
  EXPECT_LT(prior_only, 20.0);
  EXPECT_LT(cut_only, 20.0);
  EXPECT_GT(neither, 90.0);
}

}  // namespace
}  // namespace hgpt::pipeline
