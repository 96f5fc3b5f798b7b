#pragma once
// The 2-D detector stage of docs/design.md 6 as an extension point: what every
// detector hands downstream (Detection: the six points as a core
// FrameObservation, a report and the frame) and the Detector interface that
// the pipeline and the GUI hold. The detectors:
//   SilhouetteDetector (vision/silhouette_detector.h): background
//     subtraction, star skeleton and temporal labelling;
//   PointsDetector (vision/points_detector.h): points given in a file.

#include <opencv2/core.hpp>

#include <cstdint>
#include <string>
#include <vector>

#include "core/tracking/observation.h"
#include "vision/video_source.h"

namespace hgpt::vision {

enum class DetectionStatus {
  kOk,             // one person blob
  kSeveralBlobs,   // a second blob of comparable size (several_blobs_min_fraction): the target (or largest) is used
  kNoPerson,       // no blob of at least min_blob_area_px; no points given for the frame
  kDecodeFailure,  // the frame could not be decoded (VideoFrame status)
  kWarmingUp,      // the frame trained the background model only
  kGiven,          // the points were given (a points file), not detected
  kTargetMerged,   // the followed target is merged with another person's blob: no points, its position predicted
};

// Short name of a status ("ok", "several_blobs", "no_person", "given", ...).
const char* DetectionStatusName(DetectionStatus status);

// A local maximum of the star skeleton's distance signal.
struct StarPeak {
  cv::Point2d point_px;        // contour point of the maximum
  double distance_px = 0.0;    // its distance from the centroid
  double prominence_px = 0.0;  // rise above the surrounding minima of the smoothed signal
  int sample = 0;              // index in the resampled contour
};

// How a detector came to its points. A silhouette detector fills every
// field; others set the status and leave the rest empty.
struct DetectorReport {
  DetectionStatus status = DetectionStatus::kNoPerson;
  int num_blobs = 0;               // blobs of at least min_blob_area_px
  double blob_area_px = 0.0;       // area of the chosen blob
  cv::Rect blob_box;               // bounding box of the chosen blob
  cv::Point2d centroid_px;         // centroid of the chosen blob
  cv::Mat foreground;              // CV_8UC1 0/255: cleaned foreground, every blob kept
  cv::Mat silhouette;              // CV_8UC1 0/255: the chosen blob, filled (empty when none)
  // The two masks are at the detector's working size (docs/detector.md:
  // Working size): frame pixels per mask pixel along x and y, (1, 1) when the
  // frame was not scaled down. Every other field is in frame pixels.
  cv::Point2d mask_scale{1.0, 1.0};
  std::vector<cv::Point> contour;  // outer contour of the chosen blob
  std::vector<StarPeak> peaks;     // every star-skeleton candidate
  // Which blob is the person, and why (docs/detector.md: One person,
  // followed): "the largest blob" without following, else the target
  // tracker's reason ("cost 0.12 (...)", "merged with another blob ...").
  std::string target_reason;
  // The number of the person followed (TargetChoice::target_id): a new number
  // is a new person, and the track stage then starts the tracker afresh
  // (docs/detector.md: A new person); -1 when no target is followed (no
  // person, or a detector that does not follow one).
  int target_id = -1;
  // The background model found a ghost (something it holds that has gone)
  // at this frame, and made it background (docs/detector.md: Ghosts).
  bool ghost_found = false;
  bool background_repaired = false;
};

// The ghosts of a run (docs/detector.md: Ghosts), counted from its
// detector reports: what `track` warns of and the GUI shows.
struct GhostTally {
  int64_t checks = 0;        // frames whose check confirmed a ghost, repaired or not
  int64_t first_frame = -1;  // frame number of the first of them (-1: none)
  int64_t repairs = 0;       // frames where a ghost became background
  void Add(const DetectorReport& report, uint64_t frame_index) {
    if (report.ghost_found && checks++ == 0) first_frame = static_cast<int64_t>(frame_index);
    repairs += report.background_repaired ? 1 : 0;
  }
};

// What the detector stage hands downstream.
struct Detection {
  FrameObservation observation;  // the six points (core type, no cv::Mat)
  DetectorReport report;
  cv::Mat image;                 // the input frame (shared, not copied), for overlays; may be empty
};

// A 2-D detector: a pipeline stage from frames to the six points. Stateful
// (background model, label history), so one thread at a time.
class Detector {
 public:
  virtual ~Detector();

  // One frame -> its detection (pipeline stage form). A frame that failed to
  // decode gives kDecodeFailure with no visible point.
  virtual Detection Process(VideoFrame frame) = 0;

  // A frame known to show the empty scene (background model); detectors
  // without one ignore it.
  virtual void LearnEmptyScene(const cv::Mat& image) {}

  // True once the detector can report points (background learned).
  virtual bool IsWarmedUp() const { return true; }

  // Forgets every frame seen.
  virtual void Reset() = 0;

  // Short name for reports ("silhouette", "points").
  virtual std::string Name() const = 0;
};

}  // namespace hgpt::vision
