// The overlay at a bounded size (pipeline/video_pipeline.h: OverlayStage,
// OverlayPanelSize, ScaleDetectionForDrawing) and the encode stage that
// writes the overlay video on a thread of its own (EncodeStage after
// WriteStage): a tall frame is drawn at the bound with every mark where the
// full-size drawing puts it, scaled; a frame at or below the bound is drawn
// bit for bit as at its own size; the video holds every frame in order.
#include "pipeline/video_pipeline.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/mocap/asf_amc.h"
#include "pipeline/reprojection.h"
#include "pipeline/sinks.h"
#include "tests/test_data.h"
#include "vision/pipeline.h"
#include "vision/video_source.h"

namespace hgpt::pipeline {
namespace {

cv::Scalar PointColor(int j) {
  const std::array<int, 3>& c = kTrackedPointColorsBgr[static_cast<size_t>(j)];
  return cv::Scalar(c[0], c[1], c[2]);
}

// A frame of `size` with a detection: five points near the corners (the
// pelvis unseen, so the estimate hangs from the blob's centroid), a
// rectangular contour around the body, and an estimate whose body stands in
// the middle at 200 px per metre for 720 rows (the rest pose of 35.asf).
struct Scene {
  HierarchicalModelSet models;
  TrackedFrame frame;
};

Scene MakeScene(const cv::Size& size, bool started) {
  Scene s;
  s.models.skeleton = ReadAsf(testing::DataPath("mocap/cmu/35.asf"));
  const double kx = size.width / 1280.0;
  const double ky = size.height / 720.0;
  TrackedFrame& f = s.frame;
  f.detection.image = cv::Mat(size, CV_8UC3, cv::Scalar(40, 40, 40));
  FrameObservation& obs = f.detection.observation;
  obs.frame_index = 7;
  obs.points_px = ZeroTrackedPoints();
  const std::array<Vec2, kNumTrackedPoints> where = {Vec2(700, 90),  Vec2(150, 100), Vec2(1100, 120),
                                                     Vec2(180, 640), Vec2(1120, 650), Vec2(0, 0)};
  for (int j = 0; j < kNumTrackedPoints; ++j) {
    obs.visible[j] = j != kPelvisIndex;
    if (obs.visible[j]) obs.points_px[j] = Vec2(where[j].x() * kx + 0.3, where[j].y() * ky - 0.2);
  }
  vision::DetectorReport& r = f.detection.report;
  r.status = vision::DetectionStatus::kOk;
  r.num_blobs = 1;
  r.centroid_px = cv::Point2d(640.4 * kx, 360.2 * ky);
  r.contour = {cv::Point(static_cast<int>(400 * kx), static_cast<int>(150 * ky)),
               cv::Point(static_cast<int>(880 * kx), static_cast<int>(150 * ky)),
               cv::Point(static_cast<int>(880 * kx), static_cast<int>(600 * ky)),
               cv::Point(static_cast<int>(400 * kx), static_cast<int>(600 * ky))};
  r.blob_box = cv::boundingRect(r.contour);
  f.estimate.frame_index = 7;
  f.estimate.started = started;
  f.estimate.view = {60.0, 10.0};
  f.estimate.scale_px_per_m = 200.0 * ky;
  // S and the view along the ray of a camera whose axis is far from the
  // anchor (docs/design.md: The camera along the ray): a downscaled overlay
  // must scale that camera too.
  f.estimate.ray_camera_focal_px = 700.0 * kx;
  f.estimate.ray_camera_principal_point_px = Vec2(300.0 * kx, 200.0 * ky);
  f.pose = s.models.skeleton.ForwardKinematics(VecX::Zero(s.models.skeleton.NumChannels()));
  return s;
}

cv::Mat Compose(const Scene& s, int max_height_px) {
  StageTiming timing{"overlay"};
  OverlayStage stage(s.models, true, &timing, max_height_px);
  TrackedFrame f = s.frame;
  return stage.Process(std::move(f)).composed;
}

// Whether a pixel within 1 px of (x, y) is the estimate's green
// (pipeline/reprojection.cc draws (40, 220, 40)); of the points only the
// pelvis is green, and it is unseen here.
bool GreenNear(const cv::Mat& image, double x, double y) {
  for (int dy = -1; dy <= 1; ++dy)
    for (int dx = -1; dx <= 1; ++dx) {
      const int u = static_cast<int>(std::lround(x)) + dx, v = static_cast<int>(std::lround(y)) + dy;
      if (u < 0 || v < 0 || u >= image.cols || v >= image.rows) continue;
      const cv::Vec3b p = image.at<cv::Vec3b>(v, u);
      if (p[1] > 150 && p[0] < 120 && p[2] < 120) return true;
    }
  return false;
}

bool ColorAt(const cv::Mat& image, const cv::Point2d& at, const cv::Scalar& expected, int tolerance) {
  const cv::Vec3b p = image.at<cv::Vec3b>(static_cast<int>(std::lround(at.y)), static_cast<int>(std::lround(at.x)));
  for (int k = 0; k < 3; ++k)
    if (std::abs(p[k] - expected[k]) > tolerance) return false;
  return true;
}

TEST(OverlayStage, PanelSizeIsBoundedWithTheAspectKept) {
  EXPECT_EQ(OverlayPanelSize({1920, 1080}, 540), cv::Size(960, 540));
  EXPECT_EQ(OverlayPanelSize({1280, 720}, 540), cv::Size(960, 540));
  EXPECT_EQ(OverlayPanelSize({1001, 1000}, 500), cv::Size(501, 500));  // 500.5 rounds up
  EXPECT_EQ(OverlayPanelSize({3, 1000}, 10), cv::Size(1, 10));          // never 0 wide
  EXPECT_EQ(OverlayPanelSize({640, 480}, 540), cv::Size(640, 480));
  EXPECT_EQ(OverlayPanelSize({640, 540}, 540), cv::Size(640, 540));
  EXPECT_EQ(OverlayPanelSize({1920, 1080}, 0), cv::Size(1920, 1080));
  EXPECT_THROW(OverlayPanelSize({1920, 1080}, -1), std::invalid_argument);
  VideoTrackOptions o;
  EXPECT_EQ(o.overlay_height_px, 540);
  o.overlay_height_px = -2;
  std::string error;
  EXPECT_FALSE(o.Check(&error));
  EXPECT_NE(error.find("overlay_height_px must be >= 0 (got -2)"), std::string::npos) << error;
}

// The mapping is cv::resize's geometry: the mass centre of a blob, which
// INTER_AREA's area average keeps, lands where the detection's points go.
TEST(OverlayStage, ScaledDetectionFollowsTheResizedImage) {
  for (const auto& [from, to] : {std::pair{cv::Size(1280, 720), cv::Size(960, 540)},
                                 std::pair{cv::Size(1920, 1080), cv::Size(960, 540)}}) {
    cv::Mat image(from, CV_32FC1, cv::Scalar(0));
    cv::rectangle(image, cv::Rect(300, 200, 8, 12), cv::Scalar(1.0), cv::FILLED);
    cv::Mat small;
    cv::resize(image, small, to, 0, 0, cv::INTER_AREA);
    const cv::Moments m = cv::moments(small);
    vision::Detection d;
    d.observation.points_px = ZeroTrackedPoints();
    d.observation.visible[0] = true;
    d.observation.points_px[0] = Vec2(303.5, 205.5);  // the rectangle's centre
    d.report.centroid_px = cv::Point2d(303.5, 205.5);
    d.report.peaks.push_back({cv::Point2d(303.5, 205.5), 10.0, 2.0, 3});
    d.report.contour = {cv::Point(0, 0), cv::Point(from.width - 1, from.height - 1)};
    d.report.blob_box = cv::Rect(300, 200, 8, 12);
    d.image = cv::Mat(from, CV_8UC3);
    d.report.silhouette = cv::Mat(from, CV_8UC1);
    const vision::Detection s = ScaleDetectionForDrawing(d, from, to);
    EXPECT_NEAR(s.observation.points_px[0].x(), m.m10 / m.m00, 1e-3) << from << " -> " << to;
    EXPECT_NEAR(s.observation.points_px[0].y(), m.m01 / m.m00, 1e-3) << from << " -> " << to;
    EXPECT_NEAR(s.report.centroid_px.x, m.m10 / m.m00, 1e-3);
    EXPECT_NEAR(s.report.peaks[0].point_px.y, m.m01 / m.m00, 1e-3);
    EXPECT_DOUBLE_EQ(s.report.peaks[0].distance_px, 10.0 * to.height / from.height);
    // The unseen points stay at zero; the corners stay the corners.
    for (int j = 1; j < kNumTrackedPoints; ++j) EXPECT_EQ(s.observation.points_px[j], Vec2::Zero()) << j;
    EXPECT_EQ(s.report.contour[0], cv::Point(0, 0));
    EXPECT_EQ(s.report.contour[1], cv::Point(to.width - 1, to.height - 1));
    // The box is the one the resized rectangle covers (its edges, not its centres, scale).
    const double sx = static_cast<double>(to.width) / from.width, sy = static_cast<double>(to.height) / from.height;
    EXPECT_EQ(s.report.blob_box, cv::Rect(static_cast<int>(std::lround(300 * sx)), static_cast<int>(std::lround(200 * sy)),
                                          static_cast<int>(std::lround(308 * sx) - std::lround(300 * sx)),
                                          static_cast<int>(std::lround(212 * sy) - std::lround(200 * sy))));
    EXPECT_TRUE(s.image.empty());
    EXPECT_TRUE(s.report.silhouette.empty());
  }
  EXPECT_THROW(ScaleDetectionForDrawing({}, {0, 10}, {5, 5}), std::invalid_argument);
}

TEST(OverlayStage, ATallFrameIsDrawnAtTheBoundWithItsMarksScaled) {
  const Scene s = MakeScene({1280, 720}, true);
  const cv::Mat full = Compose(s, 0);
  const cv::Mat small = Compose(s, 360);
  // Video | gap | 3-D panel, each panel at the bound's height.
  ASSERT_EQ(full.size(), cv::Size(1280 + 4 + 1280, 720));
  ASSERT_EQ(small.size(), cv::Size(640 + 4 + 640, 360));
  const double k = 0.5;
  const auto map = [k](const Vec2& p) { return cv::Point2d((p.x() + 0.5) * k - 0.5, (p.y() + 0.5) * k - 0.5); };
  const FrameObservation& obs = s.frame.detection.observation;
  for (int j = 0; j < kNumTrackedPoints; ++j) {
    if (!obs.visible[j]) continue;
    const Vec2& p = obs.points_px[j];
    // The full-size drawing puts the point's disc there (the reference), the
    // bounded one at the scaled place and not at the unscaled one.
    EXPECT_TRUE(ColorAt(full, {p.x(), p.y()}, PointColor(j), 2)) << j;
    EXPECT_TRUE(ColorAt(small, map(p), PointColor(j), 2)) << j;
    if (p.x() < 640 && p.y() < 360) {
      EXPECT_FALSE(ColorAt(small, {p.x(), p.y()}, PointColor(j), 40)) << j;
    }
  }
  // The contour's edges (cyan), mid-side.
  const std::vector<cv::Point>& c = s.frame.detection.report.contour;
  for (size_t i = 0; i < c.size(); ++i) {
    const cv::Point& a = c[i];
    const cv::Point& b = c[(i + 1) % c.size()];
    const Vec2 mid(0.5 * (a.x + b.x), 0.5 * (a.y + b.y));
    EXPECT_TRUE(ColorAt(full, {mid.x(), mid.y()}, cv::Scalar(255, 255, 0), 60)) << i;
    EXPECT_TRUE(ColorAt(small, map(mid), cv::Scalar(255, 255, 0), 60)) << i;
  }
  // The reprojected estimate, computed at the full size and scaled: every
  // bone's midpoint is on a green line of the bounded overlay.
  const std::optional<Vec2> anchor = PelvisAnchorPx(s.frame.detection);
  ASSERT_TRUE(anchor.has_value());
  const ReprojectedBones bones = ReprojectPose(s.frame.pose, EstimateProjection(s.frame.estimate, *anchor));
  ASSERT_GT(bones.start_px.size(), 20u);
  int inside = 0, off = 0;
  for (size_t b = 0; b < bones.start_px.size(); ++b) {
    const Vec2 mid = 0.5 * (bones.start_px[b] + bones.tip_px[b]);
    EXPECT_TRUE(GreenNear(full, mid.x(), mid.y())) << "bone " << b;
    EXPECT_TRUE(GreenNear(small, map(mid).x, map(mid).y)) << "bone " << b;
    // Where the unscaled midpoints fall in the bounded video panel, nothing
    // is drawn: the body is at half the size about the scaled anchor.
    if (mid.x() < 638 && mid.y() < 358) {
      ++inside;
      off += GreenNear(small, mid.x(), mid.y()) ? 0 : 1;
    }
  }
  EXPECT_GT(inside, 5);
  EXPECT_EQ(off, inside);
}

TEST(OverlayStage, AFrameAtOrBelowTheBoundIsDrawnAsAtItsOwnSize) {
  for (const bool started : {false, true}) {
    SCOPED_TRACE(started ? "started" : "waiting");
    const Scene s = MakeScene({320, 240}, started);
    const cv::Mat own = Compose(s, 0);
    ASSERT_EQ(own.size(), cv::Size(320 + 4 + 320, 240));
    for (const int bound : {540, 240}) {
      const cv::Mat bounded = Compose(s, bound);
      ASSERT_EQ(bounded.size(), own.size()) << bound;
      EXPECT_EQ(cv::norm(bounded, own, cv::NORM_INF), 0.0) << bound;
    }
    EXPECT_EQ(Compose(s, 120).rows, 120);
  }
}

// Frames whose overlay image carries the frame's index as 8 bars, black or
// white (robust to the codec), for the write -> encode wiring of
// RunVideoTrackingInto.
class CodedFrames {
 public:
  explicit CodedFrames(int count) : count_(count) {}
  std::optional<TrackedFrame> Next() {
    if (next_ == count_) return std::nullopt;
    TrackedFrame f;
    f.estimate.frame_index = static_cast<uint64_t>(next_);
    f.detection.observation.frame_index = f.estimate.frame_index;
    f.composed = cv::Mat(96, 160, CV_8UC3, cv::Scalar::all(0));
    for (int bit = 0; bit < 8; ++bit)
      if ((next_ >> bit) & 1) f.composed(cv::Rect(bit * 20, 0, 20, 96)).setTo(cv::Scalar::all(255));
    ++next_;
    return f;
  }

 private:
  int count_;
  int next_ = 0;
};

int DecodeIndex(const cv::Mat& image) {
  int index = 0;
  for (int bit = 0; bit < 8; ++bit)
    if (cv::mean(image(cv::Rect(bit * 20 + 4, 8, 12, 80)))[0] > 128) index |= 1 << bit;
  return index;
}

class RecordingSink : public FrameSink {
 public:
  void Write(const TrackedFrame& f) override { indices.push_back(f.estimate.frame_index); }
  void Close() override { ++closed; }
  std::vector<uint64_t> indices;
  int closed = 0;
};

TEST(EncodeStage, TheVideoHoldsEveryFrameInOrderFromItsOwnThread) {
  const std::string path = (testing::TempDir("encode") / "overlay.mp4").string();
  constexpr int kCount = 75;  // more than two fragments of a second at 30 fps
  CodedFrames source(kCount);
  RecordingSink files;
  OverlayVideoSink video(path, 30.0);
  StageTiming write_timing{"write"}, encode_timing{"encode"};
  const ProgressCallback no_progress;
  WriteStage write({&files}, &write_timing, &no_progress, kCount);
  EncodeStage encode({&video}, &encode_timing);
  vision::PipelineOptions po;
  po.queue_capacity = 2;
  vision::Pipeline pipeline(po);
  pipeline.AddSink(encode, pipeline.AddStage(write, pipeline.AddSource(source)));
  const vision::PipelineStats stats = pipeline.Run();
  EXPECT_EQ(stats.num_sink_items, static_cast<uint64_t>(kCount));
  EXPECT_EQ(files.closed, 1);
  EXPECT_EQ(write_timing.frames, kCount);
  EXPECT_EQ(encode_timing.frames, kCount);
  ASSERT_EQ(files.indices.size(), static_cast<size_t>(kCount));
  for (int i = 0; i < kCount; ++i) EXPECT_EQ(files.indices[i], static_cast<uint64_t>(i));
  EXPECT_EQ(video.FramesWritten(), kCount);
  vision::VideoFileSource back(path);
  int n = 0;
  while (std::optional<vision::VideoFrame> f = back.Next()) {
    ASSERT_EQ(f->status, vision::FrameStatus::kOk) << n;
    EXPECT_EQ(DecodeIndex(f->image), n) << "frame " << n;
    ++n;
  }
  EXPECT_EQ(n, kCount);  // closed: complete, nothing cut
}

}  // namespace
}  // namespace hgpt::pipeline
