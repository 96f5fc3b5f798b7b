#include "core/mocap/asf_amc.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "core/common/error.h"
#include "core/mocap/bvh.h"
#include "core/mocap/extremities.h"
#include "core/mocap/features.h"
#include "tests/core/mocap/mocap_test_util.h"

namespace hgpt {
namespace {

using testing::DataPath;
using testing::ExpectInputError;
using testing::Walk35;
using testing::WriteFile;

constexpr double kCmuUnitM = (1.0 / 0.45) * 2.54 / 100.0;  // README / CMU FAQ

std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// First `n` lines of a text (keeping its line ends).
std::string FirstLines(const std::string& text, int n) {
  size_t pos = 0;
  for (int i = 0; i < n && pos != std::string::npos; ++i) {
    pos = text.find('\n', pos);
    if (pos != std::string::npos) ++pos;
  }
  return text.substr(0, pos);
}

TEST(Asf, ReadsCmuSkeleton35) {
  const Skeleton s = ReadAsf(DataPath("mocap/cmu/35.asf"));
  EXPECT_EQ(s.name(), "VICON");
  EXPECT_EQ(s.NumJoints(), 31);   // root + 30 bones (README)
  EXPECT_EQ(s.NumChannels(), 62); // 62 DOF
  EXPECT_DOUBLE_EQ(s.file_length_unit_m(), kCmuUnitM);
  EXPECT_EQ(s.joint(0).name, "root");
  EXPECT_EQ(s.ChannelLabel(0), "root.tx");
  EXPECT_EQ(s.ChannelLabel(5), "root.rz");
  // Root order RX RY RZ composes as Rz * Ry * Rx, like every bone's dof.
  EXPECT_EQ(s.joint(0).rotation_order, (std::vector<ChannelKind>{ChannelKind::kRz, ChannelKind::kRy, ChannelKind::kRx}));
  const int lhip = s.FindJoint("lhipjoint");
  const int lfemur = s.FindJoint("lfemur");
  ASSERT_GE(lhip, 0);
  ASSERT_GE(lfemur, 0);
  EXPECT_TRUE(s.joint(lhip).channels.empty());
  // The file's directions are unit to ~6 digits.
  EXPECT_NEAR(s.joint(lhip).tip_offset_m.norm(), 2.63917 * kCmuUnitM, 1e-6);
  // Children start at the parent's end.
  EXPECT_EQ(s.joint(lfemur).offset_m, s.joint(lhip).tip_offset_m);
  EXPECT_EQ(s.joint(lfemur).parent, lhip);
  // lfemur's axis is (0 0 20) XYZ and lhipjoint's (0 0 0): pre = Rz(20).
  EXPECT_TRUE(s.joint(lfemur).pre_rotation.isApprox(AxisRotation(ChannelKind::kRz, 20.0), 1e-12));
}

TEST(Amc, ReadsEveryCmuTrialWithTheReadmeFrameCounts) {
  const Skeleton s07 = ReadAsf(DataPath("mocap/cmu/07.asf"));
  const Skeleton s35 = ReadAsf(DataPath("mocap/cmu/35.asf"));
  const std::vector<std::pair<std::string, int>> trials = {
      {"07_01", 316}, {"07_02", 329}, {"07_05", 517}, {"07_09", 306}, {"07_10", 301}, {"07_11", 315},
      {"35_01", 358}, {"35_02", 406}, {"35_03", 427}, {"35_04", 433}, {"35_05", 427}, {"35_06", 438},
      {"35_07", 360}, {"35_08", 455}, {"35_09", 384}, {"35_10", 432}, {"35_11", 385}, {"35_12", 397},
      {"35_13", 454}, {"35_17", 167}, {"35_18", 175}, {"35_20", 163}, {"35_21", 161}, {"35_22", 167},
      {"35_23", 162}};
  for (const auto& trial : trials) HGPT_REQUIRE_DATA("mocap/cmu/" + trial.first + ".amc");
  for (const auto& [name, frames] : trials) {
    const Skeleton& s = name[1] == '7' ? s07 : s35;
    const Motion m = ReadAmc(DataPath("mocap/cmu/" + name + ".amc"), s);
    EXPECT_EQ(m.NumFrames(), frames) << name;
    EXPECT_DOUBLE_EQ(m.fps, 120.0);
    EXPECT_TRUE(m.frames.allFinite()) << name;
  }
}

TEST(Amc, ValuesFollowTheDofOrderAndUnits) {
  const Motion& m = Walk35();
  const Skeleton& s = m.skeleton;
  // Line 5 of 35_01.amc is frame 1's root line: TX TY TZ in ASF units, then
  // RX RY RZ in degrees.
  const std::string text = ReadText(DataPath("mocap/cmu/35_01.amc"));
  std::istringstream lines(text);
  std::string line;
  for (int i = 0; i < 5; ++i) std::getline(lines, line);
  std::istringstream root(line);
  std::string name;
  double v[6];
  root >> name >> v[0] >> v[1] >> v[2] >> v[3] >> v[4] >> v[5];
  ASSERT_EQ(name, "root");
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(m.frames(0, c), v[c] * kCmuUnitM, 1e-12);
  for (int c = 3; c < 6; ++c) EXPECT_NEAR(m.frames(0, c), v[c], 1e-12);
  EXPECT_EQ(s.ChannelLabel(s.joint(s.FindJoint("lfoot")).first_channel + 1), "lfoot.rz");
}

// The independent check of the Acclaim conventions: the cgspeed BVH
// conversion of CMU 35_07 (una-dinosauria/cmu-mocap data/035/35_07.bvh, made
// with MotionBuilder) holds, for its frame 2 (= AMC frame 1), these left-leg
// channels. Its skeleton is world-aligned at rest with ZYX channels and
// offsets in ASF units. We rebuild that chain as a BVH and compare the toe tip
// with our ASF/AMC forward kinematics.
TEST(Amc, ForwardKinematicsMatchesTheCgspeedConversion) {
  const std::string chain =
      "HIERARCHY\nROOT Hips\n{\n OFFSET 0 0 0\n"
      " CHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation\n"
      " JOINT LHipJoint\n {\n  OFFSET 0 0 0\n  CHANNELS 3 Zrotation Yrotation Xrotation\n"
      "  JOINT LeftUpLeg\n  {\n   OFFSET 1.77779 -1.88989 0.48267\n   CHANNELS 3 Zrotation Yrotation Xrotation\n"
      "   JOINT LeftLeg\n   {\n    OFFSET 2.53442 -6.96327 0.00000\n    CHANNELS 3 Zrotation Yrotation Xrotation\n"
      "    JOINT LeftFoot\n    {\n     OFFSET 2.71068 -7.44755 0.00000\n     CHANNELS 3 Zrotation Yrotation Xrotation\n"
      "     JOINT LeftToeBase\n     {\n      OFFSET 0.17992 -0.49431 2.22524\n"
      "      CHANNELS 3 Zrotation Yrotation Xrotation\n"
      "      End Site\n      {\n       OFFSET 0.00000 -0.00000 1.14687\n      }\n"
      "     }\n    }\n   }\n  }\n }\n}\n"
      "MOTION\nFrames: 1\nFrame Time: .0083333\n"
      "0.6636 18.0401 -17.9943 -5.6589 -3.1659 -1.7935 0.0000 0.0000 0.0000 -12.1935 -6.5854 -24.9590 "
      "12.0769 18.4230 66.2324 -0.0080 -4.7816 -3.0627 0.1074 -2.1134 -5.8192\n";
  BvhReadOptions options;
  options.length_unit_m = kCmuUnitM;
  const Motion bvh = ParseBvh(chain, "cgspeed-35_07-left-leg", options);
  const SkeletonPose bvh_pose = bvh.skeleton.ForwardKinematics(bvh.frames.row(0).transpose());

  HGPT_REQUIRE_DATA("mocap/cmu/35_07.amc");
  const Skeleton asf = ReadAsf(DataPath("mocap/cmu/35.asf"));
  const Motion amc = ReadAmc(DataPath("mocap/cmu/35_07.amc"), asf);
  const SkeletonPose pose = asf.ForwardKinematics(amc.frames.row(0).transpose());
  const std::vector<std::pair<std::string, std::string>> pairs = {
      {"lfemur", "LeftUpLeg"}, {"ltibia", "LeftLeg"}, {"lfoot", "LeftFoot"}, {"ltoes", "LeftToeBase"}};
  for (const auto& [ours, theirs] : pairs) {
    const Vec3 a = pose.position_m[asf.FindJoint(ours)];
    const Vec3 b = bvh_pose.position_m[bvh.skeleton.FindJoint(theirs)];
    // 4-decimal angles and 5-digit offsets in the BVH text: ~0.1 mm.
    EXPECT_LT((a - b).norm(), 5e-4) << ours << ": " << a.transpose() << " vs " << b.transpose();
  }
  const Vec3 toe = pose.tip_m[asf.FindJoint("ltoes")];
  const Vec3 toe_bvh = bvh_pose.tip_m[bvh.skeleton.FindJoint("LeftToeBase")];
  EXPECT_LT((toe - toe_bvh).norm(), 5e-4) << toe.transpose() << " vs " << toe_bvh.transpose();
}

TEST(Amc, BoneLengthsAreConstantUnderForwardKinematics) {
  const Motion& m = Walk35();
  const Skeleton& s = m.skeleton;
  SkeletonPose pose;
  for (int f = 0; f < m.NumFrames(); ++f) {
    s.ForwardKinematics(m.frames.row(f).transpose(), &pose);
    for (int j = 1; j < s.NumJoints(); ++j) {
      // FK is rigid: only rounding of the rotation products (~1e-15 per bone).
      EXPECT_NEAR((pose.tip_m[j] - pose.position_m[j]).norm(), s.joint(j).tip_offset_m.norm(), 1e-12);
      const int p = s.joint(j).parent;
      EXPECT_NEAR((pose.position_m[j] - pose.position_m[p]).norm(), s.joint(j).offset_m.norm(), 1e-12);
      if (p > 0) {
        EXPECT_LT((pose.position_m[j] - pose.tip_m[p]).norm(), 1e-12);
      }
    }
  }
}

TEST(Amc, FeetTouchTheGroundInEveryGaitCycle) {
  const Motion& m = Walk35();
  const ExtremityJoints joints = FindExtremityJoints(m.skeleton);
  SkeletonPose pose;
  std::vector<double> left, right, head, pelvis;
  for (int f = 0; f < m.NumFrames(); ++f) {
    m.skeleton.ForwardKinematics(m.frames.row(f).transpose(), &pose);
    const auto points = ExtremityPositions(pose, joints);
    left.push_back(points(1, static_cast<int>(Extremity::kLeftFoot)));
    right.push_back(points(1, static_cast<int>(Extremity::kRightFoot)));
    head.push_back(points(1, static_cast<int>(Extremity::kHead)));
    pelvis.push_back(points(1, static_cast<int>(Extremity::kPelvis)));
  }
  const double ground = std::min(*std::min_element(left.begin(), left.end()),
                                 *std::min_element(right.begin(), right.end()));
  // A walking gait cycle is about 1 s (~120 frames at 120 fps); every window
  // of one cycle holds a stance of each foot, where its tip is on the floor.
  const int window = 120;
  for (int start = 0; start + window <= m.NumFrames(); start += window / 2) {
    const double l = *std::min_element(left.begin() + start, left.begin() + start + window);
    const double r = *std::min_element(right.begin() + start, right.begin() + start + window);
    EXPECT_LT(l - ground, 0.03) << "left foot off the ground in frames " << start << "+" << window;
    EXPECT_LT(r - ground, 0.03) << "right foot off the ground in frames " << start << "+" << window;
  }
  // And in swing a foot rises clearly (not a frozen skeleton).
  EXPECT_GT(*std::max_element(left.begin(), left.end()) - ground, 0.08);
  for (int f = 0; f < m.NumFrames(); ++f) {
    EXPECT_GT(head[f] - pelvis[f], 0.4) << "frame " << f;
    EXPECT_GT(pelvis[f] - ground, 0.7) << "frame " << f;
  }
  // CMU subject 35 is an adult: head top 1.5 .. 2.0 m above the floor.
  EXPECT_GT(head[0] - ground, 1.5);
  EXPECT_LT(head[0] - ground, 2.0);
}

TEST(Amc, LeftHandIsOnTheLeftInTheHeadingFrame) {
  const Motion& m = Walk35();
  const FeatureSet features = ExtractFeatures(m);
  const MatX ext = ExtremitiesInHeadingFrame(m, features);
  int left_on_left = 0, right_on_right = 0, left_foot_left = 0;
  for (int r = 0; r < ext.rows(); ++r) {
    if (ext(r, 3 * 1) > 0.0) ++left_on_left;    // left hand x (left = +X)
    if (ext(r, 3 * 2) < 0.0) ++right_on_right;  // right hand x
    if (ext(r, 3 * 3) > 0.0) ++left_foot_left;
  }
  const double n = static_cast<double>(ext.rows());
  EXPECT_GT(left_on_left / n, 0.9);
  EXPECT_GT(right_on_right / n, 0.9);
  EXPECT_GT(left_foot_left / n, 0.9);
  // The head is up (+Y) and the walker moves forward (+y of d_ground).
  double forward = 0.0;
  for (const RootMotion& root : features.root) forward += root.d_ground_m.y();
  EXPECT_GT(forward, 1.0) << "a 3 s walk covers more than a metre forward";
  EXPECT_GT(ext.col(1).minCoeff(), 0.4);
}

// ---- bad input ---------------------------------------------------------

class AmcBadInput : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::TempDir("amc");
    skeleton_ = ReadAsf(DataPath("mocap/cmu/35.asf"));
    amc_ = ReadText(DataPath("mocap/cmu/35_01.amc"));
  }
  std::string Write(const std::string& name, const std::string& text) { return WriteFile(dir_ / name, text); }
  void Expect(const std::string& name, const std::string& text, int64_t line, const std::string& fragment) {
    const std::string path = Write(name, text);
    ExpectInputError([&] { ReadAmc(path, skeleton_); }, path, line, fragment);
  }
  std::filesystem::path dir_;
  Skeleton skeleton_;
  std::string amc_;
};

TEST_F(AmcBadInput, TruncatedInsideAFrame) {
  // 3 header lines, frames of 1 + 29 lines: frame 3 starts on line 64.
  Expect("cut.amc", FirstLines(amc_, 73), 73, "frame 3 (line 64) has no line for bone");
}

TEST_F(AmcBadInput, TruncatedInsideALine) {
  std::string text = FirstLines(amc_, 64) + "root 0.6 17.9\r\n";
  Expect("cut_line.amc", text, 65, "bone 'root' needs 6 values, got 2");
}

TEST_F(AmcBadInput, GarbledAndNonFiniteValues) {
  Expect("garbled.amc", FirstLines(amc_, 5) + "lowerback 13.2 x0.1 3.4\n", 6, "expected a number, got 'x0.1'");
  Expect("nan.amc", FirstLines(amc_, 5) + "lowerback 13.2 nan 3.4\n", 6, "not a finite number: 'nan'");
  Expect("inf.amc", FirstLines(amc_, 5) + "lowerback 13.2 -inf 3.4\n", 6, "not a finite number");
  Expect("huge.amc", FirstLines(amc_, 5) + "lowerback 13.2 1e999 3.4\n", 6, "out of range");
}

TEST_F(AmcBadInput, FramesOutOfOrderAndUnknownBones) {
  std::string text = FirstLines(amc_, 33) + "3\n";
  Expect("order.amc", text, 34, "frames out of order: expected frame 2, got 3");
  Expect("bone.amc", FirstLines(amc_, 5) + "ltail 1 2 3\n", 6, "bone 'ltail' is not in skeleton");
  Expect("twice.amc", FirstLines(amc_, 6) + FirstLines(amc_, 6).substr(FirstLines(amc_, 5).size()), 7,
         "appears twice");
  Expect("nodof.amc", FirstLines(amc_, 5) + "lhipjoint 1\n", 6, "needs 0 values, got 1");
}

TEST_F(AmcBadInput, WrongFormatsAndEmptyFiles) {
  Expect("empty.amc", "", -1, "empty file");
  Expect("blank.amc", "\r\n  \n# only a comment\n", -1, "empty file");
  Expect("header_only.amc", ":FULLY-SPECIFIED\n:DEGREES\n", 2, "no frames");
  Expect("bvh.amc", "HIERARCHY\nROOT Hips\n{\n", 1, "not an AMC file");
  Expect("asf.amc", ":version 1.10\n", 1, "unknown AMC keyword ':version'");
  Expect("junk.amc", std::string("\x7f" "ELF\x02\x01\x01\0\0\0", 10), 1, "NUL byte");
  Expect("junk2.amc", "\xff\xfe\x80 \x01\x02\n", 1, "not an AMC file");
}

TEST_F(AmcBadInput, AmcOfAnotherSkeleton) {
  Joint root;
  root.name = "root";
  root.channels = {ChannelKind::kTx, ChannelKind::kTy, ChannelKind::kTz, ChannelKind::kRx, ChannelKind::kRy,
                   ChannelKind::kRz};
  root.rotation_order = {ChannelKind::kRz, ChannelKind::kRy, ChannelKind::kRx};
  const Skeleton tiny({root}, "tiny");
  const std::string path = Write("other.amc", FirstLines(amc_, 8));
  ExpectInputError([&] { ReadAmc(path, tiny); }, path, 6, "bone 'lowerback' is not in skeleton 'tiny'");
}

TEST_F(AmcBadInput, MissingFile) {
  const std::string path = (dir_ / "does_not_exist.amc").string();
  ExpectInputError([&] { ReadAmc(path, skeleton_); }, path, -1, "cannot open");
}

class AsfBadInput : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::TempDir("asf");
    asf_ = ReadText(DataPath("mocap/cmu/35.asf"));
  }
  void Expect(const std::string& name, const std::string& text, int64_t line, const std::string& fragment) {
    const std::string path = WriteFile(dir_ / name, text);
    ExpectInputError([&] { ReadAsf(path); }, path, line, fragment);
  }
  std::filesystem::path dir_;
  std::string asf_;
};

TEST_F(AsfBadInput, Truncated) {
  // 35.asf: bone 2 (lfemur) begins on line 25; cut after its dof line.
  Expect("cut_bone.asf", FirstLines(asf_, 31), 31, "file ends inside bone 'lfemur' (begun on line 25)");
  const size_t hierarchy = asf_.find(":hierarchy");
  Expect("no_hierarchy.asf", asf_.substr(0, hierarchy), 0, "no :hierarchy section");
  Expect("open_hierarchy.asf", asf_.substr(0, asf_.rfind("end")), 0, ":hierarchy has no 'end'");
}

TEST_F(AsfBadInput, GarbledValues) {
  std::string text = asf_;
  text.replace(text.find("length 7.41015"), 14, "length 7.4x015");
  Expect("garbled.asf", text, 29, "length: expected a number, got '7.4x015'");
  text = asf_;
  text.replace(text.find("direction 0.34202 -0.939693 0 "), 30, "direction 0.34202 nan 0       ");
  Expect("nan.asf", text, 28, "not a finite number: 'nan'");
  text = asf_;
  text.replace(text.find("axis 0 0 20  XYZ"), 16, "axis 0 0 20     ");
  Expect("axis.asf", text, 30, "axis needs 4 value(s), got 3");
  text = asf_;
  text.replace(text.find("dof rx ry rz"), 12, "dof rx ry rq");
  Expect("dof.asf", text, 31, "dof: unsupported channel 'rq'");
  text = asf_;
  text.replace(text.find("     length 7.41015"), 19, "     lenght 7.41015");
  Expect("keyword.asf", text, 29, "unknown bone entry 'lenght'");
  text = asf_;
  text.replace(text.find("lfemur ltibia"), 13, "lfemur ltibix");
  Expect("hierarchy.asf", text, 0, ":hierarchy names unknown bone 'ltibix'");
}

TEST_F(AsfBadInput, WrongFormatsAndEmptyFiles) {
  Expect("empty.asf", "", -1, "empty file");
  Expect("bvh.asf", "HIERARCHY\nROOT Hips\n{\n", 1, "not an ASF file");
  Expect("amc.asf", ":FULLY-SPECIFIED\n:DEGREES\n1\nroot 0 0 0 0 0 0\n", 1, "not an ASF file: unknown keyword ':FULLY-SPECIFIED'");
  Expect("late.asf", ":version 1.10\n:bones\n", 2, "unknown ASF keyword ':bones'");
  Expect("junk.asf", std::string("PK\x03\x04\0\0", 6), 1, "NUL byte");
  Expect("text.asf", "just some words\n", 1, "not an ASF file");
}

}  // namespace
}  // namespace hgpt
