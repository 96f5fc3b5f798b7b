// OpenPose BODY_25 folders (vision/io/openpose_io.h): round trips through the
// layout OpenPose's --write_json writes, the mapping to our six points with
// and without the correction, the choice of one person, and the errors.
#include "vision/io/openpose_io.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/common/error.h"
#include "tests/test_data.h"
#include "vision/io/points_formats.h"

namespace hgpt::vision {
namespace {

namespace fs = std::filesystem;

void Write(const fs::path& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }

// A standing person: every keypoint at a distinct place, offset by `shift`.
OpenPosePerson Person(const Vec2& shift, double scale = 1.0) {
  OpenPosePerson p;
  for (int k = 0; k < kBody25Count; ++k)
    p.keypoints[k] = {shift + scale * Vec2(3.25 * k, 100.0 + 7.5 * k), 0.5 + 0.02 * k, true};
  return p;
}

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(OpenPoseIo, FolderRoundTripWithThePlainMapping) {
  const fs::path dir = testing::TempDir("op");
  std::vector<std::pair<uint64_t, std::vector<OpenPosePerson>>> frames;
  for (uint64_t f : {0, 1, 2, 5}) frames.push_back({f, {Person(Vec2(10.0 * f, 0.0))}});
  frames[2].second.clear();                                   // nobody in frame 2
  frames[3].second[0].keypoints[kBody25LWrist] = Keypoint2D{};  // a wrist not found
  WriteOpenPoseFolder(dir.string(), "walk", frames);
  ASSERT_TRUE(fs::exists(dir / "walk_000000000005_keypoints.json"));
  Write(dir / "notes.txt", "not a keypoint file");  // other files are ignored

  ForeignPointsOptions o;
  o.fps = 25.0;
  o.correct = false;
  const ObservationSequence seq = ReadOpenPoseFolder(dir.string(), o);
  ASSERT_EQ(seq.frames.size(), 4u);
  EXPECT_EQ(seq.fps, 25.0);
  EXPECT_EQ(seq.frames[3].frame_index, 5u);
  EXPECT_EQ(seq.frames[3].time_ns, 200000000);
  for (int j = 0; j < kNumTrackedPoints; ++j) EXPECT_FALSE(seq.frames[2].visible[j]);
  const int source[kNumTrackedPoints] = {kBody25Nose, kBody25LWrist, kBody25RWrist,
                                         kBody25LBigToe, kBody25RBigToe, kBody25MidHip};
  for (size_t f : {0u, 1u, 3u}) {
    for (int j = 0; j < kNumTrackedPoints; ++j) {
      const Keypoint2D& k = frames[f].second[0].keypoints[source[j]];
      ASSERT_EQ(seq.frames[f].visible[j], k.present) << f << " " << j;
      if (!k.present) continue;
      // The writer's JSON numbers round-trip exactly.
      EXPECT_EQ(seq.frames[f].points_px[j], k.px);
      EXPECT_EQ(seq.frames[f].confidence[j], k.confidence);
    }
  }
}

TEST(OpenPoseIo, ReadsTheDocumentedLayout) {
  // As OpenPose 1.7 writes it (one person, version 1.3, the unused arrays empty).
  std::string keypoints;
  for (int k = 0; k < kBody25Count; ++k)
    keypoints.append(k ? "," : "").append(std::to_string(100 + k)).append(",").append(std::to_string(200 + 2 * k)).append(",0.8");
  const std::string text = "{\"version\":1.3,\"people\":[{\"person_id\":[-1],\"pose_keypoints_2d\":[" + keypoints +
                           "],\"face_keypoints_2d\":[],\"hand_left_keypoints_2d\":[],\"hand_right_keypoints_2d\":[],"
                           "\"pose_keypoints_3d\":[],\"face_keypoints_3d\":[],\"hand_left_keypoints_3d\":[],"
                           "\"hand_right_keypoints_3d\":[]}]}";
  const std::vector<OpenPosePerson> people = ParseOpenPoseFrame(text, "f.json");
  ASSERT_EQ(people.size(), 1u);
  EXPECT_EQ(people[0].keypoints[kBody25LBigToe].px, Vec2(119, 238));
  EXPECT_DOUBLE_EQ(people[0].keypoints[kBody25LBigToe].confidence, 0.8);
  // (0, 0, 0) is a keypoint not found; a score above 1 is capped.
  std::string missing = "{\"version\":1.3,\"people\":[{\"pose_keypoints_2d\":[0,0,0,5,6,1.2";
  for (int k = 2; k < kBody25Count; ++k) missing += ",1,1,0.5";
  const std::vector<OpenPosePerson> p2 = ParseOpenPoseFrame(missing + "]}]}", "g.json");
  EXPECT_FALSE(p2[0].keypoints[kBody25Nose].present);
  EXPECT_TRUE(p2[0].keypoints[kBody25Neck].present);
  EXPECT_EQ(p2[0].keypoints[kBody25Neck].confidence, 1.0);
  EXPECT_TRUE(ParseOpenPoseFrame("{\"version\":1.3,\"people\":[]}", "h.json").empty());
}

TEST(OpenPoseIo, FrameNumbersFromFileNames) {
  EXPECT_EQ(OpenPoseFrameNumber("video_000000000123_keypoints.json", "p").value(), 123u);
  EXPECT_EQ(OpenPoseFrameNumber("000000000007_keypoints.json", "p").value(), 7u);
  EXPECT_FALSE(OpenPoseFrameNumber("video_000000000123.png", "p").has_value());
  EXPECT_NE(ErrorOf([] { OpenPoseFrameNumber("video_keypoints.json", "dir/video_keypoints.json"); })
                .find("dir/video_keypoints.json: no frame number"),
            std::string::npos);
}

TEST(OpenPoseIo, TheCorrectionMovesPointsAsDocumented) {
  OpenPosePerson p = Person(Vec2::Zero());
  const auto& k = p.keypoints;
  const KeypointCorrection c = MeasuredBody25Correction();
  const FrameObservation m = MapToTrackedPoints(Body25Keypoints(p), c);
  const Vec2 torso = k[kBody25Neck].px - k[kBody25MidHip].px;
  EXPECT_LT((m.points_px[kHeadIndex] - (k[kBody25Nose].px + c.head_up * torso +
                                        c.head_along * (k[kBody25Nose].px - k[kBody25Neck].px))).norm(), 1e-12);
  EXPECT_LT((m.points_px[kLeftHandIndex] -
             (k[kBody25LWrist].px + c.hand_extension * (k[kBody25LWrist].px - k[kBody25LElbow].px))).norm(), 1e-12);
  EXPECT_LT((m.points_px[kPelvisIndex] - (k[kBody25MidHip].px + c.pelvis_up * torso)).norm(), 1e-12);
  EXPECT_EQ(m.points_px[kRightFootIndex], k[kBody25RBigToe].px);
  // Confidence: the least of the keypoints used (nose 0.5, neck 0.52, mid-hip 0.66).
  EXPECT_DOUBLE_EQ(m.confidence[kHeadIndex], 0.5);
  EXPECT_NE(c.head_up, 0.0);  // the measured constants are in place

  // Without the elbow the corrected hand is not seen; the plain one is.
  p.keypoints[kBody25LElbow] = Keypoint2D{};
  EXPECT_FALSE(MapToTrackedPoints(Body25Keypoints(p), c).visible[kLeftHandIndex]);
  EXPECT_TRUE(MapToTrackedPoints(Body25Keypoints(p), NoKeypointCorrection()).visible[kLeftHandIndex]);
}

TEST(OpenPoseIo, FollowsOnePerson) {
  // Frame 0: the larger person (index 1) is chosen; then the one nearest the
  // previous choice, wherever it is listed.
  const OpenPosePerson small = Person(Vec2(0, 0), 0.5);
  const OpenPosePerson large = Person(Vec2(400, 0), 1.0);
  EXPECT_EQ(ChooseOpenPosePerson({small, large}, std::nullopt), 1);
  EXPECT_EQ(ChooseOpenPosePerson({Person(Vec2(405, 0), 1.0), small}, OpenPosePersonCentre(large)), 0);
  EXPECT_EQ(ChooseOpenPosePerson({OpenPosePerson{}}, std::nullopt), -1);

  ForeignPointsOptions o;
  o.correct = false;
  const ObservationSequence seq =
      MapOpenPoseFrames({{0, {small, large}}, {1, {Person(Vec2(2, 0), 1.5), Person(Vec2(410, 0), 1.0)}}}, o);
  EXPECT_NEAR(seq.frames[1].points_px[kHeadIndex].x(), 410.0, 1e-9);
}

TEST(OpenPoseIo, ErrorsNameTheFileAndThePlace) {
  EXPECT_NE(ErrorOf([] { ParseOpenPoseFrame("{\"version\":1.3,\n\"people\":[", "a.json"); }).find("a.json:2: malformed JSON"),
            std::string::npos);
  EXPECT_NE(ErrorOf([] { ParseOpenPoseFrame("[]", "a.json"); }).find("a.json: expected a JSON object"), std::string::npos);
  EXPECT_NE(ErrorOf([] { ParseOpenPoseFrame("{\"people\":[]}", "a.json"); }).find("no numeric \"version\""),
            std::string::npos);
  EXPECT_NE(ErrorOf([] { ParseOpenPoseFrame("{\"version\":1.3}", "a.json"); }).find("missing \"people\""),
            std::string::npos);
  std::string coco = "{\"version\":1.3,\"people\":[{\"pose_keypoints_2d\":[0";
  for (int i = 1; i < 54; ++i) coco += ",0";
  EXPECT_NE(ErrorOf([&] { ParseOpenPoseFrame(coco + "]}]}", "a.json"); })
                .find("people[0].pose_keypoints_2d: expected 75 values (BODY_25), got 54 (54 values: the COCO model"),
            std::string::npos);
  std::string bad = "{\"version\":1.3,\"people\":[{\"pose_keypoints_2d\":[1,2,\"x\"";
  for (int i = 3; i < 75; ++i) bad += ",0";
  EXPECT_NE(ErrorOf([&] { ParseOpenPoseFrame(bad + "]}]}", "a.json"); }).find("people[0].pose_keypoints_2d[2]: expected a number"),
            std::string::npos);
  std::string negative = "{\"version\":1.3,\"people\":[{\"pose_keypoints_2d\":[1,2,-0.5";
  for (int i = 3; i < 75; ++i) negative += ",0";
  EXPECT_NE(ErrorOf([&] { ParseOpenPoseFrame(negative + "]}]}", "a.json"); }).find("confidence must be >= 0"),
            std::string::npos);
  std::string huge = "{\"version\":1.3,\"people\":[{\"pose_keypoints_2d\":[1,1e300,0.5";
  for (int i = 3; i < 75; ++i) huge += ",0";
  EXPECT_NE(ErrorOf([&] { ParseOpenPoseFrame(huge + "]}]}", "a.json"); })
                .find("people[0].pose_keypoints_2d[1]: pixel coordinate out of range"),
            std::string::npos);
  EXPECT_NE(ErrorOf([] { ParseOpenPoseFrame("{\"version\":2.0,\"people\":[]}", "a.json"); }).find("unsupported OpenPose JSON version"),
            std::string::npos);

  const fs::path empty = testing::TempDir("empty");
  ForeignPointsOptions o;
  EXPECT_NE(ErrorOf([&] { ReadOpenPoseFolder(empty.string(), o); }).find("no *_keypoints.json files"), std::string::npos);
  const fs::path twice = testing::TempDir("twice");
  Write(twice / "a_000000000001_keypoints.json", "{\"version\":1.3,\"people\":[]}");
  Write(twice / "b_000000000001_keypoints.json", "{\"version\":1.3,\"people\":[]}");
  EXPECT_NE(ErrorOf([&] { ReadOpenPoseFolder(twice.string(), o); }).find("frame 1 also in"), std::string::npos);
  const fs::path broken = testing::TempDir("broken");
  Write(broken / "a_000000000000_keypoints.json", "{\"version\":1.3,\"people\":[]}");
  Write(broken / "a_000000000001_keypoints.json", "{\"version\":1.3,\"people\":[{}]}");
  EXPECT_NE(ErrorOf([&] { ReadOpenPoseFolder(broken.string(), o); })
                .find("a_000000000001_keypoints.json: people[0]: missing \"pose_keypoints_2d\""),
            std::string::npos);
}

TEST(OpenPoseIo, AutoFormatTakesAFolderForOpenPose) {
  const fs::path dir = testing::TempDir("auto");
  WriteOpenPoseFolder(dir.string(), "x", {{3, {Person(Vec2::Zero())}}});
  EXPECT_EQ(ResolvePointsFormat(dir.string(), PointsFormat::kAuto), PointsFormat::kOpenPose);
  ForeignPointsOptions o;
  EXPECT_EQ(ReadPointsAs(dir.string(), PointsFormat::kAuto, o).frames.at(0).frame_index, 3u);
  EXPECT_NE(ErrorOf([&] { ReadPointsAs(dir.string(), PointsFormat::kHgpt, o); }).find("a folder is read as OpenPose"),
            std::string::npos);
}

}  // namespace
}  // namespace hgpt::vision
