// Points given in a file as a detector and a frame source
// (vision/points_detector.h), alone and through the pipeline.
#include "vision/points_detector.h"

#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "core/common/error.h"
#include "tests/test_data.h"
#include "vision/io/points_io.h"
#include "vision/pipeline.h"

namespace hgpt::vision {
namespace {

// Frames `indices` with points of full double precision, some not visible.
ObservationSequence Sequence(const std::vector<uint64_t>& indices) {
  ObservationSequence s;
  s.fps = 25.0;
  s.image_width = 720;
  s.image_height = 576;
  std::mt19937_64 rng(20240611);
  std::uniform_real_distribution<double> u(0.0, 700.0), c(0.0, 1.0);
  for (const uint64_t i : indices) {
    FrameObservation o;
    o.frame_index = i;
    o.time_ns = static_cast<int64_t>(i) * 40'000'000 + 7;
    for (int j = 0; j < kNumTrackedPoints; ++j) {
      o.visible[j] = (i + j) % 5 != 2;
      if (!o.visible[j]) continue;
      o.points_px[j] = Vec2(u(rng), u(rng));
      o.confidence[j] = c(rng);
    }
    s.frames.push_back(o);
  }
  return s;
}

// Equal bit for bit.
void ExpectIdentical(const FrameObservation& a, const FrameObservation& b) {
  EXPECT_EQ(a.frame_index, b.frame_index);
  EXPECT_EQ(a.time_ns, b.time_ns);
  for (int j = 0; j < kNumTrackedPoints; ++j) {
    SCOPED_TRACE("point " + std::to_string(j));
    EXPECT_EQ(a.visible[j], b.visible[j]);
    EXPECT_EQ(std::memcmp(a.points_px[j].data(), b.points_px[j].data(), 2 * sizeof(double)), 0)
        << a.points_px[j].transpose() << " vs " << b.points_px[j].transpose();
    EXPECT_EQ(std::memcmp(&a.confidence[j], &b.confidence[j], sizeof(double)), 0);
  }
}

VideoFrame Frame(uint64_t index, int64_t time_ns, cv::Mat image = {}) {
  VideoFrame f;
  f.frame_index = index;
  f.time_ns = time_ns;
  f.image = std::move(image);
  return f;
}

// docs/formats.md: Frame ranges. A points file that starts at frame 100,
// with gaps: a range keeps its frame numbers and is placed within its span.
TEST(PointsFrameSource, ARangeOfAPointsFileKeepsItsFrameNumbers) {
  const ObservationSequence seq = Sequence({100, 101, 103, 104, 105, 110});
  const auto indices = [](FrameSource* s) {
    std::vector<uint64_t> out;
    while (auto f = s->Next()) out.push_back(f->frame_index);
    return out;
  };
  FrameRangeSource middle(std::make_unique<PointsFrameSource>(seq, "p.json"), 102, 105);
  EXPECT_EQ(middle.Info().first_frame, 102u);
  EXPECT_EQ(middle.Info().frame_count, 4);
  EXPECT_EQ(indices(&middle), (std::vector<uint64_t>{103, 104, 105}));
  FrameRangeSource head(std::make_unique<PointsFrameSource>(seq, "p.json"), 0, 101);
  EXPECT_EQ(head.Info().first_frame, 100u);
  EXPECT_EQ(head.Info().frame_count, 2);
  EXPECT_EQ(indices(&head), (std::vector<uint64_t>{100, 101}));
  FrameRangeSource tail(std::make_unique<PointsFrameSource>(seq, "p.json"), 106, 500);
  EXPECT_EQ(indices(&tail), (std::vector<uint64_t>{110}));
  EXPECT_EQ(tail.FramesShortOfCount(), 0);
  try {
    FrameRangeSource past(std::make_unique<PointsFrameSource>(seq, "p.json"), 111, 120);
    ADD_FAILURE() << "no error for a range past the last frame";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("p.json: the frame range starts at frame 111 but the stream has frames 100 "
                                         "to 110"),
              std::string::npos)
        << e.what();
  }
}

TEST(PointsFrameSource, OneImagelessFramePerPointsFrame) {
  const ObservationSequence seq = Sequence({0, 1, 2, 5, 6});
  PointsFrameSource source(seq, "walk.json");
  const FrameSourceInfo info = source.Info();
  EXPECT_EQ(info.fps, 25.0);
  EXPECT_EQ(info.frame_size, cv::Size(720, 576));
  EXPECT_EQ(info.first_frame, 0u);
  EXPECT_EQ(info.frame_count, 7);  // the span 0-6; the gap 3-4 gives no frame
  EXPECT_EQ(source.Description(), "walk.json");
  VideoFrame frame;
  frame.image = cv::Mat(2, 2, CV_8UC3);
  for (const FrameObservation& o : seq.frames) {
    ASSERT_EQ(source.Read(&frame), FrameStatus::kOk);
    EXPECT_EQ(frame.status, FrameStatus::kOk);
    EXPECT_EQ(frame.frame_index, o.frame_index);
    EXPECT_EQ(frame.time_ns, o.time_ns);
    EXPECT_TRUE(frame.image.empty());
  }
  EXPECT_EQ(source.Read(&frame), FrameStatus::kEndOfStream);
  EXPECT_EQ(frame.status, FrameStatus::kEndOfStream);
  EXPECT_EQ(source.Read(&frame), FrameStatus::kEndOfStream);
  EXPECT_EQ(source.Next(), std::nullopt);
  EXPECT_EQ(source.NumFramesRead(), 5u);
  EXPECT_EQ(source.NumDecodeFailures(), 0u);
  EXPECT_EQ(source.FramesShortOfCount(), 0);

  PointsFrameSource empty(ObservationSequence{});
  EXPECT_EQ(empty.Info().frame_count, 0);
  EXPECT_EQ(empty.Info().frame_size, cv::Size(0, 0));
  EXPECT_EQ(empty.Next(), std::nullopt);
}

TEST(PointsDetector, GivesEachFramesPointsAsGiven) {
  const ObservationSequence seq = Sequence({0, 1, 2, 3});
  PointsDetector detector(seq);
  EXPECT_EQ(detector.Name(), "points");
  EXPECT_TRUE(detector.IsWarmedUp());
  detector.LearnEmptyScene(cv::Mat(4, 4, CV_8UC3, cv::Scalar::all(1)));
  for (int pass = 0; pass < 2; ++pass) {  // Reset changes nothing
    for (const FrameObservation& o : seq.frames) {
      const Detection d = detector.Process(Frame(o.frame_index, o.time_ns));
      EXPECT_EQ(d.report.status, DetectionStatus::kGiven);
      ExpectIdentical(d.observation, o);
      EXPECT_TRUE(d.image.empty());
      EXPECT_EQ(d.report.num_blobs, 0);
      EXPECT_TRUE(d.report.peaks.empty());
    }
    detector.Reset();
  }
  // Frames come in any order: each is looked up on its own.
  ExpectIdentical(detector.Process(Frame(2, 0)).observation, seq.frames[2]);
  ExpectIdentical(detector.Process(Frame(0, 0)).observation, seq.frames[0]);
}

// A video paired with hand-made points: the video's frames pass their image
// on, and frames the file has no entry for see nobody.
TEST(PointsDetector, AFrameMissingInTheFileShowsNobody) {
  const auto dir = testing::TempDir("points");
  const std::string path = (dir / "sparse.json").string();
  WritePoints(Sequence({0, 1, 3, 4}), path);
  const ObservationSequence seq = ReadPoints(path);
  PointsDetector detector(seq, path);
  const cv::Mat image(48, 64, CV_8UC3, cv::Scalar(1, 2, 3));
  for (uint64_t i = 0; i < 6; ++i) {
    SCOPED_TRACE("frame " + std::to_string(i));
    const int64_t video_time = static_cast<int64_t>(i) * 33'333'333;
    const Detection d = detector.Process(Frame(i, video_time, image));
    EXPECT_EQ(d.image.data, image.data);
    if (i == 2 || i == 5) {
      EXPECT_EQ(d.report.status, DetectionStatus::kNoPerson);
      EXPECT_EQ(d.observation.frame_index, i);
      EXPECT_EQ(d.observation.time_ns, video_time);
      for (int j = 0; j < kNumTrackedPoints; ++j) {
        EXPECT_FALSE(d.observation.visible[j]);
        EXPECT_EQ(d.observation.points_px[j], Vec2::Zero());
        EXPECT_EQ(d.observation.confidence[j], 0.0);
      }
    } else {
      EXPECT_EQ(d.report.status, DetectionStatus::kGiven);
      ExpectIdentical(d.observation, seq.frames[i < 2 ? i : i - 1]);
    }
  }
  // The source keeps the gap: frames 0, 1, 3, 4.
  PointsFrameSource source(seq, path);
  std::vector<uint64_t> yielded;
  while (std::optional<VideoFrame> f = source.Next()) yielded.push_back(f->frame_index);
  EXPECT_EQ(yielded, (std::vector<uint64_t>{0, 1, 3, 4}));
}

TEST(PointsDetector, ADecodeFailureShowsNothing) {
  PointsDetector detector(Sequence({0, 1}));
  VideoFrame failed = Frame(1, 5);
  failed.status = FrameStatus::kDecodeFailed;
  const Detection d = detector.Process(failed);
  EXPECT_EQ(d.report.status, DetectionStatus::kDecodeFailure);
  EXPECT_EQ(d.observation.frame_index, 1u);
  EXPECT_EQ(d.observation.time_ns, 5);
  EXPECT_EQ(d.observation.NumVisibleExtremities(), 0);
  EXPECT_FALSE(d.observation.visible[kPelvisIndex]);
}

// Frame indices that do not increase: the file reader rejects them, and so
// do the detector and the source for a sequence built in memory.
TEST(PointsDetector, FrameIndicesThatDoNotIncreaseAreAnInputError) {
  const auto dir = testing::TempDir("points");
  const std::string path = (dir / "unordered.csv").string();
  std::string csv = FormatPointsCsv(Sequence({0, 1, 2}));
  const size_t row2 = csv.find("\n2,");
  ASSERT_NE(row2, std::string::npos);
  csv.replace(row2, 3, "\n1,");  // frames 0, 1, 1
  std::ofstream(path, std::ios::binary) << csv;
  try {
    ReadPoints(path);
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("must increase"), std::string::npos) << e.what();
  }

  for (const std::vector<uint64_t>& indices : {std::vector<uint64_t>{0, 2, 1}, std::vector<uint64_t>{3, 3}}) {
    const ObservationSequence bad = Sequence(indices);
    const auto expect_error = [](auto&& make) {
      try {
        make();
        ADD_FAILURE() << "no InputError";
      } catch (const InputError& e) {
        const std::string what = e.what();
        EXPECT_EQ(what.rfind("hand.json: frames[", 0), 0u) << what;
        EXPECT_NE(what.find("must increase"), std::string::npos) << what;
      }
    };
    expect_error([&] { PointsDetector d(bad, "hand.json"); });
    expect_error([&] { PointsFrameSource s(bad, "hand.json"); });
  }
}

// `track --points` through the pipeline: source -> detector -> sink gives
// the file's observations bit for bit, in order.
TEST(PointsDetector, ThroughThePipelineTheObservationsAreTheFilesBitForBit) {
  const auto dir = testing::TempDir("points");
  const std::string path = (dir / "walk.json").string();
  std::vector<uint64_t> indices;
  for (uint64_t i = 0; i < 200; ++i) {
    if (i % 17 != 9) indices.push_back(i);
  }
  WritePoints(Sequence(indices), path);
  const ObservationSequence seq = ReadPoints(path);
  PointsFrameSource source(seq, path);
  PointsDetector detector(seq, path);
  struct Sink {
    std::vector<Detection> seen;
    void Process(Detection d) { seen.push_back(std::move(d)); }
  } sink;
  PipelineOptions options;
  options.queue_capacity = 2;
  Pipeline pipeline(options);
  Detector& stage = detector;
  pipeline.AddSink(sink, pipeline.AddStage(stage, pipeline.AddSource(source)));
  const PipelineStats stats = pipeline.Run();
  EXPECT_EQ(stats.num_source_items, seq.frames.size());
  ASSERT_EQ(sink.seen.size(), seq.frames.size());
  for (size_t i = 0; i < seq.frames.size(); ++i) {
    SCOPED_TRACE("frame " + std::to_string(seq.frames[i].frame_index));
    EXPECT_EQ(sink.seen[i].report.status, DetectionStatus::kGiven);
    EXPECT_TRUE(sink.seen[i].image.empty());
    ExpectIdentical(sink.seen[i].observation, seq.frames[i]);
  }
}

}  // namespace
}  // namespace hgpt::vision
