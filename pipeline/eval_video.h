#pragma once
// `hgptrack eval video`: a video tracked on the product's frame path
// (RunVideoTrackingInto, as `track VIDEO`), scored against hand marks
// (core/eval/video_marks.h). Two rows: the detector's points and the
// tracker's estimate reprojected as the overlay draws it, so a table shows
// which stage loses accuracy. The JSON is docs/formats.md: Video evaluation
// JSON.

#include <nlohmann/json.hpp>

#include <array>
#include <atomic>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/common/progress.h"
#include "core/eval/video_marks.h"
#include "core/mocap/extremities.h"
#include "pipeline/sinks.h"
#include "pipeline/video_pipeline.h"
#include "vision/video_source.h"

namespace hgpt::pipeline {

// The six tracked points of a frame's estimate in the image: the pose's head
// top, hand tips, foot tips and pelvis, by weak perspective at the estimated
// view and scale about the pelvis anchor (pipeline/reprojection.h, the
// overlay's reprojection). Empty when the overlay draws no estimate (not
// started, no anchor).
std::optional<std::array<Vec2, kNumTrackedPoints>> ReprojectedTrackedPoints(const TrackedFrame& frame,
                                                                            const ExtremityJoints& joints);

// The middle of the estimate's hip joints in the image, reprojected as the
// points above: where hand marks put the pelvis (docs/formats.md: Marks
// JSON). Empty when ReprojectedTrackedPoints is.
std::optional<Vec2> ReprojectedMidHipPx(const TrackedFrame& frame, const HipJoints& hips);

// A sink that keeps, per frame, the detector's points ("detector") and the
// reprojected estimate with its view ("estimate"): 2 x 6 points a frame, no
// image. Both pelvises are scored as the marks', the middle of the hips:
// the estimate's is its pose's mid-hip (ReprojectedMidHipPx), the
// detector's, which aims at the root, is moved down by the model skeleton's
// RestMidHipDropFraction (StagePoints::pelvis_shift_height).
class StagePointsSink : public FrameSink {
 public:
  explicit StagePointsSink(const HierarchicalModelSet& models);
  void Write(const TrackedFrame& frame) override;
  void Close() override {}
  const StagePoints& detector() const { return detector_; }
  const StagePoints& estimate() const { return estimate_; }

 private:
  ExtremityJoints joints_;
  HipJoints hips_;
  StagePoints detector_{"detector", {}};
  StagePoints estimate_{"estimate", {}};
};

struct EvalVideoOptions {
  VideoTrackOptions track;    // the frame path's options, as `track VIDEO` builds them
  double pck_fraction = 0.1;  // a point is correct within this fraction of the body height; (0, 1]
  bool Check(std::string* error) const;
};

struct EvalVideoResult {
  VideoScore score;
  VideoTrackResult run;  // the pipeline's figures (frames, detector statuses, timings)
};

// Checks the marks against the source before tracking: the image size must
// be the video's, and a marked frame must be within the frames it states
// (from info.first_frame, frame_count of them; when it states a count). InputError naming the marks file and the
// frame's line otherwise.
void CheckMarksAgainstSource(const VideoMarks& marks, const vision::FrameSourceInfo& info,
                             const std::string& video);

// Tracks `source` (a silhouette detector on options.track.detector when
// `detector` is null) into `sinks` plus the stage-points sink, then scores.
// A marked frame past the frames read (counted from the source's
// first_frame) is an InputError naming the marks
// file and its line (also after a stop, so a partial run is not scored as a
// whole). Stage errors are rethrown as by RunVideoTrackingInto.
EvalVideoResult EvaluateVideo(vision::FrameSource& source, vision::Detector* detector,
                              const HierarchicalModelSet& models, const VideoMarks& marks,
                              const EvalVideoOptions& options, const std::vector<FrameSink*>& sinks = {},
                              const std::atomic<bool>* stop = nullptr, const ProgressCallback& progress = {});

// What the JSON names besides the score.
struct EvalVideoInfo {
  std::string hgptrack_version;
  std::string video;
  std::string marks;
  std::string model;
  std::string tracker;
  int num_particles = 0;
  std::optional<ViewAngles> view_prior;  // --view, when given
  int64_t frames_tracked = 0;
  std::optional<std::pair<uint64_t, uint64_t>> frame_range;  // --frame-range FIRST LAST, when given
};

// The document of docs/formats.md: Video evaluation JSON.
nlohmann::json EvalVideoJson(const VideoScore& score, const EvalVideoInfo& info, const std::optional<ViewRange>& view);

// The table `eval video` prints: one row per stage.
std::string FormatEvalVideoTable(const VideoScore& score);

}  // namespace hgpt::pipeline
