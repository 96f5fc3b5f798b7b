#include "core/mocap/bvh.h"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <string>

#include "core/common/error.h"
#include "core/mocap/asf_amc.h"
#include "tests/core/mocap/mocap_test_util.h"

namespace hgpt {
namespace {

using testing::DataPath;
using testing::ExpectInputError;
using testing::Walk35;
using testing::WriteFile;

// Largest distance over all frames and joints (positions and tips, matched by
// name) between two motions of the same length.
double MaxJointDistance(const Motion& a, const Motion& b) {
  EXPECT_EQ(a.NumFrames(), b.NumFrames());
  double worst = 0.0;
  SkeletonPose pa, pb;
  for (int f = 0; f < a.NumFrames(); ++f) {
    a.skeleton.ForwardKinematics(a.frames.row(f).transpose(), &pa);
    b.skeleton.ForwardKinematics(b.frames.row(f).transpose(), &pb);
    for (int j = 0; j < a.skeleton.NumJoints(); ++j) {
      const int k = b.skeleton.FindJoint(a.skeleton.joint(j).name);
      EXPECT_GE(k, 0) << a.skeleton.joint(j).name;
      if (k < 0) return INFINITY;
      worst = std::max(worst, (pa.position_m[j] - pb.position_m[k]).norm());
      worst = std::max(worst, (pa.tip_m[j] - pb.tip_m[k]).norm());
    }
  }
  return worst;
}

TEST(Bvh, AsfAmcRoundTripKeepsEveryJointPosition) {
  const Motion& walk = Walk35();
  // Default text precision, 6 significant digits: angles up to ~180 deg are
  // written to 1e-3 deg (error <= 5e-4 deg = 8.7e-6 rad), positions in cm to
  // 1e-3..1e-2 cm. A point 1 m down a chain of ~8 rotations, 3 angles each,
  // moves at most ~24 * 8.7e-6 m = 0.2 mm (errors add in the worst case), plus
  // up to 0.05 mm from the root position: bound 0.3 mm.
  const Motion back = ParseBvh(FormatBvh(walk), "roundtrip.bvh");
  EXPECT_EQ(back.skeleton.NumJoints(), walk.skeleton.NumJoints());
  EXPECT_DOUBLE_EQ(back.fps, 120.0);
  const double coarse = MaxJointDistance(walk, back);
  EXPECT_LT(coarse, 3e-4);
  // With 15 digits only the Euler re-decomposition and the cm conversion are
  // left: float rounding, 1e-9 m. So the error above is text precision only.
  BvhWriteOptions fine;
  fine.precision = 15;
  const Motion exact = ParseBvh(FormatBvh(walk, fine), "roundtrip15.bvh");
  EXPECT_LT(MaxJointDistance(walk, exact), 1e-9);
  RecordProperty("max_error_m_precision6", std::to_string(coarse));
}

TEST(Bvh, WrittenLayoutIsStandard) {
  const Motion& walk = Walk35();
  const std::string text = FormatBvh(Subsample(walk, 30.0));
  EXPECT_EQ(text.rfind("HIERARCHY\nROOT root\n{\n\tOFFSET 0 0 0\n"
                       "\tCHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation\n", 0), 0u)
      << text.substr(0, 200);
  EXPECT_NE(text.find("\nMOTION\nFrames: 90\nFrame Time: 0.0333333333\n"), std::string::npos);
  // End Sites only on the leaves: in an ASF every child starts at its
  // parent's end, so no non-leaf tip needs one.
  size_t count = 0;
  for (size_t pos = text.find("End Site"); pos != std::string::npos; pos = text.find("End Site", pos + 1)) ++count;
  int leaves = 0;
  for (int j = 0; j < walk.skeleton.NumJoints(); ++j) leaves += walk.skeleton.Children(j).empty();
  EXPECT_EQ(static_cast<int>(count), leaves);
  EXPECT_EQ(leaves, 7);  // head, l/r fingers, l/r thumb, l/r toes
  // Every joint of the ASF (31) is a BVH joint with 3 rotation channels.
  const Motion back = ParseBvh(text, "layout.bvh");
  EXPECT_EQ(back.skeleton.NumChannels(), 6 + 30 * 3);
  EXPECT_DOUBLE_EQ(back.fps, 30.0);
}

TEST(Bvh, WriterBakesAxisFramesLikeTheCgspeedConversion) {
  // cgspeed's 35_07.bvh frame 2 (= AMC frame 1) has LeftUpLeg Z Y X =
  // -12.1935 -6.5854 -24.9590 (see asf_amc_test.cc): our world-aligned rest
  // frames and ZYX decomposition give the same channel values.
  HGPT_REQUIRE_DATA("mocap/cmu/35_07.amc");
  const Skeleton asf = ReadAsf(DataPath("mocap/cmu/35.asf"));
  Motion amc = ReadAmc(DataPath("mocap/cmu/35_07.amc"), asf);
  amc.frames.conservativeResize(1, Eigen::NoChange);
  const Motion back = ParseBvh(FormatBvh(amc), "35_07.bvh");
  const int lfemur = back.skeleton.FindJoint("lfemur");
  ASSERT_GE(lfemur, 0);
  const int c = back.skeleton.joint(lfemur).first_channel;
  EXPECT_NEAR(back.frames(0, c + 0), -12.1935, 1e-3);
  EXPECT_NEAR(back.frames(0, c + 1), -6.5854, 1e-3);
  EXPECT_NEAR(back.frames(0, c + 2), -24.9590, 1e-3);
  const int root = 0;
  EXPECT_NEAR(back.frames(0, 3), -5.6589, 1e-3);  // root Zrotation
  EXPECT_NEAR(back.frames(0, 5), -1.7935, 1e-3);  // root Xrotation
  EXPECT_EQ(back.skeleton.joint(root).name, "root");
}

TEST(Bvh, WrittenAnglesAreContinuous) {
  // The other Euler solution or a 360 wrap would jump by >= 180 degrees. The
  // data itself moves fast at toe-off (ltoes.rx changes ~40 deg per frame at
  // frame 99), so the bound is the data's largest step plus a margin.
  const Motion& walk = Walk35();
  double data_step = 0.0;
  for (int f = 1; f < walk.NumFrames(); ++f) {
    data_step = std::max(data_step, (walk.frames.row(f) - walk.frames.row(f - 1)).rightCols(59).cwiseAbs().maxCoeff());
  }
  const Motion back = ParseBvh(FormatBvh(walk), "walk.bvh");
  for (int c = 0; c < back.frames.cols(); ++c) {
    if (!IsRotation(back.skeleton.channels()[c].kind)) continue;
    for (int f = 1; f < back.NumFrames(); ++f) {
      EXPECT_LT(std::abs(back.frames(f, c) - back.frames(f - 1, c)), data_step + 20.0)
          << back.skeleton.ChannelLabel(c) << " frame " << f;
    }
  }
  EXPECT_LT(data_step, 60.0);
}

constexpr const char* kSmallBvh =
    "HIERARCHY\n"
    "ROOT Hips\n{\n  OFFSET 1 2 3\n  CHANNELS 6 Xposition Yposition Zposition Xrotation Yrotation Zrotation\n"
    "  JOINT Slider\n  {\n    OFFSET 0 10 0\n    CHANNELS 4 Yposition Yrotation Xposition Zposition\n"
    "    End Site\n    {\n      OFFSET 0 0 5\n    }\n  }\n}\n"
    "MOTION\nFrames: 2\nFrame Time: 0.5\n"
    "1 2 3 0 0 0  10 0 0 0\n"
    "0 0 0 90 0 0  20 90 1 2\n";

TEST(Bvh, ReadsAnyChannelOrderAndPositionChannels) {
  const Motion m = ParseBvh(kSmallBvh, "small.bvh", BvhReadOptions{1.0});
  EXPECT_DOUBLE_EQ(m.fps, 2.0);
  ASSERT_EQ(m.skeleton.NumChannels(), 10);
  EXPECT_EQ(m.skeleton.joint(0).rotation_order,
            (std::vector<ChannelKind>{ChannelKind::kRx, ChannelKind::kRy, ChannelKind::kRz}));
  SkeletonPose pose = m.skeleton.ForwardKinematics(m.frames.row(0).transpose());
  // Position channels replace OFFSET (Blender's reading): root at (1,2,3),
  // Slider at root + (0, 10, 0).
  EXPECT_TRUE(pose.position_m[0].isApprox(Vec3(1, 2, 3)));
  EXPECT_TRUE(pose.position_m[1].isApprox(Vec3(1, 12, 3)));
  EXPECT_TRUE(pose.tip_m[1].isApprox(Vec3(1, 12, 8)));
  // Frame 2: root at 0, turned 90 about X; Slider at (1, 20, 2) in the root
  // frame = (1, -2, 20) in the world.
  m.skeleton.ForwardKinematics(m.frames.row(1).transpose(), &pose);
  EXPECT_TRUE(pose.position_m[1].isApprox(Vec3(1, -2, 20), 1e-12)) << pose.position_m[1].transpose();
  // Tip (0,0,5) -> Ry(90) -> (5,0,0) -> Rx(90) -> (5,0,0).
  EXPECT_TRUE(pose.tip_m[1].isApprox(Vec3(6, -2, 20), 1e-12)) << pose.tip_m[1].transpose();
  // Writing and reading back a BVH motion keeps it (no pre-rotations).
  BvhWriteOptions w;
  w.length_unit_m = 1.0;
  w.precision = 15;
  EXPECT_LT(MaxJointDistance(m, ParseBvh(FormatBvh(m, w), "again.bvh", BvhReadOptions{1.0})), 1e-12);
}

TEST(Bvh, NonLeafTipThatIsNotTheFirstChildIsKept) {
  Joint root;
  root.name = "spine";
  root.channels = {ChannelKind::kTx, ChannelKind::kTy, ChannelKind::kTz, ChannelKind::kRz};
  root.rotation_order = {ChannelKind::kRz};
  root.tip_offset_m = Vec3(0.0, 0.0, 0.7);  // not where "arm" starts
  Joint arm;
  arm.name = "arm";
  arm.parent = 0;
  arm.offset_m = Vec3(0.0, 1.0, 0.0);
  arm.pre_rotation = AxisRotation(ChannelKind::kRx, 30.0);
  arm.tip_offset_m = Vec3(0.2, 0.0, 0.0);
  arm.channels = {ChannelKind::kRy};
  arm.rotation_order = {ChannelKind::kRy};
  Motion m;
  m.skeleton = Skeleton({root, arm}, "branch");
  m.frames.resize(2, 5);
  m.frames << 0, 1, 0, 0, 0,  //
      0.5, 1, -2, 45, 80;
  m.fps = 25.0;
  BvhWriteOptions w;
  w.precision = 15;
  const std::string text = FormatBvh(m, w);
  EXPECT_NE(text.find("End Site"), text.rfind("End Site")) << "two End Sites expected:\n" << text;
  const Motion back = ParseBvh(text, "branch.bvh");
  EXPECT_LT(MaxJointDistance(m, back), 1e-12);
}

class BvhBadInput : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = testing::TempDir("bvh"); }
  void Expect(const std::string& name, const std::string& text, int64_t line, const std::string& fragment) {
    const std::string path = WriteFile(dir_ / name, text);
    ExpectInputError([&] { ReadBvh(path); }, path, line, fragment);
  }
  std::filesystem::path dir_;
};

TEST_F(BvhBadInput, Truncated) {
  const std::string text = kSmallBvh;
  Expect("no_frames.bvh", text.substr(0, text.find("1 2 3 0")), 18, "Frames says 2 but the file has 0 frame lines");
  Expect("one_frame.bvh", text.substr(0, text.find("0 0 0 90")), 19, "truncated");
  Expect("cut_line.bvh", text.substr(0, text.find(" 20 90 1 2")), 20, "frame 2 has 6 values, the hierarchy has 10");
  Expect("cut_hierarchy.bvh", text.substr(0, text.find("    End Site")), 9, "file ends where");
}

TEST_F(BvhBadInput, GarbledValues) {
  std::string text = kSmallBvh;
  Expect("garbled.bvh", std::string(text).replace(text.find("90 0 0  20"), 2, "9O"), 20, "expected a number, got '9O'");
  Expect("nan.bvh", std::string(text).replace(text.find("90 0 0  20"), 2, "nan"), 20, "not a finite number: 'nan'");
  Expect("offset.bvh", std::string(text).replace(text.find("OFFSET 0 10 0"), 13, "OFFSET 0 inf 0"), 8, "not a finite");
  Expect("channel.bvh", std::string(text).replace(text.find("Yrotation Xposition"), 9, "Wrotation"), 9,
         "unknown channel 'Wrotation'");
  Expect("count.bvh", std::string(text).replace(text.find("CHANNELS 4"), 10, "CHANNELS 9"), 9,
         "CHANNELS count must be at most 6");
  Expect("time.bvh", std::string(text).replace(text.find("Time: 0.5"), 9, "Time: 0"), 18, "Frame Time must be > 0");
  Expect("extra.bvh", text + "1 2 3 4 5 6 7 8 9 10\n", 21, "text after the last of the 2 frames");
  Expect("keyword.bvh", std::string(text).replace(text.find("End Site"), 3, "Fin"), 10, "unexpected 'Fin'");
}

TEST_F(BvhBadInput, WrongFormatsAndEmptyFiles) {
  Expect("empty.bvh", "", -1, "empty file");
  Expect("amc.bvh", "#!OML:ASF\n:FULLY-SPECIFIED\n:DEGREES\n1\nroot 0 0 0 0 0 0\n", 1, "not a BVH file");
  Expect("asf.bvh", ":version 1.10\n:name VICON\n", 1, "not a BVH file: expected 'HIERARCHY', got ':version'");
  Expect("junk.bvh", std::string("\x89PNG\r\n\x1a\n\0\0", 10), 3, "NUL byte");
  Expect("junk2.bvh", "\x01\x02\x03 \xfe\n", 1, "not a BVH file: expected 'HIERARCHY', got '\\x01\\x02\\x03'");
  Expect("two_roots.bvh", std::string(kSmallBvh).replace(std::string(kSmallBvh).find("MOTION"), 6, "ROOT"), 16,
         "only one ROOT is supported");
}

}  // namespace
}  // namespace hgpt
