#include "vision/video_source.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <opencv2/videoio/registry.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <stdexcept>
#include <system_error>
#include <utility>

#include "core/common/error.h"
#include "core/common/input_limits.h"
#include "core/common/check_option.h"

namespace hgpt::vision {
namespace {

namespace fs = std::filesystem;

int64_t PeriodNs(double fps) { return static_cast<int64_t>(std::llround(1e9 / fps)); }

void SetEnd(VideoFrame* frame) {
  frame->status = FrameStatus::kEndOfStream;
  frame->image.release();
}

bool IsImageExtension(const fs::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  static const char* const kExtensions[] = {".png", ".jpg", ".jpeg", ".bmp", ".tif", ".tiff",
                                            ".ppm", ".pgm", ".pnm", ".webp"};
  return std::any_of(std::begin(kExtensions), std::end(kExtensions), [&](const char* e) { return ext == e; });
}

}  // namespace

const char* FrameStatusName(FrameStatus status) {
  switch (status) {
    case FrameStatus::kOk: return "ok";
    case FrameStatus::kDecodeFailed: return "decode_failed";
    case FrameStatus::kEndOfStream: return "end_of_stream";
  }
  return "unknown";
}

cv::Mat ToBgr8(const cv::Mat& image) {
  if (image.empty()) throw std::invalid_argument("ToBgr8: empty image");
  const int channels = image.channels();
  if (channels != 1 && channels != 3 && channels != 4)
    throw std::invalid_argument("ToBgr8: expected 1, 3 or 4 channels (got " + std::to_string(channels) + ")");
  cv::Mat depth8;
  switch (image.depth()) {
    case CV_8U: depth8 = image; break;
    case CV_16U: image.convertTo(depth8, CV_8U, 1.0 / 257.0); break;
    case CV_32F:
    case CV_64F: image.convertTo(depth8, CV_8U, 255.0); break;
    default: image.convertTo(depth8, CV_8U); break;  // signed integers: saturate to [0, 255]
  }
  if (channels == 3) return depth8;
  cv::Mat bgr;
  cv::cvtColor(depth8, bgr, channels == 1 ? cv::COLOR_GRAY2BGR : cv::COLOR_BGRA2BGR);
  return bgr;
}

// ---------------------------------------------------------------------------

FrameSource::~FrameSource() = default;

std::optional<VideoFrame> FrameSource::Next() {
  VideoFrame frame;
  if (Read(&frame) == FrameStatus::kEndOfStream) return std::nullopt;
  return frame;
}

FrameStatus FrameSource::Count(FrameStatus status) {
  if (status == FrameStatus::kOk) ++num_ok_;
  if (status == FrameStatus::kDecodeFailed) ++num_decode_failures_;
  return status;
}

// ---------------------------------------------------------------------------

bool VideoFileSourceOptions::Check(std::string* error) const {
  if (!(timestamp_gap_frames == 0.0 || timestamp_gap_frames > 1.0) || !std::isfinite(timestamp_gap_frames))
    return FailCheck(error, "timestamp_gap_frames must be 0 (off) or > 1 (got " + FormatNumber(timestamp_gap_frames) +
                                ")");
  if (!(max_gap_frames > timestamp_gap_frames) || !std::isfinite(max_gap_frames))
    return FailCheck(error, "max_gap_frames must be > timestamp_gap_frames (got " + FormatNumber(max_gap_frames) + ")");
  if (!(default_fps > 0.0) || !std::isfinite(default_fps))
    return FailCheck(error, "default_fps must be > 0 (got " + FormatNumber(default_fps) + ")");
  if (max_read_retries < 0)
    return FailCheck(error, "max_read_retries must be >= 0 (got " + std::to_string(max_read_retries) + ")");
  return true;
}

VideoFileSource::VideoFileSource(const std::string& path, const VideoFileSourceOptions& options)
    : path_(path), options_(options) {
  ThrowIfInvalid(options_);
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec || !fs::exists(st)) throw InputError(path, "no such video file");
  if (fs::is_directory(st)) throw InputError(path, "is a folder, not a video file");
  const uintmax_t size = fs::file_size(path, ec);
  if (ec) throw InputError(path, "cannot read the video file: " + ec.message());
  if (size == 0) throw InputError(path, "empty file (0 bytes), not a video");

  capture_ = std::make_unique<cv::VideoCapture>();
  const int api = cv::videoio_registry::hasBackend(cv::CAP_FFMPEG) ? cv::CAP_FFMPEG : cv::CAP_ANY;
  bool opened = false;
  try {
    opened = capture_->open(path, api);
  } catch (const cv::Exception& e) {
    throw InputError(path, std::string("cannot open as a video: ") + e.what());
  }
  if (!opened) throw InputError(path, "cannot open as a video (not a video file, or a format FFmpeg cannot read)");

  const double fps = capture_->get(cv::CAP_PROP_FPS);
  info_.fps = std::isfinite(fps) && fps > 0.0 ? fps : 0.0;
  const double count = capture_->get(cv::CAP_PROP_FRAME_COUNT);
  info_.frame_count = std::isfinite(count) && count > 0.0 ? static_cast<int64_t>(std::llround(count)) : -1;
  const double width = capture_->get(cv::CAP_PROP_FRAME_WIDTH);
  const double height = capture_->get(cv::CAP_PROP_FRAME_HEIGHT);
  if (!(width >= 1.0) || !(height >= 1.0))
    throw InputError(path, "no video stream (frame size " + FormatNumber(width) + "x" + FormatNumber(height) + ")");
  // Before the first frame is decoded (and the stages allocate per frame).
  CheckFrameSize(width, height, path, "the stream's stated frame size");
  info_.frame_size = cv::Size(static_cast<int>(width), static_cast<int>(height));
}

VideoFileSource::~VideoFileSource() = default;

int64_t VideoFileSource::FramesShortOfCount() const {
  if (!ended_ || info_.frame_count < 0) return 0;
  return std::max<int64_t>(0, info_.frame_count - static_cast<int64_t>(next_index_));
}

FrameStatus VideoFileSource::Read(VideoFrame* frame) {
  const double fps = info_.fps > 0.0 ? info_.fps : options_.default_fps;
  const int64_t period_ns = PeriodNs(fps);
  // Time of a frame without a usable container timestamp.
  const auto extrapolated_time = [&] {
    return last_time_ns_ < 0 ? static_cast<int64_t>(next_index_) * period_ns : last_time_ns_ + period_ns;
  };
  const auto emit_failure = [&] {
    frame->time_ns = extrapolated_time();
    frame->frame_index = next_index_++;
    frame->status = FrameStatus::kDecodeFailed;
    frame->image.release();
    last_time_ns_ = frame->time_ns;
    return Count(FrameStatus::kDecodeFailed);
  };

  if (pending_failures_ > 0) {
    --pending_failures_;
    return emit_failure();
  }
  if (pending_) {
    *frame = std::move(*pending_);
    pending_.reset();
    next_index_ = frame->frame_index + 1;
    last_time_ns_ = frame->time_ns;
    return Count(frame->status);
  }
  if (ended_) {
    SetEnd(frame);
    return FrameStatus::kEndOfStream;
  }
  const auto grab = [&] {
    try {
      return capture_->grab();
    } catch (const cv::Exception&) {
      return false;  // treated like a failed read
    }
  };
  int failed_reads = 0;
  bool grabbed = grab();
  while (!grabbed && failed_reads < options_.max_read_retries) {
    ++failed_reads;
    grabbed = grab();
  }
  if (!grabbed) {
    ended_ = true;
    SetEnd(frame);
    return FrameStatus::kEndOfStream;
  }

  // FFmpeg's backend drops packets it cannot decode; the jump in presentation
  // timestamps is how lost frames show. Timestamps that do not increase
  // (FFmpeg reports 0 for frames flushed at the end) are extrapolated.
  const double pos_ms = capture_->get(cv::CAP_PROP_POS_MSEC);
  const int64_t container_ns = std::isfinite(pos_ms) ? static_cast<int64_t>(std::llround(pos_ms * 1e6)) : -1;
  const bool usable = container_ns >= 0 && (last_time_ns_ < 0 || container_ns > last_time_ns_);
  const int64_t time_ns = usable ? container_ns : extrapolated_time();
  // Without timestamps, each failed read before this frame was one frame.
  uint64_t missing = usable ? 0 : static_cast<uint64_t>(failed_reads);
  if (usable && last_time_ns_ >= 0 && options_.timestamp_gap_frames > 0.0) {
    const double gap = static_cast<double>(time_ns - last_time_ns_) / static_cast<double>(period_ns);
    if (gap > options_.timestamp_gap_frames && gap <= options_.max_gap_frames)
      missing = static_cast<uint64_t>(std::llround(gap)) - 1;
  } else if (usable && last_time_ns_ < 0 && failed_reads > 0) {
    missing = static_cast<uint64_t>(failed_reads);
  }

  VideoFrame current;
  current.frame_index = next_index_ + missing;
  current.time_ns = time_ns;
  cv::Mat image;
  bool retrieved = false;
  try {
    retrieved = capture_->retrieve(image) && !image.empty();
  } catch (const cv::Exception&) {
    retrieved = false;
  }
  if (retrieved) {
    // The decoder may disagree with the stated size (a size change mid-stream).
    CheckFrameSize(image.cols, image.rows, path_, "frame " + std::to_string(current.frame_index));
    current.image = ToBgr8(image);
    current.status = FrameStatus::kOk;
  } else {
    current.status = FrameStatus::kDecodeFailed;
  }

  if (missing > 0) {
    pending_ = std::move(current);
    pending_failures_ = missing - 1;
    return emit_failure();
  }
  *frame = std::move(current);
  next_index_ = frame->frame_index + 1;
  last_time_ns_ = frame->time_ns;
  return Count(frame->status);
}

// ---------------------------------------------------------------------------

bool CameraSourceOptions::Check(std::string* error) const {
  if (width < 0 || height < 0)
    return FailCheck(error, "width and height must be >= 0 (got " + std::to_string(width) + "x" +
                                std::to_string(height) + ")");
  if (!(fps >= 0.0) || !std::isfinite(fps)) return FailCheck(error, "fps must be >= 0 (got " + FormatNumber(fps) + ")");
  if (max_consecutive_failures <= 0)
    return FailCheck(error, "max_consecutive_failures must be > 0 (got " + std::to_string(max_consecutive_failures) +
                                ")");
  return true;
}

CameraSource::CameraSource(int index, const CameraSourceOptions& options) : index_(index), options_(options) {
  ThrowIfInvalid(options_);
  if (index < 0) throw InputError(Description(), "camera index must be >= 0");
  capture_ = std::make_unique<cv::VideoCapture>();
  bool opened = false;
  try {
    opened = capture_->open(index, cv::CAP_ANY);
  } catch (const cv::Exception& e) {
    throw InputError(Description(), std::string("cannot open the camera: ") + e.what());
  }
  if (!opened) throw InputError(Description(), "cannot open the camera");
  if (options_.width > 0) capture_->set(cv::CAP_PROP_FRAME_WIDTH, options_.width);
  if (options_.height > 0) capture_->set(cv::CAP_PROP_FRAME_HEIGHT, options_.height);
  if (options_.fps > 0.0) capture_->set(cv::CAP_PROP_FPS, options_.fps);
  const double fps = capture_->get(cv::CAP_PROP_FPS);
  info_.fps = std::isfinite(fps) && fps > 0.0 ? fps : 0.0;
  const double width = capture_->get(cv::CAP_PROP_FRAME_WIDTH);
  const double height = capture_->get(cv::CAP_PROP_FRAME_HEIGHT);
  // A camera may not know its size before the first frame (0 x 0).
  if (width > 0.0 || height > 0.0) CheckFrameSize(width, height, Description(), "the camera's frame size");
  info_.frame_size = width > 0.0 && height > 0.0 ? cv::Size(static_cast<int>(width), static_cast<int>(height)) : cv::Size();
  info_.frame_count = -1;
}

CameraSource::~CameraSource() = default;

std::string CameraSource::Description() const { return "camera " + std::to_string(index_); }

FrameStatus CameraSource::Read(VideoFrame* frame) {
  if (ended_) {
    SetEnd(frame);
    return FrameStatus::kEndOfStream;
  }
  cv::Mat image;
  bool ok = false;
  try {
    ok = capture_->read(image) && !image.empty();
  } catch (const cv::Exception&) {
    ok = false;
  }
  const auto now = std::chrono::steady_clock::now();
  if (!start_) start_ = now;
  frame->frame_index = next_index_++;
  frame->time_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(now - *start_).count();
  if (!ok) {
    if (++consecutive_failures_ >= options_.max_consecutive_failures) {
      ended_ = true;  // the camera is gone (unplugged, closed by the driver)
      SetEnd(frame);
      return FrameStatus::kEndOfStream;
    }
    frame->status = FrameStatus::kDecodeFailed;
    frame->image.release();
    return Count(FrameStatus::kDecodeFailed);
  }
  consecutive_failures_ = 0;
  CheckFrameSize(image.cols, image.rows, Description(), "frame " + std::to_string(frame->frame_index));
  frame->image = ToBgr8(image);
  frame->status = FrameStatus::kOk;
  return Count(FrameStatus::kOk);
}

// ---------------------------------------------------------------------------

bool ImageFolderSourceOptions::Check(std::string* error) const {
  if (!(fps > 0.0) || !std::isfinite(fps)) return FailCheck(error, "fps must be > 0 (got " + FormatNumber(fps) + ")");
  return true;
}

ImageFolderSource::ImageFolderSource(const std::string& folder, const ImageFolderSourceOptions& options)
    : folder_(folder), options_(options) {
  ThrowIfInvalid(options_);
  std::error_code ec;
  if (!fs::exists(folder, ec)) throw InputError(folder, "no such image folder");
  if (!fs::is_directory(folder, ec)) throw InputError(folder, "not a folder");
  std::vector<fs::path> paths;
  for (fs::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec)) {
    if (it->is_regular_file(ec) && IsImageExtension(it->path())) paths.push_back(it->path());
  }
  if (ec) throw InputError(folder, "cannot list the folder: " + ec.message());
  if (paths.empty()) throw InputError(folder, "the folder holds no image file (.png, .jpg, ...)");
  std::sort(paths.begin(), paths.end(),
            [](const fs::path& a, const fs::path& b) { return a.filename().string() < b.filename().string(); });
  for (const fs::path& p : paths) files_.push_back(p.string());

  info_.fps = options_.fps;
  info_.frame_count = static_cast<int64_t>(files_.size());
  const cv::Mat first = cv::imread(files_.front(), cv::IMREAD_COLOR);
  if (!first.empty()) {
    CheckFrameSize(first.cols, first.rows, files_.front(), "the image size");
    info_.frame_size = first.size();
  }
}

FrameStatus ImageFolderSource::Read(VideoFrame* frame) {
  if (next_ >= files_.size()) {
    SetEnd(frame);
    return FrameStatus::kEndOfStream;
  }
  frame->frame_index = next_;
  frame->time_ns = static_cast<int64_t>(std::llround(static_cast<double>(next_) * 1e9 / options_.fps));
  cv::Mat image;
  try {
    image = cv::imread(files_[next_], cv::IMREAD_COLOR);
  } catch (const cv::Exception&) {
    image.release();
  }
  ++next_;
  if (image.empty()) {
    frame->status = FrameStatus::kDecodeFailed;
    frame->image.release();
    return Count(FrameStatus::kDecodeFailed);
  }
  CheckFrameSize(image.cols, image.rows, files_[next_ - 1], "the image size");
  frame->image = ToBgr8(image);
  frame->status = FrameStatus::kOk;
  return Count(FrameStatus::kOk);
}

// ---------------------------------------------------------------------------

void CheckFrameSize(double width, double height, const std::string& source, const std::string& where) {
  const std::string size = FormatNumber(width) + " x " + FormatNumber(height) + " px";
  if (!(width <= static_cast<double>(kMaxFrameSidePx)) || !(height <= static_cast<double>(kMaxFrameSidePx)))
    throw InputError(source, where + " is " + size + "; " + LimitText("each side of a frame", kMaxFrameSidePx, "px"));
  if (width * height > static_cast<double>(kMaxFramePixels))
    throw InputError(source, where + " is " + size + "; " + LimitText("a frame", kMaxFramePixels, "px in all"));
}

FrameRangeSource::FrameRangeSource(std::unique_ptr<FrameSource> inner, uint64_t first, uint64_t last)
    : inner_(std::move(inner)), first_(first), last_(last) {
  if (!inner_) throw std::invalid_argument("FrameRangeSource: null source");
  if (first > last)
    throw std::invalid_argument("FrameRangeSource: first frame " + std::to_string(first) + " after last " +
                                std::to_string(last));
  const FrameSourceInfo info = inner_->Info();
  if (info.frame_count >= 0 && first >= info.first_frame + static_cast<uint64_t>(info.frame_count)) {
    const std::string frames =
        info.first_frame == 0 ? std::to_string(info.frame_count) + " frames (numbered from 0)"
                              : "frames " + std::to_string(info.first_frame) + " to " +
                                    std::to_string(info.first_frame + static_cast<uint64_t>(info.frame_count) - 1);
    throw InputError(inner_->Description(),
                     "the frame range starts at frame " + std::to_string(first) + " but the stream has " + frames);
  }
}

FrameStatus FrameRangeSource::Read(VideoFrame* frame) {
  if (ended_) {
    SetEnd(frame);
    return FrameStatus::kEndOfStream;
  }
  while (true) {
    const FrameStatus status = inner_->Read(frame);
    if (status == FrameStatus::kEndOfStream) {
      ended_ = inner_ended_ = true;
      return FrameStatus::kEndOfStream;
    }
    if (frame->frame_index < first_) continue;
    if (frame->frame_index > last_) {
      ended_ = true;
      SetEnd(frame);
      return FrameStatus::kEndOfStream;
    }
    if (frame->frame_index == last_) ended_ = true;
    return Count(status);
  }
}

FrameSourceInfo FrameRangeSource::Info() const {
  FrameSourceInfo info = inner_->Info();
  const int64_t inner_end = static_cast<int64_t>(info.first_frame) + info.frame_count;  // one past its last
  info.first_frame = std::max(first_, info.first_frame);
  if (info.frame_count >= 0)
    info.frame_count = std::max<int64_t>(0, std::min<int64_t>(static_cast<int64_t>(last_) + 1, inner_end) -
                                                static_cast<int64_t>(info.first_frame));
  return info;
}

int64_t FrameRangeSource::FramesShortOfCount() const {
  if (!inner_ended_) return 0;
  const FrameSourceInfo info = inner_->Info();
  const int64_t inner_end = static_cast<int64_t>(info.first_frame) + info.frame_count;
  const int64_t past_range =
      info.frame_count >= 0 ? std::max<int64_t>(0, inner_end - static_cast<int64_t>(last_) - 1) : 0;
  return std::max<int64_t>(0, inner_->FramesShortOfCount() - past_range);
}

std::unique_ptr<FrameSource> OpenFrameSource(const std::string& spec) {
  static const std::string kCamera = "camera:";
  if (spec.rfind(kCamera, 0) == 0) {
    const std::string number = spec.substr(kCamera.size());
    const bool digits = !number.empty() && number.size() <= 6 &&
                        std::all_of(number.begin(), number.end(), [](unsigned char c) { return std::isdigit(c); });
    if (!digits) throw InputError(spec, "expected camera:<index> with a number");
    return std::make_unique<CameraSource>(std::stoi(number));
  }
  std::error_code ec;
  if (fs::is_directory(spec, ec)) return std::make_unique<ImageFolderSource>(spec);
  return std::make_unique<VideoFileSource>(spec);
}

}  // namespace hgpt::vision
