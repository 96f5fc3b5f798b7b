// Faults from outside the program during a run (docs/formats.md: Streaming and crashes):
// a camera that stops delivering (a source that blocks, then fails, or
// ends) must give the caller a clear error or a clean end, with every sink
// written for the frames that came and closed once; a model file replaced
// or truncated on disk while a run is under way must not change the run,
// since the models are in memory (docs/architecture.md: The frame path).
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "core/common/error.h"
#include "core/eval/synthetic.h"
#include "core/mocap/asf_amc.h"
#include "core/mocap/features.h"
#include "core/tracking/model_set_io.h"
#include "pipeline/video_pipeline.h"
#include "tests/test_data.h"
#include "vision/points_detector.h"

namespace hgpt::pipeline {
namespace {

namespace fs = std::filesystem;

constexpr int kClipFrames = 40;

struct Fixture {
  HierarchicalModelSet models;
  std::string model_path;
  ObservationSequence points;  // 35_02 seen from the back, weak perspective
};

// Tiny models of 35_01 (a ring of 4 views), saved and loaded back as `track`
// does, and the 2-D points of 35_02.
const Fixture& TheFixture() {
  static const Fixture fixture = [] {
    Fixture f;
    const std::string cmu = std::string(HGPT_SOURCE_DIR) + "/assets/mocap/cmu/";
    const Skeleton skeleton = ReadAsf(cmu + "35.asf");
    const Motion train = Subsample(ReadAmc(cmu + "35_01.amc", skeleton), 30.0);
    ModelSetOptions mo;
    mo.grid.theta_step_deg = 90.0;
    mo.grid.phi_min_deg = mo.grid.phi_max_deg = 0.0;
    mo.full_gpdm.minimize.max_iterations = 40;
    mo.view_gpdm.minimize.max_iterations = 20;
    mo.lift.num_restarts = 1;
    mo.lift.minimize.max_iterations = 30;
    const fs::path dir = fs::temp_directory_path() / "hgpt_tests" / ("fault." + std::to_string(getpid()));
    fs::create_directories(dir);
    f.model_path = (dir / "models.hgpm").string();
    SaveModelSet(TrainModelSet({{"35_01", train}}, mo), f.model_path);
    f.models = LoadModelSet(f.model_path);
    const Motion test = Subsample(ReadAmc(cmu + "35_02.amc", skeleton), 30.0);
    SyntheticOptions so;
    so.view = {180.0, 0.0};
    f.points = MakeSyntheticClip(test, 0, kClipFrames, so).observations;
    return f;
  }();
  return fixture;
}

VideoTrackOptions Options() {
  VideoTrackOptions o;
  o.tracker.num_particles = 100;
  o.tracker.seed = 3;
  o.tracker.initial_view = {180.0, 0.0};
  o.tracker.max_threads = 2;
  return o;
}

// Records what the write stage hands it.
class RecordingSink : public FrameSink {
 public:
  void Write(const TrackedFrame& frame) override { indices.push_back(frame.estimate.frame_index); }
  void Close() override { ++closes; }
  std::vector<uint64_t> indices;
  int closes = 0;
};

// The frames of a points sequence; after `deliver` of them it stalls for
// `stall` (a camera that stops sending), then throws or ends the stream.
class StallingSource : public vision::FrameSource {
 public:
  enum class Then { kThrow, kEnd };
  StallingSource(const ObservationSequence& points, int deliver, std::chrono::milliseconds stall, Then then)
      : inner_(points, "camera 7"), deliver_(deliver), stall_(stall), then_(then) {}
  vision::FrameStatus Read(vision::VideoFrame* frame) override {
    if (delivered_ == deliver_) {
      std::this_thread::sleep_for(stall_);  // blocked inside the driver
      stalled_ = true;
      if (then_ == Then::kThrow) throw InputError(Description(), "no frame for 300 ms: the camera stopped delivering");
      frame->image.release();
      frame->status = vision::FrameStatus::kEndOfStream;
      return vision::FrameStatus::kEndOfStream;
    }
    ++delivered_;
    return Count(inner_.Read(frame));
  }
  vision::FrameSourceInfo Info() const override { return inner_.Info(); }
  std::string Description() const override { return inner_.Description(); }
  bool stalled() const { return stalled_.load(); }

 private:
  vision::PointsFrameSource inner_;
  int deliver_;
  std::chrono::milliseconds stall_;
  Then then_;
  int delivered_ = 0;
  std::atomic<bool> stalled_{false};
};

TEST(Faults, ACameraThatBlocksThenFailsGivesItsErrorWithEverySinkClosed) {
  const Fixture& f = TheFixture();
  constexpr int kDeliver = 25;
  StallingSource source(f.points, kDeliver, std::chrono::milliseconds(300), StallingSource::Then::kThrow);
  vision::PointsDetector detector(f.points, "camera 7");
  RecordingSink a, b;
  VideoTrackResult result;
  const auto t0 = std::chrono::steady_clock::now();
  try {
    RunVideoTrackingInto(source, &detector, f.models, Options(), {&a, &b}, &result);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "camera 7: no frame for 300 ms: the camera stopped delivering");
  }
  EXPECT_TRUE(source.stalled());
  EXPECT_GE(std::chrono::steady_clock::now() - t0, std::chrono::milliseconds(300));
  // Every frame delivered before the stall reached both sinks, in order,
  // and each sink was closed exactly once.
  for (const RecordingSink* sink : {&a, &b}) {
    ASSERT_EQ(sink->indices.size(), static_cast<size_t>(kDeliver));
    for (int i = 0; i < kDeliver; ++i) EXPECT_EQ(sink->indices[i], f.points.frames[i].frame_index);
    EXPECT_EQ(sink->closes, 1);
  }
  EXPECT_EQ(result.frames.size(), static_cast<size_t>(kDeliver));
}

TEST(Faults, ACameraThatBlocksThenEndsFinishesCleanlyWithEverySinkClosed) {
  const Fixture& f = TheFixture();
  constexpr int kDeliver = 10;
  StallingSource source(f.points, kDeliver, std::chrono::milliseconds(300), StallingSource::Then::kEnd);
  vision::PointsDetector detector(f.points, "camera 7");
  RecordingSink sink;
  VideoTrackResult result;
  RunVideoTrackingInto(source, &detector, f.models, Options(), {&sink}, &result);
  EXPECT_TRUE(source.stalled());
  EXPECT_EQ(sink.indices.size(), static_cast<size_t>(kDeliver));
  EXPECT_EQ(sink.closes, 1);
  EXPECT_EQ(result.frames_written, kDeliver);
}

// Calls `hook` once, on the source's thread, after `after` frames.
class HookedSource : public vision::FrameSource {
 public:
  HookedSource(const ObservationSequence& points, int after, std::function<void()> hook)
      : inner_(points, "points"), after_(after), hook_(std::move(hook)) {}
  vision::FrameStatus Read(vision::VideoFrame* frame) override {
    if (read_++ == after_) hook_();
    return Count(inner_.Read(frame));
  }
  vision::FrameSourceInfo Info() const override { return inner_.Info(); }
  std::string Description() const override { return inner_.Description(); }

 private:
  vision::PointsFrameSource inner_;
  int after_;
  std::function<void()> hook_;
  int read_ = 0;
};

TEST(Faults, AModelFileReplacedDuringARunDoesNotChangeIt) {
  const Fixture& f = TheFixture();
  const fs::path dir = testing::TempDir("replaced");
  const fs::path path = dir / "models.hgpm";
  fs::copy_file(f.model_path, path);
  const HierarchicalModelSet models = LoadModelSet(path.string());

  const auto run = [&](const std::function<void()>& hook) {
    HookedSource source(f.points, kClipFrames / 2, hook);
    vision::PointsDetector detector(f.points);
    VideoTrackResult r;
    RunVideoTrackingInto(source, &detector, models, Options(), {}, &r);
    return r;
  };
  const VideoTrackResult reference = run([] {});
  int hooks = 0;
  const VideoTrackResult replaced = run([&] {
    ++hooks;
    // Truncated to half, then replaced by other bytes under the same name.
    fs::resize_file(path, fs::file_size(path) / 2);
    std::ofstream(path, std::ios::binary | std::ios::trunc) << "not a model any more";
  });
  EXPECT_EQ(hooks, 1);
  EXPECT_THROW(LoadModelSet(path.string()), InputError);  // the file on disk is gone indeed
  ASSERT_EQ(replaced.frames.size(), reference.frames.size());
  ASSERT_EQ(reference.frames.size(), static_cast<size_t>(kClipFrames));
  int started = 0;
  for (size_t i = 0; i < reference.frames.size(); ++i) {
    SCOPED_TRACE("frame " + std::to_string(i));
    EXPECT_EQ(replaced.frames[i].estimate.started, reference.frames[i].estimate.started);
    EXPECT_EQ(replaced.frames[i].estimate.y_all, reference.frames[i].estimate.y_all);
    EXPECT_EQ(replaced.frames[i].estimate.view.theta_deg, reference.frames[i].estimate.view.theta_deg);
    started += reference.frames[i].estimate.started ? 1 : 0;
  }
  EXPECT_GT(started, kClipFrames / 2);  // the comparison is not on waiting frames only
}

}  // namespace
}  // namespace hgpt::pipeline
