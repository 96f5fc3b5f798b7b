// Given points as a detector and a frame source: the observations come out
// bit for bit, a frame the file does not list has nothing visible, and a
// frame given twice is an error naming the file.
#include "vision/points_detector.h"

#include <gtest/gtest.h>

#include "core/common/error.h"

namespace hgpt::vision {
namespace {

ObservationSequence Sequence() {
  ObservationSequence seq;
  seq.fps = 25.0;
  seq.image_width = 320;
  seq.image_height = 240;
  for (uint64_t i : {0u, 1u, 3u}) {  // frame 2 is not in the file
    FrameObservation o;
    o.frame_index = i;
    o.time_ns = static_cast<int64_t>(i) * 40000000;
    for (int j = 0; j < kNumTrackedPoints; ++j) {
      o.points_px[j] = Vec2(10.0 * j + 0.25 * static_cast<double>(i), 100.0 - j);
      o.visible[j] = (j + static_cast<int>(i)) % 3 != 0;
      o.confidence[j] = o.visible[j] ? 0.1 * j : 0.0;
    }
    seq.frames.push_back(o);
  }
  return seq;
}

TEST(PointsDetector, SourceAndDetectorGiveTheFileBack) {
  const ObservationSequence seq = Sequence();
  PointsFrameSource source(seq, "p.json");
  EXPECT_EQ(source.Info().frame_count, 3);
  EXPECT_EQ(source.Info().fps, 25.0);
  EXPECT_EQ(source.Info().frame_size, cv::Size(320, 240));
  PointsDetector detector(seq, "p.json");
  size_t n = 0;
  while (std::optional<VideoFrame> frame = source.Next()) {
    ASSERT_LT(n, seq.frames.size());
    EXPECT_TRUE(frame->image.empty());
    const Detection d = detector.Process(std::move(*frame));
    const FrameObservation& want = seq.frames[n];
    EXPECT_EQ(d.report.status, DetectionStatus::kGiven);
    EXPECT_EQ(d.observation.frame_index, want.frame_index);
    EXPECT_EQ(d.observation.time_ns, want.time_ns);
    for (int j = 0; j < kNumTrackedPoints; ++j) {
      EXPECT_EQ(d.observation.points_px[j], want.points_px[j]);
      EXPECT_EQ(d.observation.visible[j], want.visible[j]);
      EXPECT_EQ(d.observation.confidence[j], want.confidence[j]);
    }
    ++n;
  }
  EXPECT_EQ(n, seq.frames.size());
  VideoFrame after;
  EXPECT_EQ(source.Read(&after), FrameStatus::kEndOfStream);
  EXPECT_STREQ(DetectionStatusName(DetectionStatus::kGiven), "given");
}

TEST(PointsDetector, FrameNotInTheFileShowsNothing) {
  PointsDetector detector(Sequence());
  VideoFrame frame;
  frame.frame_index = 2;
  frame.time_ns = 80000000;
  const Detection d = detector.Process(frame);
  EXPECT_EQ(d.report.status, DetectionStatus::kNoPerson);
  EXPECT_EQ(d.observation.frame_index, 2u);
  EXPECT_EQ(d.observation.time_ns, 80000000);
  for (int j = 0; j < kNumTrackedPoints; ++j) {
    EXPECT_FALSE(d.observation.visible[j]);
    EXPECT_EQ(d.observation.points_px[j], Vec2::Zero());
  }
}

TEST(PointsDetector, UnorderedFramesAreFoundAndDuplicatesRejected) {
  ObservationSequence seq = Sequence();
  std::swap(seq.frames[0], seq.frames[2]);
  PointsDetector detector(seq);
  VideoFrame frame;
  frame.frame_index = 3;
  EXPECT_EQ(detector.Process(frame).report.status, DetectionStatus::kGiven);
  seq.frames.push_back(seq.frames[1]);
  try {
    PointsDetector twice(seq, "dup.json");
    FAIL() << "a frame given twice was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("dup.json: frame"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace hgpt::vision
