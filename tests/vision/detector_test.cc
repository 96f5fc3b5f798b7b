// The Detector interface (vision/detector.h): its default methods, the
// status names, and a detector used through it as a pipeline stage.
#include "vision/detector.h"

#include <gtest/gtest.h>

#include <memory>
#include <set>
#include <string>

#include "tests/vision/synthetic_figure.h"
#include "vision/pipeline.h"
#include "vision/silhouette_detector.h"

namespace hgpt::vision {
namespace {

// The least a detector implements: every frame gives nothing visible.
class BlindDetector : public Detector {
 public:
  Detection Process(VideoFrame frame) override {
    ++frames_seen;
    Detection d;
    d.observation.frame_index = frame.frame_index;
    d.observation.time_ns = frame.time_ns;
    d.image = frame.image;
    return d;
  }
  void Reset() override { frames_seen = 0; }
  std::string Name() const override { return "blind"; }
  int frames_seen = 0;
};

TEST(Detector, DefaultsNeedNoWarmUpAndIgnoreTheEmptyScene) {
  BlindDetector blind;
  Detector& detector = blind;
  EXPECT_TRUE(detector.IsWarmedUp());
  detector.LearnEmptyScene(cv::Mat(4, 4, CV_8UC3, cv::Scalar::all(9)));
  EXPECT_TRUE(detector.IsWarmedUp());
  EXPECT_EQ(blind.frames_seen, 0);
  EXPECT_EQ(detector.Name(), "blind");
}

TEST(Detector, StatusNamesAreShortAndDistinct) {
  const DetectionStatus all[] = {DetectionStatus::kOk, DetectionStatus::kSeveralBlobs, DetectionStatus::kNoPerson,
                                 DetectionStatus::kDecodeFailure, DetectionStatus::kWarmingUp, DetectionStatus::kGiven};
  std::set<std::string> names;
  for (DetectionStatus s : all) names.insert(DetectionStatusName(s));
  EXPECT_EQ(names.size(), std::size(all));
  EXPECT_STREQ(DetectionStatusName(DetectionStatus::kOk), "ok");
  EXPECT_STREQ(DetectionStatusName(DetectionStatus::kSeveralBlobs), "several_blobs");
  EXPECT_STREQ(DetectionStatusName(DetectionStatus::kNoPerson), "no_person");
  EXPECT_STREQ(DetectionStatusName(DetectionStatus::kDecodeFailure), "decode_failure");
  EXPECT_STREQ(DetectionStatusName(DetectionStatus::kWarmingUp), "warming_up");
  EXPECT_STREQ(DetectionStatusName(DetectionStatus::kGiven), "given");
}

// The interface's warm-up: LearnEmptyScene trains the silhouette detector's
// background, IsWarmedUp follows warmup_frames, Reset forgets it.
TEST(Detector, SilhouetteDetectorThroughTheInterface) {
  DetectorOptions options = testing::StickFigureOptions();
  options.warmup_frames = 3;
  const std::unique_ptr<Detector> detector = MakeSilhouetteDetector(options);
  EXPECT_EQ(detector->Name(), "silhouette");
  EXPECT_FALSE(detector->IsWarmedUp());
  const cv::Mat empty(240, 320, CV_8UC3, cv::Scalar(120, 130, 140));
  for (int i = 0; i < 3; ++i) detector->LearnEmptyScene(empty);
  EXPECT_TRUE(detector->IsWarmedUp());

  VideoFrame frame;
  frame.frame_index = 4;
  frame.time_ns = 400;
  frame.image = empty.clone();
  testing::StickPose pose;
  pose.hip = {160, 125};
  pose.height = 200;
  pose.left_arm_deg = -80;
  pose.right_arm_deg = 80;
  testing::DrawStickFigure(frame.image, pose, cv::Scalar(20, 20, 60));
  const Detection d = detector->Process(frame);
  EXPECT_EQ(d.report.status, DetectionStatus::kOk);
  EXPECT_EQ(d.observation.frame_index, 4u);
  EXPECT_EQ(d.observation.time_ns, 400);
  EXPECT_GE(d.observation.NumVisibleExtremities(), 3);

  // The same frames through the class give the same points.
  SilhouetteDetector direct(options);
  for (int i = 0; i < 3; ++i) direct.LearnBackground(empty);
  const Detection e = direct.Detect(frame.image, 4, 400);
  for (int j = 0; j < kNumTrackedPoints; ++j) {
    EXPECT_EQ(d.observation.visible[j], e.observation.visible[j]) << j;
    EXPECT_EQ(d.observation.points_px[j], e.observation.points_px[j]) << j;
    EXPECT_EQ(d.observation.confidence[j], e.observation.confidence[j]) << j;
  }

  VideoFrame failed;
  failed.frame_index = 5;
  failed.status = FrameStatus::kDecodeFailed;
  EXPECT_EQ(detector->Process(failed).report.status, DetectionStatus::kDecodeFailure);
  detector->Reset();
  EXPECT_FALSE(detector->IsWarmedUp());
}

// The pipeline runs a detector it only knows by the interface.
TEST(Detector, IsAPipelineStageThroughTheInterface) {
  class Frames {
   public:
    std::optional<VideoFrame> Next() {
      if (next_ == 5) return std::nullopt;
      VideoFrame f;
      f.frame_index = next_++;
      f.image = cv::Mat(8, 8, CV_8UC3, cv::Scalar::all(50));
      return f;
    }

   private:
    uint64_t next_ = 0;
  } source;
  struct Sink {
    std::vector<uint64_t> seen;
    void Process(Detection d) { seen.push_back(d.observation.frame_index); }
  } sink;
  BlindDetector blind;
  Detector& detector = blind;
  Pipeline pipeline(PipelineOptions{});
  pipeline.AddSink(sink, pipeline.AddStage(detector, pipeline.AddSource(source)));
  pipeline.Run();
  EXPECT_EQ(sink.seen, (std::vector<uint64_t>{0, 1, 2, 3, 4}));
  EXPECT_EQ(blind.frames_seen, 5);
}

}  // namespace
}  // namespace hgpt::vision
