// The size limits of core's readers (core/common/input_limits.h,
// docs/formats.md: Size limits): past each limit the reader refuses with an
// InputError naming the file, the place and the limit, and at the limit
// (where that is cheap to build) it still reads. Also the damaged-model
// cases that used to be undefined behaviour or went unchecked: huge or
// non-finite numeric settings, a sum of sequence lengths that overflowed an
// int, a model set of another version, a view grid too large for an int.
#include "core/common/input_limits.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <climits>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "core/common/error.h"
#include "core/geometry/view_sphere.h"
#include "core/gp/model_archive.h"
#include "core/gp/model_io.h"
#include "core/mocap/asf_amc.h"
#include "core/mocap/bvh.h"
#include "core/tracking/model_set_io.h"
#include "tests/test_data.h"

namespace hgpt {
namespace {

namespace fs = std::filesystem;

// Runs `f`, which must throw InputError whose message holds every fragment.
void ExpectRefused(const std::function<void()>& f, const std::vector<std::string>& fragments) {
  try {
    f();
    ADD_FAILURE() << "no InputError (expected \"" << fragments.front() << "\")";
  } catch (const InputError& e) {
    for (const std::string& frag : fragments) EXPECT_NE(std::string(e.what()).find(frag), std::string::npos) << e.what();
  }
}

// A file of `size` bytes that takes no space (a hole), so the size limits
// can be tested without writing gigabytes.
std::string SparseFile(const fs::path& path, int64_t size) {
  std::ofstream(path, std::ios::binary) << "x";
  fs::resize_file(path, static_cast<uintmax_t>(size));
  return path.string();
}

constexpr const char* kLimitsDoc = "(docs/formats.md: Size limits)";

TEST(InputLimits, OversizedTextAndModelFilesAreRefusedFromTheirSize) {
  const fs::path dir = testing::TempDir("big");
  const std::string asf = SparseFile(dir / "big.asf", kMaxTextInputBytes + 1);
  ExpectRefused([&] { ReadAsf(asf); },
                {asf + ": the file is 268435457 bytes", "the limit for a mocap text file", "268435456 bytes", kLimitsDoc});
  const std::string bvh = SparseFile(dir / "big.bvh", kMaxTextInputBytes + 1);
  ExpectRefused([&] { ReadBvh(bvh); }, {bvh + ": the file is 268435457 bytes"});
  const std::string model = SparseFile(dir / "big.hgpm", kMaxModelFileBytes + 1);
  ExpectRefused([&] { ModelArchive::Load(model); },
                {model + ": the file is 4294967297 bytes", "the limit for a model file is 4294967296 bytes"});
  // At the limit the size check passes (and the parser sees what is there).
  const std::string at_limit = SparseFile(dir / "at_limit.asf", kMaxTextInputBytes);
  ExpectRefused([&] { ReadAsf(at_limit); }, {at_limit + ":1: "});
}

// A skeleton with one channel (the root's x) and a bone without DOF: each
// AMC frame is two short lines, so a million frames is 16 MB.
constexpr const char* kNoDofAsf = R"(:version 1.10
:name nodof
:units
  length 0.45
  angle deg
:root
   order TX
   axis XYZ
   position 0 0 0
   orientation 0 0 0
:bonedata
  begin
     id 1
     name stub
     direction 1 0 0
     length 1
     axis 0 0 0 XYZ
  end
:hierarchy
  begin
    root stub
  end
)";

TEST(InputLimits, AnAmcOfMoreThanAMillionFramesIsRefusedAtTheFrameThatPassesIt) {
  const Skeleton skeleton = ParseAsf(kNoDofAsf, "nodof.asf");
  ASSERT_EQ(skeleton.NumChannels(), 1);
  std::string text;
  text.reserve(16 * (kMaxMotionFrames + 1));
  for (int64_t f = 1; f <= kMaxMotionFrames; ++f) text += std::to_string(f) + "\nroot 0\n";
  EXPECT_EQ(ParseAmc(text, "limit.amc", skeleton).NumFrames(), kMaxMotionFrames);
  text += std::to_string(kMaxMotionFrames + 1) + "\nroot 0\n";
  ExpectRefused([&] { ParseAmc(text, "over.amc", skeleton); },
                {"over.amc:2000001: frame 1000001: too many frames", "the limit for a motion is 1000000 frames",
                 kLimitsDoc});
  // The largest frame number would overflow the next one's.
  ExpectRefused([&] { ParseAmc("9223372036854775807\nroot 0\n", "max.amc", skeleton); },
                {"max.amc:1: frame number 9223372036854775807 is too large"});
}

// A BVH chain of `joints` joints with six channels each, announcing `frames`.
std::string BvhHeader(int joints, int64_t frames) {
  std::ostringstream s;
  s << "HIERARCHY\nROOT j0\n{\n OFFSET 0 0 0\n CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n";
  for (int j = 1; j < joints; ++j) {
    s << "JOINT j" << j << "\n{\n OFFSET 0 1 0\n CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n";
  }
  s << "End Site\n{\n OFFSET 0 1 0\n}\n";
  for (int j = 0; j < joints; ++j) s << "}\n";
  s << "MOTION\nFrames: " << frames << "\nFrame Time: 0.0333333\n";
  return s.str();
}

// The 1-based line of "Frames:" in a BVH text.
std::string FramesLine(const std::string& bvh) {
  const size_t at = bvh.find("Frames:");
  return std::to_string(1 + std::count(bvh.begin(), bvh.begin() + static_cast<std::ptrdiff_t>(at), '\n'));
}

TEST(InputLimits, ABvhAnnouncingTooManyFramesOrValuesIsRefusedAtItsFramesLine) {
  const std::string one = BvhHeader(1, kMaxMotionFrames + 1);
  ExpectRefused([&] { ParseBvh(one, "frames.bvh"); },
                {"frames.bvh:" + FramesLine(one) + ": Frames is 1000001", "the limit for a motion is 1000000 frames",
                 kLimitsDoc});
  // 20 joints of 6 channels: 900,000 frames are 108,000,000 values.
  const std::string many = BvhHeader(20, 900000);
  ExpectRefused([&] { ParseBvh(many, "values.bvh"); },
                {"values.bvh:" + FramesLine(many) + ": 900000 frames of 120 channels",
                 "the limit for a motion is 100000000 values"});
  // Under both limits the frame lines are counted as before.
  ExpectRefused([&] { ParseBvh(BvhHeader(1, 5), "short.bvh"); }, {"Frames says 5 but the file has 0 frame lines"});
}

ModelRecord TinyGpdmRecord() {
  MatX y(5, 2);
  y << 0, 1, 1, 0, 0, -1, -1, 0, 0, 1;
  GpdmOptions options;
  options.minimize.max_iterations = 3;
  return GpdmToRecord(TrainGpdm(y, options), "gpdm");
}

TEST(InputLimits, AModelBlockClaimingHugeDimensionsIsRefusedBeforeItIsRead) {
  ModelArchive a;
  ModelRecord r;
  r.name = "huge";
  r.type = "gpdm";
  ModelBlock b;
  b.name = "X";
  b.rows = uint64_t{1} << 40;  // with 0 columns: no elements, so the file is short
  b.cols = 0;
  r.blocks.push_back(b);
  a.Add(r);
  const std::string bytes = a.Serialize();
  ExpectRefused([&] { ModelArchive::Parse(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size(), "huge.hgm"); },
                {"huge.hgm:", "record 'huge' block 'X' is 1099511627776 x 0 at byte offset",
                 "the limit for a block's rows and columns is 2147483647 each", kLimitsDoc});
}

TEST(InputLimits, NumericSettingsMustBeFiniteAndIntegersInRange) {
  const ModelRecord good = TinyGpdmRecord();
  EXPECT_NO_THROW(GpdmFromRecord(good, "good.hgm"));
  for (const auto& [key, value, fragment] : std::vector<std::tuple<std::string, std::string, std::string>>{
           {"objective", "inf", "setting objective='inf' is not a finite number"},
           {"time_s", "nan", "setting time_s='nan' is not a finite number"},
           {"initial_objective", "-INFINITY", "is not a finite number"},
           {"iterations", "1e300", "setting iterations='1e300' is not an integer"},
           {"iterations", "99999999999", "setting iterations=99999999999 is outside [0, 2147483647]"},
           {"evaluations", "-1", "setting evaluations=-1 is outside [0, 2147483647]"},
           {"evaluations", "99999999999999999999999", "is not an integer"}}) {
    SCOPED_TRACE(key + "=" + value);
    ModelRecord r = good;
    r.SetSetting(key, value);
    ExpectRefused([&] { GpdmFromRecord(r, "bad.hgm"); }, {"bad.hgm", "record 'gpdm'", fragment});
  }
}

// A 'set' record with valid settings up to the ones a test damages.
ModelRecord SetRecord() {
  ModelRecord s;
  s.name = "set";
  s.type = "model_set";
  s.SetSetting("fps", "30");
  s.SetSetting("trials", "t");
  s.SetSetting("columns", "a");
  s.SetSetting("grid_theta_step_deg", "90");
  s.SetSetting("grid_theta_offset_deg", "0");
  s.SetSetting("grid_phi_step_deg", "10");
  s.SetSetting("grid_phi_min_deg", "0");
  s.SetSetting("grid_phi_max_deg", "0");
  s.SetSetting("num_views", "0");
  s.SetSetting("full_mean_step", "1");
  s.AddInts("sequence_lengths", {2});
  return s;
}

ModelArchive SetArchive(const ModelRecord& set, const std::string& version) {
  ModelArchive a;
  a.settings().push_back({"content", "hgptrack model set"});
  if (!version.empty()) a.settings().push_back({"model_set_version", version});
  a.Add(set);
  return a;
}

TEST(InputLimits, AModelSetOfAnotherVersionOrWithDamagedCountsIsRefused) {
  ExpectRefused([&] { ModelSetFromArchive(SetArchive(SetRecord(), "3"), "v3.hgpm"); },
                {"v3.hgpm: model set version '3' in the archive header; this build reads versions 1 to 2"});
  // Version 2 needs its motion count.
  ExpectRefused([&] { ModelSetFromArchive(SetArchive(SetRecord(), "2"), "v2.hgpm"); },
                {"v2.hgpm: the archive header has no num_motions"});
  ExpectRefused([&] { ModelSetFromArchive(SetArchive(SetRecord(), ""), "none.hgpm"); },
                {"none.hgpm: the archive header has no model_set_version"});
  // Version 1 passes that check and the loader goes on (to the next thing
  // this record lacks).
  ExpectRefused([&] { ModelSetFromArchive(SetArchive(SetRecord(), "1"), "v1.hgpm"); },
                {"v1.hgpm", "'channel_of_column'"});

  ModelRecord views = SetRecord();
  views.SetSetting("num_views", "99999999999");
  ExpectRefused([&] { ModelSetFromArchive(SetArchive(views, "1"), "views.hgpm"); },
                {"views.hgpm", "setting num_views=99999999999 is outside [0, 1048576]"});
  views.SetSetting("num_views", "4.5");
  ExpectRefused([&] { ModelSetFromArchive(SetArchive(views, "1"), "views.hgpm"); }, {"'4.5' is not an integer"});

  // Two lengths of INT_MAX: their sum used to overflow an int.
  ModelRecord lengths = SetRecord();
  lengths.blocks.clear();
  lengths.AddInts("sequence_lengths", {INT_MAX, INT_MAX});
  ExpectRefused([&] { ModelSetFromArchive(SetArchive(lengths, "1"), "lengths.hgpm"); },
                {"lengths.hgpm: record 'set' has 4294967294 training frames", "2147483647 rows"});

  ModelRecord grid = SetRecord();
  grid.SetSetting("grid_theta_step_deg", "1e-300");
  ExpectRefused([&] { ModelSetFromArchive(SetArchive(grid, "1"), "grid.hgpm"); }, {"grid.hgpm: bad view grid"});
}

TEST(InputLimits, AViewGridPastTheLimitFailsItsCheck) {
  ViewGridOptions o;
  o.phi_min_deg = o.phi_max_deg = 0.0;
  o.theta_step_deg = 360.0 / (1 << 20);  // exactly 2^20 views: allowed
  std::string error;
  EXPECT_TRUE(o.Check(&error)) << error;
  EXPECT_EQ(ViewGrid(o).Size(), 1 << 20);
  o.theta_step_deg = 360.0 / (1 << 21);
  EXPECT_FALSE(o.Check(&error));
  EXPECT_NE(error.find("the grid would have 2097152"), std::string::npos) << error;
  EXPECT_NE(error.find("the limit for a view grid is 1048576 views"), std::string::npos) << error;
  // A step so small that the count would not fit any integer.
  o.theta_step_deg = 360.0;
  o.phi_min_deg = -90.0;
  o.phi_max_deg = 90.0;
  o.phi_step_deg = 180.0 / 1e12;
  EXPECT_FALSE(o.Check(&error));
}


// Every regression seed of the fuzz corpus for these limits is refused with
// its intended message (docs/conventions.md: Tests; tests/fuzz/corpus/).
TEST(InputLimits, TheFuzzCorpusRegressionSeedsGiveTheirMessages) {
  const std::string corpus = std::string(HGPT_SOURCE_DIR) + "/tests/fuzz/corpus/";
  const auto model = [&](const std::string& name, const std::string& fragment) {
    SCOPED_TRACE(name);
    const std::string path = corpus + "model/" + name;
    ExpectRefused(
        [&] {
          const ModelArchive a = ModelArchive::Load(path);
          if (a.Find("set")) ModelSetFromArchive(a, path);
          for (const ModelRecord& r : a.records()) {
            if (r.type == kGpdmRecordType) GpdmFromRecord(r, path);
          }
        },
        {path, fragment});
  };
  model("regression_huge_block.hgm", "the limit for a block's rows and columns");
  model("regression_inf_setting.hgm", "setting objective='inf' is not a finite number");
  model("regression_huge_int_setting.hgm", "setting iterations='1e300' is not an integer");
  model("regression_model_set_v2.hgm", "no num_motions (a version-2 model set needs it)");
  model("regression_lengths_overflow.hgm", "4294967294 training frames");
  model("regression_num_views_huge.hgm", "setting num_views='1e300' is not an integer");
  model("regression_grid_too_large.hgm", "the limit for a view grid is 1048576 views");
  const std::string bvh = corpus + "bvh/";
  ExpectRefused([&] { ReadBvh(bvh + "regression_frames_limit.bvh"); }, {"Frames is 1000001", "1000000 frames"});
  ExpectRefused([&] { ReadBvh(bvh + "regression_values_limit.bvh"); }, {"900000 frames of 120 channels"});
}

}  // namespace
}  // namespace hgpt
