// MediaPipe Pose landmarks (vision/io/mediapipe_io.h): round trips through the
// JSON and the two CSV layouts, the denormalisation and the mapping to our six
// points, the format detection, and the errors.
#include "vision/io/mediapipe_io.h"

#include <gtest/gtest.h>

#include <fstream>
#include <functional>

#include "core/common/error.h"
#include "tests/test_data.h"
#include "vision/io/points_formats.h"

namespace hgpt::vision {
namespace {

std::vector<MediaPipeFrame> Sample() {
  std::vector<MediaPipeFrame> frames;
  for (uint64_t f : {0, 1, 4}) {
    MediaPipeFrame frame;
    frame.frame = f;
    if (f != 1) {  // nobody in frame 1
      std::array<MediaPipeLandmark, kMediaPipePoseCount> lm;
      for (int i = 0; i < kMediaPipePoseCount; ++i) {
        lm[i].x = 0.3 + 0.01 * i + 0.001 * f;
        lm[i].y = 0.1 + 0.02 * i;
        lm[i].z = -0.05 * i;
        lm[i].visibility = i == kMpRightIndex ? 0.2 : 0.9 - 0.01 * i;
        lm[i].presence = 1.0;
        lm[i].given = true;
      }
      frame.landmarks = lm;
    }
    frames.push_back(frame);
  }
  return frames;
}

void ExpectSame(const std::vector<MediaPipeFrame>& a, const std::vector<MediaPipeFrame>& b, bool presence) {
  ASSERT_EQ(a.size(), b.size());
  for (size_t f = 0; f < a.size(); ++f) {
    EXPECT_EQ(a[f].frame, b[f].frame);
    ASSERT_EQ(a[f].landmarks.has_value(), b[f].landmarks.has_value()) << f;
    if (!a[f].landmarks) continue;
    for (int i = 0; i < kMediaPipePoseCount; ++i) {
      const MediaPipeLandmark& x = (*a[f].landmarks)[i];
      const MediaPipeLandmark& y = (*b[f].landmarks)[i];
      EXPECT_EQ(x.x, y.x);
      EXPECT_EQ(x.y, y.y);
      EXPECT_EQ(x.z, y.z);
      EXPECT_EQ(x.visibility, y.visibility);
      if (presence) {
        EXPECT_EQ(x.presence, y.presence);
      }
      EXPECT_TRUE(y.given);
    }
  }
}

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(MediaPipeIo, JsonRoundTrip) {
  ExpectSame(Sample(), ParseMediaPipeJson(FormatMediaPipeJson(Sample()), "m.json"), true);
}

TEST(MediaPipeIo, CsvRoundTripInBothLayouts) {
  ExpectSame(Sample(), ParseMediaPipeCsv(FormatMediaPipeCsv(Sample(), true), "w.csv"), false);
  // The long layout has no row for a frame without landmarks.
  std::vector<MediaPipeFrame> expected = Sample();
  expected.erase(expected.begin() + 1);
  ExpectSame(expected, ParseMediaPipeCsv(FormatMediaPipeCsv(Sample(), false), "l.csv"), true);
}

TEST(MediaPipeIo, ReadsTheCommonLayouts) {
  // Long, as a loop over results.pose_landmarks.landmark writes it, without presence.
  std::string text = "frame,landmark,x,y,z,visibility\r\n";
  for (int i = 0; i < kMediaPipePoseCount; ++i) text += "7," + std::to_string(i) + ",0.5,0.25,-0.1,0.99\r\n";
  std::vector<MediaPipeFrame> f = ParseMediaPipeCsv(text, "l.csv");
  ASSERT_EQ(f.size(), 1u);
  EXPECT_EQ(f[0].frame, 7u);
  EXPECT_DOUBLE_EQ((*f[0].landmarks)[32].visibility, 0.99);
  // Wide with 1-based names (x1..v33), a comment line and an empty row (nobody).
  std::string wide = "# from the pose solution\nframe";
  for (int i = 1; i <= kMediaPipePoseCount; ++i)
    wide += ",x" + std::to_string(i) + ",y" + std::to_string(i) + ",z" + std::to_string(i) + ",v" + std::to_string(i);
  wide += "\n0";
  for (int i = 0; i < kMediaPipePoseCount; ++i) wide += ",0.5,0.5,0,1";
  wide += "\n1" + std::string(4 * kMediaPipePoseCount, ',') + "\n";
  f = ParseMediaPipeCsv(wide, "w.csv");
  ASSERT_EQ(f.size(), 2u);
  EXPECT_TRUE(f[0].landmarks.has_value());
  EXPECT_FALSE(f[1].landmarks.has_value());
}

TEST(MediaPipeIo, DenormalisesAndMaps) {
  ForeignPointsOptions o;
  o.image_width = 640;
  o.image_height = 480;
  o.fps = 30.0;
  o.correct = false;
  const ObservationSequence seq = MapMediaPipeFrames(Sample(), o, "m.json");
  ASSERT_EQ(seq.frames.size(), 3u);
  EXPECT_EQ(seq.image_width, 640);
  const std::vector<MediaPipeFrame> sample = Sample();
  const auto& lm = *sample[0].landmarks;
  const FrameObservation& f0 = seq.frames[0];
  // Normalised 0 and 1 are the image edges; pixel centres are integers.
  EXPECT_NEAR(f0.points_px[kHeadIndex].x(), lm[kMpNose].x * 640 - 0.5, 1e-9);
  EXPECT_NEAR(f0.points_px[kHeadIndex].y(), lm[kMpNose].y * 480 - 0.5, 1e-9);
  EXPECT_NEAR(f0.points_px[kPelvisIndex].x(), 0.5 * (lm[kMpLeftHip].x + lm[kMpRightHip].x) * 640 - 0.5, 1e-9);
  EXPECT_NEAR(f0.points_px[kLeftFootIndex].y(), lm[kMpLeftFootIndex].y * 480 - 0.5, 1e-9);
  EXPECT_NEAR(f0.points_px[kLeftHandIndex].x(), lm[kMpLeftIndex].x * 640 - 0.5, 1e-9);
  // The right index has visibility 0.2 < 0.5: not seen.
  EXPECT_FALSE(f0.visible[kRightHandIndex]);
  EXPECT_DOUBLE_EQ(f0.confidence[kLeftFootIndex], lm[kMpLeftFootIndex].visibility);
  for (int j = 0; j < kNumTrackedPoints; ++j) EXPECT_FALSE(seq.frames[1].visible[j]);
  EXPECT_EQ(seq.frames[2].time_ns, 133333333);

  // The measured correction moves the head off the nose, not the feet.
  o.correct = true;
  const FrameObservation c0 = MapMediaPipeFrames(Sample(), o, "m.json").frames[0];
  EXPECT_GT((c0.points_px[kHeadIndex] - f0.points_px[kHeadIndex]).norm(), 1.0);
  EXPECT_EQ(c0.points_px[kLeftFootIndex], f0.points_px[kLeftFootIndex]);
  EXPECT_EQ(c0.points_px[kLeftHandIndex], f0.points_px[kLeftHandIndex]);

  o.image_width = 0;
  EXPECT_NE(ErrorOf([&] { MapMediaPipeFrames(Sample(), o, "m.json"); }).find("m.json: MediaPipe landmarks are normalised"),
            std::string::npos);
}

TEST(MediaPipeIo, ToldApartFromOurPointsFiles) {
  EXPECT_TRUE(LooksLikeMediaPipe(FormatMediaPipeJson(Sample())));
  EXPECT_TRUE(LooksLikeMediaPipe(FormatMediaPipeCsv(Sample(), true)));
  EXPECT_TRUE(LooksLikeMediaPipe("# c\nframe,landmark,x,y,z,visibility\n"));
  EXPECT_FALSE(LooksLikeMediaPipe("{\"format\": \"hgptrack-points\"}"));
  EXPECT_FALSE(LooksLikeMediaPipe("# fps=30\nframe,time_ns,head_u\n"));
  const auto dir = testing::TempDir("auto");
  const std::string path = (dir / "pose.csv").string();
  std::ofstream(path, std::ios::binary) << FormatMediaPipeCsv(Sample(), false);
  ForeignPointsOptions o;
  o.image_width = 100;
  o.image_height = 100;
  EXPECT_EQ(ResolvePointsFormat(path, PointsFormat::kAuto), PointsFormat::kMediaPipe);
  EXPECT_EQ(ReadPointsAs(path, PointsFormat::kAuto, o).frames.size(), 2u);
  EXPECT_NE(ErrorOf([&] { ReadPointsAs(path, PointsFormat::kHgpt, o); }).find("pose.csv:1: expected a header"),
            std::string::npos);
}

TEST(MediaPipeIo, ErrorsNameTheFileAndThePlace) {
  EXPECT_NE(ErrorOf([] { ParseMediaPipeJson("[\n{\"frame\": 0,", "m.json"); }).find("m.json:2: malformed JSON"),
            std::string::npos);
  EXPECT_NE(ErrorOf([] { ParseMediaPipeJson("{}", "m.json"); }).find("expected a JSON array of frames"),
            std::string::npos);
  EXPECT_NE(ErrorOf([] { ParseMediaPipeJson("[{\"frame\": 0, \"landmarks\": [{\"x\": 1, \"y\": 2}]}]", "m.json"); })
                .find("frames[0].landmarks: expected 33 landmarks"),
            std::string::npos);
  std::string json = FormatMediaPipeJson(Sample());
  const size_t at = json.find("\"visibility\"", json.find("\"visibility\"") + 1);
  json.insert(json.find(':', at) + 2, std::string(1, '7'));  // visibility 7.89 of landmark 1
  EXPECT_NE(ErrorOf([&] { ParseMediaPipeJson(json, "m.json"); }).find("frames[0].landmarks[1].visibility must be in [0, 1]"),
            std::string::npos);
  EXPECT_NE(ErrorOf([] { ParseMediaPipeJson("[{\"frame\": 2, \"landmarks\": []}, {\"frame\": 1, \"landmarks\": []}]", "m.json"); })
                .find("frames[1].frame: frame numbers must increase"),
            std::string::npos);

  EXPECT_NE(ErrorOf([] { ParseMediaPipeCsv("", "m.csv"); }).find("m.csv:1: empty"), std::string::npos);
  EXPECT_NE(ErrorOf([] { ParseMediaPipeCsv("\nframe,x,y\n", "m.csv"); }).find("m.csv:2: not a MediaPipe landmark CSV header"),
            std::string::npos);
  const std::string head = "frame,landmark,x,y,z,visibility\n";
  EXPECT_NE(ErrorOf([&] { ParseMediaPipeCsv(head + "0,0,0.5,0.5,0,1\n0,0,0.5,0.5,0,1\n", "m.csv"); })
                .find("m.csv:3: landmark 0 given twice in frame 0"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] { ParseMediaPipeCsv(head + "0,33,0.5,0.5,0,1\n", "m.csv"); }).find("m.csv:2: landmark must be"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] { ParseMediaPipeCsv(head + "0,1,0.5,-2e3,0,1\n", "m.csv"); }).find("m.csv:2: y out of range"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] { ParseMediaPipeCsv(head + "0,1,abc,0.5,0,1\n", "m.csv"); }).find("m.csv:2: column x: not a number"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] { ParseMediaPipeCsv(head + "1,1,0.5,0.5,0,1\n0,1,0.5,0.5,0,1\n", "m.csv"); })
                .find("m.csv:3: frame numbers must not decrease"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] { ParseMediaPipeCsv(head + "0,1,0.5,0.5,0\n", "m.csv"); }).find("m.csv:2: expected 6 values, got 5"),
            std::string::npos);
  std::string wide = FormatMediaPipeCsv(Sample(), true);
  const size_t second = wide.find('\n') + 1;
  wide.replace(wide.find(',', second) + 1, wide.find(',', wide.find(',', second) + 1) - wide.find(',', second) - 1, "");
  EXPECT_NE(ErrorOf([&] { ParseMediaPipeCsv(wide, "w.csv"); }).find("w.csv:2: columns x0..v0: give all four values"),
            std::string::npos);
}

}  // namespace
}  // namespace hgpt::vision
