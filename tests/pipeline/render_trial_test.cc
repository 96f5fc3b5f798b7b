// The render-mocap work on CMU 35_01: the written ground truth reads back
// through the hgptrack-points reader and agrees with the renderer's camera.
#include "pipeline/render_trial.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <sstream>
#include <string>

#include "core/geometry/view_sphere.h"
#include "core/mocap/asf_amc.h"
#include "core/mocap/extremities.h"
#include "tests/test_data.h"
#include "vision/io/points_io.h"

namespace hgpt::pipeline {
namespace {

struct Rendered {
  Motion motion;
  TrialTruth truth;
  std::vector<cv::Mat> images;
};

Rendered RenderWalk(CameraRigMode mode, int count) {
  Rendered r;
  const Skeleton skeleton = ReadAsf(testing::DataPath("mocap/cmu/35.asf"));
  r.motion = Subsample(ReadAmc(testing::DataPath("mocap/cmu/35_01.amc"), skeleton), 30.0);
  RenderTrialOptions options;
  options.rig.mode = mode;
  options.rig.view = {60.0, 10.0};
  options.rig.width = 320;
  options.rig.height = 240;
  options.renderer.draw_ground = false;  // so every non-background pixel is body
  options.first_frame = 5;
  options.max_frames = count;
  BodyRenderer renderer(options.renderer);
  r.truth = RenderMocapTrial(r.motion, 4, options, &renderer,
                             [&](const cv::Mat& image, const FrameTruth&) { r.images.push_back(image.clone()); });
  return r;
}

Camera CameraFromJson(const nlohmann::json& j) {
  Camera c;
  for (int k = 0; k < 3; ++k) {
    c.position_m[k] = j["position_m"][k];
    c.target_m[k] = j["target_m"][k];
    c.up[k] = j["up"][k];
  }
  c.focal_px = j["focal_px"];
  c.width = j["width"];
  c.height = j["height"];
  c.principal_point_px = Vec2(j["principal_px"][0], j["principal_px"][1]);
  return c;
}

TEST(RenderTrial, TruthFilesAgreeWithTheRenderersCamera) {
  const Rendered r = RenderWalk(CameraRigMode::kStatic, 12);
  ASSERT_EQ(r.truth.frames.size(), 12u);
  ASSERT_EQ(r.images.size(), 12u);
  const std::string json_text = FormatTruthJson(r.truth);
  const ObservationSequence from_json = vision::ParsePointsJson(json_text, "truth.json");
  const ObservationSequence from_csv = vision::ParsePointsCsv(vision::FormatPointsCsv(ToObservations(r.truth)), "t.csv");
  ASSERT_EQ(from_json.frames.size(), 12u);
  ASSERT_EQ(from_csv.frames.size(), 12u);
  EXPECT_EQ(from_json.image_width, 320);
  EXPECT_NEAR(from_json.fps, 30.0, 1e-12);
  const nlohmann::json doc = nlohmann::json::parse(json_text);

  // Recompute the points from the AMC frame independently of the truth
  // structure: FK of the source frame, the camera as written in the file.
  const Skeleton& skeleton = r.motion.skeleton;
  const ExtremityJoints joints = FindExtremityJoints(skeleton);
  int visible = 0;
  for (size_t k = 0; k < 12; ++k) {
    const nlohmann::json& jf = doc["frames"][k];
    const int source_frame = jf["source_frame"];
    ASSERT_EQ(source_frame % 4, 0);
    const SkeletonPose pose = skeleton.ForwardKinematics(r.motion.frames.row(source_frame / 4).transpose());
    const auto points = ExtremityPositions(pose, joints);
    const Camera camera = CameraFromJson(jf["camera"]);
    for (int i = 0; i < kNumTrackedPoints; ++i) {
      const Vec2 expected = camera.Project(points.col(i));
      for (const ObservationSequence* seq : {&from_json, &from_csv}) {
        const FrameObservation& obs = seq->frames[k];
        EXPECT_EQ(obs.visible[i], camera.InImage(expected));
        if (obs.visible[i]) {
          EXPECT_LT((obs.points_px[i] - expected).norm(), 0.5) << k << " " << i;
        }
      }
      if (!from_json.frames[k].visible[i] || jf["points_occluded"][i] == 1) continue;
      // A visible, unoccluded point has body pixels within 2 px.
      ++visible;
      const cv::Mat& image = r.images[k];
      const cv::Vec3b background = image.at<cv::Vec3b>(0, 0);
      bool body = false;
      for (int dv = -2; dv <= 2; ++dv)
        for (int du = -2; du <= 2; ++du) {
          const int u = std::clamp(static_cast<int>(std::lround(expected.x())) + du, 0, image.cols - 1);
          const int v = std::clamp(static_cast<int>(std::lround(expected.y())) + dv, 0, image.rows - 1);
          body = body || cv::norm(image.at<cv::Vec3b>(v, u), background, cv::NORM_INF) > 20;
        }
      EXPECT_TRUE(body) << "frame " << k << " point " << kExtremityNames[i];
    }
  }
  EXPECT_GT(visible, 40);
  // The static camera was placed at the construction view at the first frame.
  EXPECT_NEAR(ViewDistanceDeg(r.truth.frames[0].view, {60.0, 10.0}), 0.0, 1e-9);
  EXPECT_EQ(doc["truth"]["channel_names"].size(), static_cast<size_t>(skeleton.NumChannels()));
  EXPECT_EQ(doc["frames"][3]["joint_angles"].size(), static_cast<size_t>(skeleton.NumChannels()));
}

TEST(RenderTrial, FollowCameraKeepsTheView) {
  const Rendered r = RenderWalk(CameraRigMode::kFollow, 8);
  for (const FrameTruth& t : r.truth.frames) EXPECT_NEAR(ViewDistanceDeg(t.view, {60.0, 10.0}), 0.0, 1e-6);
}

TEST(RenderTrial, ThreeDimensionalCsvIsRectangular) {
  const Rendered r = RenderWalk(CameraRigMode::kStatic, 3);
  std::istringstream in(FormatTruthCsv3d(r.truth));
  std::string line;
  std::getline(in, line);
  const auto columns = std::count(line.begin(), line.end(), ',') + 1;
  EXPECT_EQ(columns, 12 + 5 * kNumTrackedPoints + 3 * r.motion.skeleton.NumJoints() + r.motion.skeleton.NumChannels());
  int rows = 0;
  while (std::getline(in, line)) {
    EXPECT_EQ(std::count(line.begin(), line.end(), ',') + 1, columns);
    ++rows;
  }
  EXPECT_EQ(rows, 3);
  EXPECT_EQ(Truth3dCsvPath("out/walk.csv"), "out/walk.3d.csv");
}

}  // namespace
}  // namespace hgpt::pipeline
