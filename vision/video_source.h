#pragma once
// Frame sources: a video file, a camera, a folder of images. Each frame
// carries frame_index and time_ns (docs/conventions.md: Pipeline and threads). A frame that cannot
// be decoded is reported (FrameStatus::kDecodeFailed, counted), never
// skipped silently; end of stream is a status of its own; a source that
// cannot be opened is an InputError naming the path.

#include <opencv2/core.hpp>

#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace cv {
class VideoCapture;
}

namespace hgpt::vision {

enum class FrameStatus {
  kOk,            // `image` holds the decoded frame
  kDecodeFailed,  // the frame exists in the stream but could not be decoded; `image` is empty
  kEndOfStream,   // no more frames; `image` is empty
};

// Short name of a status ("ok", "decode_failed", "end_of_stream").
const char* FrameStatusName(FrameStatus status);

struct VideoFrame {
  uint64_t frame_index = 0;  // position in the stream, from 0, counting failed frames
  int64_t time_ns = 0;       // presentation time from the start of the stream
  FrameStatus status = FrameStatus::kOk;
  cv::Mat image;             // CV_8UC3 BGR when status is kOk
};

// What a source knows about its stream (0 / -1 when unknown).
struct FrameSourceInfo {
  double fps = 0.0;          // nominal frame rate; 0 when unknown
  cv::Size frame_size;       // width x height; 0 x 0 when unknown
  int64_t frame_count = -1;  // frames in the stream; -1 when unknown (cameras)
  uint64_t first_frame = 0;  // frame_index of its first frame (a FrameRangeSource's first)
};

// A stream of frames. Read() and Next() are for one thread at a time.
class FrameSource {
 public:
  virtual ~FrameSource();

  // Reads the next frame. Returns its status (also stored in frame->status);
  // kEndOfStream is returned again on every later call.
  virtual FrameStatus Read(VideoFrame* frame) = 0;

  // Frame rate, size and frame count as far as they are known.
  virtual FrameSourceInfo Info() const = 0;

  // The path or camera the frames come from (for messages).
  virtual std::string Description() const = 0;

  // Pipeline source form of Read(): frames that failed to decode are returned
  // too (with their status); std::nullopt at end of stream.
  std::optional<VideoFrame> Next();

  // After end of stream: how many fewer frames came than the stream's stated
  // frame count (0 when none, or the count is unknown). A truncated or
  // damaged file ends early without an error from the decoder; this is how
  // it shows.
  virtual int64_t FramesShortOfCount() const { return 0; }
  // The file that holds frame `frame_index` when each frame is a file of its
  // own (an image folder), for messages; empty otherwise.
  virtual std::string FrameFile(uint64_t frame_index) const { return ""; }
  // Frames returned with kOk / kDecodeFailed so far.
  uint64_t NumFramesRead() const { return num_ok_; }
  uint64_t NumDecodeFailures() const { return num_decode_failures_; }

 protected:
  // Subclasses call this on every status they return.
  FrameStatus Count(FrameStatus status);

 private:
  uint64_t num_ok_ = 0;
  uint64_t num_decode_failures_ = 0;
};

struct VideoFileSourceOptions {
  // Frames whose container timestamps jump by more than this many frame
  // periods mark the frames in between as decode failures (FFmpeg drops
  // frames it cannot decode; the gap in timestamps is how that shows). Must be
  // > 1; 0 turns the check off (for variable-frame-rate files).
  double timestamp_gap_frames = 1.5;
  // Larger timestamp jumps (in frame periods) are taken as a discontinuity
  // of the timestamps, not as lost frames (> timestamp_gap_frames).
  double max_gap_frames = 300.0;
  // fps to assume when the container gives none (> 0).
  double default_fps = 30.0;
  // A failed read is tried again this many times before it counts as the end
  // of the stream (>= 0): FFmpeg's backend fails one read on a broken packet
  // and goes on with the next one.
  int max_read_retries = 8;

  // False (with the field and value in *error unless error is null) when a field is out of range.
  bool Check(std::string* error) const;
};

// A video file read with cv::VideoCapture (FFmpeg backend). time_ns comes
// from the container's presentation timestamps when they increase, otherwise
// frame_index / fps.
class VideoFileSource : public FrameSource {
 public:
  // Opens the file; throws InputError naming the path when it is missing,
  // empty, a folder, or not a decodable video, and OptionsError for bad
  // options.
  explicit VideoFileSource(const std::string& path, const VideoFileSourceOptions& options = {});
  ~VideoFileSource() override;

  FrameStatus Read(VideoFrame* frame) override;
  FrameSourceInfo Info() const override { return info_; }
  std::string Description() const override { return path_; }

  // The container's frame count against the frames read (see FrameSource).
  // Frames that fail at the very end of a file look like its end; this is
  // how they show.
  int64_t FramesShortOfCount() const override;

 private:
  std::string path_;
  VideoFileSourceOptions options_;
  std::unique_ptr<cv::VideoCapture> capture_;
  FrameSourceInfo info_;
  uint64_t next_index_ = 0;
  int64_t last_time_ns_ = -1;
  uint64_t pending_failures_ = 0;   // decode failures to report before `pending_`
  std::optional<VideoFrame> pending_;
  bool ended_ = false;
};

struct CameraSourceOptions {
  // Requested capture size; 0 keeps the camera's default.
  int width = 0;
  int height = 0;
  // Requested frame rate; 0 keeps the camera's default.
  double fps = 0.0;
  // Consecutive failed reads after which the camera counts as gone (> 0).
  int max_consecutive_failures = 30;

  // False (with the field and value in *error unless error is null) when a field is out of range.
  bool Check(std::string* error) const;
};

// A camera by index. time_ns is the steady-clock time since the first frame.
class CameraSource : public FrameSource {
 public:
  // Opens camera `index`; throws InputError ("camera <index>: ...") when it
  // cannot be opened.
  explicit CameraSource(int index, const CameraSourceOptions& options = {});
  ~CameraSource() override;

  FrameStatus Read(VideoFrame* frame) override;
  FrameSourceInfo Info() const override { return info_; }
  std::string Description() const override;

 private:
  int index_;
  CameraSourceOptions options_;
  std::unique_ptr<cv::VideoCapture> capture_;
  FrameSourceInfo info_;
  uint64_t next_index_ = 0;
  int consecutive_failures_ = 0;
  std::optional<std::chrono::steady_clock::time_point> start_;
  bool ended_ = false;
};

struct ImageFolderSourceOptions {
  // Frame rate the images were taken at; time_ns = frame_index * 1e9 / fps (> 0).
  double fps = 30.0;

  // False (with the field and value in *error unless error is null) when a field is out of range.
  bool Check(std::string* error) const;
};

// The image files of a folder (.png .jpg .jpeg .bmp .tif .tiff .ppm .pgm
// .pnm .webp, any case), in byte-wise order of their file names (zero-pad the
// numbers: frame_0002 before frame_0010). A file that fails to load is a
// decode failure; grey or 16-bit images are converted to 8-bit BGR.
class ImageFolderSource : public FrameSource {
 public:
  // Lists the folder; throws InputError naming it when it is missing, not a
  // folder, or holds no image file.
  explicit ImageFolderSource(const std::string& folder, const ImageFolderSourceOptions& options = {});

  FrameStatus Read(VideoFrame* frame) override;
  FrameSourceInfo Info() const override { return info_; }
  std::string Description() const override { return folder_; }

  // The image files in frame order.
  const std::vector<std::string>& Files() const { return files_; }
  std::string FrameFile(uint64_t frame_index) const override {
    return frame_index < files_.size() ? files_[frame_index] : std::string();
  }

 private:
  std::string folder_;
  ImageFolderSourceOptions options_;
  std::vector<std::string> files_;
  FrameSourceInfo info_;
  size_t next_ = 0;
};

// The frames `first` to `last` (inclusive) of another source, numbered as
// that source numbers them (docs/formats.md: Frame ranges): a segment of a
// long clip tracked, written and scored with the clip's own frame numbers.
// The frames before `first` are read and dropped, not sought (seeking lands
// on key frames, and the timestamps' gap check needs every frame), so a late
// start costs the decoding of the frames before it.
class FrameRangeSource : public FrameSource {
 public:
  // Throws std::invalid_argument for a null source or first > last, and
  // InputError naming the source when it states a frame count and `first`
  // is past its last frame.
  FrameRangeSource(std::unique_ptr<FrameSource> inner, uint64_t first, uint64_t last);

  // The inner source's frames with frame_index in [first, last]; after
  // `last`, kEndOfStream without reading further.
  FrameStatus Read(VideoFrame* frame) override;
  // The inner source's rate and size; first_frame: `first`, or the inner
  // source's first frame when that is later; frame_count: the frames of the
  // range that the stream holds (-1 when the inner count is unknown).
  FrameSourceInfo Info() const override;
  std::string Description() const override { return inner_->Description(); }
  // The inner source's shortfall less the frames past `last` that it stated
  // (0 while the range has not run out early).
  int64_t FramesShortOfCount() const override;

  uint64_t first() const { return first_; }
  uint64_t last() const { return last_; }
  // The frames keep the inner source's numbers, and so its files.
  std::string FrameFile(uint64_t frame_index) const override { return inner_->FrameFile(frame_index); }

 private:
  std::unique_ptr<FrameSource> inner_;
  uint64_t first_;
  uint64_t last_;
  bool ended_ = false;
  bool inner_ended_ = false;  // the inner stream ran out before `last`
};

// Throws InputError naming `source` and `where` ("frame 12", "the stream's
// stated frame size") when a frame of width x height px exceeds
// kMaxFrameSidePx on a side or kMaxFramePixels in all
// (core/common/input_limits.h; NaN counts as too large). Every source calls
// it before it hands a frame on, the video and camera sources also on the
// size stated when they open.
void CheckFrameSize(double width, double height, const std::string& source, const std::string& where);

// Opens "camera:<index>" as a camera, a folder as an image folder, and
// anything else as a video file.
std::unique_ptr<FrameSource> OpenFrameSource(const std::string& spec);

// Converts an image of any depth and 1, 3 or 4 channels to CV_8UC3 BGR
// (float images are taken to be in [0, 1], 16-bit ones in [0, 65535]).
// Throws std::invalid_argument for an empty image or another channel count.
cv::Mat ToBgr8(const cv::Mat& image);

}  // namespace hgpt::vision
