#include "vision/pipeline.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <random>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "core/common/error.h"
#include "tests/test_data.h"
#include "tests/vision/synthetic_figure.h"
#include "vision/silhouette_detector.h"
#include "vision/video_source.h"

#include <opencv2/imgcodecs.hpp>

namespace hgpt::vision {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

struct Item {
  uint64_t frame_index = 0;
  int64_t time_ns = 0;
  int64_t value = 0;
};

// Emits frames 0 .. count-1.
class TestSource {
 public:
  explicit TestSource(uint64_t count) : count_(count) {}
  std::optional<Item> Next() {
    if (next_ >= count_) return std::nullopt;
    Item item{next_, static_cast<int64_t>(next_) * 33'333'333, static_cast<int64_t>(next_)};
    ++next_;
    return item;
  }
  void Finish() { finished = true; }
  uint64_t produced() const { return next_; }
  bool finished = false;

 private:
  uint64_t count_;
  uint64_t next_ = 0;
};

// A stage that waits a random time (simulated work), optionally throws on
// one frame, and adds `add` to the value.
class TestStage {
 public:
  TestStage(uint32_t seed, int max_delay_us, int64_t add) : rng_(seed), delay_(0, max_delay_us), add_(add) {}
  Item Process(Item item) {
    std::this_thread::sleep_for(std::chrono::microseconds(delay_(rng_)));
    if (throw_at && item.frame_index == *throw_at)
      throw std::runtime_error("stage failed on frame " + std::to_string(item.frame_index));
    item.value += add_;
    ++processed;
    return item;
  }
  void Finish() { finished = true; }
  std::optional<uint64_t> throw_at;
  int processed = 0;
  bool finished = false;

 private:
  std::mt19937 rng_;
  std::uniform_int_distribution<int> delay_;
  int64_t add_;
};

// A stage with another output type and no Finish().
struct ToString {
  std::string Process(const Item& item) { return std::to_string(item.frame_index) + ":" + std::to_string(item.value); }
};

class TestSink {
 public:
  explicit TestSink(int delay_us = 0) : delay_us_(delay_us) {}
  void Process(Item item) {
    if (delay_us_ > 0) std::this_thread::sleep_for(std::chrono::microseconds(delay_us_));
    received.push_back(item);
    count.fetch_add(1, std::memory_order_release);
    if (stop_after && received.size() == *stop_after) stop->store(true);
  }
  void Finish() { finished = true; }
  std::vector<Item> received;
  std::atomic<int> count{0};
  bool finished = false;
  std::optional<size_t> stop_after;
  std::atomic<bool>* stop = nullptr;

 private:
  int delay_us_;
};

TEST(Pipeline, EveryFrameOnceAndInOrderThroughFourStages) {
  constexpr uint64_t kFrames = 300;
  TestSource source(kFrames);
  TestStage a(1, 300, 10), b(2, 300, 100);
  TestSink sink(150);
  PipelineOptions options;
  options.queue_capacity = 2;
  Pipeline pipeline(options);
  auto p0 = pipeline.AddSource(source);
  auto p1 = pipeline.AddStage(a, p0);
  auto p2 = pipeline.AddStage(b, p1);
  pipeline.AddSink(sink, p2);
  const PipelineStats stats = pipeline.Run();
  ASSERT_EQ(sink.received.size(), kFrames);
  for (uint64_t i = 0; i < kFrames; ++i) {
    EXPECT_EQ(sink.received[i].frame_index, i);
    EXPECT_EQ(sink.received[i].time_ns, static_cast<int64_t>(i) * 33'333'333);
    EXPECT_EQ(sink.received[i].value, static_cast<int64_t>(i) + 110);
  }
  EXPECT_EQ(stats.num_source_items, kFrames);
  EXPECT_EQ(stats.num_sink_items, kFrames);
  EXPECT_EQ(stats.num_dropped, 0u);
  EXPECT_FALSE(stats.stop_requested);
  EXPECT_TRUE(source.finished && a.finished && b.finished && sink.finished);
}

TEST(Pipeline, StagesChangeTheItemType) {
  TestSource source(5);
  ToString to_string;
  struct Collect {
    std::vector<std::string> lines;
    void Process(std::string s) { lines.push_back(std::move(s)); }
  } collect;
  Pipeline pipeline(PipelineOptions{});
  pipeline.AddSink(collect, pipeline.AddStage(to_string, pipeline.AddSource(source)));
  pipeline.Run();
  EXPECT_EQ(collect.lines, (std::vector<std::string>{"0:0", "1:1", "2:2", "3:3", "4:4"}));
}

TEST(Pipeline, ExceptionInTheMiddleStageStopsTheRunAndIsRethrown) {
  TestSource source(10'000'000);
  TestStage a(3, 50, 1), b(4, 50, 1);
  b.throw_at = 40;
  TestSink sink;
  Pipeline pipeline(PipelineOptions{});
  pipeline.AddSink(sink, pipeline.AddStage(b, pipeline.AddStage(a, pipeline.AddSource(source))));
  const auto start = Clock::now();
  try {
    pipeline.Run();
    ADD_FAILURE() << "Run() did not rethrow";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "stage failed on frame 40");
  }
  EXPECT_LT(Clock::now() - start, 5s);
  // The source stopped soon after, nothing after frame 39 reached the sink,
  // and every Finish() ran (writers close their files).
  EXPECT_LT(source.produced(), 1000u);
  ASSERT_LE(sink.received.size(), 40u);
  for (size_t i = 0; i < sink.received.size(); ++i) EXPECT_EQ(sink.received[i].frame_index, i);
  EXPECT_TRUE(source.finished && a.finished && b.finished && sink.finished);
}

TEST(Pipeline, ExceptionInASourceOrFinishIsRethrown) {
  struct ThrowingSource {
    int n = 0;
    std::optional<Item> Next() {
      if (++n == 5) throw InputError("video.mp4", "broken");
      return Item{};
    }
  } source;
  TestSink sink;
  Pipeline pipeline(PipelineOptions{});
  pipeline.AddSink(sink, pipeline.AddSource(source));
  EXPECT_THROW(pipeline.Run(), InputError);
  EXPECT_TRUE(sink.finished);
  // The items read before the failure all reached the sink.
  EXPECT_EQ(sink.received.size(), 4u);

  struct ThrowingFinish {
    void Process(Item) {}
    void Finish() { throw std::runtime_error("cannot close the file"); }
  } writer;
  TestSource source2(3);
  Pipeline pipeline2(PipelineOptions{});
  pipeline2.AddSink(writer, pipeline2.AddSource(source2));
  EXPECT_THROW(pipeline2.Run(), std::runtime_error);
}

TEST(Pipeline, StopRequestEndsTheRunPromptlyAndRunsEveryFinish) {
  std::atomic<bool> stop{false};
  TestSource source(UINT64_MAX);
  TestStage a(5, 200, 0), b(6, 200, 0);
  TestSink sink;
  sink.stop_after = 50;
  sink.stop = &stop;
  Pipeline pipeline(PipelineOptions{});
  pipeline.AddSink(sink, pipeline.AddStage(b, pipeline.AddStage(a, pipeline.AddSource(source))));
  const auto start = Clock::now();
  const PipelineStats stats = pipeline.Run(&stop);
  EXPECT_LT(Clock::now() - start, 5s);
  EXPECT_TRUE(stats.stop_requested);
  EXPECT_TRUE(source.finished && a.finished && b.finished && sink.finished);
  // Offline: the frames already read were drained to the sink, in order.
  EXPECT_EQ(stats.num_sink_items, stats.num_source_items);
  EXPECT_GE(sink.received.size(), 50u);
  EXPECT_LE(sink.received.size(), 50u + 3 * 4 + 3);  // queued + in the stages' hands
  for (size_t i = 0; i < sink.received.size(); ++i) EXPECT_EQ(sink.received[i].frame_index, i);
}

TEST(Pipeline, StopRequestedBeforeRunReadsNothing) {
  std::atomic<bool> stop{true};
  TestSource source(100);
  TestSink sink;
  Pipeline pipeline(PipelineOptions{});
  pipeline.AddSink(sink, pipeline.AddSource(source));
  const PipelineStats stats = pipeline.Run(&stop);
  EXPECT_TRUE(stats.stop_requested);
  EXPECT_EQ(stats.num_source_items, 0u);
  EXPECT_TRUE(source.finished && sink.finished);
}

// A camera-like source producing as fast as it can; the sink is slow.
class FastSource {
 public:
  FastSource(uint64_t count, const std::atomic<int>* sink_count) : count_(count), sink_count_(sink_count) {}
  std::optional<Item> Next() {
    if (next_ == count_) {
      sink_count_at_end = sink_count_->load(std::memory_order_acquire);
      return std::nullopt;
    }
    std::this_thread::sleep_for(100us);  // frame interval of the "camera"
    return Item{next_++, 0, 0};
  }
  int sink_count_at_end = -1;

 private:
  uint64_t count_;
  uint64_t next_ = 0;
  const std::atomic<int>* sink_count_;
};

TEST(Pipeline, LiveModeDropsStaleFramesAndNeverBlocksTheSource) {
  constexpr uint64_t kFrames = 300;
  TestSink sink(2000);  // 2 ms per frame: 20 times slower than the source
  FastSource source(kFrames, &sink.count);
  TestStage pass(7, 0, 0);
  PipelineOptions options;
  options.mode = PipelineMode::kLive;
  options.queue_capacity = 2;
  Pipeline pipeline(options);
  pipeline.AddSink(sink, pipeline.AddStage(pass, pipeline.AddSource(source)));
  const PipelineStats stats = pipeline.Run();
  EXPECT_EQ(stats.num_source_items, kFrames);
  EXPECT_GT(stats.num_dropped, kFrames / 2);
  EXPECT_EQ(stats.num_sink_items + stats.num_dropped, kFrames);
  // The source finished while the sink had done a fraction of the frames:
  // it never waited for the sink.
  EXPECT_LT(source.sink_count_at_end, static_cast<int>(kFrames / 3));
  for (size_t i = 1; i < sink.received.size(); ++i)
    EXPECT_LT(sink.received[i - 1].frame_index, sink.received[i].frame_index);
  // The newest frame is never the one dropped.
  ASSERT_FALSE(sink.received.empty());
  EXPECT_EQ(sink.received.back().frame_index, kFrames - 1);
}

TEST(Pipeline, OfflineModeWithTheSameSlowSinkLosesNothing) {
  constexpr uint64_t kFrames = 60;
  TestSink sink(1000);
  FastSource source(kFrames, &sink.count);
  PipelineOptions options;
  options.queue_capacity = 2;
  Pipeline pipeline(options);
  pipeline.AddSink(sink, pipeline.AddSource(source));
  const PipelineStats stats = pipeline.Run();
  EXPECT_EQ(stats.num_dropped, 0u);
  ASSERT_EQ(sink.received.size(), kFrames);
  // Blocking hand-off: the source waited for the sink.
  EXPECT_GT(source.sink_count_at_end, static_cast<int>(kFrames) - 5);
}

TEST(Pipeline, MisuseIsALogicError) {
  TestSource source(1);
  TestStage a(8, 0, 0), b(9, 0, 0);
  TestSink sink;
  Pipeline pipeline(PipelineOptions{});
  auto p0 = pipeline.AddSource(source);
  EXPECT_THROW(pipeline.AddSource(source), std::logic_error);
  pipeline.AddStage(a, p0);
  EXPECT_THROW(pipeline.AddStage(b, p0), std::logic_error);  // a port feeds one stage
  EXPECT_THROW(pipeline.Run(), std::logic_error);             // no sink
  PipelinePort<Item> unconnected;
  EXPECT_THROW(pipeline.AddSink(sink, unconnected), std::logic_error);

  TestSource source2(3);
  TestSink sink2;
  Pipeline pipeline2(PipelineOptions{});
  auto q0 = pipeline2.AddSource(source2);
  pipeline2.AddStage(a, q0);  // its output feeds nothing
  EXPECT_THROW(pipeline2.Run(), std::logic_error);

  Pipeline pipeline3(PipelineOptions{});
  TestSource source3(3);
  pipeline3.AddSink(sink2, pipeline3.AddSource(source3));
  pipeline3.Run();
  EXPECT_THROW(pipeline3.Run(), std::logic_error);

  PipelineOptions bad;
  bad.queue_capacity = 0;
  std::string error;
  EXPECT_FALSE(bad.Check(&error));
  EXPECT_NE(error.find("queue_capacity"), std::string::npos);
  EXPECT_THROW(Pipeline{bad}, OptionsError);
}

TEST(Mailbox, HoldsTheLatestValueOnly) {
  Mailbox<int> box;
  EXPECT_EQ(box.Take(), std::nullopt);
  box.Put(1);
  box.Put(2);
  EXPECT_EQ(box.Take(), 2);
  EXPECT_EQ(box.Take(), std::nullopt);
  std::thread writer([&] {
    for (int i = 0; i < 10000; ++i) box.Put(i);
  });
  int last = -1;
  while (last != 9999) {
    if (auto v = box.Take()) {
      EXPECT_GT(*v, last);
      last = *v;
    }
  }
  writer.join();
}


// The vision stages plugged together: image folder -> detector -> sink.
TEST(Pipeline, FrameSourceAndDetectorAreStages) {
  const auto dir = hgpt::testing::TempDir("frames");
  const cv::Size size(320, 240);
  for (int i = 0; i < 12; ++i) {
    cv::Mat frame(size, CV_8UC3, cv::Scalar(120, 130, 140));
    if (i >= 6) {
      testing::StickPose pose;
      pose.hip = {100.0 + 10 * i, 125};
      pose.height = 200;
      pose.left_arm_deg = -80;
      pose.right_arm_deg = 80;
      testing::DrawStickFigure(frame, pose, cv::Scalar(20, 20, 60));
    }
    cv::imwrite((dir / cv::format("f%03d.png", i)).string(), frame);
  }
  ImageFolderSource source(dir.string());
  DetectorOptions options = testing::StickFigureOptions();
  options.warmup_frames = 5;
  SilhouetteDetector detector(options);
  struct Statuses {
    std::vector<std::pair<uint64_t, DetectionStatus>> seen;
    void Process(Detection d) { seen.emplace_back(d.observation.frame_index, d.report.status); }
  } sink;
  Pipeline pipeline(PipelineOptions{});
  pipeline.AddSink(sink, pipeline.AddStage(detector, pipeline.AddSource(source)));
  pipeline.Run();
  ASSERT_EQ(sink.seen.size(), 12u);
  for (uint64_t i = 0; i < 12; ++i) {
    EXPECT_EQ(sink.seen[i].first, i);
    const DetectionStatus expected =
        i < 5 ? DetectionStatus::kWarmingUp : (i < 6 ? DetectionStatus::kNoPerson : DetectionStatus::kOk);
    EXPECT_EQ(sink.seen[i].second, expected) << i;
  }
}

}  // namespace
}  // namespace hgpt::vision
