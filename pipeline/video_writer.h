#pragma once
// The product's one MP4 writer (track's overlay, the demo's rendered input,
// render-mocap), on FFmpeg's libavformat/libavcodec (docs/formats.md: Overlay
// video (MP4)).
//
// - Codec: H.264 (libx264, which browsers and players play) when this FFmpeg
//   build has it, else MPEG-4 Part 2 ("mp4v"); Codec() says which was used.
// - Container: a fragmented MP4 with a fragment per second (a key frame per
//   second, each fragment flushed to the file as it closes). A file cut off
//   by a crash or a kill plays up to its last complete fragment; a file that
//   was closed is a complete MP4 with its index at the end.
// - Opens on the first frame with its size; an odd width or height is padded
//   by one black pixel (4:2:0 needs even sizes). Every error names the file.
//
// OpenCV's VideoWriter (4.6) cannot be asked for fragments: its MP4 keeps the
// index to the end and is unplayable when cut off (docs/formats.md: Overlay video (MP4)).

#include <opencv2/core.hpp>

#include <cstdint>
#include <memory>
#include <string>

namespace hgpt::pipeline {

enum class VideoCodec { kAuto, kH264, kMpeg4 };

// "auto", "h264", "mpeg4"; throws std::invalid_argument on another name.
VideoCodec ParseVideoCodec(const std::string& name);
const char* VideoCodecName(VideoCodec codec);
// The codec kAuto picks in this build: kH264 when an H.264 encoder exists.
VideoCodec AutoVideoCodec();

class Mp4Writer {
 public:
  // Nothing is opened until the first Write(); fps > 0. `crf` is x264's
  // constant rate factor in [0, 51]: 23 (its default) for videos to watch,
  // lower for videos that are inputs to the detector (the demo's rendered
  // input uses kInputCrf); MPEG-4 scales its bit rate alike.
  Mp4Writer(std::string path, double fps, VideoCodec codec = VideoCodec::kAuto, int crf = kViewCrf);
  static constexpr int kViewCrf = 23;
  static constexpr int kInputCrf = 12;
  ~Mp4Writer();
  Mp4Writer(const Mp4Writer&) = delete;
  Mp4Writer& operator=(const Mp4Writer&) = delete;

  // Appends a frame (8-bit BGR; every frame the size of the first). Throws
  // InputError naming the file when it cannot be opened or written (a full
  // disk, a folder that went away) or a frame has another size.
  void Write(const cv::Mat& frame);
  // Finishes the file (also done, without throwing, by the destructor).
  // Throws InputError when the last packets or the index cannot be written.
  void Close();
  int64_t FramesWritten() const { return frames_; }
  bool IsOpen() const;
  const std::string& path() const { return path_; }
  // The codec in use ("h264" or "mpeg4"); before the first frame, the one
  // that will be used.
  std::string Codec() const;

 private:
  struct Encoder;
  void Open(const cv::Size& size);
  [[noreturn]] void Fail(const std::string& what, int av_error);

  std::string path_;
  double fps_;
  VideoCodec codec_;
  int crf_;
  std::unique_ptr<Encoder> enc_;
  cv::Size size_;
  int64_t frames_ = 0;
  bool closed_ = false;
};

}  // namespace hgpt::pipeline
