#pragma once
// The star skeleton (Fujiyoshi & Lipton 1998) of a person's outer contour:
// the contour resampled by arc length, its distance from the centroid
// smoothed, and the local maxima of that signal that rise far enough above
// their surroundings (topographic prominence) as extremity candidates.

#include <opencv2/core.hpp>

#include <string>
#include <vector>

#include "vision/detector.h"

namespace hgpt::vision {

struct StarSkeletonOptions {
  // Contour points resampled by arc length before the distance signal (>= 32).
  int contour_samples = 256;
  // Width of the circular moving average on the distance signal, in samples
  // (odd, >= 1, <= contour_samples / 8).
  int smoothing_window = 7;
  // A local maximum is a candidate when it rises this far above the
  // surrounding minima (topographic prominence), as a fraction of the blob
  // height, in (0, 1).
  double min_peak_prominence = 0.02;

  // False (with the field and value in *error unless error is null) when a field is out of range.
  bool Check(std::string* error) const;
};

// Star skeleton of a closed contour: resamples it, smooths the distance from
// `center` and returns the local maxima with prominence >= min_prominence_px
// (Fujiyoshi & Lipton 1998), in contour order. Fewer than 3 points, or a
// contour of zero length, give none.
std::vector<StarPeak> StarSkeletonPeaks(const std::vector<cv::Point>& contour, const cv::Point2d& center,
                                        int num_samples, int smoothing_window, double min_prominence_px);

// The same with the options, for a blob `blob_height_px` tall: the minimum
// prominence is min_peak_prominence * blob_height_px.
std::vector<StarPeak> StarSkeletonPeaks(const std::vector<cv::Point>& contour, const cv::Point2d& center,
                                        double blob_height_px, const StarSkeletonOptions& options);

}  // namespace hgpt::vision
