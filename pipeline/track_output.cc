#include "pipeline/track_output.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include "pipeline/output_files.h"
#include "core/common/check_option.h"
#include "core/common/error.h"
#include "core/common/number_format.h"
#include "core/geometry/pinhole.h"
#include "core/geometry/view_sphere.h"
#include "core/mocap/bvh.h"
#include "core/mocap/extremities.h"

namespace hgpt::pipeline {
namespace {

// The frame's joints; a frame made without the track stage's reconstruction
// is a programming error, not something to redo here.
const std::vector<Vec3>& JointsOf(const HierarchicalModelSet& models, const TrackOutputFrame& f) {
  if (f.joints_m.size() != static_cast<size_t>(models.skeleton.NumJoints()))
    throw std::invalid_argument("track writers: frame " + std::to_string(f.estimate.frame_index) + " has " +
                                std::to_string(f.joints_m.size()) + " joints, the skeleton " +
                                std::to_string(models.skeleton.NumJoints()));
  return f.joints_m;
}

}  // namespace

std::vector<Vec3> PelvisRelativeJoints(const SkeletonPose& pose) {
  std::vector<Vec3> joints;
  joints.reserve(pose.position_m.size());
  for (const Vec3& q : pose.position_m) joints.push_back(q - pose.position_m[0]);
  return joints;
}

bool TrackFileOptions::Check(std::string* error) const {
  if (!(bvh_unit_m > 0.0) || !std::isfinite(bvh_unit_m))
    return FailField(error, "bvh_unit_m", "> 0", bvh_unit_m);
  if (!(focal_px >= 0.0) || !std::isfinite(focal_px))
    return FailField(error, "focal_px", ">= 0", focal_px);
  if (!(image_translation_gain >= 0.0 && image_translation_gain <= 1.0))
    return FailField(error, "image_translation_gain", "in [0, 1]", image_translation_gain);
  if (principal_point_px && !principal_point_px->allFinite())
    return FailField(error, "principal_point_px", "finite", principal_point_px->x());
  return true;
}

TrackBvhMotion::TrackBvhMotion(const HierarchicalModelSet& models, const TrackFileOptions& options)
    : models_(models), options_(options), position_m_(0.0, models.PelvisHeightM(), 0.0) {
  ThrowIfInvalid(options_);
}

VecX TrackBvhMotion::Next(const TrackOutputFrame& f) {
  constexpr double kDegToRad = M_PI / 180.0;
  const PoseEstimate& e = f.estimate;
  const FrameObservation& b = f.observation;
  const bool pelvis_seen = b.visible[kPelvisIndex] && e.started && e.scale_px_per_m > 0.0;
  const bool centred = options_.focal_px > 0.0 && options_.image_width > 0 && options_.image_height > 0;
  // The pelvis in the camera's frame from the image: sideways (u - cx) / s
  // (camera right = world +X), along the axis focal / s, with s = f / Z (S
  // itself, or S times the ray's length when S is along the ray).
  const double s = pelvis_seen ? ImageScalePxPerM(e, b.points_px[kPelvisIndex]) : e.scale_px_per_m;
  Vec2 seen_m = Vec2::Zero();
  if (pelvis_seen && centred) {
    const double cx = options_.principal_point_px ? options_.principal_point_px->x()
                                                  : ImageCentrePx(options_.image_width, options_.image_height).x();
    seen_m = Vec2((b.points_px[kPelvisIndex].x() - cx) / s, options_.focal_px / s);
  }
  if (have_previous_ && previous_.estimate.started) {
    // The training step of the frame nearest to the previous estimate, turned
    // into the world by the previous heading (the body stands still while
    // the filter waits).
    const RootMotion& step = models_.NextStep(previous_.estimate.nearest_training_frame);
    const double h = heading_deg_ * kDegToRad;
    position_m_ += Vec3(std::cos(h) * step.d_ground_m.x() + std::sin(h) * step.d_ground_m.y(), 0.0,
                        -std::sin(h) * step.d_ground_m.x() + std::cos(h) * step.d_ground_m.y());
    const double g = options_.image_translation_gain;
    if (g > 0.0 && pelvis_seen && camera_known_ && centred) {
      const Vec3 measured(camera_m_.x() + seen_m.x(), position_m_.y(), camera_m_.z() - seen_m.y());
      position_m_ += g * (measured - position_m_);
    } else if (g > 0.0 && pelvis_seen && previous_.observation.visible[kPelvisIndex]) {
      const double du = b.points_px[kPelvisIndex].x() - previous_.observation.points_px[kPelvisIndex].x();
      const double step_x = position_m_.x() - previous_position_x_;
      position_m_.x() += g * (du / s - step_x);
    }
  }
  // The camera, on the first frame with a scale: focal / S away along +Z
  // (and to the side the image puts it).
  if (!camera_known_ && options_.focal_px > 0.0 && e.started && e.scale_px_per_m > 0.0) {
    const double along = options_.focal_px / s;
    camera_m_ = Vec3(position_m_.x() - seen_m.x(), 0.0, position_m_.z() + along);
    camera_known_ = true;
  }
  const double bearing_deg =
      camera_known_ ? std::atan2(camera_m_.x() - position_m_.x(), camera_m_.z() - position_m_.z()) / kDegToRad : 0.0;
  const double heading = bearing_deg - e.view.theta_deg;
  // Continuous over frames (no 360-degree jumps in the BVH's root yaw).
  heading_deg_ = have_previous_ ? heading_deg_ + WrapDeg180(heading - heading_deg_) : WrapDeg180(heading);
  previous_ = f;
  previous_position_x_ = position_m_.x();
  have_previous_ = true;
  return FrameFromFeatures(models_.skeleton, models_.layout, e.y_all, heading_deg_, position_m_);
}

nlohmann::json TrackJsonHeader(const HierarchicalModelSet& models, double fps, const std::string& tracker_name,
                               const TrackFileOptions& options) {
  nlohmann::json doc;
  doc["format"] = "hgptrack-track";
  doc["version"] = 1;
  if (!options.hgptrack_version.empty()) doc["hgptrack_version"] = options.hgptrack_version;
  doc["fps"] = fps;
  doc["tracker"] = tracker_name;
  // The focal length the tracker and the BVH root used (given or from the
  // assumed field of view; 0: none).
  doc["focal_px"] = options.focal_px;
  doc["columns"] = models.layout.names;
  doc["motions"] = models.MotionLabels();
  nlohmann::json joints = nlohmann::json::array();
  for (const Joint& j : models.skeleton.joints()) joints.push_back(j.name);
  doc["joints"] = joints;
  return doc;
}

nlohmann::json TrackJsonFrame(const HierarchicalModelSet& models, const TrackOutputFrame& f) {
  using nlohmann::json;
  const PoseEstimate& e = f.estimate;
  json o;
  o["frame"] = e.frame_index;
  o["time_ns"] = e.time_ns;
  o["view"] = {{"theta_deg", e.view.theta_deg}, {"phi_deg", e.view.phi_deg}};
  // docs/formats.md: Track JSON, "view_modes" (the view posterior, heaviest first).
  json modes = json::array();
  for (const ViewMode& m : e.view_modes)
    modes.push_back({{"theta_deg", m.view.theta_deg},
                     {"phi_deg", m.view.phi_deg},
                     {"weight", m.weight},
                     {"spread_deg", m.spread_deg}});
  o["view_modes"] = modes;
  o["scale_px_per_m"] = e.scale_px_per_m;
  // docs/formats.md: Track output JSON, "pelvis_px" and "ray_camera".
  o["pelvis_px"] = e.pelvis_px ? json::array({e.pelvis_px->x(), e.pelvis_px->y()}) : json();
  if (e.ray_camera_focal_px > 0.0 && e.ray_camera_principal_point_px)
    o["ray_camera"] = {{"focal_px", e.ray_camera_focal_px},
                       {"principal_point_px", {e.ray_camera_principal_point_px->x(), e.ray_camera_principal_point_px->y()}}};
  o["ess"] = e.ess;
  // The motion of the estimate and the posterior of each (docs/formats.md:
  // Track output JSON Lines).
  o["motion"] = models.MotionModels(e.motion).motion_label;
  json posterior = json::object();
  for (int m = 0; m < models.NumMotions(); ++m)
    posterior[models.MotionModels(m).motion_label] = m < static_cast<int>(e.motion_posterior.size()) ? e.motion_posterior[m] : 0.0;
  o["motion_posterior"] = posterior;
  o["resampled"] = e.resampled;
  o["started"] = e.started;
  if (!f.detection.empty()) o["detection"] = f.detection;
  if (!f.target.empty()) o["target"] = f.target;
  if (f.target_id >= 0) o["target_id"] = f.target_id;
  if (f.tracker_restarted) o["tracker_restarted"] = true;
  if (f.background_repaired) o["background_repaired"] = true;
  o["observed_points"] = e.observed_points;
  o["step_ms"] = f.step_ms;
  o["angles_deg"] = std::vector<double>(e.y_all.data(), e.y_all.data() + e.y_all.size());
  json pts = json::array();
  for (const Vec3& p : JointsOf(models, f)) pts.push_back({p.x(), p.y(), p.z()});
  o["joints_m"] = pts;
  json obs = json::array();
  for (int j = 0; j < kNumTrackedPoints; ++j) {
    obs.push_back({f.observation.points_px[j].x(), f.observation.points_px[j].y(), f.observation.visible[j] ? 1 : 0,
                   f.observation.confidence[j]});
  }
  o["points_px"] = obs;
  return o;
}

std::string TrackJsonDocumentHead(const nlohmann::json& header) {
  if (!header.is_object() || header.empty()) throw std::invalid_argument("TrackJsonDocumentHead: the header is not an object");
  std::string text = header.dump(1);
  // Reopen the object for the frames: drop its closing brace.
  text.pop_back();
  while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
  return text + ",\n \"frames\": [";
}

std::string TrackJsonDocumentFrame(const std::string& frame_line, bool first) {
  return (first ? "\n  " : ",\n  ") + frame_line;
}

std::string TrackJsonDocumentTail() { return "\n ]\n}\n"; }

std::string TrackJsonDocument(const nlohmann::json& header, const std::vector<std::string>& frame_lines) {
  std::string text = TrackJsonDocumentHead(header);
  for (size_t i = 0; i < frame_lines.size(); ++i) text += TrackJsonDocumentFrame(frame_lines[i], i == 0);
  return text + TrackJsonDocumentTail();
}

std::string TrackCsvHeader(const HierarchicalModelSet& models, const TrackFileOptions& options) {
  std::string out;
  if (!options.hgptrack_version.empty()) out += "# hgptrack " + options.hgptrack_version + "\n";
  out += "frame,time_ns,theta_deg,phi_deg,scale_px_per_m,ess,observed_points,step_ms,motion";
  for (const std::string& label : models.MotionLabels()) out += ",p_" + label;
  for (const std::string& c : models.layout.names) out += "," + c;
  out += ",started,detection";
  for (const char* p : kExtremityNames) {
    const std::string n(p);
    out += "," + n + "_u_px," + n + "_v_px," + n + "_visible," + n + "_confidence";
  }
  for (const Joint& j : models.skeleton.joints()) out += "," + j.name + "_x_m," + j.name + "_y_m," + j.name + "_z_m";
  for (int m = 1; m <= kCsvViewModes; ++m) {
    const std::string p = ",view_mode" + std::to_string(m) + "_";
    out += p + "theta_deg" + p + "phi_deg" + p + "weight" + p + "spread_deg";
  }
  out += "\n";
  return out;
}

std::string TrackCsvRow(const HierarchicalModelSet& models, const TrackOutputFrame& f) {
  std::ostringstream out;
  out << std::setprecision(8);
  const PoseEstimate& e = f.estimate;
  out << e.frame_index << "," << e.time_ns << "," << e.view.theta_deg << "," << e.view.phi_deg << ","
      << e.scale_px_per_m << "," << e.ess << "," << e.observed_points << "," << f.step_ms << ","
      << models.MotionModels(e.motion).motion_label;
  for (int m = 0; m < models.NumMotions(); ++m)
    out << "," << (m < static_cast<int>(e.motion_posterior.size()) ? e.motion_posterior[m] : 0.0);
  for (int c = 0; c < e.y_all.size(); ++c) out << "," << e.y_all(c);
  out << "," << (e.started ? 1 : 0) << "," << f.detection;
  const FrameObservation& o = f.observation;
  for (int j = 0; j < kNumTrackedPoints; ++j)
    out << "," << o.points_px[j].x() << "," << o.points_px[j].y() << "," << (o.visible[j] ? 1 : 0) << ","
        << o.confidence[j];
  for (const Vec3& p : JointsOf(models, f)) out << "," << p.x() << "," << p.y() << "," << p.z();
  // Empty fields where the posterior has fewer modes: every row keeps the header's field count.
  for (int m = 0; m < kCsvViewModes; ++m) {
    if (m < static_cast<int>(e.view_modes.size())) {
      const ViewMode& v = e.view_modes[m];
      out << "," << v.view.theta_deg << "," << v.view.phi_deg << "," << v.weight << "," << v.spread_deg;
    } else {
      out << ",,,,";
    }
  }
  out << "\n";
  return out.str();
}

void WriteTrackBvh(const std::string& path, const HierarchicalModelSet& models,
                   const std::vector<TrackOutputFrame>& frames, double fps, const TrackFileOptions& options) {
  BvhWriteOptions bvh;
  bvh.length_unit_m = options.bvh_unit_m;
  BvhFormatter formatter(models.skeleton, fps, bvh);
  TrackBvhMotion motion(models, options);
  std::string text = formatter.Header(std::to_string(frames.size()));
  for (const TrackOutputFrame& f : frames) text += formatter.FrameLine(motion.Next(f));
  WriteTextFile(path, text);
}

void WriteTrackJson(const std::string& path, const HierarchicalModelSet& models,
                    const std::vector<TrackOutputFrame>& frames, double fps, const std::string& tracker_name,
                    const TrackFileOptions& options) {
  std::vector<std::string> lines;
  lines.reserve(frames.size());
  for (const TrackOutputFrame& f : frames) lines.push_back(TrackJsonFrame(models, f).dump());
  WriteTextFile(path, TrackJsonDocument(TrackJsonHeader(models, fps, tracker_name, options), lines));
}

void WriteTrackCsv(const std::string& path, const HierarchicalModelSet& models,
                   const std::vector<TrackOutputFrame>& frames, const TrackFileOptions& options) {
  std::string text = TrackCsvHeader(models, options);
  for (const TrackOutputFrame& f : frames) text += TrackCsvRow(models, f);
  WriteTextFile(path, text);
}

}  // namespace hgpt::pipeline
