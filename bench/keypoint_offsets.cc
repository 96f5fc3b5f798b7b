// keypoint_offsets: measures how OpenPose's BODY_25 keypoints sit against our
// six points on rendered CMU bodies, fits the correction coefficients of
// vision/io/keypoint_mapping.h, and writes the inputs and scores the
// `track --points` MPJPE comparison of docs/formats.md: Mapping to our six points.
//
//   keypoint_offsets fit DATA_DIR
//       renders 35_01 (fit) and 35_02 (test) at 16 views; prints the
//       coefficients and the pixel error of each point, plain and corrected.
//   keypoint_offsets write DATA_DIR AMC THETA PHI OUT_DIR
//       writes OUT_DIR/ours.json (our six points), OUT_DIR/openpose/ (BODY_25
//       files) and OUT_DIR/truth.json (the render truth) for one trial and view.
//   keypoint_offsets mpjpe TRUTH_JSON TRACK_JSON
//       mean per-joint position error (mm, heading frame, pelvis at the origin,
//       bone starts of every joint but the root, started frames) of a track
//       output against the render truth.
//
// OpenPose itself does not run here (no network weights): its keypoints are
// the CMU joints that correspond to them, projected by the render's camera.
// The CMU skeleton has no face, so the nose, eyes and ears come from a head
// model (kNose* below): the fitted head terms are only as good as it is.
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "core/common/error.h"
#include "core/mocap/asf_amc.h"
#include "core/mocap/extremities.h"
#include "pipeline/render_trial.h"
#include "render/body_renderer.h"
#include "render/camera_rig.h"
#include "render/osmesa_context.h"
#include "vision/io/keypoint_mapping.h"
#include "vision/io/openpose_io.h"
#include "vision/io/points_io.h"

namespace {

using namespace hgpt;
using vision::Keypoint2D;
using vision::OpenPosePerson;

// Head model on the CMU `head` bone (from its start at the top of the neck to
// the head top): the nose at 45 % of its height and 0.10 m forward, the eyes
// at 55 % and 0.08 m forward, 0.032 m to each side, the ears at 45 %, 0.075 m
// to each side (adult head proportions).
constexpr double kNoseHeight = 0.45, kNoseForwardM = 0.10;
constexpr double kEyeHeight = 0.55, kEyeForwardM = 0.08, kEyeSideM = 0.032;
constexpr double kEarHeight = 0.45, kEarSideM = 0.075;

struct Joints {
  int head, lhumerus, rhumerus, lradius, rradius, lwrist, rwrist, lfemur, rfemur, ltibia, rtibia, lfoot, rfoot,
      ltoes, rtoes;
};

int Need(const Skeleton& s, const char* name) {
  const int j = s.FindJoint(name);
  if (j < 0) throw InputError(s.name(), std::string("no joint ") + name);
  return j;
}

Joints FindJoints(const Skeleton& s) {
  return {Need(s, "head"),   Need(s, "lhumerus"), Need(s, "rhumerus"), Need(s, "lradius"), Need(s, "rradius"),
          Need(s, "lwrist"), Need(s, "rwrist"),   Need(s, "lfemur"),   Need(s, "rfemur"),  Need(s, "ltibia"),
          Need(s, "rtibia"), Need(s, "lfoot"),    Need(s, "rfoot"),    Need(s, "ltoes"),   Need(s, "rtoes")};
}

// The 25 BODY_25 points in the world, metres. The rest pose faces +Z with its
// left along +X (docs/formats.md: Conventions), so a joint's forward axis is
// world_from_joint * +Z and its left axis world_from_joint * +X.
std::array<Vec3, vision::kBody25Count> Body25World(const SkeletonPose& p, const Joints& j) {
  using namespace vision;
  std::array<Vec3, kBody25Count> w;
  const Vec3 head0 = p.position_m[j.head];
  const Vec3 axis = p.tip_m[j.head] - head0;
  const Vec3 fwd = p.world_from_joint[j.head] * Vec3::UnitZ();
  const Vec3 left = p.world_from_joint[j.head] * Vec3::UnitX();
  w[kBody25Nose] = head0 + kNoseHeight * axis + kNoseForwardM * fwd;
  w[kBody25LEye] = head0 + kEyeHeight * axis + kEyeForwardM * fwd + kEyeSideM * left;
  w[kBody25REye] = head0 + kEyeHeight * axis + kEyeForwardM * fwd - kEyeSideM * left;
  w[kBody25LEar] = head0 + kEarHeight * axis + kEarSideM * left;
  w[kBody25REar] = head0 + kEarHeight * axis - kEarSideM * left;
  w[kBody25LShoulder] = p.position_m[j.lhumerus];
  w[kBody25RShoulder] = p.position_m[j.rhumerus];
  w[kBody25Neck] = 0.5 * (w[kBody25LShoulder] + w[kBody25RShoulder]);
  w[kBody25LElbow] = p.position_m[j.lradius];
  w[kBody25RElbow] = p.position_m[j.rradius];
  w[kBody25LWrist] = p.position_m[j.lwrist];
  w[kBody25RWrist] = p.position_m[j.rwrist];
  w[kBody25LHip] = p.position_m[j.lfemur];
  w[kBody25RHip] = p.position_m[j.rfemur];
  w[kBody25MidHip] = 0.5 * (w[kBody25LHip] + w[kBody25RHip]);
  w[kBody25LKnee] = p.position_m[j.ltibia];
  w[kBody25RKnee] = p.position_m[j.rtibia];
  w[kBody25LAnkle] = p.position_m[j.lfoot];
  w[kBody25RAnkle] = p.position_m[j.rfoot];
  // OpenPose's big toe is the toe's tip; the small toe 0.04 m outward and
  // 0.02 m back of it; the heel 0.05 m behind and below the ankle.
  for (const auto& [toes, foot, big, small, heel, side] :
       {std::tuple{j.ltoes, j.lfoot, kBody25LBigToe, kBody25LSmallToe, kBody25LHeel, 1.0},
        std::tuple{j.rtoes, j.rfoot, kBody25RBigToe, kBody25RSmallToe, kBody25RHeel, -1.0}}) {
    const Vec3 ffwd = (p.tip_m[toes] - p.position_m[foot]).normalized();
    const Vec3 fleft = p.world_from_joint[foot] * Vec3::UnitX();
    w[big] = p.tip_m[toes];
    w[small] = p.tip_m[toes] + side * 0.04 * fleft - 0.02 * ffwd;
    w[heel] = p.position_m[foot] - 0.05 * ffwd - Vec3(0.0, 0.05, 0.0);
  }
  return w;
}

// One rendered frame: the OpenPose person and our six points (both: present =
// in front of the camera and in the image; no occlusion, as OpenPose also
// guesses hidden limbs).
struct Sample {
  OpenPosePerson person;
  FrameObservation ours;
};

std::vector<Sample> RenderSamples(const std::string& data, const std::string& amc, const ViewAngles& view,
                                  pipeline::TrialTruth* truth_out = nullptr) {
  const Skeleton skeleton = ReadAsf(data + "/mocap/cmu/35.asf");
  const Motion source = ReadAmc(data + "/mocap/cmu/" + amc + ".amc", skeleton);
  std::vector<int> kept;
  const Motion motion = Subsample(source, 30.0, &kept);
  const int step = kept.size() > 1 ? kept[1] - kept[0] : 1;
  pipeline::RenderTrialOptions options;
  options.rig.mode = CameraRigMode::kFollow;
  options.rig.view = view;
  static BodyRenderer* renderer = new BodyRenderer(options.renderer);  // one GL context for the program
  pipeline::TrialTruth truth = pipeline::RenderMocapTrial(motion, step, options, renderer, {});
  truth.asf = "35.asf";
  truth.amc = amc + ".amc";
  const Joints joints = FindJoints(skeleton);
  const ExtremityJoints ext = FindExtremityJoints(skeleton);
  std::vector<Sample> samples;
  SkeletonPose pose;
  for (const pipeline::FrameTruth& t : truth.frames) {
    skeleton.ForwardKinematics(t.joint_angles, &pose);
    Sample s;
    const auto world = Body25World(pose, joints);
    for (int k = 0; k < vision::kBody25Count; ++k) {
      Vec2 px;
      if (t.camera.ProjectIfInFront(world[k], &px) && t.camera.InImage(px)) {
        s.person.keypoints[k] = {px, 0.9, true};
      }
    }
    const auto six = ExtremityPositions(pose, ext);
    s.ours.frame_index = t.frame;
    s.ours.time_ns = t.time_ns;
    for (int i = 0; i < kNumTrackedPoints; ++i) {
      Vec2 px;
      if (t.camera.ProjectIfInFront(six.col(i), &px) && t.camera.InImage(px)) {
        s.ours.points_px[i] = px;
        s.ours.visible[i] = true;
        s.ours.confidence[i] = 1.0;
      }
    }
    samples.push_back(s);
  }
  if (truth_out) *truth_out = std::move(truth);
  return samples;
}

std::vector<ViewAngles> FitViews() {
  std::vector<ViewAngles> views;
  for (double phi : {0.0, 20.0})
    for (double theta = 0.0; theta < 360.0; theta += 45.0) views.push_back({theta, phi});
  return views;
}

// Least squares r = sum_k c_k * a_k over 2-D rows.
struct Lsq {
  Eigen::MatrixXd ata;
  Eigen::VectorXd atb;
  explicit Lsq(int n) : ata(Eigen::MatrixXd::Zero(n, n)), atb(Eigen::VectorXd::Zero(n)) {}
  void Add(const std::vector<Vec2>& a, const Vec2& r) {
    for (int d = 0; d < 2; ++d) {
      for (size_t i = 0; i < a.size(); ++i) {
        atb(i) += a[i](d) * r(d);
        for (size_t k = 0; k < a.size(); ++k) ata(i, k) += a[i](d) * a[k](d);
      }
    }
  }
  Eigen::VectorXd Solve() const { return ata.ldlt().solve(atb); }
};

bool AllPresent(const OpenPosePerson& p, std::initializer_list<int> ids) {
  for (int i : ids)
    if (!p.keypoints[i].present) return false;
  return true;
}

vision::KeypointCorrection Fit(const std::vector<Sample>& samples) {
  using namespace vision;
  Lsq head(2), hand(1), pelvis(1);
  for (const Sample& s : samples) {
    const auto& k = s.person.keypoints;
    if (AllPresent(s.person, {kBody25Nose, kBody25Neck, kBody25MidHip}) && s.ours.visible[kHeadIndex])
      head.Add({k[kBody25Neck].px - k[kBody25MidHip].px, k[kBody25Nose].px - k[kBody25Neck].px},
               s.ours.points_px[kHeadIndex] - k[kBody25Nose].px);
    for (const auto& [j, w, e] : {std::tuple{kLeftHandIndex, kBody25LWrist, kBody25LElbow},
                                  std::tuple{kRightHandIndex, kBody25RWrist, kBody25RElbow}}) {
      if (AllPresent(s.person, {w, e}) && s.ours.visible[j])
        hand.Add({k[w].px - k[e].px}, s.ours.points_px[j] - k[w].px);
    }
    if (AllPresent(s.person, {kBody25Neck, kBody25MidHip}) && s.ours.visible[kPelvisIndex])
      pelvis.Add({k[kBody25Neck].px - k[kBody25MidHip].px}, s.ours.points_px[kPelvisIndex] - k[kBody25MidHip].px);
  }
  KeypointCorrection c;
  const Eigen::VectorXd h = head.Solve();
  c.head_up = h(0);
  c.head_along = h(1);
  c.hand_extension = hand.Solve()(0);
  c.pelvis_up = pelvis.Solve()(0);
  return c;
}

// Mean pixel error per point of the mapped points against ours (points both
// have), and the mean torso length in pixels for scale.
void PrintErrors(const char* label, const std::vector<Sample>& samples, const vision::KeypointCorrection& c) {
  std::array<double, kNumTrackedPoints> sum{};
  std::array<int, kNumTrackedPoints> n{};
  double torso = 0.0;
  int nt = 0;
  for (const Sample& s : samples) {
    const FrameObservation m = vision::MapToTrackedPoints(vision::Body25Keypoints(s.person), c);
    for (int j = 0; j < kNumTrackedPoints; ++j) {
      if (!m.visible[j] || !s.ours.visible[j]) continue;
      sum[j] += (m.points_px[j] - s.ours.points_px[j]).norm();
      ++n[j];
    }
    const auto& k = s.person.keypoints;
    if (k[vision::kBody25Neck].present && k[vision::kBody25MidHip].present) {
      torso += (k[vision::kBody25Neck].px - k[vision::kBody25MidHip].px).norm();
      ++nt;
    }
  }
  std::printf("%-28s", label);
  double all = 0.0;
  int nall = 0;
  for (int j = 0; j < kNumTrackedPoints; ++j) {
    std::printf(" %s %6.2f", kExtremityNames[j], n[j] ? sum[j] / n[j] : 0.0);
    all += sum[j];
    nall += n[j];
  }
  std::printf("  | all %6.2f px (torso %.1f px)\n", nall ? all / nall : 0.0, nt ? torso / nt : 0.0);
}

int RunFit(const std::string& data) {
  std::vector<Sample> train, test;
  for (const ViewAngles& v : FitViews()) {
    for (const Sample& s : RenderSamples(data, "35_01", v)) train.push_back(s);
    for (const Sample& s : RenderSamples(data, "35_02", v)) test.push_back(s);
  }
  const vision::KeypointCorrection c = Fit(train);
  std::printf("fit on 35_01, %zu frames over %zu views (theta 0..315 step 45, phi 0 and 20), 640x480, 5 m, follow\n",
              train.size(), FitViews().size());
  std::printf("head_up %.4f head_along %.4f hand_extension %.4f pelvis_up %.4f\n", c.head_up, c.head_along,
              c.hand_extension, c.pelvis_up);
  std::printf("mean pixel error against our points:\n");
  PrintErrors("35_01 plain", train, vision::NoKeypointCorrection());
  PrintErrors("35_01 fitted", train, c);
  PrintErrors("35_01 built-in", train, vision::MeasuredBody25Correction());
  PrintErrors("35_02 plain", test, vision::NoKeypointCorrection());
  PrintErrors("35_02 fitted", test, c);
  PrintErrors("35_02 built-in", test, vision::MeasuredBody25Correction());
  return 0;
}

int RunWrite(const std::string& data, const std::string& amc, double theta, double phi, const std::string& out) {
  pipeline::TrialTruth truth;
  const std::vector<Sample> samples = RenderSamples(data, amc, {theta, phi}, &truth);
  std::filesystem::create_directories(out);
  ObservationSequence ours;
  ours.fps = truth.fps;
  ours.image_width = truth.options.rig.width;
  ours.image_height = truth.options.rig.height;
  std::vector<std::pair<uint64_t, std::vector<OpenPosePerson>>> frames;
  for (const Sample& s : samples) {
    ours.frames.push_back(s.ours);
    frames.emplace_back(s.ours.frame_index, std::vector<OpenPosePerson>{s.person});
  }
  vision::WritePoints(ours, out + "/ours.json");
  vision::WriteOpenPoseFolder(out + "/openpose", amc, frames);
  pipeline::WriteTruthFiles(truth, out + "/truth.json", "");
  std::printf("%zu frames of %s at (%g, %g) -> %s/{ours.json,openpose/,truth.json}\n", samples.size(), amc.c_str(),
              theta, phi, out.c_str());
  return 0;
}

nlohmann::json ReadJson(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, "cannot open");
  return nlohmann::json::parse(in);
}

int RunMpjpe(const std::string& truth_path, const std::string& track_path) {
  const nlohmann::json truth = ReadJson(truth_path);
  const nlohmann::json track = ReadJson(track_path);
  std::map<uint64_t, const nlohmann::json*> by_frame;
  for (const auto& f : truth["frames"]) by_frame[f["frame"].get<uint64_t>()] = &f;
  double sum = 0.0;
  int64_t n = 0, frames = 0;
  for (const auto& f : track["frames"]) {
    if (!f["started"].get<bool>()) continue;
    const auto it = by_frame.find(f["frame"].get<uint64_t>());
    if (it == by_frame.end()) throw InputError(track_path, "frame without truth");
    const nlohmann::json& t = *it->second;
    const Mat3 world_from_heading = WorldFromHeading(t["heading_deg"].get<double>());
    const Vec3 pelvis(t["pelvis_m"][0].get<double>(), t["pelvis_m"][1].get<double>(), t["pelvis_m"][2].get<double>());
    const auto& tj = t["joint_positions_m"];
    const auto& ej = f["joints_m"];
    if (tj.size() != ej.size()) throw InputError(track_path, "joint counts differ from the truth's");
    for (size_t j = 1; j < tj.size(); ++j) {
      const Vec3 w(tj[j][0].get<double>(), tj[j][1].get<double>(), tj[j][2].get<double>());
      const Vec3 truth_h = world_from_heading.transpose() * (w - pelvis);
      const Vec3 est(ej[j][0].get<double>(), ej[j][1].get<double>(), ej[j][2].get<double>());
      sum += (est - truth_h).norm();
      ++n;
    }
    ++frames;
  }
  if (n == 0) throw InputError(track_path, "no started frame");
  std::printf("MPJPE %.1f mm over %lld started frames, %lld joint positions\n", 1000.0 * sum / n,
              static_cast<long long>(frames), static_cast<long long>(n));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  ConfigureMallocForSoftwareRendering();
  const std::vector<std::string> a(argv + 1, argv + argc);
  try {
    if (a.size() == 2 && a[0] == "fit") return RunFit(a[1]);
    if (a.size() == 6 && a[0] == "write") return RunWrite(a[1], a[2], std::stod(a[3]), std::stod(a[4]), a[5]);
    if (a.size() == 3 && a[0] == "mpjpe") return RunMpjpe(a[1], a[2]);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "keypoint_offsets: error: %s\n", e.what());
    return 1;
  }
  std::fprintf(stderr,
               "usage: keypoint_offsets fit DATA_DIR\n"
               "       keypoint_offsets write DATA_DIR AMC THETA PHI OUT_DIR\n"
               "       keypoint_offsets mpjpe TRUTH_JSON TRACK_JSON\n");
  return 2;
}
