// track --save-points (pipeline/points_sink.h): the file it writes reads back
// as the detections it received, in both layouts; and, through the built
// hgptrack, a run on saved points saves the same points and tracks the same.
#include "pipeline/points_sink.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/common/error.h"
#include "core/mocap/asf_amc.h"
#include "core/tracking/model_set_io.h"
#include "tests/test_data.h"
#include "vision/io/openpose_io.h"
#include "vision/io/points_io.h"

namespace hgpt::pipeline {
namespace {

namespace fs = std::filesystem;

TrackedFrame Frame(uint64_t index) {
  TrackedFrame f;
  FrameObservation& o = f.detection.observation;
  o.frame_index = index;
  o.time_ns = static_cast<int64_t>(index) * 33333333 + 7;
  for (int j = 0; j < kNumTrackedPoints; ++j) {
    o.visible[j] = (j + index) % 3 != 0;
    // Values with no short decimal form, to see the precision kept.
    o.points_px[j] = o.visible[j] ? Vec2(100.0 / 3.0 + j + index, 2.0 / 7.0 * (j + 1)) : Vec2::Zero();
    o.confidence[j] = o.visible[j] ? 1.0 / (j + 2) : 0.0;
  }
  return f;
}

std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(PointsSink, SavedPointsReadBackExactly) {
  const fs::path dir = testing::TempDir("sink");
  for (const char* name : {"saved.json", "sub/saved.CSV"}) {
    const std::string path = (dir / name).string();
    {
      PointsFileSink sink(path, 29.97, 320, 240);
      for (uint64_t f : {0, 1, 2, 4}) sink.Write(Frame(f));
      sink.Close();
    }
    const ObservationSequence read = vision::ReadPoints(path);
    EXPECT_EQ(read.fps, 29.97);
    EXPECT_EQ(read.image_width, 320);
    EXPECT_EQ(read.image_height, 240);
    ASSERT_EQ(read.frames.size(), 4u) << name;
    for (size_t i = 0; i < read.frames.size(); ++i) {
      const FrameObservation want = Frame(read.frames[i].frame_index).detection.observation;
      const uint64_t expected_frames[] = {0, 1, 2, 4};
      EXPECT_EQ(read.frames[i].frame_index, expected_frames[i]);
      EXPECT_EQ(read.frames[i].time_ns, want.time_ns);
      for (int j = 0; j < kNumTrackedPoints; ++j) {
        EXPECT_EQ(read.frames[i].visible[j], want.visible[j]);
        EXPECT_EQ(read.frames[i].confidence[j], want.confidence[j]) << name;
        if (want.visible[j]) {
          EXPECT_EQ(read.frames[i].points_px[j], want.points_px[j]) << name;
        }
      }
    }
  }
}

TEST(PointsSink, AnInterruptedRunKeepsItsFrames) {
  // Each frame is flushed: the CSV holds it before Close.
  const std::string path = (testing::TempDir("flush") / "p.csv").string();
  PointsFileSink sink(path, 30.0, 0, 0);
  sink.Write(Frame(0));
  sink.Write(Frame(1));
  EXPECT_EQ(vision::ParsePointsCsv(Slurp(path), path).frames.size(), 2u);
  sink.Close();
}

TEST(PointsSink, RefusesOtherExtensionsAndUnwritablePaths) {
  const fs::path dir = testing::TempDir("bad");
  EXPECT_THROW(PointsFileSink((dir / "p.txt").string(), 30.0, 0, 0), InputError);
  std::ofstream(dir / "file") << "x";
  EXPECT_THROW(PointsFileSink((dir / "file" / "p.json").string(), 30.0, 0, 0), InputError);
}

// A person walking to the right in OpenPose's layout, 20 frames.
std::vector<std::pair<uint64_t, std::vector<vision::OpenPosePerson>>> Walk() {
  std::vector<std::pair<uint64_t, std::vector<vision::OpenPosePerson>>> frames;
  for (uint64_t f = 0; f < 20; ++f) {
    vision::OpenPosePerson p;
    const double x = 100.0 + 3.0 * f;
    const double swing = 10.0 * std::sin(0.6 * f);
    auto set = [&](int k, double u, double v) { p.keypoints[k] = {Vec2(x + u, v), 0.875, true}; };
    set(vision::kBody25Nose, 4, 60);
    set(vision::kBody25Neck, 0, 75);
    set(vision::kBody25MidHip, 0, 135);
    set(vision::kBody25LElbow, swing * 0.5, 105);
    set(vision::kBody25LWrist, swing, 130);
    set(vision::kBody25RElbow, -swing * 0.5, 105);
    set(vision::kBody25RWrist, -swing, 130);
    set(vision::kBody25LBigToe, 2 * swing, 205);
    set(vision::kBody25RBigToe, -2 * swing, 205);
    frames.push_back({f, {p}});
  }
  return frames;
}

// A track CSV without its step_ms column (docs/formats.md: Track output CSV),
// the one value that differs between two equal runs.
std::string WithoutTimes(const std::string& csv) {
  std::istringstream in(csv);
  std::string line, out;
  while (std::getline(in, line)) {
    if (line.rfind('#', 0) == 0) {  // the "# hgptrack VERSION" line
      out += line + "\n";
      continue;
    }
    size_t start = 0;
    for (int c = 0; c < 7; ++c) start = line.find(',', start) + 1;
    out += line.substr(0, start) + line.substr(line.find(',', start)) + "\n";
  }
  return out;
}

int RunHgptrack(const std::string& args) { return std::system((std::string("\"") + HGPTRACK_EXE + "\" " + args + " > /dev/null").c_str()); }

TEST(PointsSink, TrackOnSavedPointsSavesTheSamePoints) {
  const fs::path dir = testing::TempDir("cli");
  const Skeleton skeleton = ReadAsf(testing::DataPath("mocap/cmu/35.asf"));
  const Motion train = ReadAmc(testing::DataPath("mocap/cmu/35_01.amc"), skeleton);
  ModelSetOptions mo;  // a small ring of views, short optimisations: only the points matter here
  mo.grid.theta_step_deg = 90.0;
  mo.grid.phi_min_deg = mo.grid.phi_max_deg = 0.0;
  mo.full_gpdm.minimize.max_iterations = 20;
  mo.view_gpdm.minimize.max_iterations = 10;
  mo.lift.num_restarts = 1;
  mo.lift.minimize.max_iterations = 10;
  const HierarchicalModelSet models = TrainModelSet({{"35_01", train}}, mo);
  const std::string model = (dir / "m.hgpm").string();
  SaveModelSet(models, model);
  const std::string openpose = (dir / "openpose").string();
  vision::WriteOpenPoseFolder(openpose, "walk", Walk());

  const std::string common = " --model \"" + model + "\" --view 90 0 -q ";
  const std::string first = (dir / "first.json").string();
  const std::string second = (dir / "second.json").string();
  ASSERT_EQ(RunHgptrack("track --points \"" + openpose + "\"" + common + "-o \"" + (dir / "a").string() +
                "\" --save-points \"" + first + "\""), 0);
  ASSERT_EQ(RunHgptrack("track --points \"" + first + "\"" + common + "-o \"" + (dir / "b").string() +
                "\" --save-points \"" + second + "\""), 0);

  // The saved detections are the mapped OpenPose points.
  vision::ForeignPointsOptions fo;
  fo.fps = models.fps;
  const ObservationSequence mapped = vision::ReadOpenPoseFolder(openpose, fo);
  const ObservationSequence saved = vision::ReadPoints(first);
  ASSERT_EQ(saved.frames.size(), mapped.frames.size());
  for (size_t f = 0; f < saved.frames.size(); ++f) {
    for (int j = 0; j < kNumTrackedPoints; ++j) {
      ASSERT_EQ(saved.frames[f].visible[j], mapped.frames[f].visible[j]);
      EXPECT_EQ(saved.frames[f].points_px[j], mapped.frames[f].points_px[j]);
      EXPECT_EQ(saved.frames[f].confidence[j], mapped.frames[f].confidence[j]);
    }
  }
  // Rerun on them: the same detections, byte for byte, and the same estimate.
  EXPECT_EQ(Slurp(second), Slurp(first));
  EXPECT_EQ(WithoutTimes(Slurp((dir / "b.csv").string())), WithoutTimes(Slurp((dir / "a.csv").string())));
}

}  // namespace
}  // namespace hgpt::pipeline
