#pragma once
// Writers of tracking results: BVH (opens in Blender), per-frame JSON and
// CSV (joint angles, 3-D joint positions, view, scale, effective sample
// size, timing).

#include <string>
#include <vector>

#include "core/tracking/observation.h"
#include "core/tracking/tracker.h"

namespace hgpt::pipeline {


struct TrackOutputFrame {
  PoseEstimate estimate;
  FrameObservation observation;  // the 2-D input of the frame
  double step_ms = 0.0;          // filter time of the frame
  // The detector's verdict on the frame ("ok", "several_blobs", "no_person",
  // "decode_failure", "warming_up", "given" for points read from a file).
  std::string detection;
  // The estimate's joints in the heading frame with the pelvis at the origin
  // (one per skeleton joint): the frame's one pose reconstruction, made by the
  // track stage (pipeline/video_pipeline.h) and shared by every writer.
  std::vector<Vec3> joints_m;
};

// The joints of a pose relative to its pelvis (joints_m above).
std::vector<Vec3> PelvisRelativeJoints(const SkeletonPose& pose);

// BVH of the estimated motion on the model set's skeleton. The body is placed
// in a camera-centred world: the camera looks along -Z from +Z, so the body's
// heading is minus the estimated azimuth; the root travels by the training
// steps of the nearest training frames.
void WriteTrackBvh(const std::string& path, const HierarchicalModelSet& models,
                   const std::vector<TrackOutputFrame>& frames, double fps);

// JSON: {"format": "hgptrack-track", "version": 1, "fps", "tracker", "columns": [...],
//        "joints": [...], "frames": [{frame, time_ns, view: {theta_deg, phi_deg},
//        scale_px_per_m, ess, resampled, started (false: nothing seen yet, the filter waits),
//        detection (the detector's status, video input only), observed_points, step_ms, angles_deg: [...],
//        joints_m: [[x, y, z], ...] (heading frame, pelvis at the origin),
//        points_px: [[u, v, visible, confidence] x 6]}]}
void WriteTrackJson(const std::string& path, const HierarchicalModelSet& models,
                    const std::vector<TrackOutputFrame>& frames, double fps, const std::string& tracker_name);

// CSV: one row per frame: frame, time_ns, theta_deg, phi_deg, scale_px_per_m,
// ess, observed_points, step_ms, one column per joint angle, started (0/1),
// detection (the detector's status; empty for --points input),
// the 2-D input as <point>_u_px, <point>_v_px, <point>_visible,
// <point>_confidence for the six points, and the 3-D joints (heading frame,
// pelvis at the origin, as in the JSON) as <joint>_x_m, <joint>_y_m, <joint>_z_m.
void WriteTrackCsv(const std::string& path, const HierarchicalModelSet& models,
                   const std::vector<TrackOutputFrame>& frames);

}  // namespace hgpt::pipeline
