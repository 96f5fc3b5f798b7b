// The size limits of vision's readers (core/common/input_limits.h,
// docs/formats.md: Size limits): frames too large for the pipeline (stated
// by a video when it opens, or an image of a folder) and points files too
// long, each refused with an InputError naming the file, the place and the
// limit.
#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "core/common/error.h"
#include "core/common/input_limits.h"
#include "tests/test_data.h"
#include "vision/io/points_io.h"
#include "vision/video_source.h"

namespace hgpt::vision {
namespace {

namespace fs = std::filesystem;

void ExpectRefused(const std::function<void()>& f, const std::vector<std::string>& fragments) {
  try {
    f();
    ADD_FAILURE() << "no InputError (expected \"" << fragments.front() << "\")";
  } catch (const InputError& e) {
    for (const std::string& frag : fragments) EXPECT_NE(std::string(e.what()).find(frag), std::string::npos) << e.what();
  }
}

TEST(InputLimits, FrameSizesPastEitherLimitAreRefused) {
  EXPECT_NO_THROW(CheckFrameSize(16384, 8192, "v.mp4", "frame 3"));  // 2^27 px: at both limits
  ExpectRefused([] { CheckFrameSize(16385, 8, "v.mp4", "frame 3"); },
                {"v.mp4: frame 3 is 16385 x 8 px", "the limit for each side of a frame is 16384 px",
                 "(docs/formats.md: Size limits)"});
  ExpectRefused([] { CheckFrameSize(12000, 12000, "v.mp4", "frame 3"); },
                {"v.mp4: frame 3 is 12000 x 12000 px", "the limit for a frame is 134217728 px in all"});
  ExpectRefused([] { CheckFrameSize(std::nan(""), 10, "v.mp4", "the stream's stated frame size"); },
                {"v.mp4: the stream's stated frame size is nan x 10 px"});
  ExpectRefused([] { CheckFrameSize(1e300, 1e300, "v.mp4", "frame 0"); }, {"each side"});
}

TEST(InputLimits, AVideoStatingAFrameTooWideIsRefusedWhenOpened) {
  const fs::path dir = testing::TempDir("wide");
  // 16400 x 8: past the side limit, yet tiny (MJPG allows 65535 a side).
  const std::string path = (dir / "wide.avi").string();
  {
    cv::VideoWriter writer(path, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 30.0, cv::Size(16400, 8));
    ASSERT_TRUE(writer.isOpened());
    for (int i = 0; i < 3; ++i) writer.write(cv::Mat(8, 16400, CV_8UC3, cv::Scalar(40, 80, 120)));
  }
  ExpectRefused([&] { VideoFileSource source(path); },
                {path + ": the stream's stated frame size is 16400 x 8 px", "16384 px"});
  // The same width at the limit opens and reads.
  const std::string ok_path = (dir / "ok.avi").string();
  {
    cv::VideoWriter writer(ok_path, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 30.0, cv::Size(16384, 8));
    ASSERT_TRUE(writer.isOpened());
    writer.write(cv::Mat(8, 16384, CV_8UC3, cv::Scalar(40, 80, 120)));
  }
  VideoFileSource ok(ok_path);
  VideoFrame frame;
  EXPECT_EQ(ok.Read(&frame), FrameStatus::kOk);
  EXPECT_EQ(frame.image.cols, 16384);
}

TEST(InputLimits, AnImageTooWideInAFolderIsRefusedNamingTheImage) {
  const fs::path dir = testing::TempDir("folder");
  const std::string small = (dir / "frame_0000.png").string();
  const std::string wide = (dir / "frame_0001.png").string();
  ASSERT_TRUE(cv::imwrite(small, cv::Mat(8, 8, CV_8UC3, cv::Scalar(1, 2, 3))));
  ASSERT_TRUE(cv::imwrite(wide, cv::Mat(2, 16400, CV_8UC3, cv::Scalar(1, 2, 3))));
  ImageFolderSource source(dir.string());
  VideoFrame frame;
  EXPECT_EQ(source.Read(&frame), FrameStatus::kOk);
  ExpectRefused([&] { source.Read(&frame); }, {wide + ": the image size is 16400 x 2 px", "16384 px"});
  // As the first image, it is refused when the folder is opened.
  fs::remove(small);
  ExpectRefused([&] { ImageFolderSource first(dir.string()); }, {wide + ": the image size is 16400 x 2 px"});
}

TEST(InputLimits, PointsFilesPastTheSizeOrFrameLimitAreRefused) {
  const fs::path dir = testing::TempDir("points");
  const fs::path big = dir / "big.json";
  std::ofstream(big) << "{";
  fs::resize_file(big, static_cast<uintmax_t>(kMaxTextInputBytes + 1));
  ExpectRefused([&] { ReadPoints(big.string()); },
                {big.string() + ": the file is 268435457 bytes", "the limit for a points file is 268435456 bytes"});

  // A CSV of one frame more than the limit (about 60 MB in memory).
  std::string csv = "frame,time_ns";
  for (const char* p : {"head", "left_hand", "right_hand", "left_foot", "right_foot", "pelvis"}) {
    for (const char* f : {"_u", "_v", "_visible", "_confidence"}) csv += std::string(",") + p + f;
  }
  csv += "\n";
  const std::string rest = ",0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0\n";
  csv.reserve(csv.size() + (kMaxPointsFrames + 1) * (rest.size() + 8));
  for (int64_t f = 0; f <= kMaxPointsFrames; ++f) csv += std::to_string(f) + rest;
  ExpectRefused([&] { ParsePointsCsv(csv, "long.csv"); },
                {"long.csv:1000002: too many frames", "the limit for a points file is 1000000 frames"});
}

}  // namespace
}  // namespace hgpt::vision
