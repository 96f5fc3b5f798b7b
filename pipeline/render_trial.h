#pragma once
// Rendering a mocap trial off-screen with its per-frame ground truth: the
// work behind `hgptrack render-mocap`, kept out of the command so tests run
// it directly.
//
// Ground-truth files. JSON: a hgptrack-points file (vision/io/points_io.h,
// version 1, read by `hgptrack track --points`) whose top level and frames
// carry extra keys, which the points reader ignores:
//   top level  "truth": { "schema": "hgptrack-render-truth", "version": 1,
//                "pixel_convention": "pixel_centre", "asf", "amc",
//                "source_fps", "subsample_step", "camera_mode",
//                "construction_view": {"theta_deg", "phi_deg"}, "distance_m",
//                "static_anchor": "first_frame" or "path_middle",
//                "vertical_fov_deg", "joint_names": [...], "joint_parents": [...],
//                "channel_names": ["root.tx", ..., "lfemur.rx", ...] }
//   per frame  "source_frame": index in the AMC (at source_fps),
//              "view": {"theta_deg", "phi_deg"} true relative view (view_sphere.h),
//              "heading_deg", "pelvis_m": [x, y, z],
//              "points_3d_m": six [x, y, z] (world), "points_depth_m": six,
//              "points_occluded": six 0/1 (hidden by the body; pelvis always 0),
//              "camera": {"position_m", "target_m", "up", "focal_px",
//                         "principal_px": [cx, cy], "width", "height",
//                         "camera_from_world": 3 rows},
//              "joint_positions_m": one [x, y, z] per joint (bone starts),
//              "joint_angles": the AMC frame vector in channel_names order
//                              (degrees; root translation in metres).
// "points" hold [u, v, visible, confidence]: Camera::Project of points_3d_m
// (camera.h: integer pixel coordinates are pixel CENTRES, as OpenCV and
// core/geometry/pinhole.h), visible = in front and inside the image,
// confidence = 1 when visible, else 0.
// CSV: --truth-csv X.csv is exactly the hgptrack-points CSV (so --points
// reads it); the 3-D truth goes beside it in X.3d.csv with the columns
//   frame,time_ns,source_frame,view_theta_deg,view_phi_deg,heading_deg,
//   pelvis_x_m,pelvis_y_m,pelvis_z_m,camera_x_m,camera_y_m,camera_z_m,
//   <point>_x_m,<point>_y_m,<point>_z_m,<point>_depth_m,<point>_occluded (x6),
//   <joint>_x_m,<joint>_y_m,<joint>_z_m (every joint), <channel label> (every channel).

#include <opencv2/core.hpp>

#include <functional>
#include <string>
#include <vector>

#include "core/common/progress.h"
#include "core/eval/video_marks.h"
#include "core/geometry/view_sphere.h"
#include "core/mocap/skeleton.h"
#include "core/tracking/observation.h"
#include "render/body_draw_list.h"
#include "render/body_renderer.h"
#include "render/camera_rig.h"
#include "render/ground_truth.h"

namespace hgpt::pipeline {

// A second person walking through the scene (render-mocap --second-amc): a
// clutter walker the detector must not follow; the truth stays the target's
// (a target point it hides is marked occluded). Its path is turned to run
// the other way (or the same way) along a line parallel to the target's,
// centred on the target's camera anchor and moved toward the camera (in
// front of the target) or away (behind), in its own colours.
struct SecondWalkerOptions {
  double depth_offset_m = 1.0;  // + toward the camera (passes in front), - away (behind); |x| <= 50
  double side_offset_m = 0.0;   // along the image's right axis at the anchor, metres; |x| <= 50
  int delay_frames = 0;         // its frame k is drawn with the target's frame k + delay_frames; |x| <= 10^6
  bool reverse = true;          // true: walks the other way; false: the same way
  BodyStyleOptions style{{0.30f, 0.72f, 0.30f}, {0.15f, 0.48f, 0.20f}, {0.55f, 0.55f, 0.58f}, {0.40f, 0.40f, 0.40f}};
  bool Check(std::string* error) const;
};

struct RenderTrialOptions {
  CameraRigOptions rig;          // camera mode, view, distance, field of view, image size
  BodyRendererOptions renderer;  // background, ground, light, anti-aliasing
  BodyStyleOptions style;        // body colours and radii
  PointsTruthOptions truth;      // occlusion tolerance
  int first_frame = 0;           // first frame of the (subsampled) motion to render; >= 0
  int max_frames = 0;            // frames to render from first_frame; 0 = to the end
  // Static camera anchor. false: the first rendered frame's pelvis and
  // heading (the view is the true view at frame 0, as core/eval/synthetic.h).
  // true: the middle of the rendered pelvis path with the first frame's
  // heading, so a long walk stays in view (the true view then differs at
  // frame 0).
  bool anchor_at_path_middle = false;
  // A second walker's motion (not owned; must outlive the call; already at
  // the output rate), or null for none.
  const Motion* second_motion = nullptr;
  SecondWalkerOptions second;
  bool Check(std::string* error) const;
};

// What a camera adds to the rendered image (render-mocap --light-drift,
// --noise): the truth does not change. Every draw is a function of (seed,
// frame).
struct CameraEffectsOptions {
  // The light drifts over the clip: each frame is scaled by
  // 1 + light_drift * sin(2 pi t / light_period_s), warmer when brighter (red
  // up and blue down by a fifth of that); [0, 0.9].
  double light_drift = 0.0;
  double light_period_s = 8.0;  // seconds per cycle; > 0
  double noise_sigma = 0.0;     // Gaussian noise per pixel and channel, in 0-255 levels; [0, 100]
  uint64_t seed = 1;
  bool Any() const { return light_drift > 0.0 || noise_sigma > 0.0; }
  bool Check(std::string* error) const;
};

// Applies the effects to a CV_8UC3 image of frame `frame` at `fps`.
// Throws std::invalid_argument for another image type.
void ApplyCameraEffects(const CameraEffectsOptions& options, uint64_t frame, double fps, cv::Mat* image);

struct FrameTruth {
  uint64_t frame = 0;           // output frame index, from 0
  int64_t time_ns = 0;          // frame / fps
  int source_frame = 0;         // frame of the source AMC
  ViewAngles view;              // true relative view
  BodyPlacement body;           // pelvis and heading
  Camera camera;                // the camera that rendered it
  TrackedPoints3D points_world; // the six points, world
  TrackedPointsTruth points;    // their pixels, depth, visibility, occlusion
  std::optional<Vec2> mid_hip_px;  // the middle of the hip joints in the image (a marks pelvis); empty: no hip joints
  std::vector<Vec3> joint_positions_m;
  VecX joint_angles;            // the frame vector
};

struct TrialTruth {
  std::string asf;
  std::string amc;
  double source_fps = 120.0;
  int subsample_step = 1;
  double fps = 30.0;
  RenderTrialOptions options;
  std::vector<std::string> joint_names;
  std::vector<int> joint_parents;
  std::vector<std::string> channel_names;
  std::vector<FrameTruth> frames;
};

// Receives each rendered frame (BGR, camera size) with its truth.
using RenderedFrameSink = std::function<void(const cv::Mat& image, const FrameTruth& truth)>;

// Renders frames [first_frame, first_frame + max_frames) of `motion` (already
// subsampled to the output rate; `source_step` is the subsampling step, for
// source_frame) and returns the truth. The static camera is placed relative
// to the first rendered frame's pelvis and heading (or the path middle, see
// anchor_at_path_middle). Throws OptionsError for
// bad options, InputError when the skeleton lacks a tracked point.
TrialTruth RenderMocapTrial(const Motion& motion, int source_step, const RenderTrialOptions& options,
                            BodyRenderer* renderer, const RenderedFrameSink& sink, const ProgressCallback& progress = {});

// The frame with its six true points drawn (occluded ones as not visible).
cv::Mat WithTruthOverlay(const cv::Mat& image, const FrameTruth& truth);

// The 2-D part as an observation sequence (hgptrack-points).
ObservationSequence ToObservations(const TrialTruth& truth);
// Hand marks as a person would make them (docs/formats.md: Marks JSON) from
// every `every`-th rendered frame (from frame 0): each point inside the image,
// occluded ones too (a person marks where a hidden hand must be); the view
// range is the smallest that holds every rendered frame's true view.
// Throws std::invalid_argument for every < 1.
VideoMarks MarksFromTruth(const TrialTruth& truth, int every);
// The JSON document described above.
std::string FormatTruthJson(const TrialTruth& truth);
// The 3-D CSV described above.
std::string FormatTruthCsv3d(const TrialTruth& truth);
// X.csv -> X.3d.csv.
std::string Truth3dCsvPath(const std::string& points_csv_path);
// Renumbers the frames as video frames after `empty_frames` frames of the
// empty scene: frame += empty_frames, time_ns from the new frame at
// truth->fps (docs/formats.md: Render ground truth).
void ShiftToVideoFrames(uint64_t empty_frames, TrialTruth* truth);
// Writes the JSON (when json_path is not empty) and the two CSVs (when
// csv_path is not empty). Throws InputError when a file cannot be written.
void WriteTruthFiles(const TrialTruth& truth, const std::string& json_path, const std::string& csv_path);

}  // namespace hgpt::pipeline
