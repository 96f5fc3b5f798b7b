// The one reprojection of an estimate (track's overlay and the GUI), and the
// GUI's compute thread without a window: an error on the worker reaches the
// thread that stops it, a click's point chooses the target, the background
// plate is checked as track checks it; the video panel's mapping from panel
// to frame pixels, the controls' ranges against Check(), and the particles
// the latent panel draws for one motion.
#include "pipeline/gui_worker.h"

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <random>
#include <vector>

#include "core/common/error.h"
#include "core/geometry/pinhole.h"
#include "core/geometry/view_sphere.h"
#include "core/mocap/asf_amc.h"
#include "pipeline/latent_plot.h"
#include "pipeline/reprojection.h"
#include "tests/test_data.h"

namespace hgpt::pipeline {
namespace {

// The one reprojection against the closed form of weak perspective: at
// view (0, 0) the camera looks along -Z from +Z (view_sphere.h), so image u
// follows +X and v follows -Y, scaled by S, about the pelvis pixel.
TEST(Reprojection, FrontViewIsTheClosedForm) {
  SkeletonPose pose;
  pose.position_m = {Vec3(0.1, 0.9, 0.0), Vec3(0.3, 1.4, 0.2)};
  pose.tip_m = {Vec3(0.3, 1.4, 0.2), Vec3(-0.2, 0.5, 0.0)};
  const double s = 150.0;
  const Vec2 pelvis_px(300.0, 250.0);
  const ReprojectedBones b = ReprojectPose(pose, ViewAngles{0.0, 0.0}, s, pelvis_px);
  ASSERT_EQ(b.start_px.size(), 2u);
  ASSERT_EQ(b.tip_px.size(), 2u);
  for (size_t j = 0; j < 2; ++j) {
    const Vec3 d = pose.tip_m[j] - pose.position_m[0];
    EXPECT_NEAR(b.tip_px[j].x(), pelvis_px.x() + s * d.x(), 1e-9);
    EXPECT_NEAR(b.tip_px[j].y(), pelvis_px.y() - s * d.y(), 1e-9);
  }
  EXPECT_NEAR((b.start_px[0] - pelvis_px).norm(), 0.0, 1e-12);  // the pelvis lands on its anchor
}

// Turning the view about the vertical by 180 degrees mirrors u about the
// pelvis and keeps v (an invariance of the view sphere).
TEST(Reprojection, BackViewMirrorsTheFrontView) {
  SkeletonPose pose;
  pose.position_m = {Vec3::Zero()};
  pose.tip_m = {Vec3(0.4, -0.7, 0.1)};
  const Vec2 anchor(10.0, 20.0);
  const ReprojectedBones front = ReprojectPose(pose, ViewAngles{0.0, 0.0}, 100.0, anchor);
  const ReprojectedBones back = ReprojectPose(pose, ViewAngles{180.0, 0.0}, 100.0, anchor);
  EXPECT_NEAR(back.tip_px[0].x() - anchor.x(), -(front.tip_px[0].x() - anchor.x()), 1e-9);
  EXPECT_NEAR(back.tip_px[0].y(), front.tip_px[0].y(), 1e-9);
}

// docs/design.md: The camera along the ray. An estimate whose view and S
// belong to the virtual camera along the ray is drawn through it: for body
// points on the plane at right angles to the ray (one distance D from the
// camera), the true view and S = f / D reproduce a real pinhole camera's
// pixels exactly, far off its axis, where weak perspective about the pelvis
// in the image is tens of pixels off.
TEST(Reprojection, AnEstimateAlongTheRayIsDrawnThroughItsVirtualCamera) {
  const PinholeCamera camera =
      PinholeCamera::LookAt(Vec3(0.0, 3.5, -5.0), Vec3(0.0, 0.9, 0.0), Vec3::UnitY(), 500.0, 960, 540);
  const Vec3 pelvis(-3.0, 0.9, 2.0);
  const Vec3 to_camera = camera.position_m - pelvis;
  PoseEstimate estimate;
  estimate.view = ViewFromDirection(to_camera);
  estimate.scale_px_per_m = camera.focal_px / to_camera.norm();
  estimate.ray_camera_focal_px = camera.focal_px;
  estimate.ray_camera_principal_point_px = camera.PrincipalPoint();
  const Vec2 anchor = camera.Project(pelvis);
  const EstimateProjection along_ray(estimate, anchor);
  const EstimateProjection in_image(estimate.view, estimate.scale_px_per_m, anchor);
  const Vec3 e1 = to_camera.cross(Vec3::UnitY()).normalized(), e2 = to_camera.normalized().cross(e1);
  double image_error = 0.0;
  for (const Vec2& ab : {Vec2(0.0, 0.0), Vec2(0.4, 0.0), Vec2(0.0, -0.9), Vec2(-0.3, 0.8)}) {
    const Vec3 q = pelvis + ab.x() * e1 + ab.y() * e2;
    Vec2 px, weak;
    ASSERT_TRUE(along_ray.Project(q, pelvis, &px));
    EXPECT_LT((px - camera.Project(q)).norm(), 1e-6) << ab.transpose();
    ASSERT_TRUE(in_image.Project(q, pelvis, &weak));
    image_error = std::max(image_error, (weak - camera.Project(q)).norm());
  }
  EXPECT_GT(image_error, 10.0);
}

// One rule for the anchor: the observed pelvis, else the silhouette's
// centroid when a person was found, else nothing to draw.
TEST(Reprojection, PelvisAnchorRule) {
  vision::Detection d;
  d.report.status = vision::DetectionStatus::kNoPerson;
  EXPECT_FALSE(PelvisAnchorPx(d).has_value());
  d.report.status = vision::DetectionStatus::kOk;
  d.report.centroid_px = cv::Point2d(40.0, 50.0);
  ASSERT_TRUE(PelvisAnchorPx(d).has_value());
  EXPECT_EQ(*PelvisAnchorPx(d), Vec2(40.0, 50.0));
  d.observation.visible[kPelvisIndex] = true;
  d.observation.points_px[kPelvisIndex] = Vec2(41.0, 61.0);
  EXPECT_EQ(*PelvisAnchorPx(d), Vec2(41.0, 61.0));
  // An estimate is drawn where its fit put the pelvis, when it says.
  PoseEstimate e;
  EXPECT_EQ(*EstimateAnchorPx(d, e), Vec2(41.0, 61.0));
  e.pelvis_px = Vec2(45.0, 70.0);
  EXPECT_EQ(*EstimateAnchorPx(d, e), Vec2(45.0, 70.0));
}

TEST(GuiWorker, ErrorOnTheWorkerIsRethrownByStop) {
  const HierarchicalModelSet models;
  DemoClipOptions demo;
  demo.asf = "/nonexistent/07.asf";
  demo.amc = "/nonexistent/07_01.amc";
  GuiWorker worker(models, TrackerKind::kHierarchical, MakeDemoClip(demo), GuiControls{});
  worker.Start();
  EXPECT_THROW(worker.Stop(), InputError);
  EXPECT_TRUE(worker.Failed());
}

TEST(GuiWorker, RejectsBadSettings) {
  const HierarchicalModelSet models;
  GuiControls bad;
  bad.settings.tracker.num_particles = 0;
  EXPECT_THROW(GuiWorker(models, TrackerKind::kHierarchical, MakeVideoClip("/nonexistent.mp4"), bad), OptionsError);
}

// ---------------------------------------------------------------------------
// The video panel's mapping (FitFrameInPanel, PanelToFramePx).

// A 640 x 480 frame in a 1280 x 960 panel is drawn at twice its size from the
// corner: panel (2 i + 1, 2 j + 1) is the centre of pixel (i, j).
TEST(PanelMapping, ExactScaleTwoIsTheClosedForm) {
  const cv::Size frame(640, 480);
  const PanelFit fit = FitFrameInPanel(frame, cv::Size2d(1280.0, 960.0));
  EXPECT_EQ(fit.scale, 2.0);
  EXPECT_EQ(fit.offset, cv::Point2d(0.0, 0.0));
  const std::optional<cv::Point2d> p = PanelToFramePx(fit, frame, cv::Point2d(7.0, 11.0));
  ASSERT_TRUE(p.has_value());
  EXPECT_EQ(*p, cv::Point2d(3.0, 5.0));
  EXPECT_EQ(*PanelToFramePx(fit, frame, cv::Point2d(0.0, 0.0)), cv::Point2d(-0.5, -0.5));  // the outer corner
  EXPECT_EQ(*PanelToFramePx(fit, frame, cv::Point2d(1280.0, 960.0)), cv::Point2d(639.5, 479.5));
}

// A wide panel letterboxes left and right, a tall one above and below: the
// frame is centred, (u, v) = ((x - ox) / s - 0.5, (y - oy) / s - 0.5), and the
// bars are not the frame.
TEST(PanelMapping, LetterboxedPanelsMapByTheClosedForm) {
  const cv::Size frame(640, 480);
  struct Case {
    cv::Size2d panel;
    double scale, ox, oy;
  };
  for (const Case& c : {Case{{800.0, 400.0}, 400.0 / 480.0, (800.0 - 640.0 * 400.0 / 480.0) / 2.0, 0.0},
                        Case{{320.0, 700.0}, 0.5, 0.0, (700.0 - 240.0) / 2.0},
                        Case{{515.0, 381.0}, 381.0 / 480.0, (515.0 - 640.0 * 381.0 / 480.0) / 2.0, 0.0}}) {
    const PanelFit fit = FitFrameInPanel(frame, c.panel);
    EXPECT_NEAR(fit.scale, c.scale, 1e-12);
    EXPECT_NEAR(fit.offset.x, c.ox, 1e-9);
    EXPECT_NEAR(fit.offset.y, c.oy, 1e-9);
    EXPECT_NEAR(fit.drawn_size.width, 640.0 * c.scale, 1e-9);
    EXPECT_NEAR(fit.drawn_size.height, 480.0 * c.scale, 1e-9);
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> ux(0.0, c.panel.width), uy(0.0, c.panel.height);
    for (int k = 0; k < 200; ++k) {
      const cv::Point2d q(ux(rng), uy(rng));
      const double u = (q.x - c.ox) / c.scale - 0.5, v = (q.y - c.oy) / c.scale - 0.5;
      const bool inside = u >= -0.5 && u <= 639.5 && v >= -0.5 && v <= 479.5;
      const std::optional<cv::Point2d> p = PanelToFramePx(fit, frame, q);
      ASSERT_EQ(p.has_value(), inside) << q;
      if (!inside) continue;
      EXPECT_NEAR(p->x, u, 1e-9);
      EXPECT_NEAR(p->y, v, 1e-9);
      // And back: the drawing of the target point lands where the click was.
      const cv::Point2d back = FrameToPanelPoint(fit, *p);
      EXPECT_NEAR(back.x, q.x, 1e-9);
      EXPECT_NEAR(back.y, q.y, 1e-9);
    }
  }
  EXPECT_THROW(FitFrameInPanel(cv::Size(0, 480), cv::Size2d(10, 10)), std::invalid_argument);
  EXPECT_THROW(FitFrameInPanel(frame, cv::Size2d(0, 10)), std::invalid_argument);
}

// ---------------------------------------------------------------------------
// The controls' ranges (GuiControlOf) against Check().

// The value of `field` as the type it holds, from a control's value.
OptionValue Typed(const OptionField<AppSettings>& field, double v) {
  switch (field.type) {
    case OptionType::kBool: return OptionValue(v != 0.0);
    case OptionType::kInt: return OptionValue(static_cast<int>(v));
    default: return OptionValue(v);
  }
}

// Every value that a control of the GUI can set passes Check(), for the
// defaults of both kinds of input and frame heights unknown, small and HD;
// every field the tables give a GUI range keeps a control. The tables' own
// ranges do not all pass: the walk over them counts what the narrowing removed.
TEST(GuiControls, EveryValueAControlOffersPassesCheck) {
  int rejected_in_tables = 0;
  for (const AppSettings& base : {AppSettings{}, DetectorInputDefaults()}) {
    ASSERT_TRUE(base.Check(nullptr));
    for (int frame_height : {0, 240, 480, 1080}) {
      for (const OptionField<AppSettings>& f : SettingsFields().fields) {
        const GuiFieldControl control = GuiControlOf(f, base, frame_height);
        const bool has_range = f.type == OptionType::kBool ? f.gui_checkbox : f.gui.max > f.gui.min;
        if (f.type != OptionType::kChoice) {
          EXPECT_EQ(control.kind != GuiFieldControl::Kind::kNone, has_range) << f.Path();
        }
        for (double v : GuiControlValues(control)) {
          AppSettings s = base;
          f.set(s, Typed(f, v));
          std::string error;
          EXPECT_TRUE(s.Check(&error)) << f.Path() << " = " << v << " (frame height " << frame_height << "): " << error;
        }
        if (frame_height == 0 && f.type == OptionType::kInt && has_range) {
          for (int v = static_cast<int>(f.gui.min); v <= static_cast<int>(f.gui.max); ++v) {
            AppSettings s = base;
            f.set(s, OptionValue(v));
            rejected_in_tables += s.Check(nullptr) ? 0 : 1;
          }
        }
      }
    }
  }
  // working_height_px 1-119 and background_height_px 1-59, for both bases.
  EXPECT_EQ(rejected_in_tables, 2 * (119 + 59));
}

// The working height: a "full size" checkbox for 0 and a slider from 120 (the
// smallest Check() takes) to the frame height; 1-119 are not offered.
TEST(GuiControls, WorkingHeightIsFullSizeOrAtLeast120UpToTheFrame) {
  const OptionField<AppSettings>* f = SettingsFields().Find("detector.working_height_px");
  ASSERT_NE(f, nullptr);
  AppSettings s = DetectorInputDefaults();
  for (const auto& [frame_height, max] : std::vector<std::pair<int, double>>{{1080, 1080}, {0, 2160}, {480, 480}, {360, 480}}) {
    const GuiFieldControl c = GuiControlOf(*f, s, frame_height);
    ASSERT_EQ(c.kind, GuiFieldControl::Kind::kIntSlider);
    EXPECT_TRUE(c.has_off_value);
    EXPECT_EQ(c.off_value, 0);
    EXPECT_EQ(c.off_label, "full size");
    EXPECT_EQ(c.min, 120.0);
    // A frame shorter than the value set (480) keeps the value on the slider.
    EXPECT_EQ(c.max, max) << "frame height " << frame_height;
    const std::vector<double> values = GuiControlValues(c);
    EXPECT_EQ(values.front(), 0.0);
    EXPECT_EQ(values[1], 120.0);
    EXPECT_EQ(values.size(), static_cast<size_t>(max - 120 + 2));
  }
}

// The background model's height: a "working size" checkbox for 0 and a
// slider from 60 (the smallest Check() takes) to the table's 480.
TEST(GuiControls, BackgroundHeightIsTheWorkingSizeOrAtLeast60) {
  const OptionField<AppSettings>* f = SettingsFields().Find("detector.background_height_px");
  ASSERT_NE(f, nullptr);
  const GuiFieldControl c = GuiControlOf(*f, DetectorInputDefaults(), 480);
  ASSERT_EQ(c.kind, GuiFieldControl::Kind::kIntSlider);
  EXPECT_TRUE(c.has_off_value);
  EXPECT_EQ(c.off_value, 0);
  EXPECT_EQ(c.off_label, "working size");
  EXPECT_EQ(c.min, 60.0);
  EXPECT_EQ(c.max, 480.0);
}

// A range bounded by another field: predicted_frames <= max_track_gap_frames.
TEST(GuiControls, PredictedFramesStopAtTheTrackGap) {
  const OptionField<AppSettings>* f = SettingsFields().Find("detector.predicted_frames");
  ASSERT_NE(f, nullptr);
  AppSettings s;
  s.detector.max_track_gap_frames = 2;
  ASSERT_TRUE(s.Check(nullptr));
  const GuiFieldControl c = GuiControlOf(*f, s, 480);
  EXPECT_EQ(c.kind, GuiFieldControl::Kind::kIntSlider);
  EXPECT_FALSE(c.has_off_value);
  EXPECT_EQ(c.min, 0.0);
  EXPECT_EQ(c.max, 2.0);
  s.detector.max_track_gap_frames = 30;
  EXPECT_EQ(GuiControlOf(*f, s, 480).max, f->gui.max);  // the table's 5
}

// ---------------------------------------------------------------------------
// The latent panel's particles of one motion (ParticlesOfMotion).

TEST(LatentParticles, OnlyTheMotionsOwnWithWeightsScaledToAllParticles) {
  ParticleSnapshot s;
  for (int i = 0; i < 5; ++i) s.x_all.push_back(LatentPoint(i, 10.0 * i, -i));
  s.motion = {0, 1, 0, 2, 1};
  s.weight = {0.1, 0.2, 0.3, 0.15, 0.25};
  const MotionParticles jog = ParticlesOfMotion(s, 1);
  ASSERT_EQ(jog.x_all.size(), 2u);
  EXPECT_EQ(jog.x_all[0], s.x_all[1]);
  EXPECT_EQ(jog.x_all[1], s.x_all[4]);
  // weight x (particles drawn) = weight x N.
  ASSERT_EQ(jog.weight.size(), 2u);
  EXPECT_NEAR(jog.weight[0] * 2, 0.2 * 5, 1e-12);
  EXPECT_NEAR(jog.weight[1] * 2, 0.25 * 5, 1e-12);
  EXPECT_EQ(jog.num_other, 3);
  EXPECT_NEAR(jog.other_weight, 0.55, 1e-12);
  const MotionParticles none = ParticlesOfMotion(s, 3);
  EXPECT_TRUE(none.x_all.empty());
  EXPECT_TRUE(none.weight.empty());
  EXPECT_EQ(none.num_other, 5);
  EXPECT_NEAR(none.other_weight, 1.0, 1e-12);
  // Without labels every particle is motion 0's.
  ParticleSnapshot unlabelled = s;
  unlabelled.motion.clear();
  EXPECT_EQ(ParticlesOfMotion(unlabelled, 0).x_all.size(), 5u);
  EXPECT_EQ(ParticlesOfMotion(unlabelled, 1).num_other, 5);
  ParticleSnapshot bad = s;
  bad.motion.pop_back();
  EXPECT_THROW(ParticlesOfMotion(bad, 0), std::invalid_argument);
  bad = s;
  bad.weight.push_back(0.0);
  EXPECT_THROW(ParticlesOfMotion(bad, 0), std::invalid_argument);
}

// ---------------------------------------------------------------------------
// A clip of two people (a red one on the left, a wider blue one on the
// right, walking right) over a textured background, as an image folder, and
// its clean plate.

constexpr int kClipWidth = 320, kClipHeight = 240, kClipFrames = 10;

cv::Point2d LeftPersonAt(int frame) { return {80.0 + 2.0 * frame, 130.0}; }
cv::Point2d RightPersonAt(int frame) { return {230.0 + 2.0 * frame, 130.0}; }

cv::Mat Background() {
  cv::Mat plate(kClipHeight, kClipWidth, CV_8UC3);
  cv::RNG rng(11);
  rng.fill(plate, cv::RNG::UNIFORM, cv::Scalar(90, 100, 90), cv::Scalar(130, 140, 130));
  cv::GaussianBlur(plate, plate, cv::Size(5, 5), 0);
  return plate;
}

void DrawPerson(cv::Mat* image, cv::Point2d centre, cv::Size half, cv::Scalar colour) {
  cv::ellipse(*image, cv::Point(cvRound(centre.x), cvRound(centre.y)), half, 0.0, 0.0, 360.0, colour, cv::FILLED);
}

// `frames` frames of the background as dir/frames/f000.png..., with
// draw(k, &frame) drawing the people of frame k; returns the folder.
template <typename Draw>
std::string WriteFrames(const std::filesystem::path& dir, int frames, Draw draw) {
  const cv::Mat background = Background();
  std::filesystem::create_directories(dir / "frames");
  for (int k = 0; k < frames; ++k) {
    cv::Mat f = background.clone();
    draw(k, &f);
    char name[32];
    std::snprintf(name, sizeof name, "f%03d.png", k);
    cv::imwrite((dir / "frames" / name).string(), f);
  }
  return (dir / "frames").string();
}

struct TwoPeopleClip {
  std::string folder;
  std::string plate;
};

TwoPeopleClip WriteTwoPeopleClip(const std::filesystem::path& dir) {
  const std::string folder = WriteFrames(dir, kClipFrames, [](int k, cv::Mat* f) {
    DrawPerson(f, LeftPersonAt(k), cv::Size(18, 60), cv::Scalar(40, 40, 220));
    DrawPerson(f, RightPersonAt(k), cv::Size(24, 62), cv::Scalar(220, 60, 40));
  });
  cv::imwrite((dir / "plate.png").string(), Background());
  return {folder, (dir / "plate.png").string()};
}

// A model set small enough to train in a fraction of a second: the tests
// below look at the detector; the tracker only has to run.
const HierarchicalModelSet& TinyModels() {
  static const HierarchicalModelSet models = [] {
    const Skeleton skeleton = ReadAsf(testing::DataPath("mocap/cmu/35.asf"));
    Motion walk = ReadAmc(testing::DataPath("mocap/cmu/35_01.amc"), skeleton);
    walk.frames.conservativeResize(160, Eigen::NoChange);  // 40 frames at 30 fps
    ModelSetOptions mo;
    mo.grid.theta_step_deg = 180.0;
    mo.grid.phi_min_deg = mo.grid.phi_max_deg = 0.0;
    mo.full_gpdm.minimize.max_iterations = 5;
    mo.view_gpdm.minimize.max_iterations = 5;
    mo.lift.num_restarts = 1;
    mo.lift.minimize.max_iterations = 5;
    return TrainModelSet({{"35_01", walk}}, mo);
  }();
  return models;
}

// Every result of a worker, collected on its thread as they are put
// (without their images unless keep_images).
class ResultLog {
 public:
  explicit ResultLog(bool keep_images = false) : keep_images_(keep_images) {}
  void Attach(GuiWorker* worker) {
    worker_ = worker;
  }
  std::function<void()> Callback() {
    return [this] {
      std::optional<GuiFrameResult> r = worker_->results().Take();
      std::lock_guard lock(mutex_);
      if (r) {
        if (!keep_images_) r->image.release();
        results_.push_back(std::move(*r));
      }
      changed_.notify_all();
    };
  }
  // Waits until the worker put `frames` results of its `starts`-th start or
  // stopped (a generous bound on a hang, not a timing).
  std::vector<GuiFrameResult> WaitFor(uint64_t starts, uint64_t frames) {
    std::unique_lock lock(mutex_);
    changed_.wait_for(lock, std::chrono::seconds(120), [&] {
      if (worker_->Failed() || !worker_->State().running) return true;
      return !results_.empty() && results_.back().starts == starts && results_.back().frames_since_start >= frames;
    });
    std::vector<GuiFrameResult> out;
    for (const GuiFrameResult& r : results_)
      if (r.starts == starts) out.push_back(r);
    return out;
  }

 private:
  bool keep_images_ = false;
  GuiWorker* worker_ = nullptr;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::vector<GuiFrameResult> results_;
};

// Starts `worker` with `log` attached and waits for the first run's `frames` results.
std::vector<GuiFrameResult> StartAndWait(GuiWorker* worker, ResultLog* log, size_t frames) {
  log->Attach(worker);
  worker->Start(log->Callback());
  return log->WaitFor(1, frames);
}

// The controls of the detector tests below: the video defaults, a small
// filter, as fast as possible, holding after `pause_after` frames (-1: never).
GuiControls FastControls(int64_t pause_after) {
  GuiControls controls;
  controls.settings = DetectorInputDefaults();
  controls.settings.tracker.num_particles = 20;
  controls.realtime = false;
  controls.pause_after_frames = pause_after;
  return controls;
}

// The first target is the largest blob (the right person); Retarget at frame
// 3 on a point beside the left person restarts the detector there, and from
// that frame on the followed blob is the left person, chosen as the blob
// nearest the point. The plate seeds the detector, so frame 0 already has
// both people and no warm-up.
TEST(GuiWorker, RetargetFollowsTheBlobNearestThePointFromThatFrame) {
  const TwoPeopleClip clip = WriteTwoPeopleClip(testing::TempDir("clip"));
  const GuiControls controls = FastControls(6);
  GuiWorker worker(TinyModels(), TrackerKind::kHierarchical, MakeVideoClip(clip.folder, clip.plate), controls);
  ResultLog log;
  log.Attach(&worker);
  worker.Start(log.Callback());

  const std::vector<GuiFrameResult> before = log.WaitFor(1, 6);
  ASSERT_FALSE(worker.Failed());
  ASSERT_EQ(before.size(), 6u);
  EXPECT_NE(worker.State().background.find("plate.png"), std::string::npos) << worker.State().background;
  for (const GuiFrameResult& r : before) {
    EXPECT_EQ(r.frame_size, cv::Size(kClipWidth, kClipHeight));
    EXPECT_EQ(r.num_blobs, 2) << "frame " << r.frame_index;
    EXPECT_LT(cv::norm(r.centroid_px - RightPersonAt(static_cast<int>(r.frame_index))), 3.0)
        << "frame " << r.frame_index << ": " << r.target_reason;
    EXPECT_FALSE(r.target_point_px.has_value());
  }
  EXPECT_EQ(before.front().frame_index, 0u);
  EXPECT_EQ(before.front().target_reason, "the largest blob (no target yet)");

  // Nearer the left person (80 + 6 = 86 at frame 3) than the right (236).
  const cv::Point2d click(120.0, 100.0);
  worker.Retarget(click, 3);
  const std::vector<GuiFrameResult> after = log.WaitFor(2, 6);
  ASSERT_FALSE(worker.Failed());
  ASSERT_EQ(after.size(), 6u);
  EXPECT_EQ(after.front().frame_index, 3u);
  EXPECT_EQ(after.front().target_reason, "the blob nearest the target point (120, 100)");
  for (const GuiFrameResult& r : after) {
    EXPECT_LT(cv::norm(r.centroid_px - LeftPersonAt(static_cast<int>(r.frame_index))), 3.0)
        << "frame " << r.frame_index << ": " << r.target_reason;
    ASSERT_TRUE(r.target_point_px.has_value());
    EXPECT_EQ(*r.target_point_px, click);
  }
  EXPECT_EQ(worker.Controls().settings.detector.target_x_px, 120.0);
  EXPECT_EQ(worker.Controls().settings.detector.target_y_px, 100.0);
  worker.Stop();
}

// docs/detector.md: A new person. One person walks through frames 0-3, the
// scene is empty on 4-8 (the target is lost after target_max_missed_frames
// = 3 of them), and someone in other clothes comes in on 9-12: the GUI's
// tracker restarts at frame 9, as the video pipeline's does, and only there.
TEST(GuiWorker, ANewPersonRestartsTheTrackerOnce) {
  const std::filesystem::path dir = testing::TempDir("newcomer");
  constexpr int kFrames = 13;
  const std::string folder = WriteFrames(dir, kFrames, [](int k, cv::Mat* f) {
    if (k <= 3) DrawPerson(f, LeftPersonAt(k), cv::Size(18, 60), cv::Scalar(40, 40, 220));
    if (k >= 9) DrawPerson(f, RightPersonAt(k), cv::Size(24, 62), cv::Scalar(220, 60, 40));
  });
  cv::imwrite((dir / "plate.png").string(), Background());
  GuiControls controls = FastControls(kFrames);
  controls.settings.detector.target_max_missed_frames = 3;
  GuiWorker worker(TinyModels(), TrackerKind::kHierarchical,
                   MakeVideoClip(folder, (dir / "plate.png").string()), controls);
  ResultLog log;
  const std::vector<GuiFrameResult> results = StartAndWait(&worker, &log, kFrames);
  ASSERT_FALSE(worker.Failed());
  ASSERT_EQ(results.size(), static_cast<size_t>(kFrames));
  for (const GuiFrameResult& r : results) {
    const int k = static_cast<int>(r.frame_index);
    EXPECT_EQ(r.tracker_restarted, k == 9) << "frame " << k << ": " << r.target_reason;
    if (k <= 3) {
      EXPECT_EQ(r.target_id, 0) << "frame " << k;
    }
    if (k >= 9) {
      EXPECT_EQ(r.target_id, 1) << "frame " << k << ": " << r.target_reason;
    }
  }
  worker.Stop();
}

// docs/detector.md: Ghosts. A person stands still for frames 0-29 and then
// has gone (30-49): the clip's mode keeps him, and the empty scene shows his
// ghost. With the repair off the GUI reports it from the first check that
// confirms it on, and the ghost is no blob unless mask_ghosts is off; with
// the repair on, the ghost is made background.
TEST(GuiWorker, AGhostIsReportedOrRepaired) {
  constexpr int kFrames = 50;
  const std::string folder = WriteFrames(testing::TempDir("ghost"), kFrames, [](int k, cv::Mat* f) {
    if (k < 30) DrawPerson(f, cv::Point2d(160.0, 120.0), cv::Size(20, 60), cv::Scalar(40, 40, 220));
  });
  for (const auto& [repair, mask] : {std::pair{false, true}, std::pair{false, false}, std::pair{true, true}}) {
    SCOPED_TRACE(repair ? "repair on" : mask ? "repair off, masked" : "repair off, not masked");
    GuiControls controls = FastControls(kFrames);
    controls.settings.detector.repair_ghosts = repair;
    controls.settings.detector.mask_ghosts = mask;
    GuiWorker worker(TinyModels(), TrackerKind::kHierarchical, MakeVideoClip(folder, ""), controls);
    ResultLog log;
    const std::vector<GuiFrameResult> results = StartAndWait(&worker, &log, kFrames);
    ASSERT_FALSE(worker.Failed());
    ASSERT_EQ(results.size(), static_cast<size_t>(kFrames));
    for (const GuiFrameResult& r : results) {
      if (r.frame_index < 30) {
        EXPECT_EQ(r.ghosts.checks, 0) << "frame " << r.frame_index;
      }
    }
    const GuiFrameResult& end = results.back();
    if (repair) {
      EXPECT_GE(end.ghosts.repairs, 1);
      EXPECT_EQ(end.ghosts.checks, end.ghosts.repairs);
      EXPECT_EQ(end.detection_status, vision::DetectionStatus::kNoPerson) << end.target_reason;
    } else {
      EXPECT_EQ(end.ghosts.repairs, 0);
      EXPECT_GE(end.ghosts.checks, 1);
      EXPECT_GE(end.ghosts.first_frame, 30);
      EXPECT_LT(end.ghosts.first_frame, 50);
      if (mask) {
        EXPECT_EQ(end.detection_status, vision::DetectionStatus::kNoPerson) << end.target_reason;
      } else {
        EXPECT_NE(end.detection_status, vision::DetectionStatus::kNoPerson);  // the ghost is a blob
      }
    }
    worker.Stop();
  }
}

// docs/formats.md: Frame ranges. A clip played over frames 3-7 starts at
// frame 3 with the clip's own numbers, ends after 7, and a seek to frame 5
// (the clip's number, not a count of frames into the range) restarts there.
// A range that starts past the clip's last frame fails at once, naming it.
TEST(GuiWorker, AFrameRangeKeepsTheClipsFrameNumbers) {
  const TwoPeopleClip clip = WriteTwoPeopleClip(testing::TempDir("range"));
  GuiWorker worker(TinyModels(), TrackerKind::kHierarchical,
                   MakeVideoClip(clip.folder, clip.plate, GuiFrameRange{3, 7}), FastControls(-1));
  ResultLog log;
  log.Attach(&worker);
  worker.Start(log.Callback());
  const std::vector<GuiFrameResult> played = log.WaitFor(1, 5);
  ASSERT_FALSE(worker.Failed());
  ASSERT_EQ(played.size(), 5u);
  for (size_t k = 0; k < played.size(); ++k) EXPECT_EQ(played[k].frame_index, 3 + k);
  EXPECT_EQ(worker.State().first_frame, 3u);
  EXPECT_EQ(worker.State().frame_count, 5);

  worker.EditControls([](GuiControls* c) {
    c->seek_frame = 5;
    ++c->seek_generation;
  });
  const std::vector<GuiFrameResult> sought = log.WaitFor(2, 3);
  ASSERT_FALSE(worker.Failed());
  ASSERT_EQ(sought.size(), 3u);
  for (size_t k = 0; k < sought.size(); ++k) EXPECT_EQ(sought[k].frame_index, 5 + k);
  worker.Stop();

  try {
    MakeVideoClip(clip.folder, clip.plate, GuiFrameRange{kClipFrames, kClipFrames + 4});
    FAIL() << "no error for a range past the clip";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(clip.folder), std::string::npos) << e.what();
  }
  EXPECT_THROW(MakeVideoClip(clip.folder, clip.plate, GuiFrameRange{5, 4}), std::invalid_argument);
}

// docs/formats.md: Frames missing from the stream. A frame without an image
// (here a file of the folder that is not an image) still brings a picture:
// the frame before it at half brightness, of the clip's size.
TEST(GuiWorker, AFrameWithoutAnImageShowsTheLastOneDimmed) {
  const TwoPeopleClip clip = WriteTwoPeopleClip(testing::TempDir("missing"));
  std::ofstream(std::filesystem::path(clip.folder) / "f004.png") << "not a PNG";
  const GuiControls controls = FastControls(6);
  GuiWorker worker(TinyModels(), TrackerKind::kHierarchical, MakeVideoClip(clip.folder, clip.plate), controls);
  ResultLog log(/*keep_images=*/true);
  log.Attach(&worker);
  worker.Start(log.Callback());
  const std::vector<GuiFrameResult> results = log.WaitFor(1, 6);
  ASSERT_FALSE(worker.Failed());
  ASSERT_EQ(results.size(), 6u);
  const GuiFrameResult& missing = results[4];
  ASSERT_EQ(missing.frame_index, 4u);
  EXPECT_EQ(missing.detection_status, vision::DetectionStatus::kDecodeFailure);
  ASSERT_FALSE(missing.image.empty());
  EXPECT_EQ(missing.frame_size, cv::Size(kClipWidth, kClipHeight));
  // Its background corner is half frame 3's (the marks and the label aside).
  const cv::Mat frame3 = cv::imread(clip.folder + "/f003.png");
  const cv::Rect corner(0, 0, 20, 20);
  cv::Mat expected, got;
  frame3(corner).convertTo(expected, CV_32F, 0.5);
  missing.image(corner).convertTo(got, CV_32F);
  EXPECT_LT(cv::norm(expected, got, cv::NORM_INF), 1.5);
  worker.Stop();
}

// --background's errors are track's (vision::SeedBackgroundForSource), at
// once: a missing plate and one of another size name the file.
TEST(GuiWorker, BackgroundPlateErrorsNameTheFile) {
  const std::filesystem::path dir = testing::TempDir("plates");
  const TwoPeopleClip clip = WriteTwoPeopleClip(dir);
  const std::string missing = (dir / "missing.png").string();
  try {
    MakeVideoClip(clip.folder, missing);
    FAIL() << "no error for a missing plate";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(missing), std::string::npos) << e.what();
  }
  const std::string small = (dir / "small.png").string();
  cv::imwrite(small, cv::Mat(80, 100, CV_8UC3, cv::Scalar(0, 0, 0)));
  try {
    MakeVideoClip(clip.folder, small);
    FAIL() << "no error for a plate of another size";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(small + ": the background image is 100x80 but the frames of"), std::string::npos)
        << e.what();
  }
  EXPECT_NO_THROW(MakeVideoClip(clip.folder, clip.plate));
}

}  // namespace
}  // namespace hgpt::pipeline
