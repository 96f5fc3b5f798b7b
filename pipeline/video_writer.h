#pragma once
// The product's one MP4 writer (track's overlay, the demo's rendered input,
// render-mocap): opens on the first frame with its size, names the file in
// every error.

#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>

#include <string>

namespace hgpt::pipeline {

class Mp4Writer {
 public:
  // Nothing is opened until the first Write(); fps > 0.
  Mp4Writer(std::string path, double fps);
  // Appends a frame (BGR; every frame the size of the first). Throws
  // InputError naming the file when it cannot be opened or a frame has
  // another size.
  void Write(const cv::Mat& frame);
  // Finishes the file (also done by the destructor); frames written so far.
  void Close();
  int64_t FramesWritten() const { return frames_; }
  bool IsOpen() const { return writer_.isOpened(); }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  double fps_;
  cv::VideoWriter writer_;
  cv::Size size_;
  int64_t frames_ = 0;
};

}  // namespace hgpt::pipeline
