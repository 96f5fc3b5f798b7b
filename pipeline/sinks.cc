#include "pipeline/sinks.h"

#include <opencv2/imgcodecs.hpp>

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <utility>

#include "core/common/error.h"
#include "pipeline/output_files.h"

namespace hgpt::pipeline {

TrackOutputFrame ToTrackRecord(const TrackedFrame& f) {
  TrackOutputFrame out;
  out.estimate = f.estimate;
  out.observation = f.detection.observation;
  out.step_ms = f.track_ms;
  out.detection = vision::DetectionStatusName(f.detection.report.status);
  out.target = f.detection.report.target_reason;
  out.target_id = f.detection.report.target_id;
  out.tracker_restarted = f.tracker_restarted;
  out.background_repaired = f.detection.report.background_repaired;
  out.joints_m = PelvisRelativeJoints(f.pose);
  return out;
}

namespace {

double NowS() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

std::string ErrnoText(int err) { return err != 0 ? std::strerror(err) : "no system error"; }

}  // namespace

// One output file written through a buffer that is handed to the kernel at
// each Flush(), so a killed process leaves every flushed byte on disk.
class TrackFileSink::Stream {
 public:
  explicit Stream(std::string path) : path_(std::move(path)) {
    MakeParentDirectories(path_);
    file_ = std::fopen(path_.c_str(), "wb");
    if (file_ == nullptr) throw InputError(path_, "cannot open for writing: " + ErrnoText(errno));
  }
  ~Stream() {
    if (file_ != nullptr) std::fclose(file_);
  }
  Stream(const Stream&) = delete;
  Stream& operator=(const Stream&) = delete;

  void Append(const std::string& text) {
    if (!failed_) buffer_ += text;
  }
  int64_t Size() const { return written_ + static_cast<int64_t>(buffer_.size()); }
  bool failed() const { return failed_; }
  const std::string& path() const { return path_; }

  void Flush() {
    if (failed_ || file_ == nullptr) return;
    errno = 0;
    if (!buffer_.empty() && std::fwrite(buffer_.data(), 1, buffer_.size(), file_) != buffer_.size()) Fail("cannot write");
    if (std::fflush(file_) != 0) Fail("cannot write");
    written_ += static_cast<int64_t>(buffer_.size());
    buffer_.clear();
    // Writes to a file whose folder was deleted still succeed, into a file
    // nobody can open: stop instead of losing every later frame silently.
    struct stat st {};
    if (fstat(fileno(file_), &st) == 0 && st.st_nlink == 0) {
      errno = 0;
      Fail("the file was deleted while being written (or its folder was)");
    }
  }
  // Overwrites bytes already written (the BVH frame count).
  void Overwrite(int64_t offset, const std::string& text) {
    Flush();
    if (failed_) return;
    errno = 0;
    if (fseeko(file_, static_cast<off_t>(offset), SEEK_SET) != 0 ||
        std::fwrite(text.data(), 1, text.size(), file_) != text.size() || std::fflush(file_) != 0 ||
        fseeko(file_, 0, SEEK_END) != 0)
      Fail("cannot update the frame count");
  }
  void Close() {
    Flush();
    if (file_ == nullptr) return;
    std::FILE* f = file_;
    file_ = nullptr;
    errno = 0;
    if (std::fclose(f) != 0 && !failed_) Fail("cannot close");
  }

 private:
  [[noreturn]] void Fail(const char* what) {
    const int err = errno;
    failed_ = true;
    buffer_.clear();
    throw InputError(path_, err != 0 ? std::string(what) + ": " + std::strerror(err) : std::string(what));
  }

  std::string path_;
  std::FILE* file_ = nullptr;
  std::string buffer_;
  int64_t written_ = 0;
  bool failed_ = false;
};

TrackFileSink::TrackFileSink(TrackFilePaths paths, const HierarchicalModelSet& models, double fps,
                             std::string tracker_name, TrackFileOptions options, uint64_t first_frame)
    : paths_(std::move(paths)), models_(models), fps_(fps), tracker_name_(std::move(tracker_name)),
      options_(std::move(options)), first_frame_(first_frame) {
  ThrowIfInvalid(options_);
  if (!paths_.json.empty() && paths_.jsonl.empty())
    throw std::invalid_argument("TrackFileSink: " + paths_.json + " is made from JSON Lines: give their path too");
  if (!(fps_ > 0.0)) throw std::invalid_argument("TrackFileSink: fps must be > 0");
}

TrackFileSink::~TrackFileSink() = default;

void TrackFileSink::Open() {
  // Every file is opened (and its header flushed) before any frame, so an
  // error names the first file that cannot be made.
  if (!paths_.bvh.empty()) {
    BvhWriteOptions bvh;
    bvh.length_unit_m = options_.bvh_unit_m;
    bvh_formatter_ = std::make_unique<BvhFormatter>(models_.skeleton, fps_, bvh);
    bvh_motion_ = std::make_unique<TrackBvhMotion>(models_, options_);
    std::string placeholder = "0";
    placeholder.resize(kBvhFrameCountWidth, ' ');
    const std::string header = bvh_formatter_->Header(placeholder);
    bvh_count_offset_ = static_cast<int64_t>(header.rfind("Frames: ")) + 8;
    bvh_ = std::make_unique<Stream>(paths_.bvh);
    bvh_->Append(header);
  }
  if (!paths_.csv.empty()) {
    csv_ = std::make_unique<Stream>(paths_.csv);
    csv_->Append(TrackCsvHeader(models_, options_));
  }
  if (!paths_.jsonl.empty()) {
    nlohmann::json header = TrackJsonHeader(models_, fps_, tracker_name_, options_);
    header["format"] = "hgptrack-track-lines";
    jsonl_ = std::make_unique<Stream>(paths_.jsonl);
    jsonl_->Append(header.dump() + "\n");
  }
}

void TrackFileSink::Flush() {
  // The JSON Lines last: a frame there is in the BVH and CSV too.
  std::exception_ptr first;
  for (Stream* s : {bvh_.get(), csv_.get(), jsonl_.get()}) {
    if (s == nullptr) continue;
    try {
      s->Flush();
    } catch (...) {
      if (!first) first = std::current_exception();
    }
  }
  last_flush_s_ = NowS();
  if (first) std::rethrow_exception(first);
}

void TrackFileSink::Write(const TrackedFrame& frame) {
  if (closed_) throw std::logic_error("TrackFileSink: Write after Close");
  if (frame.estimate.frame_index < first_frame_) return;
  if (!opened_) {
    opened_ = true;
    last_flush_s_ = NowS();  // the headers go out with the first frames
    Open();
  }
  const TrackOutputFrame record = ToTrackRecord(frame);
  if (bvh_) bvh_->Append(bvh_formatter_->FrameLine(bvh_motion_->Next(record)));
  if (csv_) csv_->Append(TrackCsvRow(models_, record));
  if (jsonl_) jsonl_->Append(TrackJsonFrame(models_, record).dump() + "\n");
  ++frames_;
  if (NowS() - last_flush_s_ >= kFlushIntervalS) Flush();
}

void TrackFileSink::Close() {
  if (closed_) return;
  closed_ = true;
  if (!opened_) return;
  std::exception_ptr first;
  const auto attempt = [&first](const auto& action) {
    try {
      action();
    } catch (...) {
      if (!first) first = std::current_exception();
    }
  };
  attempt([&] { Flush(); });
  if (bvh_) {
    std::string count = std::to_string(bvh_formatter_->FramesFormatted());
    count.resize(kBvhFrameCountWidth, ' ');
    attempt([&] { bvh_->Overwrite(bvh_count_offset_, count); });
  }
  for (Stream* s : {bvh_.get(), csv_.get(), jsonl_.get()})
    if (s != nullptr) attempt([&] { s->Close(); });
  if (!paths_.json.empty() && jsonl_ && !jsonl_->failed())
    attempt([&] { WriteTrackJsonFromLines(paths_.jsonl, paths_.json); });
  if (first) std::rethrow_exception(first);
}

int64_t WriteTrackJsonFromLines(const std::string& jsonl_path, const std::string& json_path, int64_t max_frames) {
  std::ifstream in(jsonl_path, std::ios::binary);
  if (!in) throw InputError(jsonl_path, "cannot open: " + ErrnoText(errno));
  std::string line;
  if (!std::getline(in, line) || in.eof()) throw InputError(jsonl_path, 1, "no complete header line");
  nlohmann::json header = nlohmann::json::parse(line, nullptr, false);
  if (!header.is_object() || header.value("format", "") != "hgptrack-track-lines")
    throw InputError(jsonl_path, 1, "not an hgptrack-track-lines header");
  header["format"] = "hgptrack-track";
  // Through a temporary file renamed at the end, so a half-written document
  // never has the final name; a path that is not a regular file (a device, a
  // pipe) cannot be replaced and is written directly.
  std::error_code ec;
  const auto status = std::filesystem::status(json_path, ec);
  const bool direct = !ec && std::filesystem::exists(status) && !std::filesystem::is_regular_file(status);
  const std::string tmp = direct ? json_path : json_path + ".tmp";
  MakeParentDirectories(json_path);
  std::FILE* out = std::fopen(tmp.c_str(), "wb");
  if (out == nullptr) throw InputError(json_path, "cannot open for writing: " + ErrnoText(errno));
  const auto put = [&](const std::string& text) {
    if (std::fwrite(text.data(), 1, text.size(), out) != text.size()) {
      const int err = errno;
      std::fclose(out);
      if (!direct) std::remove(tmp.c_str());
      throw InputError(json_path, "cannot write: " + ErrnoText(err));
    }
  };
  put(TrackJsonDocumentHead(header));
  int64_t frames = 0;
  int64_t line_number = 1;
  while ((max_frames < 0 || frames < max_frames) && std::getline(in, line)) {
    ++line_number;
    // A last line without its newline is a frame cut off mid-write: left out.
    if (in.eof()) break;
    if (!nlohmann::json::accept(line)) {
      std::fclose(out);
      if (!direct) std::remove(tmp.c_str());
      throw InputError(jsonl_path, line_number, "a frame line that does not parse");
    }
    put(TrackJsonDocumentFrame(line, frames == 0));
    ++frames;
  }
  put(TrackJsonDocumentTail());
  errno = 0;
  if (std::fflush(out) != 0 || (!direct && fsync(fileno(out)) != 0)) {
    const int err = errno;
    std::fclose(out);
    if (!direct) std::remove(tmp.c_str());
    throw InputError(json_path, "cannot write: " + ErrnoText(err));
  }
  if (std::fclose(out) != 0) {
    if (!direct) std::remove(tmp.c_str());
    throw InputError(json_path, "cannot close: " + ErrnoText(errno));
  }
  if (direct) return frames;
  if (std::rename(tmp.c_str(), json_path.c_str()) != 0) {
    const int err = errno;
    std::remove(tmp.c_str());
    throw InputError(json_path, "cannot rename " + tmp + " to it: " + ErrnoText(err));
  }
  return frames;
}

void OverlayVideoSink::Write(const TrackedFrame& frame) {
  if (!frame.composed.empty()) writer_.Write(frame.composed);
}

void SnapshotSink::Write(const TrackedFrame& frame) {
  if (frame.estimate.frame_index != frame_index_ || frame.composed.empty()) return;
  if (!cv::imwrite(path_, frame.composed)) throw InputError(path_, "cannot write the PNG snapshot");
}

}  // namespace hgpt::pipeline
