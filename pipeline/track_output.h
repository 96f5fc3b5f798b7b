#pragma once
// Writers of tracking results: BVH (opens in Blender), per-frame JSON and
// CSV (joint angles, 3-D joint positions, view, scale, effective sample
// size, timing).

#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <vector>

#include "core/tracking/observation.h"
#include "core/tracking/model_set.h"
#include "core/tracking/tracker.h"

namespace hgpt::pipeline {


struct TrackOutputFrame {
  PoseEstimate estimate;
  FrameObservation observation;  // the 2-D input of the frame
  double step_ms = 0.0;          // filter time of the frame
  // The detector's verdict on the frame ("ok", "several_blobs", "no_person",
  // "decode_failure", "warming_up", "given" for points read from a file).
  std::string detection;
  // Why the detector's blob is the person (the target tracker's reason,
  // docs/detector.md: One person, followed); empty for --points input.
  std::string target;
  int target_id = -1;              // the person followed (DetectorReport::target_id); -1: none
  bool tracker_restarted = false;  // the tracker started afresh here, for a new person
  bool background_repaired = false;  // a ghost became background here (DetectorReport::background_repaired)
  // The estimate's joints in the heading frame with the pelvis at the origin
  // (one per skeleton joint): the frame's one pose reconstruction, made by the
  // track stage (pipeline/video_pipeline.h) and shared by every writer.
  std::vector<Vec3> joints_m;
};

// The joints of a pose relative to its pelvis (joints_m above).
std::vector<Vec3> PelvisRelativeJoints(const SkeletonPose& pose);

// How the track files are written (docs/formats.md: Track output BVH, Track output JSON Lines).
struct TrackFileOptions {
  double bvh_unit_m = 0.01;  // metres per BVH length unit: 0.01 (cm) or 1 (m, Blender's scale 1)
  // The camera's focal length in pixels (the tracker's focal_px): with it the
  // BVH root's heading also turns by the bearing of the camera as the person
  // travels (paper Fig. 9); 0: a camera far away, the heading is -theta.
  double focal_px = 0.0;
  // The image size (0 x 0: unknown): its centre is the principal point that
  // places the pelvis in the camera's frame from its pixel position.
  int image_width = 0;
  int image_height = 0;
  // The camera's principal point, pixels (unset: the image centre).
  std::optional<Vec2> principal_point_px;
  // Weight in [0, 1] per frame of the position measured in the image (with
  // focal_px and the image size: sideways (u - cx) / S and along the axis
  // focal / S; without: the sideways image motion du / S) against the
  // position the learned steps reach; 0: the steps alone.
  double image_translation_gain = 0.3;
  std::string hgptrack_version;  // recorded in the JSON and CSV headers; empty: not written
  bool Check(std::string* error) const;
};

// The BVH root of a tracked motion, frame by frame (docs/formats.md: Track
// output BVH, "BVH root"). The world: +Y up, the camera's optical axis along
// -Z, the camera on the +Z side. The pelvis starts at (0, pelvis height, 0);
// the root travels by the learned step of the nearest training frame turned
// by the heading, pulled toward where the image puts it; the heading is the
// bearing of the camera from the pelvis minus the tracked azimuth theta.
class TrackBvhMotion {
 public:
  TrackBvhMotion(const HierarchicalModelSet& models, const TrackFileOptions& options);
  // The frame vector (skeleton channels) of the next frame; frames in order.
  VecX Next(const TrackOutputFrame& frame);
  double heading_deg() const { return heading_deg_; }
  const Vec3& position_m() const { return position_m_; }

 private:
  const HierarchicalModelSet& models_;
  TrackFileOptions options_;
  bool have_previous_ = false;
  TrackOutputFrame previous_;
  bool camera_known_ = false;
  Vec3 camera_m_ = Vec3::Zero();  // ground point below the camera (focal_px > 0)
  Vec3 position_m_;
  double previous_position_x_ = 0.0;
  double heading_deg_ = 0.0;
};

// View modes written per CSV row (the JSON holds them all): docs/formats.md: Track CSV.
inline constexpr int kCsvViewModes = 2;

// The track file contents, a piece at a time (the sinks stream them).
nlohmann::json TrackJsonHeader(const HierarchicalModelSet& models, double fps, const std::string& tracker_name,
                               const TrackFileOptions& options);
nlohmann::json TrackJsonFrame(const HierarchicalModelSet& models, const TrackOutputFrame& frame);
std::string TrackCsvHeader(const HierarchicalModelSet& models, const TrackFileOptions& options);
std::string TrackCsvRow(const HierarchicalModelSet& models, const TrackOutputFrame& frame);
// The single JSON document: the header's fields and "frames": [the frames].
// `frame_lines` are TrackJsonFrame dumps, one per frame.
std::string TrackJsonDocument(const nlohmann::json& header, const std::vector<std::string>& frame_lines);
// The same in pieces, for a document written as it is read: the head (up to
// "frames": [), each frame (`first` for the first), the tail.
std::string TrackJsonDocumentHead(const nlohmann::json& header);
std::string TrackJsonDocumentFrame(const std::string& frame_line, bool first);
std::string TrackJsonDocumentTail();

// BVH of the estimated motion on the model set's skeleton (TrackBvhMotion).
void WriteTrackBvh(const std::string& path, const HierarchicalModelSet& models,
                   const std::vector<TrackOutputFrame>& frames, double fps, const TrackFileOptions& options = {});

// JSON: {"format": "hgptrack-track", "version": 1, "hgptrack_version", "fps", "tracker", "columns": [...],
//        "joints": [...], "frames": [{frame, time_ns, view: {theta_deg, phi_deg},
//        scale_px_per_m, ess, resampled, started (false: nothing seen yet, the filter waits),
//        detection (the detector's status, video input only), observed_points, step_ms, angles_deg: [...],
//        joints_m: [[x, y, z], ...] (heading frame, pelvis at the origin),
//        points_px: [[u, v, visible, confidence] x 6]}]}
void WriteTrackJson(const std::string& path, const HierarchicalModelSet& models,
                    const std::vector<TrackOutputFrame>& frames, double fps, const std::string& tracker_name,
                    const TrackFileOptions& options = {});

// CSV: a first line "# hgptrack VERSION" when the version is known, then a
// header row and one row per frame: frame, time_ns, theta_deg, phi_deg, scale_px_per_m,
// ess, observed_points, step_ms, one column per joint angle, started (0/1),
// detection (the detector's status; empty for --points input),
// the 2-D input as <point>_u_px, <point>_v_px, <point>_visible,
// <point>_confidence for the six points, and the 3-D joints (heading frame,
// pelvis at the origin, as in the JSON) as <joint>_x_m, <joint>_y_m, <joint>_z_m.
void WriteTrackCsv(const std::string& path, const HierarchicalModelSet& models,
                   const std::vector<TrackOutputFrame>& frames, const TrackFileOptions& options = {});

}  // namespace hgpt::pipeline
