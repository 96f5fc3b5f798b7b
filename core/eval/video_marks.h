#pragma once
// Hand marks of a video and the scoring of a tracked video against them
// (docs/formats.md: Marks JSON, and Video evaluation JSON): plain data and
// a pure function, so `hgptrack eval video` and its closed-form test share
// one scoring. The reader is vision/io/marks_io.h; the run that produces
// the stage points is pipeline/eval_video.h.

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/common/eigen_types.h"
#include "core/geometry/view_sphere.h"
#include "core/tracking/observation.h"

namespace hgpt {

// One marked frame. A point that is not marked (null, or the key left out)
// is empty. Hands and foot tips are unordered pairs: the order in the file
// says nothing about left and right.
// A true view or range of views. theta: [lo, hi] in [0, 360], lo > hi
// wraps through 0 (e.g. [350, 10]); phi: [lo, hi] in [-90, 90], lo <= hi.
struct ViewRange {
  double theta_lo_deg = 0.0;
  double theta_hi_deg = 0.0;
  double phi_lo_deg = 0.0;
  double phi_hi_deg = 0.0;
};

struct FrameMarks {
  uint64_t frame = 0;  // frame number, from 0, as OpenCV decodes the video
  std::optional<Vec2> head_top;
  std::optional<Vec2> pelvis;
  std::array<std::optional<Vec2>, 2> hands;
  std::array<std::optional<Vec2>, 2> foot_tips;
  // This frame's true view or range; it overrides the clip's (VideoMarks::view)
  // for a person whose view changes, as one crossing a wide picture does.
  std::optional<ViewRange> view;
  int64_t line = -1;  // 1-based line of the frame's key in the marks file (-1: unknown)
};

struct VideoMarks {
  std::string path;  // the file they came from (named in errors)
  int image_width = 0;
  int image_height = 0;
  std::optional<ViewRange> view;
  std::vector<FrameMarks> frames;  // increasing frame numbers
};

// Great-circle distance in degrees from `view` to the nearest view of
// `range` (0 inside it). theta wraps at 360.
double ViewRangeDistanceDeg(const ViewAngles& view, const ViewRange& range);

// One stage's 2-D points for one frame, in the tracked-point order (head,
// left hand, right hand, left foot, right foot, pelvis); `visible` false: the
// stage reported nothing there. `has_view`: the stage estimates a view.
struct StageFramePoints {
  uint64_t frame = 0;
  std::array<Vec2, kNumTrackedPoints> points_px = ZeroTrackedPoints();
  std::array<bool, kNumTrackedPoints> visible{};
  bool has_view = false;
  ViewAngles view;
};

// A stage's points over the clip ("detector": what the detector saw;
// "estimate": the tracker's pose reprojected), frames in increasing order.
// A marked frame the stage has no entry for counts as nothing reported.
// `pelvis_shift_height` moves the stage's pelvis before it is scored, in
// units of the frame's body height (+v down): for a stage whose pelvis is
// another point than the marks' middle of the hip joints, such as the
// detector's, which aims at the CMU root (docs/formats.md: Video evaluation
// JSON).
struct StagePoints {
  std::string name;
  std::vector<StageFramePoints> frames;
  Vec2 pelvis_shift_height = Vec2::Zero();
};

// Where a frame's body height came from (docs/formats.md: Video evaluation JSON).
enum class HeightSource { kFeet, kClipMedian };

// The error of one marked point: empty when the stage did not report it.
struct MarkedPointError {
  std::string point;  // "head_top", "hand", "foot_tip", "pelvis"
  std::optional<double> error_px;
};

struct FrameScore {
  uint64_t frame = 0;
  double height_px = 0.0;
  HeightSource height_source = HeightSource::kFeet;
  std::vector<MarkedPointError> points;  // one per marked point
  std::optional<double> view_error_deg;  // when the marks give a view and the stage estimated one
};

// Figures over the marked points of one kind (or all of them).
struct PointTally {
  int marked = 0;     // marked points
  int reported = 0;   // of those, reported by the stage
  int correct = 0;    // reported within pck_fraction x body height
  double sum_px = 0.0;      // over the reported ones
  double sum_height = 0.0;  // error / body height, over the reported ones
  // Fraction of the marked points within the threshold (unreported = wrong).
  double Pck() const { return marked > 0 ? static_cast<double>(correct) / marked : 0.0; }
  double MeanPx() const { return reported > 0 ? sum_px / reported : 0.0; }
  double MeanHeightFraction() const { return reported > 0 ? sum_height / reported : 0.0; }
};

struct StageScore {
  std::string name;
  Vec2 pelvis_shift_height = Vec2::Zero();  // as given in StagePoints
  PointTally all;
  PointTally head_top, hands, foot_tips, pelvis;
  int view_frames = 0;          // marked frames with a view error
  double mean_view_error_deg = 0.0;
  double max_view_error_deg = 0.0;
  // The view once the start is over (docs/formats.md: eval video): the mean
  // over the later half of those frames (the last view_frames - view_frames / 2
  // of them; the only one when there is one), and the last one's error.
  double late_view_error_deg = 0.0;
  double final_view_error_deg = 0.0;
  std::vector<FrameScore> frames;
};

struct VideoScore {
  double pck_fraction = 0.1;
  double median_height_px = 0.0;  // over the frames whose height comes from their feet
  int frames_with_feet_height = 0;
  int marked_frames = 0;
  std::vector<StageScore> stages;  // in the order given
};

// Scores every stage against the marks: per marked frame, the body height
// is the distance from head_top to the lower foot tip (larger v); a frame
// without head_top or without a foot tip takes the median over the frames
// that have both. Hands and foot tips are matched with the better of the two
// left/right assignments (more matched points first, then the smaller sum of
// errors). A stage's pelvis is moved by its pelvis_shift_height x the
// frame's height first. A point is correct when its error is at most pck_fraction x the
// frame's height. Throws InputError naming marks.path when no frame gives a
// height; std::invalid_argument for pck_fraction <= 0 or stage frames out of
// order.
VideoScore ScoreAgainstMarks(const VideoMarks& marks, const std::vector<StagePoints>& stages,
                             double pck_fraction = 0.1);

// "feet" or "clip_median" (docs/formats.md: Video evaluation JSON).
const char* HeightSourceName(HeightSource source);

}  // namespace hgpt
