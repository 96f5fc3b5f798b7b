#include "vision/clip_background.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <stdexcept>
#include <system_error>

#include "core/common/error.h"
#include "core/common/parallel_for.h"

namespace hgpt::vision {
namespace {

bool IsCamera(const std::string& spec) { return spec.rfind("camera:", 0) == 0; }

// Index of sample k of n in a clip of `count` frames: the middle of the k-th
// of n equal parts, so the samples avoid the first and last frames alike.
int64_t SampleIndex(int k, int n, int64_t count) {
  return std::min<int64_t>(count - 1, static_cast<int64_t>((k + 0.5) * static_cast<double>(count) / n));
}

}  // namespace

std::vector<cv::Mat> SampleClipFrames(const std::string& spec, int num_frames) {
  if (num_frames < 1) throw std::invalid_argument("SampleClipFrames: num_frames must be >= 1");
  std::vector<cv::Mat> frames;
  std::vector<std::string> where;  // each sample's file, or its frame number, for the size check's message
  std::error_code ec;
  if (std::filesystem::is_directory(spec, ec)) {
    const ImageFolderSource folder(spec);
    const auto& files = folder.Files();
    const int64_t count = static_cast<int64_t>(files.size());
    int64_t last = -1;
    for (int k = 0; k < num_frames; ++k) {
      const int64_t i = SampleIndex(k, num_frames, count);
      if (i == last) continue;
      last = i;
      cv::Mat image = cv::imread(files[static_cast<size_t>(i)], cv::IMREAD_UNCHANGED);
      if (image.empty()) continue;
      frames.push_back(ToBgr8(image));
      where.push_back(files[static_cast<size_t>(i)]);
    }
  } else {
    cv::VideoCapture capture;
    if (!capture.open(spec, cv::CAP_FFMPEG) || !capture.isOpened())
      throw InputError(spec, "cannot open the video to sample its background");
    const double stated = capture.get(cv::CAP_PROP_FRAME_COUNT);
    if (!(stated >= 1.0) || !std::isfinite(stated))
      throw InputError(spec, "the video's frame count is unknown, so its background cannot be sampled; give "
                             "--background IMAGE or --detector-clip-background 0 (warm up on an empty opening)");
    const int64_t count = static_cast<int64_t>(stated);
    int64_t last = -1;
    for (int k = 0; k < num_frames; ++k) {
      const int64_t i = SampleIndex(k, num_frames, count);
      if (i == last) continue;
      last = i;
      cv::Mat image;
      // A seek lands on the frame (FFmpeg decodes on from the keyframe before
      // it): a few GOPs of decoding per sample, not the whole clip.
      if (!capture.set(cv::CAP_PROP_POS_FRAMES, static_cast<double>(i))) continue;
      if (!capture.read(image) || image.empty()) continue;
      frames.push_back(ToBgr8(image));
      where.push_back("frame " + std::to_string(i));
    }
  }
  if (frames.size() < 3)
    throw InputError(spec, "only " + std::to_string(frames.size()) + " of " + std::to_string(num_frames) +
                               " frames sampled for the background could be read (at least 3 are needed)");
  const auto size_text = [](const cv::Mat& m) { return std::to_string(m.cols) + "x" + std::to_string(m.rows); };
  for (size_t k = 1; k < frames.size(); ++k) {
    if (frames[k].size() != frames.front().size())
      throw InputError(spec, where[k] + " is " + size_text(frames[k]) + " but " + where.front() + " is " +
                                 size_text(frames.front()) +
                                 ": the sampled frames differ in size, so they have no common background");
  }
  return frames;
}

cv::Mat TemporalMedian(const std::vector<cv::Mat>& frames) {
  if (frames.empty()) throw std::invalid_argument("TemporalMedian: no frames");
  const cv::Size size = frames.front().size();
  for (const cv::Mat& f : frames) {
    if (f.type() != CV_8UC3 || f.size() != size)
      throw std::invalid_argument("TemporalMedian: expected CV_8UC3 frames of one size");
  }
  const size_t n = frames.size();
  cv::Mat out(size, CV_8UC3);
  // A 256-bin count per value is slower than nth_element on a few dozen
  // values; the values of one pixel are gathered into a small buffer.
  // Rows go through ParallelFor (TBB, with the fork and join shown to
  // ThreadSanitizer), not cv::parallel_for_: OpenCV's pool lives in an
  // uninstrumented library and TSan reports its hand-over as a race.
  ParallelFor(0, size.height, [&](int y) {
    std::vector<uchar> values(n);
    {
      uchar* dst = out.ptr<uchar>(y);
      for (int x = 0; x < size.width * 3; ++x) {
        for (size_t i = 0; i < n; ++i) values[i] = frames[i].ptr<uchar>(y)[x];
        std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(n / 2), values.end());
        dst[x] = values[n / 2];
      }
    }
  });
  return out;
}

cv::Mat TemporalMode(const std::vector<cv::Mat>& frames, double tolerance_levels) {
  if (frames.empty()) throw std::invalid_argument("TemporalMode: no frames");
  if (!(tolerance_levels > 0.0 && tolerance_levels <= 255.0))
    throw std::invalid_argument("TemporalMode: tolerance_levels must be in (0, 255]");
  const cv::Size size = frames.front().size();
  for (const cv::Mat& f : frames) {
    if (f.type() != CV_8UC3 || f.size() != size)
      throw std::invalid_argument("TemporalMode: expected CV_8UC3 frames of one size");
  }
  const size_t n = frames.size();
  const int tolerance = static_cast<int>(std::floor(tolerance_levels));
  cv::Mat out(size, CV_8UC3);
  ParallelFor(0, size.height, [&](int y) {  // see TemporalMedian
    std::vector<const cv::Vec3b*> row(n);
    {
      for (size_t i = 0; i < n; ++i) row[i] = frames[i].ptr<cv::Vec3b>(y);
      cv::Vec3b* dst = out.ptr<cv::Vec3b>(y);
      for (int x = 0; x < size.width; ++x) {
        size_t best = 0;
        int best_support = -1;
        for (size_t i = 0; i < n; ++i) {
          const cv::Vec3b a = row[i][x];
          int support = 0;
          for (size_t j = 0; j < n; ++j) {
            const cv::Vec3b b = row[j][x];
            const int d = std::max({std::abs(a[0] - b[0]), std::abs(a[1] - b[1]), std::abs(a[2] - b[2])});
            support += d <= tolerance ? 1 : 0;
          }
          if (support > best_support) {
            best_support = support;
            best = i;
          }
        }
        const cv::Vec3b a = row[best][x];
        std::array<int, 3> sum{0, 0, 0};
        int count = 0;
        for (size_t j = 0; j < n; ++j) {
          const cv::Vec3b b = row[j][x];
          if (std::max({std::abs(a[0] - b[0]), std::abs(a[1] - b[1]), std::abs(a[2] - b[2])}) > tolerance) continue;
          for (int c = 0; c < 3; ++c) sum[c] += b[c];
          ++count;
        }
        for (int c = 0; c < 3; ++c) dst[x][c] = static_cast<uchar>((sum[c] + count / 2) / count);
      }
    }
  });
  return out;
}

cv::Mat ReadBackgroundImage(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw InputError(path, "no such background image file");
  cv::Mat image = cv::imread(path, cv::IMREAD_UNCHANGED);
  if (image.empty()) throw InputError(path, "cannot be read as an image");
  if (image.channels() != 1 && image.channels() != 3 && image.channels() != 4)
    throw InputError(path, "expected a grey, colour or colour+alpha image (got " +
                               std::to_string(image.channels()) + " channels)");
  return ToBgr8(image);
}

std::string SeedBackgroundForSource(SilhouetteDetector* detector, const std::string& spec,
                                    const std::string& plate_path, cv::Size frame_size) {
  if (detector == nullptr) throw std::invalid_argument("SeedBackgroundForSource: null detector");
  const DetectorOptions& o = detector->options();
  const bool clip = !IsCamera(spec);
  if (!plate_path.empty()) {
    cv::Mat plate = ReadBackgroundImage(plate_path);
    if (frame_size.area() > 0 && plate.size() != frame_size)
      throw InputError(plate_path, "the background image is " + std::to_string(plate.cols) + "x" +
                                       std::to_string(plate.rows) + " but the frames of " + spec + " are " +
                                       std::to_string(frame_size.width) + "x" + std::to_string(frame_size.height));
    std::vector<cv::Mat> samples;
    if (clip && o.clip_background) samples = SampleClipFrames(spec, o.clip_background_frames);
    detector->SeedBackground(plate, samples);
    return "background: " + plate_path + (samples.empty() ? "" : ", with the noise of " +
                                                                     std::to_string(samples.size()) +
                                                                     " frames sampled over the clip");
  }
  if (!clip || !o.clip_background)
    return "background: learned from the first " + std::to_string(o.warmup_frames) +
           " frames (they should show the empty scene)";
  std::vector<cv::Mat> samples = SampleClipFrames(spec, o.clip_background_frames);
  // The mode at the detector's working size (docs/detector.md: Working size):
  // the plate the model sees, at a fraction of the cost for a large frame.
  const cv::Size full = samples.front().size();
  for (cv::Mat& sample : samples) sample = detector->ToWorkingSize(sample);
  const cv::Mat plate = TemporalMode(samples, o.clip_background_clean_threshold);
  detector->SeedBackground(plate, samples);
  const std::string at = plate.size() == full ? std::string()
                                               : " at the working size " + std::to_string(plate.cols) + "x" +
                                                     std::to_string(plate.rows);
  return "background: mode of " + std::to_string(samples.size()) + " frames sampled over the clip" + at;
}

}  // namespace hgpt::vision
