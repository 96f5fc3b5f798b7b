#include "pipeline/video_writer.h"

#include <utility>

#include "core/common/error.h"

namespace hgpt::pipeline {

Mp4Writer::Mp4Writer(std::string path, double fps) : path_(std::move(path)), fps_(fps) {
  if (!(fps_ > 0.0)) throw InputError(path_, "an MP4 needs a frame rate > 0");
}

void Mp4Writer::Write(const cv::Mat& frame) {
  if (!writer_.isOpened()) {
    if (frames_ > 0) throw InputError(path_, "the overlay video was closed");
    writer_.open(path_, cv::VideoWriter::fourcc('m', 'p', '4', 'v'), fps_, frame.size());
    if (!writer_.isOpened()) throw InputError(path_, "cannot open the video for writing");
    size_ = frame.size();
  }
  if (frame.size() != size_)
    throw InputError(path_, "frame " + std::to_string(frames_) + " is " + std::to_string(frame.cols) + "x" +
                                std::to_string(frame.rows) + ", the video " + std::to_string(size_.width) + "x" +
                                std::to_string(size_.height));
  writer_.write(frame);
  ++frames_;
}

void Mp4Writer::Close() {
  if (writer_.isOpened()) writer_.release();
}

}  // namespace hgpt::pipeline
