#include "pipeline/render_trial.h"

#include "core/common/version.h"

#include "render/overlay.h"
#include "core/common/check_option.h"
#include "pipeline/output_files.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "core/common/error.h"
#include "core/mocap/extremities.h"
#include "core/mocap/features.h"
#include "vision/io/points_io.h"

namespace hgpt::pipeline {
namespace {

using nlohmann::json;

json Vec(const Vec3& v) { return json::array({v.x(), v.y(), v.z()}); }

const char* ModeName(CameraRigMode mode) { return mode == CameraRigMode::kStatic ? "static" : "follow"; }

}  // namespace

bool SecondWalkerOptions::Check(std::string* error) const {
  const OptionFailure fail(error, "SecondWalkerOptions: ");
  if (!(std::abs(depth_offset_m) <= 50.0)) return fail("depth_offset_m must be in [-50, 50] (got " + std::to_string(depth_offset_m) + ")");
  if (!(std::abs(side_offset_m) <= 50.0)) return fail("side_offset_m must be in [-50, 50] (got " + std::to_string(side_offset_m) + ")");
  if (std::abs(delay_frames) > 1000000) return fail("delay_frames must be in [-1000000, 1000000] (got " + std::to_string(delay_frames) + ")");
  return style.Check(error);
}

bool RenderTrialOptions::Check(std::string* error) const {
  const OptionFailure fail(error, "RenderTrialOptions: ");
  if (first_frame < 0) return fail("first_frame must be >= 0 (got " + std::to_string(first_frame) + ")");
  if (max_frames < 0) return fail("max_frames must be >= 0 (got " + std::to_string(max_frames) + ")");
  return rig.Check(error) && renderer.Check(error) && style.Check(error) && truth.Check(error) &&
         (second_motion == nullptr || second.Check(error));
}

bool CameraEffectsOptions::Check(std::string* error) const {
  const OptionFailure fail(error, "CameraEffectsOptions: ");
  if (!(light_drift >= 0.0 && light_drift <= 0.9)) return fail("light_drift must be in [0, 0.9] (got " + std::to_string(light_drift) + ")");
  if (!(light_period_s > 0.0 && std::isfinite(light_period_s)))
    return fail("light_period_s must be > 0 (got " + std::to_string(light_period_s) + ")");
  if (!(noise_sigma >= 0.0 && noise_sigma <= 100.0)) return fail("noise_sigma must be in [0, 100] (got " + std::to_string(noise_sigma) + ")");
  return true;
}

void ApplyCameraEffects(const CameraEffectsOptions& options, uint64_t frame, double fps, cv::Mat* image) {
  if (image == nullptr || image->type() != CV_8UC3) throw std::invalid_argument("ApplyCameraEffects: expected a CV_8UC3 image");
  if (options.light_drift > 0.0) {
    const double s = std::sin(2.0 * 3.14159265358979323846 * (frame / fps) / options.light_period_s);
    const double gain = 1.0 + options.light_drift * s;
    const double warm = 0.2 * options.light_drift * s;
    cv::multiply(*image, cv::Scalar(gain * (1.0 - warm), gain, gain * (1.0 + warm)), *image);  // BGR
  }
  if (options.noise_sigma > 0.0) {
    // One generator per (seed, frame): the noise of a frame does not depend on the frames before it.
    cv::RNG rng(options.seed * 0x9E3779B97F4A7C15ULL + frame + 1);
    cv::Mat noise(image->size(), CV_16SC3);
    rng.fill(noise, cv::RNG::NORMAL, cv::Scalar::all(0.0), cv::Scalar::all(options.noise_sigma));
    cv::Mat wide;
    image->convertTo(wide, CV_16SC3);
    wide += noise;
    wide.convertTo(*image, CV_8UC3);  // saturates to [0, 255]
  }
}

TrialTruth RenderMocapTrial(const Motion& motion, int source_step, const RenderTrialOptions& options,
                            BodyRenderer* renderer, const RenderedFrameSink& sink, const ProgressCallback& progress) {
  ThrowIfInvalid(options);
  const Skeleton& skeleton = motion.skeleton;
  const int n = motion.NumFrames();
  if (options.first_frame >= n)
    throw OptionsError("first frame " + std::to_string(options.first_frame) + " is past the end of " +
                       motion.source + " (" + std::to_string(n) + " frames at " + std::to_string(motion.fps) +
                       " fps)");
  const int last = options.max_frames > 0 ? std::min(n, options.first_frame + options.max_frames) : n;
  const ExtremityJoints extremity_joints = FindExtremityJoints(skeleton);
  const FeatureSet features = ExtractFeatures(motion);
  const BodyTopology topology = TopologyFromSkeleton(skeleton);

  TrialTruth truth;
  truth.fps = motion.fps;
  truth.source_fps = motion.fps * source_step;
  truth.subsample_step = source_step;
  truth.options = options;
  truth.joint_names = topology.name;
  truth.joint_parents = topology.parent;
  for (int c = 0; c < skeleton.NumChannels(); ++c) truth.channel_names.push_back(skeleton.ChannelLabel(c));

  auto placement = [&](int f) { return BodyPlacement{features.root[f].position_m, features.root[f].heading_deg}; };
  BodyPlacement anchor = placement(options.first_frame);
  if (options.anchor_at_path_middle) {
    // Midpoint of the path's extent (not the mean, which a pause would pull).
    Vec3 lo = anchor.pelvis_m;
    Vec3 hi = anchor.pelvis_m;
    for (int f = options.first_frame; f < last; ++f) {
      lo = lo.cwiseMin(features.root[f].position_m);
      hi = hi.cwiseMax(features.root[f].position_m);
    }
    anchor.pelvis_m = 0.5 * (lo + hi);
    anchor.pelvis_m.y() = features.root[options.first_frame].position_m.y();
  }
  const CameraRig rig(options.rig, anchor);

  // The second walker: its path centred on the anchor, turned to run
  // parallel (or anti-parallel) to the target's, moved along the ground
  // direction to the camera (SecondWalkerOptions).
  const Motion* second = options.second_motion;
  BodyTopology second_topology;
  Mat3 second_rotation = Mat3::Identity();
  Vec3 second_from = Vec3::Zero(), second_to = Vec3::Zero();
  if (second != nullptr) {
    if (second->NumFrames() == 0) throw InputError(second->source, "the second walker's motion has no frames");
    second_topology = TopologyFromSkeleton(second->skeleton);
    const FeatureSet f2 = ExtractFeatures(*second);
    Vec3 lo = f2.root[0].position_m, hi = lo;
    for (const auto& r : f2.root) {
      lo = lo.cwiseMin(r.position_m);
      hi = hi.cwiseMax(r.position_m);
    }
    second_from = 0.5 * (lo + hi);
    second_from.y() = 0.0;
    const double yaw = anchor.heading_deg - f2.root[0].heading_deg + (options.second.reverse ? 180.0 : 0.0);
    second_rotation = WorldFromHeading(yaw);
    const Camera at_anchor = rig.CameraFor(anchor);
    Vec3 toward = at_anchor.position_m - anchor.pelvis_m;
    toward.y() = 0.0;
    toward = toward.norm() > 1e-9 ? Vec3(toward.normalized()) : Vec3(0.0, 0.0, 1.0);
    const Vec3 right = Vec3::UnitY().cross(toward).normalized();  // the image's right, seen from the camera
    second_to = anchor.pelvis_m + options.second.depth_offset_m * toward + options.second.side_offset_m * right;
    second_to.y() = 0.0;
  }
  SkeletonPose second_pose;

  // Hand marks put the pelvis at the middle of the hips, not at the root
  // (docs/formats.md: Marks JSON); a skeleton without named hips gets none.
  std::optional<HipJoints> hips;
  try {
    hips = FindHipJoints(skeleton);
  } catch (const InputError&) {
  }
  SkeletonPose pose;
  cv::Mat image;
  cv::Mat depth;
  for (int f = options.first_frame; f < last; ++f) {
    const VecX frame = motion.frames.row(f).transpose();
    skeleton.ForwardKinematics(frame, &pose);
    FrameTruth t;
    t.frame = static_cast<uint64_t>(f - options.first_frame);
    t.time_ns = static_cast<int64_t>(std::llround(t.frame * 1e9 / motion.fps));
    t.source_frame = f * source_step;
    t.body = placement(f);
    t.camera = rig.CameraFor(t.body);
    t.view = rig.TrueView(t.body);
    t.points_world = ExtremityPositions(pose, extremity_joints);
    t.joint_positions_m = pose.position_m;
    t.joint_angles = frame;
    if (hips) t.mid_hip_px = t.camera.Project(MidHipPosition(pose, *hips));
    BodyDrawList draw = BuildBodyDrawList(pose, topology, options.style);
    const int g = f - options.first_frame - options.second.delay_frames;
    if (second != nullptr && g >= 0 && g < second->NumFrames()) {
      second->skeleton.ForwardKinematics(second->frames.row(g).transpose(), &second_pose);
      for (auto* points : {&second_pose.position_m, &second_pose.tip_m})
        for (Vec3& q : *points) q = second_rotation * (q - second_from) + second_to;
      const BodyDrawList other = BuildBodyDrawList(second_pose, second_topology, options.second.style);
      draw.capsules.insert(draw.capsules.end(), other.capsules.begin(), other.capsules.end());
      draw.spheres.insert(draw.spheres.end(), other.spheres.begin(), other.spheres.end());
    }
    renderer->RenderInto(draw, t.camera, &image, &depth);
    t.points = ComputePointsTruth(t.camera, t.points_world, &depth, options.truth);
    if (sink) sink(image, t);
    truth.frames.push_back(std::move(t));
    Report(progress, {"rendering", f - options.first_frame + 1, last - options.first_frame, 0.0, ""});
  }
  return truth;
}

ObservationSequence ToObservations(const TrialTruth& truth) {
  ObservationSequence seq;
  seq.fps = truth.fps;
  seq.image_width = truth.options.rig.width;
  seq.image_height = truth.options.rig.height;
  for (const FrameTruth& t : truth.frames) {
    FrameObservation obs;
    obs.frame_index = t.frame;
    obs.time_ns = t.time_ns;
    for (int i = 0; i < kNumTrackedPoints; ++i) {
      obs.points_px[i] = t.points[i].px;
      obs.visible[i] = t.points[i].visible;
      obs.confidence[i] = t.points[i].visible ? 1.0 : 0.0;
    }
    seq.frames.push_back(obs);
  }
  return seq;
}

VideoMarks MarksFromTruth(const TrialTruth& truth, int every) {
  if (every < 1) throw std::invalid_argument("MarksFromTruth: every must be >= 1 (got " + std::to_string(every) + ")");
  VideoMarks marks;
  marks.image_width = truth.options.rig.width;
  marks.image_height = truth.options.rig.height;
  auto inside = [&](const Vec2& px) {
    return px.x() >= -0.5 && px.x() <= marks.image_width - 0.5 && px.y() >= -0.5 && px.y() <= marks.image_height - 0.5;
  };
  auto mark = [&](const TrackedPointTruth& p) -> std::optional<Vec2> {
    const bool inside = p.visible && p.px.x() >= -0.5 && p.px.x() <= marks.image_width - 0.5 &&
                        p.px.y() >= -0.5 && p.px.y() <= marks.image_height - 0.5;
    return inside ? std::optional<Vec2>(p.px) : std::nullopt;
  };
  std::vector<double> thetas;
  double phi_lo = 90.0, phi_hi = -90.0;
  for (const FrameTruth& t : truth.frames) {
    thetas.push_back(WrapDeg360(t.view.theta_deg));
    phi_lo = std::min(phi_lo, t.view.phi_deg);
    phi_hi = std::max(phi_hi, t.view.phi_deg);
    if (t.frame % static_cast<uint64_t>(every) != 0) continue;
    FrameMarks m;
    m.frame = t.frame;
    m.head_top = mark(t.points[kHeadIndex]);
    // The marks' pelvis is the middle of the hips, where the root is in view.
    if (t.mid_hip_px && mark(t.points[kPelvisIndex]) && inside(*t.mid_hip_px)) m.pelvis = *t.mid_hip_px;
    m.hands = {mark(t.points[kLeftHandIndex]), mark(t.points[kRightHandIndex])};
    m.foot_tips = {mark(t.points[kLeftFootIndex]), mark(t.points[kRightFootIndex])};
    marks.frames.push_back(m);
  }
  if (!thetas.empty()) {
    // The smallest arc that holds every azimuth: the complement of the
    // largest gap between neighbours on the circle.
    std::sort(thetas.begin(), thetas.end());
    size_t after_gap = 0;
    double gap = 360.0 - thetas.back() + thetas.front();
    for (size_t i = 1; i < thetas.size(); ++i)
      if (thetas[i] - thetas[i - 1] > gap) {
        gap = thetas[i] - thetas[i - 1];
        after_gap = i;
      }
    const double lo = thetas[after_gap];
    const double hi = thetas[after_gap == 0 ? thetas.size() - 1 : after_gap - 1];
    marks.view = ViewRange{lo, hi, std::clamp(phi_lo, -90.0, 90.0), std::clamp(phi_hi, -90.0, 90.0)};
  }
  return marks;
}

std::string FormatTruthJson(const TrialTruth& truth) {
  json doc = json::parse(vision::FormatPointsJson(ToObservations(truth)));
  const RenderTrialOptions& o = truth.options;
  doc["truth"] = {{"schema", "hgptrack-render-truth"},
                  {"version", 1},
                  {"hgptrack_version", BuildVersion()},
                  {"pixel_convention", "pixel_centre"},
                  {"asf", truth.asf},
                  {"amc", truth.amc},
                  {"source_fps", truth.source_fps},
                  {"subsample_step", truth.subsample_step},
                  {"camera_mode", ModeName(o.rig.mode)},
                  {"static_anchor", o.anchor_at_path_middle ? "path_middle" : "first_frame"},
                  {"construction_view", {{"theta_deg", o.rig.view.theta_deg}, {"phi_deg", o.rig.view.phi_deg}}},
                  {"distance_m", o.rig.distance_m},
                  {"vertical_fov_deg", o.rig.vertical_fov_deg},
                  {"joint_names", truth.joint_names},
                  {"joint_parents", truth.joint_parents},
                  {"channel_names", truth.channel_names}};
  json& frames = doc["frames"];
  for (size_t k = 0; k < truth.frames.size(); ++k) {
    const FrameTruth& t = truth.frames[k];
    json& jf = frames[k];
    jf["source_frame"] = t.source_frame;
    jf["view"] = {{"theta_deg", t.view.theta_deg}, {"phi_deg", t.view.phi_deg}};
    jf["heading_deg"] = t.body.heading_deg;
    jf["pelvis_m"] = Vec(t.body.pelvis_m);
    json p3 = json::array(), depth = json::array(), occluded = json::array();
    for (int i = 0; i < kNumTrackedPoints; ++i) {
      p3.push_back(Vec(t.points_world.col(i)));
      depth.push_back(t.points[i].depth_m);
      occluded.push_back(t.points[i].occluded ? 1 : 0);
    }
    jf["points_3d_m"] = p3;
    jf["points_depth_m"] = depth;
    jf["points_occluded"] = occluded;
    const Mat3 r = t.camera.CameraFromWorldRotation();
    const Vec2 c = t.camera.PrincipalPoint();
    jf["camera"] = {{"position_m", Vec(t.camera.position_m)},
                    {"target_m", Vec(t.camera.target_m)},
                    {"up", Vec(t.camera.up)},
                    {"focal_px", t.camera.focal_px},
                    {"principal_px", json::array({c.x(), c.y()})},
                    {"width", t.camera.width},
                    {"height", t.camera.height},
                    {"camera_from_world", json::array({Vec(r.row(0)), Vec(r.row(1)), Vec(r.row(2))})}};
    json joints = json::array();
    for (const Vec3& p : t.joint_positions_m) joints.push_back(Vec(p));
    jf["joint_positions_m"] = joints;
    jf["joint_angles"] = std::vector<double>(t.joint_angles.data(), t.joint_angles.data() + t.joint_angles.size());
  }
  return doc.dump(1) + "\n";
}

std::string FormatTruthCsv3d(const TrialTruth& truth) {
  std::ostringstream out;
  out.precision(10);
  out << "frame,time_ns,source_frame,view_theta_deg,view_phi_deg,heading_deg,pelvis_x_m,pelvis_y_m,pelvis_z_m,"
         "camera_x_m,camera_y_m,camera_z_m";
  for (const char* name : kExtremityNames)
    for (const char* field : {"_x_m", "_y_m", "_z_m", "_depth_m", "_occluded"}) out << "," << name << field;
  for (const std::string& name : truth.joint_names)
    for (const char* field : {"_x_m", "_y_m", "_z_m"}) out << "," << name << field;
  for (const std::string& name : truth.channel_names) out << "," << name;
  out << "\n";
  for (const FrameTruth& t : truth.frames) {
    out << t.frame << "," << t.time_ns << "," << t.source_frame << "," << t.view.theta_deg << "," << t.view.phi_deg
        << "," << t.body.heading_deg;
    for (const Vec3& v : {t.body.pelvis_m, t.camera.position_m}) out << "," << v.x() << "," << v.y() << "," << v.z();
    for (int i = 0; i < kNumTrackedPoints; ++i) {
      const Vec3 p = t.points_world.col(i);
      out << "," << p.x() << "," << p.y() << "," << p.z() << "," << t.points[i].depth_m << ","
          << (t.points[i].occluded ? 1 : 0);
    }
    for (const Vec3& p : t.joint_positions_m) out << "," << p.x() << "," << p.y() << "," << p.z();
    for (int c = 0; c < t.joint_angles.size(); ++c) out << "," << t.joint_angles(c);
    out << "\n";
  }
  return out.str();
}

std::string Truth3dCsvPath(const std::string& points_csv_path) {
  std::filesystem::path p(points_csv_path);
  p.replace_extension(".3d.csv");
  return p.string();
}

void ShiftToVideoFrames(uint64_t empty_frames, TrialTruth* truth) {
  for (FrameTruth& t : truth->frames) {
    t.frame += empty_frames;
    t.time_ns = static_cast<int64_t>(std::llround(t.frame * 1e9 / truth->fps));
  }
}

void WriteTruthFiles(const TrialTruth& truth, const std::string& json_path, const std::string& csv_path) {
  if (!json_path.empty()) WriteTextFile(json_path, FormatTruthJson(truth));
  if (!csv_path.empty()) {
    WriteTextFile(csv_path, vision::FormatPointsCsv(ToObservations(truth)));
    WriteTextFile(Truth3dCsvPath(csv_path), FormatTruthCsv3d(truth));
  }
}

cv::Mat WithTruthOverlay(const cv::Mat& image, const FrameTruth& t) {
  cv::Mat out = image.clone();
  TrackedPoints2D points;
  for (int i = 0; i < kNumTrackedPoints; ++i) {
    points[i].px = t.points[i].px;
    points[i].visible = t.points[i].visible && !t.points[i].occluded;
    points[i].confidence = 1.0;
  }
  PointOverlayOptions options;
  options.draw_confidence = false;
  DrawTrackedPoints(points, &out, options);
  return out;
}

}  // namespace hgpt::pipeline
