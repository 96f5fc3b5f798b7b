// `eval video`: the frame path scored against hand marks (pipeline/eval_video.h).
#include "pipeline/eval_video.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "core/common/error.h"
#include "core/geometry/view_sphere.h"
#include "pipeline/reprojection.h"

namespace hgpt::pipeline {

std::optional<std::array<Vec2, kNumTrackedPoints>> ReprojectedTrackedPoints(const TrackedFrame& frame,
                                                                            const ExtremityJoints& joints) {
  const PoseEstimate& e = frame.estimate;
  if (!e.started || !(e.scale_px_per_m > 0.0) || frame.pose.position_m.empty()) return std::nullopt;
  const std::optional<Vec2> anchor = EstimateAnchorPx(frame.detection, e);
  if (!anchor) return std::nullopt;
  const Eigen::Matrix<double, 3, kNumTrackedPoints> p = ExtremityPositions(frame.pose, joints);
  const Vec3 pelvis = frame.pose.position_m[0];
  const EstimateProjection projection(e, *anchor);
  std::array<Vec2, kNumTrackedPoints> out = ZeroTrackedPoints();
  for (int j = 0; j < kNumTrackedPoints; ++j)
    if (!projection.Project(p.col(j), pelvis, &out[j])) return std::nullopt;
  return out;
}

std::optional<Vec2> ReprojectedMidHipPx(const TrackedFrame& frame, const HipJoints& hips) {
  const PoseEstimate& e = frame.estimate;
  if (!e.started || !(e.scale_px_per_m > 0.0) || frame.pose.position_m.empty()) return std::nullopt;
  const std::optional<Vec2> anchor = EstimateAnchorPx(frame.detection, e);
  if (!anchor) return std::nullopt;
  Vec2 px;
  if (!EstimateProjection(e, *anchor).Project(MidHipPosition(frame.pose, hips), frame.pose.position_m[0], &px))
    return std::nullopt;
  return px;
}

StagePointsSink::StagePointsSink(const HierarchicalModelSet& models)
    : joints_(FindExtremityJoints(models.skeleton)), hips_(FindHipJoints(models.skeleton)) {
  detector_.pelvis_shift_height = Vec2(0.0, RestMidHipDropFraction(models.skeleton));
}

void StagePointsSink::Write(const TrackedFrame& frame) {
  const FrameObservation& obs = frame.detection.observation;
  StageFramePoints d;
  d.frame = obs.frame_index;
  d.points_px = obs.points_px;
  d.visible = obs.visible;
  detector_.frames.push_back(d);
  StageFramePoints e;
  e.frame = obs.frame_index;
  if (const auto points = ReprojectedTrackedPoints(frame, joints_)) {
    e.points_px = *points;
    e.points_px[static_cast<int>(Extremity::kPelvis)] = *ReprojectedMidHipPx(frame, hips_);
    e.visible.fill(true);
  }
  if (frame.estimate.started) {
    e.has_view = true;
    e.view = frame.estimate.view;
  }
  estimate_.frames.push_back(e);
}

bool EvalVideoOptions::Check(std::string* error) const {
  std::string sub;
  if (!track.Check(&sub)) {
    if (error) *error = "track." + sub;
    return false;
  }
  if (!(pck_fraction > 0.0 && pck_fraction <= 1.0)) {
    if (error) *error = "pck_fraction must be in (0, 1] (got " + std::to_string(pck_fraction) + ")";
    return false;
  }
  return true;
}

namespace {

std::string FrameError(const FrameMarks& m, uint64_t first, int64_t frames, const std::string& video) {
  if (first == 0)
    return "frame " + std::to_string(m.frame) + " is past the end of " + video + " (" + std::to_string(frames) +
           " frames, numbered from 0)";
  const uint64_t end = first + static_cast<uint64_t>(std::max<int64_t>(frames, 0));
  return "frame " + std::to_string(m.frame) + " is outside the frames of " + video + " that are tracked (" +
         std::to_string(first) + " to " + std::to_string(end == first ? first : end - 1) + ")";
}

}  // namespace

void CheckMarksAgainstSource(const VideoMarks& marks, const vision::FrameSourceInfo& info, const std::string& video) {
  const cv::Size size = info.frame_size;
  if (size.width > 0 && size.height > 0 && (size.width != marks.image_width || size.height != marks.image_height))
    throw InputError(marks.path, "image_size " + std::to_string(marks.image_width) + "x" +
                                     std::to_string(marks.image_height) + " is not the size of " + video + " (" +
                                     std::to_string(size.width) + "x" + std::to_string(size.height) + ")");
  if (info.frame_count > 0)
    for (const FrameMarks& m : marks.frames)
      if (m.frame < info.first_frame || m.frame - info.first_frame >= static_cast<uint64_t>(info.frame_count))
        throw InputError(marks.path, m.line, FrameError(m, info.first_frame, info.frame_count, video));
}

EvalVideoResult EvaluateVideo(vision::FrameSource& source, vision::Detector* detector,
                              const HierarchicalModelSet& models, const VideoMarks& marks,
                              const EvalVideoOptions& options, const std::vector<FrameSink*>& sinks,
                              const std::atomic<bool>* stop, const ProgressCallback& progress) {
  ThrowIfInvalid(options);
  CheckMarksAgainstSource(marks, source.Info(), source.Description());
  StagePointsSink points(models);
  std::vector<FrameSink*> all = sinks;
  all.push_back(&points);
  EvalVideoResult result;
  VideoTrackOptions track = options.track;
  track.keep_frames = false;  // the stage-points sink keeps what the scoring needs
  RunVideoTrackingInto(source, detector, models, track, all, &result.run, stop, progress);
  const uint64_t first = source.Info().first_frame;
  for (const FrameMarks& m : marks.frames)
    if (m.frame < first || m.frame - first >= static_cast<uint64_t>(result.run.frames_written))
      throw InputError(marks.path, m.line, FrameError(m, first, result.run.frames_written, source.Description()));
  result.score = ScoreAgainstMarks(marks, {points.detector(), points.estimate()}, options.pck_fraction);
  return result;
}

namespace {

nlohmann::json OrNull(double value, bool present) { return present ? nlohmann::json(value) : nlohmann::json(); }

nlohmann::json TallyJson(const PointTally& t) {
  return {{"marked", t.marked},
          {"reported", t.reported},
          {"correct", t.correct},
          {"pck", OrNull(t.Pck(), t.marked > 0)},
          {"mean_error_px", OrNull(t.MeanPx(), t.reported > 0)},
          {"mean_error_height", OrNull(t.MeanHeightFraction(), t.reported > 0)}};
}

}  // namespace

nlohmann::json EvalVideoJson(const VideoScore& score, const EvalVideoInfo& info, const std::optional<ViewRange>& view) {
  using nlohmann::json;
  json doc = {{"format", "hgptrack-eval-video"}, {"version", 1}};
  if (!info.hgptrack_version.empty()) doc["hgptrack_version"] = info.hgptrack_version;
  doc["video"] = info.video;
  doc["marks"] = info.marks;
  doc["model"] = info.model;
  doc["tracker"] = info.tracker;
  doc["particles"] = info.num_particles;
  doc["view_prior"] = info.view_prior ? json{{"theta_deg", info.view_prior->theta_deg}, {"phi_deg", info.view_prior->phi_deg}}
                                      : json();
  doc["frames_tracked"] = info.frames_tracked;
  doc["frame_range"] = info.frame_range ? json{info.frame_range->first, info.frame_range->second} : json();
  doc["marked_frames"] = score.marked_frames;
  doc["pck_fraction"] = score.pck_fraction;
  doc["median_height_px"] = score.median_height_px;
  doc["frames_with_feet_height"] = score.frames_with_feet_height;
  doc["view_range"] = view ? json{{"theta_deg", {view->theta_lo_deg, view->theta_hi_deg}},
                                  {"phi_deg", {view->phi_lo_deg, view->phi_hi_deg}}}
                           : json();
  json stages = json::array();
  for (const StageScore& s : score.stages) {
    json st = {{"name", s.name}, {"pelvis_shift_height", {s.pelvis_shift_height.x(), s.pelvis_shift_height.y()}}};
    st["all"] = TallyJson(s.all);
    st["head_top"] = TallyJson(s.head_top);
    st["hands"] = TallyJson(s.hands);
    st["foot_tips"] = TallyJson(s.foot_tips);
    st["pelvis"] = TallyJson(s.pelvis);
    st["view"] = s.view_frames > 0 ? json{{"frames", s.view_frames},
                                          {"mean_error_deg", s.mean_view_error_deg},
                                          {"max_error_deg", s.max_view_error_deg},
                                          {"late_mean_error_deg", s.late_view_error_deg},
                                          {"final_error_deg", s.final_view_error_deg}}
                                   : json();
    json frames = json::array();
    for (const FrameScore& f : s.frames) {
      json points = json::array();
      for (const MarkedPointError& p : f.points)
        points.push_back({{"point", p.point}, {"error_px", p.error_px ? json(*p.error_px) : json()}});
      frames.push_back({{"frame", f.frame},
                        {"height_px", f.height_px},
                        {"height_source", HeightSourceName(f.height_source)},
                        {"points", points},
                        {"view_error_deg", f.view_error_deg ? json(*f.view_error_deg) : json()}});
    }
    st["frames"] = frames;
    stages.push_back(st);
  }
  doc["stages"] = stages;
  return doc;
}

std::string FormatEvalVideoTable(const VideoScore& score) {
  std::ostringstream out;
  char line[256];
  std::snprintf(line, sizeof line, "%d marked frames, body height %.0f px (median of %d frames with feet); PCK at %.2g h\n",
                score.marked_frames, score.median_height_px, score.frames_with_feet_height, score.pck_fraction);
  out << line;
  std::snprintf(line, sizeof line, "%-9s %7s %9s %8s %7s | %6s %6s %6s %6s | %9s %8s | %9s %9s\n", "stage", "PCK",
                "reported", "mean px", "mean/h", "head", "hands", "feet", "pelvis", "pelvis px", "pelvis/h",
                "view deg", "late deg");
  out << line;
  auto pct = [](const PointTally& t) {
    char b[16];
    if (t.marked == 0) return std::string("-");
    std::snprintf(b, sizeof b, "%.0f%%", 100.0 * t.Pck());
    return std::string(b);
  };
  for (const StageScore& s : score.stages) {
    char reported[32], view[32], late[32], pelvis_px[32], pelvis_h[32];
    std::snprintf(reported, sizeof reported, "%d/%d", s.all.reported, s.all.marked);
    if (s.view_frames > 0) {
      std::snprintf(view, sizeof view, "%.1f", s.mean_view_error_deg);
      std::snprintf(late, sizeof late, "%.1f", s.late_view_error_deg);
    } else {
      std::snprintf(view, sizeof view, "-");
      std::snprintf(late, sizeof late, "-");
    }
    if (s.pelvis.reported > 0) {
      std::snprintf(pelvis_px, sizeof pelvis_px, "%.1f", s.pelvis.MeanPx());
      std::snprintf(pelvis_h, sizeof pelvis_h, "%.3f", s.pelvis.MeanHeightFraction());
    } else {
      std::snprintf(pelvis_px, sizeof pelvis_px, "-");
      std::snprintf(pelvis_h, sizeof pelvis_h, "-");
    }
    std::snprintf(line, sizeof line, "%-9s %6.1f%% %9s %8.1f %7.3f | %6s %6s %6s %6s | %9s %8s | %9s %9s\n",
                  s.name.c_str(), 100.0 * s.all.Pck(), reported, s.all.MeanPx(), s.all.MeanHeightFraction(),
                  pct(s.head_top).c_str(), pct(s.hands).c_str(), pct(s.foot_tips).c_str(), pct(s.pelvis).c_str(),
                  pelvis_px, pelvis_h, view, late);
    out << line;
  }
  return out.str();
}

}  // namespace hgpt::pipeline
