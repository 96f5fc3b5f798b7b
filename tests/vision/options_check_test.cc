#include "core/common/check_option.h"

#include <gtest/gtest.h>

#include <string>

#include "vision/pipeline.h"
#include "vision/silhouette_detector.h"
#include "vision/video_source.h"

namespace hgpt::vision {
namespace {

// Check(nullptr) gives the verdict without writing through the pointer, for
// valid and for bad options; with a pointer the message names the field.
template <typename Options>
void ExpectNullErrorIsAllowed(const Options& bad, const std::string& field) {
  SCOPED_TRACE(field);
  EXPECT_TRUE(Options{}.Check(nullptr));
  EXPECT_FALSE(bad.Check(nullptr));
  std::string error;
  EXPECT_FALSE(bad.Check(&error));
  EXPECT_NE(error.find(field), std::string::npos) << error;
}

TEST(OptionsCheck, EveryCheckOfVisionAcceptsANullErrorPointer) {
  VideoFileSourceOptions video;
  video.default_fps = 0.0;
  ExpectNullErrorIsAllowed(video, "default_fps");
  CameraSourceOptions camera;
  camera.max_consecutive_failures = 0;
  ExpectNullErrorIsAllowed(camera, "max_consecutive_failures");
  ImageFolderSourceOptions folder;
  folder.fps = -1.0;
  ExpectNullErrorIsAllowed(folder, "fps");
  PipelineOptions pipeline;
  pipeline.queue_capacity = 0;
  ExpectNullErrorIsAllowed(pipeline, "queue_capacity");
  SegmentationOptions segmentation;
  segmentation.history = 0;
  ExpectNullErrorIsAllowed(segmentation, "history");
  StarSkeletonOptions star;
  star.contour_samples = 8;
  ExpectNullErrorIsAllowed(star, "contour_samples");
  LabellingOptions labelling;
  labelling.max_track_gap_frames = -1;
  ExpectNullErrorIsAllowed(labelling, "max_track_gap_frames");
  DetectorOptions detector;
  detector.max_jump = 0.0;
  ExpectNullErrorIsAllowed(detector, "max_jump");
  detector = {};
  detector.learning_rate = 3.0;
  ExpectNullErrorIsAllowed(detector, "learning_rate");
}

TEST(OptionsCheck, NumbersAreShortAndMessagesNameTheField) {
  EXPECT_EQ(FormatNumber(3.0), "3");
  EXPECT_EQ(FormatNumber(0.0002), "0.0002");
  EXPECT_EQ(FormatNumber(-1.5), "-1.5");
  std::string error;
  EXPECT_FALSE(FailField(&error, "history", "> 0", 0));
  EXPECT_EQ(error, "history must be > 0 (got 0)");
  EXPECT_FALSE(FailField(nullptr, "history", "> 0", 0));
}

}  // namespace
}  // namespace hgpt::vision
