#include "vision/video_source.h"

#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "core/common/error.h"
#include "tests/test_data.h"

namespace hgpt::vision {
namespace {

const char* const kIntelVideo = "video/intel_one_by_one_person_detection.mp4";

void Write(const std::filesystem::path& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

// Expects an InputError whose message names `path` and contains `words`.
template <typename F>
void ExpectInputError(F&& open, const std::string& path, const std::string& words) {
  try {
    open();
    ADD_FAILURE() << "no InputError for " << path;
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path), std::string::npos) << what;
    EXPECT_NE(what.find(words), std::string::npos) << what;
  }
}

TEST(VideoFileSource, ReadsTheRealVideoToTheEnd) {
  HGPT_REQUIRE_DATA(kIntelVideo);
  const std::string path = testing::DataPath(kIntelVideo);
  VideoFileSource source(path);
  const FrameSourceInfo info = source.Info();
  EXPECT_DOUBLE_EQ(info.fps, 10.0);
  EXPECT_EQ(info.frame_size, cv::Size(768, 432));
  EXPECT_EQ(info.frame_count, 1394);  // ffprobe -count_frames (README.md)
  EXPECT_EQ(source.Description(), path);

  VideoFrame frame;
  uint64_t n = 0;
  while (source.Read(&frame) != FrameStatus::kEndOfStream) {
    ASSERT_EQ(frame.status, FrameStatus::kOk) << "frame " << n;
    ASSERT_EQ(frame.frame_index, n);
    // 10 fps: the container's timestamps are multiples of 100 ms.
    ASSERT_EQ(frame.time_ns, static_cast<int64_t>(n) * 100'000'000) << "frame " << n;
    ASSERT_EQ(frame.image.type(), CV_8UC3);
    ASSERT_EQ(frame.image.size(), cv::Size(768, 432));
    ++n;
  }
  EXPECT_EQ(n, 1394u);
  EXPECT_EQ(source.NumFramesRead(), 1394u);
  EXPECT_EQ(source.NumDecodeFailures(), 0u);
  EXPECT_EQ(source.FramesShortOfCount(), 0);
  EXPECT_TRUE(frame.image.empty());
  // End of stream stays end of stream.
  EXPECT_EQ(source.Read(&frame), FrameStatus::kEndOfStream);
  EXPECT_EQ(source.Next(), std::nullopt);
}

TEST(VideoFileSource, BadFilesAreInputErrorsNamingThePath) {
  HGPT_REQUIRE_DATA(kIntelVideo);
  const auto dir = testing::TempDir("bad_videos");
  const std::string missing = (dir / "missing.mp4").string();
  ExpectInputError([&] { VideoFileSource s(missing); }, missing, "no such");
  const std::string empty = (dir / "empty.mp4").string();
  Write(empty, "");
  ExpectInputError([&] { VideoFileSource s(empty); }, empty, "empty");
  const std::string text = (dir / "notes.mp4").string();
  Write(text, "these are notes, not a video\n");
  ExpectInputError([&] { VideoFileSource s(text); }, text, "cannot open as a video");
  ExpectInputError([&] { VideoFileSource s(dir.string()); }, dir.string(), "folder");
  VideoFileSourceOptions bad;
  bad.timestamp_gap_frames = 0.5;
  EXPECT_THROW(VideoFileSource(testing::DataPath(kIntelVideo), bad), OptionsError);
}

// A 20-frame MJPEG file whose frame `broken` has its JPEG data overwritten.
std::string WriteBrokenMjpeg(const std::filesystem::path& dir, int broken) {
  const std::string path = (dir / "broken.avi").string();
  cv::VideoWriter writer(path, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 10.0, cv::Size(64, 48));
  if (!writer.isOpened()) throw std::runtime_error("cannot write " + path);
  for (int i = 0; i < 20; ++i) {
    cv::Mat m(48, 64, CV_8UC3, cv::Scalar(10 * i, 100, 200 - 10 * i));
    cv::circle(m, {3 * i, 24}, 5, cv::Scalar::all(255), cv::FILLED);
    writer.write(m);
  }
  writer.release();
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  std::string bytes = ss.str();
  in.close();
  const std::string soi("\xFF\xD8\xFF", 3);
  size_t pos = 0;
  for (int n = 0; n <= broken; ++n) {
    pos = bytes.find(soi, n == 0 ? 0 : pos + 3);
    if (pos == std::string::npos) throw std::runtime_error("JPEG frame not found");
  }
  for (size_t k = 0; k < 300 && pos + k < bytes.size(); ++k) bytes[pos + k] = static_cast<char>(k * 37);
  Write(path, bytes);
  return path;
}

TEST(VideoFileSource, ABrokenFrameMidStreamIsReportedNotSkipped) {
  const auto dir = testing::TempDir("broken");
  VideoFileSource source(WriteBrokenMjpeg(dir, 10));
  std::vector<VideoFrame> frames;
  while (auto f = source.Next()) frames.push_back(std::move(*f));
  ASSERT_EQ(frames.size(), 20u);
  for (uint64_t i = 0; i < 20; ++i) {
    EXPECT_EQ(frames[i].frame_index, i);
    EXPECT_EQ(frames[i].time_ns, static_cast<int64_t>(i) * 100'000'000);
    EXPECT_EQ(frames[i].status, i == 10 ? FrameStatus::kDecodeFailed : FrameStatus::kOk) << i;
    EXPECT_EQ(frames[i].image.empty(), i == 10);
  }
  EXPECT_EQ(source.NumDecodeFailures(), 1u);
  EXPECT_EQ(source.NumFramesRead(), 19u);
}

TEST(VideoFileSource, ABrokenLastFrameShowsAsFramesShortOfCount) {
  const auto dir = testing::TempDir("broken_last");
  VideoFileSource source(WriteBrokenMjpeg(dir, 19));
  uint64_t n = 0;
  while (source.Next()) ++n;
  EXPECT_EQ(n, 19u);
  EXPECT_EQ(source.FramesShortOfCount(), 1);
}

// The reference for a range is the same file read whole: the frames inside
// it must come out identical, with the stream's own numbers and times.
TEST(FrameRangeSource, GivesTheRangeWithTheStreamsOwnNumbersTimesAndImages) {
  const auto dir = testing::TempDir("range");
  const std::string path = WriteBrokenMjpeg(dir, 10);
  std::vector<VideoFrame> whole;
  VideoFileSource all(path);
  while (auto f = all.Next()) whole.push_back(std::move(*f));
  ASSERT_EQ(whole.size(), 20u);

  FrameRangeSource range(std::make_unique<VideoFileSource>(path), 8, 12);
  EXPECT_EQ(range.Info().frame_count, 5);
  EXPECT_EQ(range.Info().first_frame, 8u);
  EXPECT_EQ(range.Info().frame_size, cv::Size(64, 48));
  EXPECT_EQ(range.Description(), path);
  std::vector<VideoFrame> got;
  while (auto f = range.Next()) got.push_back(std::move(*f));
  ASSERT_EQ(got.size(), 5u);
  for (size_t k = 0; k < got.size(); ++k) {
    const VideoFrame& ref = whole[8 + k];
    EXPECT_EQ(got[k].frame_index, ref.frame_index);
    EXPECT_EQ(got[k].time_ns, ref.time_ns);
    EXPECT_EQ(got[k].status, ref.status);
    ASSERT_EQ(got[k].image.empty(), ref.image.empty());
    if (!ref.image.empty()) {
      EXPECT_EQ(cv::norm(got[k].image, ref.image, cv::NORM_INF), 0.0) << k;
    }
  }
  EXPECT_EQ(range.NumFramesRead(), 4u);  // frame 10 failed to decode, and is passed on as such
  EXPECT_EQ(range.NumDecodeFailures(), 1u);
  VideoFrame frame;
  EXPECT_EQ(range.Read(&frame), FrameStatus::kEndOfStream);
  EXPECT_EQ(range.FramesShortOfCount(), 0);
}

TEST(FrameRangeSource, ARangePastTheEndIsClampedAndAStartPastItIsAnError) {
  const auto dir = testing::TempDir("range_end");
  const std::string path = WriteBrokenMjpeg(dir, 5);
  FrameRangeSource tail(std::make_unique<VideoFileSource>(path), 15, 100);
  EXPECT_EQ(tail.Info().frame_count, 5);
  std::vector<uint64_t> indices;
  while (auto f = tail.Next()) indices.push_back(f->frame_index);
  EXPECT_EQ(indices, (std::vector<uint64_t>{15, 16, 17, 18, 19}));
  EXPECT_EQ(tail.FramesShortOfCount(), 0);

  ExpectInputError([&] { FrameRangeSource r(std::make_unique<VideoFileSource>(path), 20, 30); }, path,
                   "starts at frame 20 but the stream has 20 frames");
  EXPECT_THROW(FrameRangeSource(std::make_unique<VideoFileSource>(path), 6, 5), std::invalid_argument);
  EXPECT_THROW(FrameRangeSource(nullptr, 0, 5), std::invalid_argument);
}

TEST(FrameRangeSource, AFileThatEndsEarlyInsideTheRangeShowsItsShortfall) {
  const auto dir = testing::TempDir("range_short");
  const std::string path = WriteBrokenMjpeg(dir, 19);  // the last frame is lost: the file looks one short
  FrameRangeSource inside(std::make_unique<VideoFileSource>(path), 10, 30);
  uint64_t n = 0;
  while (inside.Next()) ++n;
  EXPECT_EQ(n, 9u);  // 10 to 18
  EXPECT_EQ(inside.FramesShortOfCount(), 1);
  // A range that ends before the damage never reaches it.
  FrameRangeSource before(std::make_unique<VideoFileSource>(path), 2, 6);
  n = 0;
  while (before.Next()) ++n;
  EXPECT_EQ(n, 5u);
  EXPECT_EQ(before.FramesShortOfCount(), 0);
}

TEST(ImageFolderSource, OrdersFramesByName) {
  const auto dir = testing::TempDir("images");
  // Written out of order; the value of each image is its rank by name.
  const std::vector<std::pair<std::string, int>> files = {
      {"frame_0010.png", 3}, {"frame_0002.png", 1}, {"frame_0001.jpg", 0}, {"frame_0003.PNG", 2}};
  for (const auto& [name, rank] : files) {
    cv::imwrite((dir / name).string(), cv::Mat(6, 8, CV_8UC1, cv::Scalar(40 * (rank + 1))));
  }
  Write(dir / "notes.txt", "not an image");
  ImageFolderSourceOptions options;
  options.fps = 25.0;
  ImageFolderSource source(dir.string(), options);
  ASSERT_EQ(source.Files().size(), 4u);
  EXPECT_EQ(source.Info().frame_count, 4);
  EXPECT_EQ(source.Info().frame_size, cv::Size(8, 6));
  EXPECT_DOUBLE_EQ(source.Info().fps, 25.0);
  VideoFrame frame;
  for (int i = 0; i < 4; ++i) {
    ASSERT_EQ(source.Read(&frame), FrameStatus::kOk);
    EXPECT_EQ(frame.frame_index, static_cast<uint64_t>(i));
    EXPECT_EQ(frame.time_ns, 40'000'000LL * i);
    ASSERT_EQ(frame.image.type(), CV_8UC3);  // grey converted to BGR
    EXPECT_NEAR(frame.image.at<cv::Vec3b>(0, 0)[0], 40 * (i + 1), 2) << source.Files()[i];
  }
  EXPECT_EQ(source.Read(&frame), FrameStatus::kEndOfStream);
  EXPECT_EQ(source.Read(&frame), FrameStatus::kEndOfStream);
}

TEST(ImageFolderSource, AnUnreadableImageIsADecodeFailure) {
  const auto dir = testing::TempDir("images_broken");
  cv::imwrite((dir / "a.png").string(), cv::Mat(4, 4, CV_8UC3, cv::Scalar::all(1)));
  Write(dir / "b.png", "not a png");
  cv::imwrite((dir / "c.png").string(), cv::Mat(4, 4, CV_16UC1, cv::Scalar(65535)));
  ImageFolderSource source(dir.string());
  VideoFrame frame;
  EXPECT_EQ(source.Read(&frame), FrameStatus::kOk);
  EXPECT_EQ(source.Read(&frame), FrameStatus::kDecodeFailed);
  EXPECT_EQ(frame.frame_index, 1u);
  EXPECT_TRUE(frame.image.empty());
  EXPECT_EQ(source.Read(&frame), FrameStatus::kOk);
  EXPECT_EQ(frame.image.type(), CV_8UC3);
  EXPECT_EQ(source.NumDecodeFailures(), 1u);
  EXPECT_EQ(source.NumFramesRead(), 2u);
}

TEST(ImageFolderSource, MissingOrEmptyFolderIsAnInputError) {
  const auto dir = testing::TempDir("images_empty");
  ExpectInputError([&] { ImageFolderSource s(dir.string()); }, dir.string(), "no image file");
  Write(dir / "readme.txt", "text");
  ExpectInputError([&] { ImageFolderSource s(dir.string()); }, dir.string(), "no image file");
  const std::string missing = (dir / "nope").string();
  ExpectInputError([&] { ImageFolderSource s(missing); }, missing, "no such");
  const std::string file = (dir / "readme.txt").string();
  ExpectInputError([&] { ImageFolderSource s(file); }, file, "not a folder");
}

TEST(OpenFrameSource, ChoosesTheKindFromTheSpec) {
  HGPT_REQUIRE_DATA(kIntelVideo);
  const auto dir = testing::TempDir("open");
  cv::imwrite((dir / "0.png").string(), cv::Mat(4, 4, CV_8UC3, cv::Scalar::all(1)));
  EXPECT_NE(dynamic_cast<ImageFolderSource*>(OpenFrameSource(dir.string()).get()), nullptr);
  EXPECT_NE(dynamic_cast<VideoFileSource*>(OpenFrameSource(testing::DataPath(kIntelVideo)).get()), nullptr);
  ExpectInputError([] { OpenFrameSource("camera:front"); }, "camera:front", "camera:<index>");
  ExpectInputError([] { CameraSource c(-1); }, "camera -1", "index");
}

TEST(ToBgr8, ConvertsDepthsAndChannels) {
  EXPECT_THROW(ToBgr8(cv::Mat()), std::invalid_argument);
  EXPECT_THROW(ToBgr8(cv::Mat(2, 2, CV_8UC2)), std::invalid_argument);
  const cv::Mat f = ToBgr8(cv::Mat(2, 2, CV_32FC1, cv::Scalar(0.5)));
  EXPECT_EQ(f.type(), CV_8UC3);
  EXPECT_EQ(f.at<cv::Vec3b>(1, 1), cv::Vec3b(128, 128, 128));
  const cv::Mat b = ToBgr8(cv::Mat(2, 2, CV_8UC4, cv::Scalar(1, 2, 3, 4)));
  EXPECT_EQ(b.at<cv::Vec3b>(0, 0), cv::Vec3b(1, 2, 3));
  EXPECT_EQ(ToBgr8(cv::Mat(1, 1, CV_16UC3, cv::Scalar::all(65535))).at<cv::Vec3b>(0, 0), cv::Vec3b(255, 255, 255));
}

}  // namespace
}  // namespace hgpt::vision
