// The detector on the real Intel clip (static camera, six people one at a
// time): background learned from the empty first seconds, then every 10th
// frame. Writes overlay PNGs of a few frames with a person for inspection.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include <iostream>
#include <map>
#include <string>

#include "core/mocap/extremities.h"
#include "tests/test_data.h"
#include "vision/labelling.h"
#include "vision/silhouette_detector.h"
#include "vision/overlay.h"
#include "vision/video_source.h"

namespace hgpt::vision {
namespace {

TEST(DetectorOnRealVideo, FindsThePeopleOfTheIntelClip) {
  HGPT_REQUIRE_DATA("video/intel_one_by_one_person_detection.mp4");
  VideoFileSource source(testing::DataPath("video/intel_one_by_one_person_detection.mp4"));
  DetectorOptions options;
  options.warmup_frames = 0;  // learned explicitly below
  // The detector sees every 10th frame: a target that left is given up after
  // 3 of them (30 frames, 3 s), and the next person walks in 2 s later.
  options.target_max_missed_frames = 3;
  options.target_gate_heights = 2.0;
  SilhouetteDetector detector(options);
  const auto out_dir = testing::TempDir("overlays");

  // Frames (10 fps) to save as PNGs, and the people's standing times (README.md).
  const std::map<uint64_t, std::string> to_save = {{130, "woman_grey_cardigan"}, {330, "man_black_hoodie"},
                                                   {600, "woman_blond"},         {810, "man_black_tshirt"},
                                                   {1050, "woman_grey_top"},     {1300, "man_grey_shirt"}};
  std::map<uint64_t, Detection> detections;
  VideoFrame frame;
  while (source.Read(&frame) != FrameStatus::kEndOfStream) {
    ASSERT_EQ(frame.status, FrameStatus::kOk);
    if (frame.frame_index < 40) {  // 4 s of empty scene (the first person comes at 6 s)
      detector.LearnBackground(frame.image);
      continue;
    }
    if (frame.frame_index % 10 != 0) continue;
    Detection d = detector.Process(frame);
    if (to_save.count(frame.frame_index) != 0) {
      cv::Mat overlay = frame.image.clone();
      DrawDetection(overlay, d);
      const auto path = out_dir / ("frame_" + std::to_string(frame.frame_index) + "_" +
                                   to_save.at(frame.frame_index) + ".png");
      ASSERT_TRUE(cv::imwrite(path.string(), overlay));
    }
    detections.emplace(frame.frame_index, std::move(d));
  }
  std::cout << "overlays in " << out_dir.string() << "\n";

  // The empty scene just after learning the background: nobody.
  for (uint64_t f : {40, 50}) EXPECT_EQ(detections.at(f).report.status, DetectionStatus::kNoPerson) << f;
  // While each person stands at the table (README.md times, in frames), a
  // blob of a whole person (about 400 px of the 432 px frame) is found, with
  // the head and at least one foot most of the time. The bounds are what the
  // detector achieves on this clip with a margin, so a regression shows.
  const std::pair<uint64_t, uint64_t> standing[] = {{90, 180},   {260, 430},   {540, 680},
                                                    {780, 850},  {950, 1170},  {1260, 1340}};
  int frames = 0, person = 0, head = 0, foot = 0, head_in_top_fifth = 0, cut = 0;
  for (const auto& [first, last] : standing) {
    for (uint64_t f = first; f <= last; f += 10) {
      const Detection& d = detections.at(f);
      ++frames;
      const bool whole = d.report.status != DetectionStatus::kNoPerson && d.report.blob_box.height >= 300;
      person += whole ? 1 : 0;
      head += whole && d.observation.visible[0] ? 1 : 0;
      foot += whole && (d.observation.visible[3] || d.observation.visible[4]) ? 1 : 0;
      if (whole && d.observation.visible[0]) {
        // The head is in the top part of the blob, the pelvis in the middle.
        const bool top_fifth = d.observation.points_px[0].y() < d.report.blob_box.y + 0.2 * d.report.blob_box.height;
        head_in_top_fifth += top_fifth ? 1 : 0;
        if (!top_fifth) std::cout << "frame " << f << ": head below the blob's top fifth\n";
        // A blob cut by the side or the bottom has no pelvis (docs/detector.md:
        // A body cut by the image border).
        if (!d.observation.visible[kPelvisIndex]) {
          // (The clip's 432 rows are under the working height: the mask is the frame's size.)
          ASSERT_EQ(d.report.mask_scale, cv::Point2d(1.0, 1.0));
          EXPECT_TRUE(CutBySideOrBottom(d.report.blob_box, d.report.silhouette.size())) << f;
          ++cut;
          std::cout << "frame " << f << ": cut by the border, no pelvis (box " << d.report.blob_box << ")\n";
          continue;
        }
        EXPECT_NEAR(d.observation.points_px[kPelvisIndex].y(), d.report.blob_box.y + 0.5 * d.report.blob_box.height,
                    0.15 * d.report.blob_box.height)
            << f;
      }
    }
  }
  std::cout << "standing frames " << frames << ": person " << person << ", head " << head << ", a foot " << foot
            << ", cut by the border " << cut << "\n";
  EXPECT_GE(person, 0.9 * frames);
  EXPECT_LE(cut, frames / 20);  // 1 of 83: frame 800's feet on the bottom row
  // 55 of 83 before a head on the top row counted (docs/detector.md: A body
  // cut by the image border), 63 since.
  EXPECT_GE(head, 0.7 * frames);
  // The man in the grey shirt against the white wall (frames 1260-1340) is
  // segmented without his head and upper back in most frames, and a
  // shoulder corner is then taken for the head now and then: 1 of 55 heads
  // lies below the blob's top fifth at the default background height, 0 of
  // 54 at the working size (where two such shoulder heads lie just inside it).
  EXPECT_GE(head_in_top_fifth, head - 2);
  EXPECT_GE(foot, 0.8 * frames);
}

}  // namespace
}  // namespace hgpt::vision
