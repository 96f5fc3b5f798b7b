#pragma once
// The background of a clip without an empty opening (docs/detector.md:
// Background): frames sampled evenly over a video file or image folder, their
// per-pixel temporal median as the clean plate, and the seeding of a
// SilhouetteDetector from it (or from a plate the user gives), so that a
// person in view from frame 0 is found at once.

#include <opencv2/core.hpp>

#include <string>
#include <vector>

#include "vision/silhouette_detector.h"

namespace hgpt::vision {

// Up to `num_frames` (>= 1) frames spread evenly over the video file or image
// folder `spec` (frame k of n at (k + 0.5) / n of the clip; a video seeks to
// each). Frames that fail to decode are left out. Throws InputError naming
// `spec` when it cannot be opened, its frame count is unknown, or fewer than
// 3 frames could be read; std::invalid_argument for num_frames < 1.
std::vector<cv::Mat> SampleClipFrames(const std::string& spec, int num_frames);

// The per-pixel, per-channel median of `frames` (CV_8UC3, one size; for an
// even count the upper median). Throws std::invalid_argument when `frames`
// is empty or they differ in type or size.
cv::Mat TemporalMedian(const std::vector<cv::Mat>& frames);

// The per-pixel temporal mode of `frames` (CV_8UC3, one size): for each
// pixel, the sample that the most samples agree with (largest channel
// difference at most `tolerance_levels`), averaged with those that agree
// (ties: the earlier sample). Unlike the median it keeps the background where
// people stood still for more than half the clip, one after another, since
// each of them differs from the others. Throws std::invalid_argument like
// TemporalMedian, or for a tolerance outside (0, 255].
cv::Mat TemporalMode(const std::vector<cv::Mat>& frames, double tolerance_levels);

// A background image file (any format imread reads), as CV_8UC3. Throws
// InputError naming the file when it cannot be read.
cv::Mat ReadBackgroundImage(const std::string& path);

// Seeds `detector` for the source `spec` (a video file, image folder or
// camera:N) and returns one line saying how, for the log:
//  - with `plate_path`: that image is the background (an InputError when its
//    size differs from `frame_size`, unless that is 0 x 0); for a file or
//    folder, sampled frames give the model the scene's noise;
//  - else, for a file or folder with options().clip_background: the mode (TemporalMode) of
//    options().clip_background_frames sampled frames, taken at the detector's
//    working size (SilhouetteDetector::ToWorkingSize);
//  - else nothing is seeded and the detector warms up on the first frames
//    (a camera, or clip_background off).
std::string SeedBackgroundForSource(SilhouetteDetector* detector, const std::string& spec,
                                    const std::string& plate_path, cv::Size frame_size);

}  // namespace hgpt::vision
