// The MP4 writer: frames read back by an independent decoder (OpenCV's
// capture), the codec it reports, a file cut off by SIGKILL that still plays
// up to its last fragment, and errors that name the file.
#include "pipeline/video_writer.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "core/common/error.h"
#include "tests/test_data.h"

extern char** environ;

namespace hgpt::pipeline {
namespace {

namespace fs = std::filesystem;

// A smooth moving pattern (compresses well, so the decoded frame is close).
cv::Mat Pattern(const cv::Size& size, int n) {
  cv::Mat m(size, CV_8UC3);
  for (int y = 0; y < size.height; ++y)
    for (int x = 0; x < size.width; ++x)
      m.at<cv::Vec3b>(y, x) = cv::Vec3b(static_cast<uchar>((x * 4 + n * 3) % 256), static_cast<uchar>(y * 4 % 256),
                                        static_cast<uchar>(128));
  cv::circle(m, cv::Point(n * 2 % size.width, size.height / 2), size.height / 6, cv::Scalar(255, 255, 255), -1);
  return m;
}

struct ReadBack {
  int frames = 0;
  cv::Size size;
  std::string fourcc;
  double max_mean_abs_diff = 0.0;  // against Pattern(), over the frames read
};

ReadBack Read(const std::string& path, const cv::Size& written) {
  ReadBack r;
  cv::VideoCapture cap(path, cv::CAP_FFMPEG);
  if (!cap.isOpened()) return r;
  const int f = static_cast<int>(cap.get(cv::CAP_PROP_FOURCC));
  r.fourcc = {static_cast<char>(f & 255), static_cast<char>((f >> 8) & 255), static_cast<char>((f >> 16) & 255),
              static_cast<char>((f >> 24) & 255)};
  cv::Mat m;
  while (cap.read(m)) {
    r.size = m.size();
    const cv::Mat crop = m(cv::Rect(cv::Point(0, 0), written));
    cv::Mat diff;
    cv::absdiff(crop, Pattern(written, r.frames), diff);
    const cv::Scalar mean = cv::mean(diff);
    r.max_mean_abs_diff = std::max(r.max_mean_abs_diff, (mean[0] + mean[1] + mean[2]) / 3.0);
    ++r.frames;
  }
  return r;
}

TEST(Mp4Writer, EveryFrameReadsBackWithTheCodecItReports) {
  const auto dir = testing::TempDir("mp4");
  for (const VideoCodec codec : {VideoCodec::kAuto, VideoCodec::kMpeg4}) {
    const std::string path = (dir / (std::string(VideoCodecName(codec)) + ".mp4")).string();
    const cv::Size size(96, 64);
    Mp4Writer w(path, 30.0, codec);
    for (int n = 0; n < 45; ++n) w.Write(Pattern(size, n));
    EXPECT_EQ(w.FramesWritten(), 45);
    const std::string used = w.Codec();
    w.Close();
    const ReadBack r = Read(path, size);
    EXPECT_EQ(r.frames, 45) << path;
    EXPECT_EQ(r.size, size);
    EXPECT_LT(r.max_mean_abs_diff, 12.0) << path;  // lossy, but the same pictures in the same order
    // What the file holds is what the writer said it used.
    if (used == "h264") {
      EXPECT_TRUE(r.fourcc == "avc1" || r.fourcc == "h264") << r.fourcc;
    } else {
      EXPECT_EQ(used, "mpeg4");
      EXPECT_TRUE(r.fourcc == "mp4v" || r.fourcc == "FMP4") << r.fourcc;
    }
    if (codec == VideoCodec::kMpeg4) {
      EXPECT_EQ(used, "mpeg4");
    } else {
      EXPECT_EQ(used, VideoCodecName(AutoVideoCodec()));
    }
  }
}

TEST(Mp4Writer, OddSizesArePaddedByOnePixel) {
  const auto dir = testing::TempDir("odd");
  const std::string path = (dir / "odd.mp4").string();
  const cv::Size size(65, 49);
  {
    Mp4Writer w(path, 25.0);
    for (int n = 0; n < 10; ++n) w.Write(Pattern(size, n));
    w.Close();
  }
  const ReadBack r = Read(path, size);
  EXPECT_EQ(r.frames, 10);
  EXPECT_EQ(r.size, cv::Size(66, 50));
  EXPECT_LT(r.max_mean_abs_diff, 14.0);
}

// The child of the test below, started as a new process (posix_spawn of
// this test binary: nothing runs between fork and exec, which a threaded,
// sanitized parent needs): writes 100 frames at 30 fps and kills itself.
TEST(Mp4Writer, DISABLED_ChildWritesThenKillsItself) {
  const char* path = std::getenv("HGPT_MP4_KILL_PATH");
  const char* codec = std::getenv("HGPT_MP4_KILL_CODEC");
  ASSERT_TRUE(path != nullptr && codec != nullptr) << "run by AFileCutOffBySigkillPlaysUpToItsLastFragment";
  Mp4Writer w(path, 30.0, ParseVideoCodec(codec));
  for (int n = 0; n < 100; ++n) w.Write(Pattern(cv::Size(160, 120), n));
  raise(SIGKILL);
}

// A process killed while writing (no destructor, no trailer): the file plays
// up to the last fragment that was closed, one per second of video.
TEST(Mp4Writer, AFileCutOffBySigkillPlaysUpToItsLastFragment) {
  const auto dir = testing::TempDir("kill");
  const cv::Size size(160, 120);
  for (const VideoCodec codec : {VideoCodec::kAuto, VideoCodec::kMpeg4}) {
    const std::string path = (dir / (std::string(VideoCodecName(codec)) + ".mp4")).string();
    const int written = 100;  // 3.3 s at 30 fps: fragments close at frames 30, 60 and 90
    std::string self = fs::read_symlink("/proc/self/exe").string();
    std::string filter = "--gtest_filter=Mp4Writer.DISABLED_ChildWritesThenKillsItself";
    std::string also = "--gtest_also_run_disabled_tests";
    std::vector<char*> argv{self.data(), filter.data(), also.data(), nullptr};
    std::vector<std::string> env_text;
    for (char** e = environ; *e != nullptr; ++e) env_text.emplace_back(*e);
    env_text.push_back("HGPT_MP4_KILL_PATH=" + path);
    env_text.push_back(std::string("HGPT_MP4_KILL_CODEC=") + VideoCodecName(codec));
    std::vector<char*> envp;
    for (std::string& e : env_text) envp.push_back(e.data());
    envp.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
    pid_t pid = -1;
    ASSERT_EQ(posix_spawn(&pid, self.c_str(), &actions, nullptr, argv.data(), envp.data()), 0);
    posix_spawn_file_actions_destroy(&actions);
    int status = 0;
    ASSERT_EQ(waitpid(pid, &status, 0), pid);
    ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) << "child status " << status;
    const ReadBack r = Read(path, size);
    EXPECT_GE(r.frames, 90) << path;  // every closed fragment
    EXPECT_LE(r.frames, written) << path;
    EXPECT_LT(r.max_mean_abs_diff, 12.0) << path;
  }
}

TEST(Mp4Writer, ErrorsNameTheFile) {
  const auto dir = testing::TempDir("errors");
  const cv::Mat frame = Pattern(cv::Size(32, 32), 0);
  const auto expect_error = [](const std::string& path, const auto& action, const std::string& fragment) {
    try {
      action();
      ADD_FAILURE() << "no error for " << path;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
  };
  const std::string missing = (dir / "no_such_folder" / "x.mp4").string();
  expect_error(missing, [&] { Mp4Writer(missing, 30.0).Write(frame); }, "cannot open the video for writing");
  expect_error("x.mp4", [&] { Mp4Writer("x.mp4", 0.0); }, "frame rate");
  expect_error("x.mp4", [&] { Mp4Writer("x.mp4", std::nan("")); }, "frame rate");
  const std::string sized = (dir / "sized.mp4").string();
  {
    Mp4Writer w(sized, 30.0);
    w.Write(frame);
    expect_error(sized, [&] { w.Write(Pattern(cv::Size(16, 16), 1)); }, "is 16x16, the video 32x32");
    expect_error(sized, [&] { w.Write(cv::Mat(32, 32, CV_8UC1, cv::Scalar(0))); }, "not an 8-bit BGR image");
    w.Close();
    expect_error(sized, [&] { w.Write(frame); }, "closed");
  }
  // A full disk: the error comes at the first flush (the header, or a
  // fragment), never as a crash or a silent loss.
  expect_error("/dev/full", [&] {
    Mp4Writer w("/dev/full", 30.0);
    for (int n = 0; n < 120; ++n) w.Write(Pattern(cv::Size(32, 32), n));
    w.Close();
  }, "/dev/full");
  EXPECT_THROW(ParseVideoCodec("vp9"), std::invalid_argument);
  EXPECT_EQ(ParseVideoCodec("h264"), VideoCodec::kH264);
}

}  // namespace
}  // namespace hgpt::pipeline
