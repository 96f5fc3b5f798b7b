#include "pipeline/track_output.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include "pipeline/output_files.h"
#include "core/common/error.h"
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

void WriteTrackBvh(const std::string& path, const HierarchicalModelSet& models,
                   const std::vector<TrackOutputFrame>& frames, double fps) {
  Motion motion;
  motion.skeleton = models.skeleton;
  motion.fps = fps;
  motion.source = path;
  motion.frames.resize(static_cast<Eigen::Index>(frames.size()), models.skeleton.NumChannels());
  const double height = models.PelvisHeightM();
  Vec3 position(0.0, height, 0.0);
  for (size_t n = 0; n < frames.size(); ++n) {
    const PoseEstimate& e = frames[n].estimate;
    const double heading = -e.view.theta_deg;
    if (n > 0 && frames[n - 1].estimate.started) {
      // The training step of the frame nearest to the previous estimate,
      // turned into the world by the previous heading (the body stands
      // still while the filter waits).
      const RootMotion& step = models.NextStep(frames[n - 1].estimate.nearest_training_frame);
      const double h = -frames[n - 1].estimate.view.theta_deg * M_PI / 180.0;
      position.x() += std::cos(h) * step.d_ground_m.x() + std::sin(h) * step.d_ground_m.y();
      position.z() += -std::sin(h) * step.d_ground_m.x() + std::cos(h) * step.d_ground_m.y();
    }
    motion.frames.row(static_cast<Eigen::Index>(n)) =
        FrameFromFeatures(models.skeleton, models.layout, e.y_all, heading, position).transpose();
  }
  WriteBvh(motion, path);
}

void WriteTrackJson(const std::string& path, const HierarchicalModelSet& models,
                    const std::vector<TrackOutputFrame>& frames, double fps, const std::string& tracker_name) {
  using nlohmann::json;
  json doc;
  doc["format"] = "hgptrack-track";
  doc["version"] = 1;
  doc["fps"] = fps;
  doc["tracker"] = tracker_name;
  doc["columns"] = models.layout.names;
  json joints = json::array();
  for (const Joint& j : models.skeleton.joints()) joints.push_back(j.name);
  doc["joints"] = joints;
  json jf = json::array();
  for (const TrackOutputFrame& f : frames) {
    const PoseEstimate& e = f.estimate;
    json o;
    o["frame"] = e.frame_index;
    o["time_ns"] = e.time_ns;
    o["view"] = {{"theta_deg", e.view.theta_deg}, {"phi_deg", e.view.phi_deg}};
    o["scale_px_per_m"] = e.scale_px_per_m;
    o["ess"] = e.ess;
    o["resampled"] = e.resampled;
    o["started"] = e.started;
    if (!f.detection.empty()) o["detection"] = f.detection;
    o["observed_points"] = e.observed_points;
    o["step_ms"] = f.step_ms;
    o["angles_deg"] = std::vector<double>(e.y_all.data(), e.y_all.data() + e.y_all.size());
    json pts = json::array();
    for (const Vec3& p : JointsOf(models, f)) pts.push_back({p.x(), p.y(), p.z()});
    o["joints_m"] = pts;
    json obs = json::array();
    for (int j = 0; j < kNumTrackedPoints; ++j) {
      obs.push_back({f.observation.points_px[j].x(), f.observation.points_px[j].y(),
                     f.observation.visible[j] ? 1 : 0, f.observation.confidence[j]});
    }
    o["points_px"] = obs;
    jf.push_back(o);
  }
  doc["frames"] = jf;
  WriteTextFile(path, doc.dump(1) + "\n");
}

void WriteTrackCsv(const std::string& path, const HierarchicalModelSet& models,
                   const std::vector<TrackOutputFrame>& frames) {
  std::ostringstream out;
  out << std::setprecision(8);
  out << "frame,time_ns,theta_deg,phi_deg,scale_px_per_m,ess,observed_points,step_ms";
  for (const std::string& c : models.layout.names) out << "," << c;
  out << ",started,detection";
  for (const char* p : kExtremityNames) out << "," << p << "_u_px," << p << "_v_px," << p << "_visible," << p << "_confidence";
  for (const Joint& j : models.skeleton.joints()) out << "," << j.name << "_x_m," << j.name << "_y_m," << j.name << "_z_m";
  out << "\n";
  for (const TrackOutputFrame& f : frames) {
    const PoseEstimate& e = f.estimate;
    out << e.frame_index << "," << e.time_ns << "," << e.view.theta_deg << "," << e.view.phi_deg << ","
        << e.scale_px_per_m << "," << e.ess << "," << e.observed_points << "," << f.step_ms;
    for (int c = 0; c < e.y_all.size(); ++c) out << "," << e.y_all(c);
    out << "," << (e.started ? 1 : 0) << "," << f.detection;
    const FrameObservation& o = f.observation;
    for (int j = 0; j < kNumTrackedPoints; ++j)
      out << "," << o.points_px[j].x() << "," << o.points_px[j].y() << "," << (o.visible[j] ? 1 : 0) << ","
          << o.confidence[j];
    for (const Vec3& p : JointsOf(models, f)) out << "," << p.x() << "," << p.y() << "," << p.z();
    out << "\n";
  }
  WriteTextFile(path, out.str());
}

}  // namespace hgpt::pipeline
