// The threaded video pipeline (app/video_pipeline.h) on a rendered walk:
// every frame once and in order, the same estimates as a single-threaded
// detector -> tracker loop with the same seed, valid outputs; a clean stop on
// a truncated file, on an error in a stage, on a stop request, and (through
// the built hgptrack) on SIGINT.
#include "pipeline/video_pipeline.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "pipeline/recover.h"
#include "pipeline/render_trial.h"
#include "pipeline/settings_io.h"
#include "pipeline/track_output.h"
#include "core/common/error.h"
#include "core/mocap/asf_amc.h"
#include "core/mocap/bvh.h"
#include "core/mocap/features.h"
#include "core/tracking/model_set_io.h"
#include "tests/test_data.h"
#include "vision/points_detector.h"
#include "vision/video_source.h"

extern char** environ;

namespace hgpt::pipeline {
namespace {

namespace fs = std::filesystem;

constexpr int kWarmup = 15;      // empty frames before the walk
constexpr int kWalkFrames = 45;  // frames of 35_02 at 30 fps
constexpr int kFrames = kWarmup + kWalkFrames;

// Models trained on 35_01 (a small ring of views), and 35_02 rendered from
// the side: written once as an MP4 (what render-mocap and demo write) and as
// an MJPG AVI, whose frames can be read up to where the file is cut.
struct Scene {
  fs::path dir;
  HierarchicalModelSet models;
  std::string model_path;
  std::string mp4;
  std::string avi;
  std::string long_mp4;  // the walk four times over, for the SIGINT test
  std::vector<cv::Mat> frames;
  double focal_px = 0.0;
};

void WriteVideo(const std::string& path, int fourcc, const std::vector<cv::Mat>& frames) {
  cv::VideoWriter writer(path, fourcc, 30.0, frames.front().size());
  if (!writer.isOpened()) throw std::runtime_error("cannot write " + path);
  for (const cv::Mat& f : frames) writer.write(f);
}

const Scene& TheScene() {
  static const Scene scene = [] {
    Scene s;
    s.dir = fs::temp_directory_path() / "hgpt_tests" / ("video_pipeline." + std::to_string(getpid()));
    fs::remove_all(s.dir);
    fs::create_directories(s.dir);
    const Skeleton skeleton = ReadAsf(testing::DataPath("mocap/cmu/35.asf"));
    const Motion train = ReadAmc(testing::DataPath("mocap/cmu/35_01.amc"), skeleton);
    ModelSetOptions mo;
    mo.grid.theta_step_deg = 45.0;
    mo.grid.phi_min_deg = mo.grid.phi_max_deg = 0.0;
    mo.full_gpdm.minimize.max_iterations = 60;
    mo.view_gpdm.minimize.max_iterations = 30;
    mo.lift.num_restarts = 1;
    mo.lift.minimize.max_iterations = 40;
    s.models = TrainModelSet({{"35_01", train}}, mo);
    s.model_path = (s.dir / "models.hgpm").string();
    SaveModelSet(s.models, s.model_path);

    const Motion test = Subsample(ReadAmc(testing::DataPath("mocap/cmu/35_02.amc"), skeleton), 30.0);
    RenderTrialOptions ro;
    ro.rig.view = {90.0, 10.0};
    ro.rig.width = 320;
    ro.rig.height = 240;
    ro.rig.distance_m = 4.5;
    ro.anchor_at_path_middle = true;
    ro.max_frames = kWalkFrames;
    ro.renderer.msaa_samples = 0;
    BodyRenderer renderer(ro.renderer);
    std::vector<cv::Mat> walk;
    const TrialTruth truth = RenderMocapTrial(test, 4, ro, &renderer,
                                              [&](const cv::Mat& image, const FrameTruth&) { walk.push_back(image.clone()); });
    const cv::Mat empty = renderer.Render(BodyDrawList{}, truth.frames.front().camera);
    for (int i = 0; i < kWarmup; ++i) s.frames.push_back(empty);
    s.frames.insert(s.frames.end(), walk.begin(), walk.end());
    s.focal_px = truth.frames.front().camera.Intrinsics()(0, 0);
    s.mp4 = (s.dir / "walk.mp4").string();
    s.avi = (s.dir / "walk.avi").string();
    WriteVideo(s.mp4, cv::VideoWriter::fourcc('m', 'p', '4', 'v'), s.frames);
    WriteVideo(s.avi, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), s.frames);
    std::vector<cv::Mat> long_frames(s.frames.begin(), s.frames.begin() + kWarmup);
    for (int k = 0; k < 4; ++k) long_frames.insert(long_frames.end(), walk.begin(), walk.end());
    s.long_mp4 = (s.dir / "long.mp4").string();
    WriteVideo(s.long_mp4, cv::VideoWriter::fourcc('m', 'p', '4', 'v'), long_frames);
    return s;
  }();
  return scene;
}

// What `track VIDEO` uses (DetectorInputDefaults), on this scene.
VideoTrackOptions Options() {
  VideoTrackOptions o;
  o.tracker = DetectorInputDefaults().tracker;
  o.tracker.num_particles = 200;
  o.tracker.seed = 7;
  o.tracker.initial_view = {90.0, 10.0};
  o.tracker.initial_view_spread_deg = 15.0;
  o.tracker.focal_px = TheScene().focal_px;
  o.tracker.max_threads = 2;
  o.detector.warmup_frames = kWarmup;
  return o;
}

// Frames of a video file as the product reads them; the file must be
// complete (its stated frame count reached).
int CountFrames(const std::string& path, cv::Size* size = nullptr) {
  vision::VideoFileSource source(path);
  int n = 0;
  while (std::optional<vision::VideoFrame> f = source.Next()) {
    EXPECT_EQ(f->status, vision::FrameStatus::kOk) << path << " frame " << n;
    EXPECT_EQ(f->frame_index, static_cast<uint64_t>(n));
    if (size) *size = f->image.size();
    ++n;
  }
  EXPECT_EQ(source.FramesShortOfCount(), 0) << path;
  return n;
}

void ExpectFramesInOrder(const VideoTrackResult& r) {
  for (size_t i = 0; i < r.frames.size(); ++i) {
    ASSERT_EQ(r.frames[i].estimate.frame_index, i);
    ASSERT_EQ(r.frames[i].observation.frame_index, i);
    ASSERT_EQ(r.detections[i].observation.frame_index, i);
  }
}

std::string Truncate(const std::string& path, double fraction, const fs::path& dir) {
  std::ifstream in(path, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const fs::path out = dir / ("cut_" + fs::path(path).filename().string());
  std::ofstream(out, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size() * fraction));
  return out.string();
}

// The overlay image of every frame as the given sinks see it.
class OverlayRecorder : public FrameSink {
 public:
  void Write(const TrackedFrame& f) override { images.push_back(f.composed.clone()); }
  void Close() override {}
  std::vector<cv::Mat> images;
};

TEST(VideoPipeline, EveryFrameOnceInOrderAndEqualToTheSingleThreadedRun) {
  const Scene& scene = TheScene();
  const fs::path dir = testing::TempDir("out");
  VideoTrackOptions o = Options();
  o.overlay_mp4 = (dir / "overlay.mp4").string();
  o.snapshot_png = (dir / "frame.png").string();
  o.snapshot_frame = kWarmup + 20;
  o.queue_capacity = 2;
  vision::VideoFileSource source(scene.mp4);
  OverlayRecorder overlays;
  VideoTrackResult r;
  RunVideoTrackingInto(source, nullptr, scene.models, o, {&overlays}, &r);
  ASSERT_EQ(r.frames.size(), static_cast<size_t>(kFrames));
  ASSERT_EQ(r.detections.size(), r.frames.size());
  ExpectFramesInOrder(r);
  EXPECT_EQ(r.pipeline.num_source_items, static_cast<uint64_t>(kFrames));
  EXPECT_EQ(r.pipeline.num_sink_items, static_cast<uint64_t>(kFrames));
  EXPECT_EQ(r.pipeline.num_dropped, 0u);
  EXPECT_FALSE(r.pipeline.stop_requested);
  EXPECT_EQ(r.decode_failures, 0);
  EXPECT_EQ(r.frames_short_of_count, 0);
  for (const StageTiming& s : r.stages) EXPECT_EQ(s.frames, kFrames) << s.name;

  // The reference: the same file, detector and tracker, one frame at a time
  // on this thread, the filter on one thread.
  vision::VideoFileSource again(scene.mp4);
  vision::SilhouetteDetector detector(o.detector);
  // The pipeline's camera for the tracker: focal length and principal point
  // from the video's size (ForImageSize).
  TrackerOptions one_thread = ForImageSize(o.tracker, again.Info().frame_size.width, again.Info().frame_size.height);
  one_thread.max_threads = 1;
  ASSERT_TRUE(one_thread.principal_point_px.has_value());
  std::unique_ptr<Tracker> tracker = MakeTracker(o.kind, scene.models, one_thread);
  int i = 0;
  int person_frames = 0;
  while (std::optional<vision::VideoFrame> f = again.Next()) {
    ASSERT_LT(i, kFrames);
    const vision::Detection d = detector.Process(std::move(*f));
    const PoseEstimate e = tracker->Step(d.observation);
    const TrackOutputFrame& got = r.frames[i];
    person_frames += d.report.status == vision::DetectionStatus::kOk ? 1 : 0;
    EXPECT_EQ(r.detections[i].report.status, d.report.status) << "frame " << i;
    for (int j = 0; j < kNumTrackedPoints; ++j) {
      EXPECT_EQ(got.observation.visible[j], d.observation.visible[j]) << "frame " << i << " point " << j;
      EXPECT_EQ(got.observation.points_px[j], d.observation.points_px[j]) << "frame " << i << " point " << j;
    }
    // Bit for bit: the seed fixes every draw, whatever the threads.
    EXPECT_EQ(got.estimate.y_all, e.y_all) << "frame " << i;
    EXPECT_EQ(got.estimate.x_all, e.x_all) << "frame " << i;
    EXPECT_EQ(got.estimate.view.theta_deg, e.view.theta_deg) << "frame " << i;
    EXPECT_EQ(got.estimate.view.phi_deg, e.view.phi_deg) << "frame " << i;
    EXPECT_EQ(got.estimate.scale_px_per_m, e.scale_px_per_m) << "frame " << i;
    EXPECT_EQ(got.estimate.ess, e.ess) << "frame " << i;
    ++i;
  }
  EXPECT_EQ(i, kFrames);
  EXPECT_GE(person_frames, kWalkFrames - 2);  // the walk is seen, so the comparison is not on empty frames

  // The outputs: an overlay of every frame (video | 3-D view, side by side),
  // the PNG of the chosen frame, and the writers' files read back.
  cv::Size overlay_size;
  EXPECT_EQ(CountFrames(o.overlay_mp4, &overlay_size), kFrames);
  EXPECT_GE(overlay_size.width, 2 * 320);
  // The video, encoded on its own stage, holds the overlay images in frame
  // order: each decoded frame is nearer its own overlay than its neighbours'.
  ASSERT_EQ(overlays.images.size(), static_cast<size_t>(kFrames));
  {
    vision::VideoFileSource video(o.overlay_mp4);
    const auto distance = [](const cv::Mat& a, const cv::Mat& b) { return cv::norm(a, b, cv::NORM_L2SQR); };
    for (int f = 0; f < kFrames; ++f) {
      const std::optional<vision::VideoFrame> v = video.Next();
      ASSERT_TRUE(v.has_value()) << f;
      const double own = distance(v->image, overlays.images[f]);
      if (f > 0) {
        EXPECT_LT(own, distance(v->image, overlays.images[f - 1])) << "frame " << f;
      }
      if (f + 1 < kFrames) {
        EXPECT_LT(own, distance(v->image, overlays.images[f + 1])) << "frame " << f;
      }
    }
  }
  const cv::Mat png = cv::imread(o.snapshot_png);
  ASSERT_FALSE(png.empty());
  EXPECT_EQ(png.size(), overlay_size);
  const std::string prefix = (dir / "track").string();
  WriteTrackBvh(prefix + ".bvh", scene.models, r.frames, 30.0);
  WriteTrackJson(prefix + ".json", scene.models, r.frames, 30.0, "hierarchical");
  const Motion bvh = ReadBvh(prefix + ".bvh");
  EXPECT_EQ(bvh.frames.rows(), kFrames);
  std::ifstream json_in(prefix + ".json");
  const nlohmann::json json = nlohmann::json::parse(json_in);
  EXPECT_EQ(json["frames"].size(), static_cast<size_t>(kFrames));

  // The CSV: a rectangular table whose 2-D and 3-D columns agree with the
  // JSON (the same frames, written independently).
  WriteTrackCsv(prefix + ".csv", scene.models, r.frames);
  std::ifstream csv_in(prefix + ".csv");
  std::vector<std::vector<std::string>> rows;
  for (std::string line; std::getline(csv_in, line);) {
    std::vector<std::string> cells;
    std::stringstream ls(line);
    for (std::string cell; std::getline(ls, cell, ',');) cells.push_back(cell);
    if (!line.empty() && line.back() == ',') cells.emplace_back();  // getline drops a last empty field
    rows.push_back(cells);
  }
  ASSERT_EQ(rows.size(), static_cast<size_t>(kFrames + 1));
  const std::vector<std::string>& header = rows[0];
  for (const auto& row : rows) ASSERT_EQ(row.size(), header.size());
  const auto column = [&](const std::string& name) {
    const auto it = std::find(header.begin(), header.end(), name);
    EXPECT_NE(it, header.end()) << name;
    return static_cast<size_t>(it - header.begin());
  };
  const size_t head_u = column("head_u_px"), pelvis_visible = column("pelvis_visible"), started = column("started");
  const std::string last_joint = scene.models.skeleton.joints().back().name;
  const size_t last_joint_y = column(last_joint + "_y_m");
  for (int f = 0; f < kFrames; ++f) {
    const auto& row = rows[f + 1];
    const nlohmann::json& jf = json["frames"][f];
    EXPECT_NEAR(std::stod(row[head_u]), jf["points_px"][0][0].get<double>(), 1e-4);
    EXPECT_EQ(std::stoi(row[pelvis_visible]), jf["points_px"][kPelvisIndex][2].get<int>());
    EXPECT_EQ(std::stoi(row[started]), jf["started"].get<bool>() ? 1 : 0);
    EXPECT_EQ(row[column("detection")], jf["detection"].get<std::string>());
    EXPECT_EQ(jf["detection"].get<std::string>(), vision::DetectionStatusName(r.detections[f].report.status));
    if (f < kWarmup) {
      EXPECT_EQ(jf["detection"].get<std::string>(), "warming_up");
    }
    EXPECT_NEAR(std::stod(row[last_joint_y]), jf["joints_m"].back()[1].get<double>(), 1e-6);
    // The two heaviest view modes (docs/formats.md: Track output CSV), empty where the JSON has none.
    const nlohmann::json& modes = jf["view_modes"];
    EXPECT_EQ(modes.empty(), !jf["started"].get<bool>());
    for (size_t m = 0; m < 2; ++m) {
      const std::string p = "view_mode" + std::to_string(m + 1) + "_";
      if (m < modes.size()) {
        EXPECT_NEAR(std::stod(row[column(p + "weight")]), modes[m]["weight"].get<double>(), 1e-6);
        EXPECT_NEAR(std::stod(row[column(p + "theta_deg")]), modes[m]["theta_deg"].get<double>(), 1e-4);
      } else {
        EXPECT_EQ(row[column(p + "weight")], "");
      }
    }
    // Where the fit put the pelvis and, with a focal length, the camera
    // along the ray (docs/formats.md: Track output JSON).
    if (jf["started"].get<bool>() && jf["observed_points"].get<int>() > 0) {
      ASSERT_TRUE(jf["pelvis_px"].is_array()) << "frame " << f;
      EXPECT_EQ(jf["pelvis_px"].size(), 2u);
    }
    if (jf["started"].get<bool>() && json["focal_px"].get<double>() > 0.0) {
      ASSERT_TRUE(jf.contains("ray_camera")) << "frame " << f;
      EXPECT_EQ(jf["ray_camera"]["focal_px"].get<double>(), json["focal_px"].get<double>());
      EXPECT_EQ(jf["ray_camera"]["principal_point_px"].size(), 2u);
    }
    if (!modes.empty()) {
      EXPECT_NEAR(modes[0]["theta_deg"].get<double>(), jf["view"]["theta_deg"].get<double>(), 1e-9);
      double total = 0.0;
      for (const auto& m : modes) total += m["weight"].get<double>();
      EXPECT_LE(total, 1.0 + 1e-9);
    }
  }
}

// Points given in a file go through the same pipeline as a video
// (PointsFrameSource -> PointsDetector -> tracker -> writer) and give what
// `track --points` computes frame by frame; a video paired with those points
// gives the same estimates and an overlay of every frame.
// A new person (docs/detector.md: A new person): the track stage restarts
// the tracker when the detector's target number changes to another person's.
class CountingTracker : public Tracker {
 public:
  explicit CountingTracker(std::unique_ptr<Tracker> inner) : inner_(std::move(inner)) {}
  PoseEstimate Step(const FrameObservation& obs) override { return inner_->Step(obs); }
  void Reset() override {
    ++resets;
    inner_->Reset();
  }
  TrackerKind kind() const override { return inner_->kind(); }
  const TrackerOptions& options() const override { return inner_->options(); }
  ParticleSnapshot Snapshot() const override { return inner_->Snapshot(); }
  int resets = 0;

 private:
  std::unique_ptr<Tracker> inner_;
};

// A file's frames with some of them lost: frames [lost_first, lost_last]
// come back as decode failures without an image, as VideoFileSource gives
// the slots of a gap in the timestamps.
class LosingSource : public vision::FrameSource {
 public:
  LosingSource(const std::string& path, uint64_t lost_first, uint64_t lost_last)
      : inner_(path), lost_first_(lost_first), lost_last_(lost_last) {}
  vision::FrameStatus Read(vision::VideoFrame* frame) override {
    vision::FrameStatus status = inner_.Read(frame);
    if (status == vision::FrameStatus::kOk && frame->frame_index >= lost_first_ && frame->frame_index <= lost_last_) {
      frame->image = cv::Mat();
      frame->status = status = vision::FrameStatus::kDecodeFailed;
    }
    return Count(status);
  }
  vision::FrameSourceInfo Info() const override { return inner_.Info(); }
  std::string Description() const override { return inner_.Description(); }

 private:
  vision::VideoFileSource inner_;
  uint64_t lost_first_, lost_last_;
};

// docs/formats.md: Frames missing from the stream. A frame without an image
// still gets its overlay frame, of the others' size: the last image dimmed,
// with the prediction. The overlay video keeps one frame per output frame
// and the clip's timing.
TEST(OverlayStage, AFrameWithoutAnImageKeepsItsPlaceInTheOverlay) {
  const Scene& scene = TheScene();
  const fs::path dir = testing::TempDir("lost");
  VideoTrackOptions o = Options();
  o.overlay_mp4 = (dir / "overlay.mp4").string();
  constexpr uint64_t kLostFirst = kWarmup + 10, kLostLast = kWarmup + 12;
  LosingSource source(scene.mp4, kLostFirst, kLostLast);
  OverlayRecorder overlays;
  VideoTrackResult r;
  RunVideoTrackingInto(source, nullptr, scene.models, o, {&overlays}, &r);
  ASSERT_EQ(r.frames.size(), static_cast<size_t>(kFrames));
  EXPECT_EQ(r.decode_failures, static_cast<int64_t>(kLostLast - kLostFirst + 1));
  ASSERT_EQ(overlays.images.size(), static_cast<size_t>(kFrames));
  const cv::Size size = overlays.images.front().size();
  for (int f = 0; f < kFrames; ++f) {
    ASSERT_EQ(overlays.images[f].size(), size) << "frame " << f;
    if (f < static_cast<int>(kLostFirst) || f > static_cast<int>(kLostLast)) continue;
    // The video panel is the last image at half brightness: most pixels of
    // its left part (the marks and the text aside) are half the frame
    // before the gap's.
    const cv::Rect part(0, 0, size.width / 3, size.height);
    cv::Mat before, now, diff;
    overlays.images[kLostFirst - 1](part).convertTo(before, CV_32F, 0.5);
    overlays.images[f](part).convertTo(now, CV_32F);
    cv::absdiff(before, now, diff);
    cv::Mat close;
    cv::inRange(diff.reshape(1), 0.0, 1.5, close);
    EXPECT_GT(cv::countNonZero(close), 0.8 * close.total()) << "frame " << f;
    EXPECT_GT(cv::mean(before)[0], 10.0) << "frame " << f;  // not black on both
    EXPECT_TRUE(r.frames[f].estimate.started) << "frame " << f;
  }
  EXPECT_EQ(CountFrames(o.overlay_mp4), kFrames);
  EXPECT_EQ(r.first_missing_frame, static_cast<int64_t>(kLostFirst));
  const std::string warning = DescribeMissingFrames(r, source);
  EXPECT_NE(warning.find(scene.mp4 + ": 3 frames have no image (the first is frame " + std::to_string(kLostFirst) + ";"),
            std::string::npos)
      << warning;
}

// An image folder's missing frame is a file that is not an image: the
// warning names it, through a frame range too.
TEST(DescribeMissingFrames, NamesTheFileOfAnImageFolder) {
  const fs::path dir = testing::TempDir("folder_missing");
  const cv::Mat image(48, 64, CV_8UC3, cv::Scalar(90, 90, 90));
  for (const char* name : {"f0.png", "f1.png", "f2.png", "f3.png"}) cv::imwrite((dir / name).string(), image);
  std::ofstream(dir / "f2.png") << "not a PNG";
  VideoTrackResult r;
  r.decode_failures = 1;
  r.first_missing_frame = 2;
  const vision::ImageFolderSource folder(dir.string());
  const std::string file = (dir / "f2.png").string();
  const std::string expected = "the first is frame 2, " + file + ", not a readable image";
  EXPECT_NE(DescribeMissingFrames(r, folder).find(expected), std::string::npos) << DescribeMissingFrames(r, folder);
  vision::FrameRangeSource range(std::make_unique<vision::ImageFolderSource>(dir.string()), 1, 3);
  EXPECT_NE(DescribeMissingFrames(r, range).find(file), std::string::npos) << DescribeMissingFrames(r, range);
  r.decode_failures = 0;
  EXPECT_EQ(DescribeMissingFrames(r, folder), "");
}

// A ghost left in the background is a warning that says where and what to
// do (docs/detector.md: Ghosts); none when there was none or it was repaired.
TEST(DescribeGhosts, WarnsOfAGhostLeftInTheBackgroundOnly) {
  vision::GhostTally r;
  EXPECT_EQ(DescribeGhosts(r), "");
  r.checks = 3;
  r.first_frame = 30;
  const std::string warning = DescribeGhosts(r);
  EXPECT_NE(warning.find("first found at frame 30 (3 checks)"), std::string::npos) << warning;
  EXPECT_NE(warning.find("--detector-repair-ghosts"), std::string::npos) << warning;
  EXPECT_NE(warning.find("--background IMAGE"), std::string::npos) << warning;
  r.repairs = 3;
  EXPECT_EQ(DescribeGhosts(r), "");
}

TEST(TrackStage, RestartsTheTrackerForANewPersonOnly) {
  const Scene& scene = TheScene();
  const std::vector<int> ids = {-1, 0, 0, -1, 0, 1, 1, -1, -1, 2, 2};
  const std::vector<bool> restart_at = {false, false, false, false, false, true, false, false, false, true, false};
  for (const bool restart : {true, false}) {
    CountingTracker tracker(MakeTracker(TrackerKind::kHierarchical, scene.models, {}));
    StageTiming timing;
    TrackStage stage(&tracker, scene.models, &timing, restart);
    for (size_t f = 0; f < ids.size(); ++f) {
      vision::Detection d;
      d.observation.frame_index = f;
      d.report.target_id = ids[f];
      d.report.background_repaired = f == 3;  // reaches the track record (docs/detector.md: Ghosts)
      const TrackedFrame out = stage.Process(std::move(d));
      EXPECT_EQ(ToTrackRecord(out).background_repaired, f == 3);
      EXPECT_EQ(out.tracker_restarted, restart && restart_at[f]) << "frame " << f << " restart " << restart;
      EXPECT_EQ(ToTrackRecord(out).tracker_restarted, out.tracker_restarted);
      EXPECT_EQ(ToTrackRecord(out).target_id, ids[f]);
    }
    EXPECT_EQ(tracker.resets, restart ? 2 : 0);
  }
}

TEST(VideoPipeline, PointsGoThroughTheSamePipelineAsAVideo) {
  const Scene& scene = TheScene();
  ObservationSequence seq;
  seq.fps = 30.0;
  seq.image_width = 320;
  seq.image_height = 240;
  {
    vision::VideoFileSource video(scene.mp4);
    vision::SilhouetteDetector detector(Options().detector);
    while (std::optional<vision::VideoFrame> f = video.Next()) {
      // Every third frame missing, as in a hand-made file.
      if (f->frame_index % 3 == 1) continue;
      seq.frames.push_back(detector.Process(std::move(*f)).observation);
    }
  }
  VideoTrackOptions o = Options();
  vision::PointsFrameSource source(seq);
  vision::PointsDetector points(seq);
  VideoTrackResult r;
  RunVideoTrackingInto(source, &points, scene.models, o, {}, &r);
  ASSERT_EQ(r.frames.size(), seq.frames.size());
  EXPECT_EQ(r.decode_failures, 0);

  // The reference: the tracker stepped on each points frame, as `track
  // --points` does, with the camera of the points' image size.
  TrackerOptions one_thread = ForImageSize(o.tracker, seq.image_width, seq.image_height);
  one_thread.max_threads = 1;
  std::unique_ptr<Tracker> tracker = MakeTracker(o.kind, scene.models, one_thread);
  int started = 0;
  for (size_t i = 0; i < seq.frames.size(); ++i) {
    SCOPED_TRACE("frame " + std::to_string(seq.frames[i].frame_index));
    const PoseEstimate e = tracker->Step(seq.frames[i]);
    const TrackOutputFrame& got = r.frames[i];
    EXPECT_EQ(got.detection, "given");
    EXPECT_EQ(r.detections[i].report.status, vision::DetectionStatus::kGiven);
    EXPECT_EQ(got.observation.frame_index, seq.frames[i].frame_index);
    EXPECT_EQ(got.observation.time_ns, seq.frames[i].time_ns);
    for (int j = 0; j < kNumTrackedPoints; ++j) {
      EXPECT_EQ(got.observation.visible[j], seq.frames[i].visible[j]);
      EXPECT_EQ(got.observation.points_px[j], seq.frames[i].points_px[j]);
      EXPECT_EQ(got.observation.confidence[j], seq.frames[i].confidence[j]);
    }
    EXPECT_EQ(got.estimate.started, e.started);
    EXPECT_EQ(got.estimate.y_all, e.y_all);
    EXPECT_EQ(got.estimate.x_all, e.x_all);
    EXPECT_EQ(got.estimate.view.theta_deg, e.view.theta_deg);
    EXPECT_EQ(got.estimate.scale_px_per_m, e.scale_px_per_m);
    EXPECT_EQ(got.estimate.ess, e.ess);
    started += e.started ? 1 : 0;
  }
  EXPECT_GE(started, kWalkFrames / 2);  // the comparison is not on waiting frames only

  // The video with those points: frames without an entry see nobody, the
  // others track as above.
  const fs::path dir = testing::TempDir("out");
  o.overlay_mp4 = (dir / "paired.mp4").string();
  vision::VideoFileSource video(scene.mp4);
  vision::PointsDetector paired_points(seq);
  VideoTrackResult paired;
  RunVideoTrackingInto(video, &paired_points, scene.models, o, {}, &paired);
  ASSERT_EQ(paired.frames.size(), static_cast<size_t>(kFrames));
  size_t k = 0;
  for (const TrackOutputFrame& f : paired.frames) {
    if (f.observation.frame_index % 3 == 1) {
      EXPECT_EQ(f.detection, "no_person");
      EXPECT_EQ(f.observation.NumVisibleExtremities(), 0);
      continue;
    }
    ASSERT_LT(k, r.frames.size());
    EXPECT_EQ(f.detection, "given");
    EXPECT_EQ(f.observation.points_px[kHeadIndex], r.frames[k].observation.points_px[kHeadIndex]);
    ++k;
  }
  EXPECT_EQ(k, r.frames.size());
  EXPECT_EQ(CountFrames(o.overlay_mp4), kFrames);
}

TEST(VideoPipeline, TruncatedFileEndsCleanlyAndReportsTheShortfall) {
  const Scene& scene = TheScene();
  const fs::path dir = testing::TempDir("cut");
  // An MP4 cut short loses its index (written last): it does not open, and
  // the error names the file.
  const std::string cut_mp4 = Truncate(scene.mp4, 0.6, dir);
  try {
    vision::VideoFileSource source(cut_mp4);
    FAIL() << "a truncated MP4 opened";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(cut_mp4), std::string::npos) << e.what();
  }
  // An AVI decodes up to the cut, which then looks like the end of the
  // stream: the pipeline finishes with the frames there are, in order, and
  // says how many are missing.
  const std::string cut_avi = Truncate(scene.avi, 0.6, dir);
  vision::VideoFileSource source(cut_avi);
  ASSERT_EQ(source.Info().frame_count, kFrames);
  VideoTrackOptions o = Options();
  o.overlay_mp4 = (dir / "overlay.mp4").string();
  const VideoTrackResult r = RunVideoTracking(source, scene.models, o);
  ASSERT_GT(r.frames.size(), static_cast<size_t>(kWarmup));
  ASSERT_LT(r.frames.size(), static_cast<size_t>(kFrames));
  ExpectFramesInOrder(r);
  EXPECT_EQ(r.frames_short_of_count + static_cast<int64_t>(r.frames.size()), kFrames);
  EXPECT_EQ(r.stated_frame_count, kFrames);
  EXPECT_EQ(CountFrames(o.overlay_mp4), static_cast<int>(r.frames.size()));
}

// A source that fails like a camera unplugged at frame `fail_at`, or hands
// over a two-channel frame (a broken source) that the detector rejects.
class FaultySource : public vision::FrameSource {
 public:
  enum class Fault { kThrowOnRead, kTwoChannelImage };
  FaultySource(const std::string& path, int fail_at, Fault fault) : inner_(path), fail_at_(fail_at), fault_(fault) {}
  vision::FrameStatus Read(vision::VideoFrame* frame) override {
    const vision::FrameStatus status = inner_.Read(frame);
    if (static_cast<int>(frame->frame_index) == fail_at_ && status == vision::FrameStatus::kOk) {
      if (fault_ == Fault::kThrowOnRead) throw InputError(Description(), "frame " + std::to_string(fail_at_) + ": injected read error");
      frame->image = cv::Mat(frame->image.size(), CV_8UC2, cv::Scalar(0, 0));
    }
    return Count(status);
  }
  vision::FrameSourceInfo Info() const override { return inner_.Info(); }
  std::string Description() const override { return inner_.Description(); }

 private:
  vision::VideoFileSource inner_;
  int fail_at_;
  Fault fault_;
};

TEST(VideoPipeline, AnErrorInAStageStopsEveryStageAndIsRethrown) {
  const Scene& scene = TheScene();
  const fs::path dir = testing::TempDir("err");
  constexpr int kFailAt = kWarmup + 10;
  {
    // The source stage: the error reaches the caller; the overlay written so
    // far is closed (the writer's Finish ran) and holds frames in order.
    FaultySource source(scene.mp4, kFailAt, FaultySource::Fault::kThrowOnRead);
    VideoTrackOptions o = Options();
    o.overlay_mp4 = (dir / "source_error.mp4").string();
    VideoTrackResult partial;
    try {
      RunVideoTrackingInto(source, scene.models, o, &partial);
      FAIL() << "no error";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("injected read error"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(scene.mp4), std::string::npos) << e.what();
    }
    // Every frame read before the failing read went through all stages
    // (vision/pipeline.h), in order, and the overlay holds exactly those.
    ExpectFramesInOrder(partial);
    EXPECT_EQ(partial.frames.size(), static_cast<size_t>(kFailAt));
    EXPECT_EQ(CountFrames(o.overlay_mp4), static_cast<int>(partial.frames.size()));
  }
  {
    // The detector stage: a frame it cannot read.
    FaultySource source(scene.mp4, kFailAt, FaultySource::Fault::kTwoChannelImage);
    EXPECT_THROW(RunVideoTracking(source, scene.models, Options()), std::invalid_argument);
  }
  {
    // The writer stage: the overlay cannot be created.
    vision::VideoFileSource source(scene.mp4);
    VideoTrackOptions o = Options();
    o.overlay_mp4 = (dir / "no_such_folder" / "overlay.mp4").string();
    try {
      RunVideoTracking(source, scene.models, o);
      FAIL() << "no error";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(o.overlay_mp4), std::string::npos) << e.what();
    }
  }
}

TEST(VideoPipeline, StopRequestEndsWithClosedOutputs) {
  const Scene& scene = TheScene();
  const fs::path dir = testing::TempDir("stop");
  VideoTrackOptions o = Options();
  o.overlay_mp4 = (dir / "overlay.mp4").string();
  std::atomic<bool> stop{false};
  constexpr int kStopAfter = kWarmup + 8;
  vision::VideoFileSource source(scene.mp4);
  const VideoTrackResult r = RunVideoTracking(source, scene.models, o, &stop, [&](const ProgressEvent& p) {
    if (p.done >= kStopAfter) stop.store(true);
  });
  EXPECT_TRUE(r.pipeline.stop_requested);
  // Frames already in flight are finished; the source reads no more.
  EXPECT_GE(r.frames.size(), static_cast<size_t>(kStopAfter));
  EXPECT_LT(r.frames.size(), static_cast<size_t>(kFrames));
  ExpectFramesInOrder(r);
  EXPECT_EQ(r.frames_short_of_count, 0);  // a stop is not a truncated file
  EXPECT_EQ(CountFrames(o.overlay_mp4), static_cast<int>(r.frames.size()));
}

// Runs the built hgptrack with stdout and stderr to files; returns its pid.
pid_t Spawn(const std::vector<std::string>& args, const fs::path& out, const fs::path& err) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  std::vector<std::string> all{HGPTRACK_EXE};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  // SIGINT unblocked and at its default in the child, whatever this
  // process (or the CI runner) inherited.
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  sigset_t none, sigint;
  sigemptyset(&none);
  sigemptyset(&sigint);
  sigaddset(&sigint, SIGINT);
  posix_spawnattr_setsigmask(&attr, &none);
  posix_spawnattr_setsigdefault(&attr, &sigint);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, HGPTRACK_EXE, &actions, &attr, argv.data(), environ);
  posix_spawnattr_destroy(&attr);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) throw std::runtime_error(std::string("cannot start ") + HGPTRACK_EXE);
  return pid;
}

std::string ReadText(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Exit code of a child that exited (fails the test when it was killed, or
// kills it and fails after ten minutes).
int ExitCode(pid_t pid, const fs::path& err) {
  int status = 0;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(10);
  pid_t got = 0;
  while ((got = waitpid(pid, &status, WNOHANG)) == 0 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  if (got == 0) {
    kill(pid, SIGKILL);
    waitpid(pid, &status, 0);
    ADD_FAILURE() << "hgptrack still running after 10 minutes; stderr: " << ReadText(err);
    return -1;
  }
  EXPECT_EQ(got, pid);
  EXPECT_TRUE(WIFEXITED(status)) << "hgptrack did not exit normally (signal " << (WIFSIGNALED(status) ? WTERMSIG(status) : 0)
                                 << "); stderr: " << ReadText(err);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(TrackCommand, SigintLeavesValidClosedOutputs) {
  const Scene& scene = TheScene();
  const fs::path dir = testing::TempDir("sigint");
  const std::string prefix = (dir / "track").string();
  // Many particles on one thread make every walk frame slow (the warm-up
  // frames, where the filter waits, are quick), and the video is long, so
  // the interrupt lands mid-video.
  const fs::path settings = dir / "settings.json";
  std::ofstream(settings) << R"({"detector": {"warmup_frames": )" << kWarmup << "}}";
  const pid_t pid = Spawn({"track", scene.long_mp4, "--model", scene.model_path, "-o", prefix, "--view", "90", "10",
                           "--particles", "20000", "--threads", "1", "--settings", settings.string(), "-q"},
                          dir / "stdout.txt", dir / "stderr.txt");
  // The overlay appears when the first frame reaches the writer, after the
  // handler is installed.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(5);
  bool exited = false;
  while (!fs::exists(prefix + ".mp4") && std::chrono::steady_clock::now() < deadline) {
    int status = 0;
    if (waitpid(pid, &status, WNOHANG) == pid) {
      exited = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ASSERT_FALSE(exited) << "hgptrack ended before the interrupt; stderr: " << ReadText(dir / "stderr.txt");
  ASSERT_TRUE(fs::exists(prefix + ".mp4")) << "no overlay after 5 minutes";
  ASSERT_EQ(kill(pid, SIGINT), 0);
  EXPECT_EQ(ExitCode(pid, dir / "stderr.txt"), 130) << ReadText(dir / "stderr.txt");
  EXPECT_NE(ReadText(dir / "stdout.txt").find("(interrupted)"), std::string::npos) << ReadText(dir / "stdout.txt");

  // Every output is complete for the frames tracked, and they agree.
  std::ifstream json_in(prefix + ".json");
  const nlohmann::json json = nlohmann::json::parse(json_in);
  const int n = static_cast<int>(json["frames"].size());
  EXPECT_GT(n, 0);
  EXPECT_LT(n, kWarmup + 4 * kWalkFrames) << "the interrupt came after the last frame";
  for (int i = 0; i < n; ++i) EXPECT_EQ(json["frames"][i]["frame"].get<int>(), i);
  EXPECT_EQ(ReadBvh(prefix + ".bvh").frames.rows(), n);
  const std::string csv = ReadText(prefix + ".csv");
  // The "# hgptrack VERSION" line, the header row, a row per frame.
  EXPECT_EQ(csv.rfind("# hgptrack ", 0), 0u);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), n + 2);
  EXPECT_EQ(CountFrames(prefix + ".mp4"), n);
}

TEST(TrackCommand, TruncatedVideoFailsNamingTheFileAndKeepsTheFramesRead) {
  const Scene& scene = TheScene();
  const fs::path dir = testing::TempDir("cut");
  const std::string cut = Truncate(scene.avi, 0.6, dir);
  const std::string prefix = (dir / "track").string();
  const pid_t pid = Spawn({"track", cut, "--model", scene.model_path, "-o", prefix, "--view", "90", "10", "-q"},
                          dir / "stdout.txt", dir / "stderr.txt");
  EXPECT_EQ(ExitCode(pid, dir / "stderr.txt"), 1);
  const std::string err = ReadText(dir / "stderr.txt");
  EXPECT_NE(err.find("hgptrack: error: " + cut + ": frame "), std::string::npos) << err;
  EXPECT_NE(err.find("truncated"), std::string::npos) << err;
  std::ifstream json_in(prefix + ".json");
  const nlohmann::json json = nlohmann::json::parse(json_in);
  EXPECT_GT(json["frames"].size(), static_cast<size_t>(kWarmup));
  EXPECT_LT(json["frames"].size(), static_cast<size_t>(kFrames));
}

// A settings file (the GUI's Save) reaches the detector of `track VIDEO`,
// not only the tracker: the warm-up decides the first frame the filter sees.
TEST(TrackCommand, SettingsFileReachesTheDetector) {
  const Scene& scene = TheScene();
  const fs::path dir = testing::TempDir("settings");
  // Frames started: by default the clip's own background (no warm-up) shows
  // the whole walk; with clip_background off, the default warm-up (30) hides
  // the walk's first frames, a warm-up of kWarmup shows all of it, and one
  // longer than the video none.
  const int default_warmup = vision::DetectorOptions{}.warmup_frames;
  ASSERT_GT(default_warmup, kWarmup);
  struct Case {
    int warmup;  // -1: no settings file; else the warm-up with clip_background off
    int min_started, max_started;
  };
  for (const Case c : {Case{-1, kWalkFrames - 2, kWalkFrames}, Case{default_warmup, 1, kFrames - default_warmup},
                       Case{kWarmup, kWalkFrames - 2, kWalkFrames}, Case{1000, 0, 0}}) {
    const bool nobody = c.max_started == 0;  // an error naming the file, the outputs still written
    SCOPED_TRACE("warm-up " + std::to_string(c.warmup));
    const std::string prefix = (dir / ("w" + std::to_string(c.warmup))).string();
    std::vector<std::string> args{"track", scene.mp4, "--model", scene.model_path, "-o", prefix, "--no-overlay", "-q"};
    if (c.warmup >= 0) {
      const fs::path settings = dir / ("settings" + std::to_string(c.warmup) + ".json");
      std::ofstream(settings) << R"({"schema": "hgptrack-settings", "version": 1, "detector": )"
                              << R"({"clip_background": false, "warmup_frames": )" << c.warmup << "}}";
      args.insert(args.end(), {"--settings", settings.string()});
    }
    const pid_t pid = Spawn(args, dir / "stdout.txt", dir / "stderr.txt");
    const int code = ExitCode(pid, dir / "stderr.txt");
    const std::string err = ReadText(dir / "stderr.txt");
    ASSERT_EQ(code, nobody ? 1 : 0) << err;
    if (nobody) {
      EXPECT_NE(err.find(scene.mp4 + ": no frame showed a person"), std::string::npos) << err;
    }
    std::ifstream json_in(prefix + ".json");
    const nlohmann::json json = nlohmann::json::parse(json_in);
    ASSERT_EQ(json["frames"].size(), static_cast<size_t>(kFrames));
    int started = 0;
    for (const auto& f : json["frames"]) started += f["started"].get<bool>() ? 1 : 0;
    EXPECT_GE(started, c.min_started);
    EXPECT_LE(started, c.max_started);
  }
}


// The streamed track files are byte for byte what the whole-list writers
// make of the same frames (an independent path through the same records).
TEST(TrackFiles, StreamedFilesEqualTheWholeRunWriters) {
  const Scene& scene = TheScene();
  const fs::path dir = testing::TempDir("stream");
  const std::string prefix = (dir / "s").string();
  TrackFileOptions fo;
  fo.focal_px = TheScene().focal_px;
  fo.hgptrack_version = "test-version";
  TrackFileSink sink(TrackFilePaths::WithPrefix(prefix), scene.models, 30.0, "hierarchical", fo);
  vision::VideoFileSource source(scene.mp4);
  VideoTrackResult r;
  RunVideoTrackingInto(source, nullptr, scene.models, Options(), {&sink}, &r);
  ASSERT_EQ(r.frames.size(), static_cast<size_t>(kFrames));
  EXPECT_EQ(sink.FramesWritten(), kFrames);
  const std::string whole = (dir / "w").string();
  WriteTrackBvh(whole + ".bvh", scene.models, r.frames, 30.0, fo);
  WriteTrackCsv(whole + ".csv", scene.models, r.frames, fo);
  WriteTrackJson(whole + ".json", scene.models, r.frames, 30.0, "hierarchical", fo);
  // The BVH differs only in the padding of the frame count.
  std::string streamed_bvh = ReadText(prefix + ".bvh");
  const size_t at = streamed_bvh.find("Frames: ") + 8;
  const size_t end = streamed_bvh.find('\n', at);
  EXPECT_EQ(end - at, static_cast<size_t>(kBvhFrameCountWidth));
  streamed_bvh.replace(at, end - at, std::to_string(kFrames));
  EXPECT_EQ(streamed_bvh, ReadText(whole + ".bvh"));
  EXPECT_EQ(ReadText(prefix + ".csv"), ReadText(whole + ".csv"));
  EXPECT_EQ(ReadText(prefix + ".json"), ReadText(whole + ".json"));
  EXPECT_EQ(ReadBvh(prefix + ".bvh").frames.rows(), kFrames);
  // The JSON Lines: a header line, then each frame as in the document.
  std::ifstream lines(prefix + ".jsonl");
  std::string line;
  ASSERT_TRUE(std::getline(lines, line));
  const nlohmann::json header = nlohmann::json::parse(line);
  EXPECT_EQ(header["format"], "hgptrack-track-lines");
  EXPECT_EQ(header["hgptrack_version"], "test-version");
  std::ifstream json_in(prefix + ".json");
  const nlohmann::json doc = nlohmann::json::parse(json_in);
  EXPECT_EQ(doc["format"], "hgptrack-track");
  EXPECT_EQ(doc["hgptrack_version"], "test-version");
  int n = 0;
  while (std::getline(lines, line)) EXPECT_EQ(nlohmann::json::parse(line), doc["frames"][n++]);
  EXPECT_EQ(n, kFrames);
  EXPECT_EQ(ReadText(prefix + ".csv").rfind("# hgptrack test-version\n", 0), 0u);
}

// Files cut anywhere, as a kill leaves them: recovery keeps the frames all of
// them hold complete, and those frames are the run's first frames.
TEST(TrackFiles, RecoveryOfFilesCutAnywhere) {
  const Scene& scene = TheScene();
  const fs::path dir = testing::TempDir("recover");
  const std::string full = (dir / "full").string();
  {
    TrackFileSink sink(TrackFilePaths::WithPrefix(full), scene.models, 30.0, "hierarchical");
    vision::VideoFileSource source(scene.mp4);
    VideoTrackResult r;
    RunVideoTrackingInto(source, nullptr, scene.models, Options(), {&sink}, &r);
  }
  std::ifstream json_in(full + ".json");
  const nlohmann::json truth = nlohmann::json::parse(json_in);
  const Motion truth_bvh = ReadBvh(full + ".bvh");
  const auto cut = [&](const std::string& from, const std::string& to, double fraction) {
    const std::string text = ReadText(from);
    std::ofstream(to, std::ios::binary) << text.substr(0, static_cast<size_t>(text.size() * fraction));
  };
  // (jsonl, csv, bvh) fractions: the JSON Lines shortest (as the sink flushes
  // them last), or not.
  const std::vector<std::array<double, 3>> cases = {
      {0.5, 0.6, 0.7}, {0.9, 0.55, 0.8}, {0.99, 0.99, 0.3}, {1.0, 1.0, 1.0}, {0.31, 0.77, 0.77}};
  int k = 0;
  for (const auto& c : cases) {
    SCOPED_TRACE("case " + std::to_string(k));
    const std::string prefix = (dir / ("cut" + std::to_string(k++))).string();
    cut(full + ".jsonl", prefix + ".jsonl", c[0]);
    cut(full + ".csv", prefix + ".csv", c[1]);
    cut(full + ".bvh", prefix + ".bvh", c[2]);
    const RecoverReport rep = RecoverTrackFiles(TrackFilePaths::WithPrefix(prefix));
    EXPECT_EQ(rep.frames, std::min({rep.jsonl_frames, rep.csv_frames, rep.bvh_frames}));
    ASSERT_GT(rep.frames, 0);
    if (c[0] == 1.0) {
      EXPECT_EQ(rep.frames, kFrames);
    }
    std::ifstream in(prefix + ".json");
    const nlohmann::json doc = nlohmann::json::parse(in);
    ASSERT_EQ(static_cast<int64_t>(doc["frames"].size()), rep.frames);
    for (int64_t i = 0; i < rep.frames; ++i) EXPECT_EQ(doc["frames"][i], truth["frames"][i]);
    const Motion bvh = ReadBvh(prefix + ".bvh");
    ASSERT_EQ(bvh.frames.rows(), rep.frames);
    EXPECT_TRUE(bvh.frames.isApprox(truth_bvh.frames.topRows(rep.frames), 1e-9));
    const std::string csv = ReadText(prefix + ".csv");
    EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), rep.frames + 1);
    // Recovering twice changes nothing.
    EXPECT_EQ(RecoverTrackFiles(TrackFilePaths::WithPrefix(prefix)).frames, rep.frames);
  }
  // Damage before the end is not a crash's: an error naming file and line.
  const std::string bad = (dir / "bad").string();
  std::string text = ReadText(full + ".jsonl");
  text.replace(text.find("\n{") + 1, 1, "[");
  std::ofstream(bad + ".jsonl", std::ios::binary) << text;
  try {
    RecoverTrackFiles(TrackFilePaths::WithPrefix(bad));
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(bad + ".jsonl:2: a frame line that does not parse"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(RecoverTrackFiles(TrackFilePaths::WithPrefix((dir / "none").string())), InputError);
}

// Complete lines of a file being written (the header excluded).
int64_t CompleteFrameLines(const std::string& path, int header_lines) {
  const std::string text = ReadText(path);
  const int64_t lines = std::count(text.begin(), text.end(), '\n');
  return std::max<int64_t>(0, lines - header_lines);
}

// SIGKILL at three points of a run: the CSV and JSON Lines parse, they lost
// at most the last second of frames (the files grew within the second
// before the kill), `hgptrack recover` finishes a BVH and a JSON with the
// same frames, and the overlay plays up to its last fragment.
TEST(TrackCommand, SigkillLosesAtMostTheLastSecond) {
  const Scene& scene = TheScene();
  const fs::path dir = testing::TempDir("sigkill");
  const fs::path settings = dir / "settings.json";
  std::ofstream(settings) << R"({"detector": {"warmup_frames": )" << kWarmup << "}}";
  constexpr int kTotal = kWarmup + 4 * kWalkFrames;
  const std::vector<int> kill_after = {1, kWarmup + 2 * kWalkFrames, kTotal - 30};
  // The kill comes this long after the count is reached, so it does not
  // coincide with a flush.
  const std::vector<double> delay_s = {0.35, 0.8, 0.6};
  ASSERT_EQ(delay_s.size(), kill_after.size());
  for (size_t k = 0; k < kill_after.size(); ++k) {
    SCOPED_TRACE("kill after " + std::to_string(kill_after[k]) + " frames");
    const std::string prefix = (dir / ("k" + std::to_string(k))).string();
    // Slow walk frames (many particles, one thread), as in the SIGINT test.
    const pid_t pid = Spawn({"track", scene.long_mp4, "--model", scene.model_path, "-o", prefix, "--view", "90",
                             "10", "--particles", "20000", "--threads", "1", "--settings", settings.string(), "-q"},
                            dir / "stdout.txt", dir / "stderr.txt");
    using Clock = std::chrono::steady_clock;
    const auto deadline = Clock::now() + std::chrono::minutes(8);
    int64_t seen = 0;
    auto last_growth = Clock::now();
    Clock::time_point reached{};
    bool exited = false;
    while (Clock::now() < deadline) {
      int status = 0;
      if (waitpid(pid, &status, WNOHANG) == pid) {
        exited = true;
        break;
      }
      const int64_t now_seen = fs::exists(prefix + ".jsonl") ? CompleteFrameLines(prefix + ".jsonl", 1) : 0;
      if (now_seen > seen) {
        seen = now_seen;
        last_growth = Clock::now();
      }
      if (seen >= kill_after[k] && reached == Clock::time_point{}) reached = Clock::now();
      if (reached != Clock::time_point{} && Clock::now() - reached >= std::chrono::duration<double>(delay_s[k])) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    ASSERT_FALSE(exited) << "hgptrack ended before the kill; stderr: " << ReadText(dir / "stderr.txt");
    ASSERT_EQ(kill(pid, SIGKILL), 0);
    const auto killed_at = Clock::now();
    int status = 0;
    ASSERT_EQ(waitpid(pid, &status, 0), pid);
    ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL);
    EXPECT_LE(std::chrono::duration<double>(killed_at - last_growth).count(), 1.0);

    // Every complete line parses; a frame seen before the kill is still there.
    const int64_t jsonl_frames = CompleteFrameLines(prefix + ".jsonl", 1);
    EXPECT_GE(jsonl_frames, seen);
    {
      std::ifstream in(prefix + ".jsonl");
      std::string line;
      for (int64_t i = 0; i <= jsonl_frames && std::getline(in, line); ++i)
        EXPECT_TRUE(nlohmann::json::accept(line)) << "line " << i + 1;
    }
    EXPECT_GE(CompleteFrameLines(prefix + ".csv", 2), jsonl_frames);  // flushed before the JSON Lines
    EXPECT_FALSE(fs::exists(prefix + ".json"));                       // made only at the end

    const pid_t rec = Spawn({"recover", prefix}, dir / "rec_out.txt", dir / "rec_err.txt");
    ASSERT_EQ(ExitCode(rec, dir / "rec_err.txt"), 0) << ReadText(dir / "rec_err.txt");
    std::ifstream json_in(prefix + ".json");
    const nlohmann::json json = nlohmann::json::parse(json_in);
    ASSERT_EQ(static_cast<int64_t>(json["frames"].size()), jsonl_frames);
    for (int64_t i = 0; i < jsonl_frames; ++i) EXPECT_EQ(json["frames"][i]["frame"].get<int64_t>(), i);
    EXPECT_EQ(ReadBvh(prefix + ".bvh").frames.rows(), jsonl_frames);
    EXPECT_EQ(CompleteFrameLines(prefix + ".csv", 2), jsonl_frames);

    // The overlay: every fragment closed before the kill plays (a fragment
    // per second of video, 30 frames).
    cv::VideoCapture cap(prefix + ".mp4", cv::CAP_FFMPEG);
    int played = 0;
    for (cv::Mat m; cap.isOpened() && cap.read(m);) ++played;
    EXPECT_GE(played, jsonl_frames - 30 - 4) << "overlay frames that play";
    std::printf("SIGKILL after %lld frames seen: the files last grew %.2f s before the kill; kept %lld frames "
                "(jsonl), %lld (csv); the overlay plays %d frames\n",
                static_cast<long long>(seen), std::chrono::duration<double>(killed_at - last_growth).count(),
                static_cast<long long>(jsonl_frames), static_cast<long long>(CompleteFrameLines(prefix + ".csv", 2)),
                played);
  }
}

// Each output on a full disk: exit 1, an error naming that file, and the
// other outputs valid for the frames written until then.
TEST(TrackCommand, AFullDiskFailsNamingTheFileAndTheOtherOutputsStayValid) {
  const Scene& scene = TheScene();
  const fs::path dir = testing::TempDir("full");
  if (!fs::exists("/dev/full")) GTEST_SKIP() << "no /dev/full on this machine";
  for (const std::string ext : {"bvh", "csv", "jsonl", "json", "mp4"}) {
    SCOPED_TRACE(ext);
    const std::string prefix = (dir / ext).string();
    fs::create_symlink("/dev/full", prefix + "." + ext);
    const pid_t pid = Spawn({"track", scene.mp4, "--model", scene.model_path, "-o", prefix, "--view", "90", "10",
                             "--particles", "100", "-q"},
                            dir / "stdout.txt", dir / "stderr.txt");
    EXPECT_EQ(ExitCode(pid, dir / "stderr.txt"), 1);
    const std::string err = ReadText(dir / "stderr.txt");
    EXPECT_NE(err.find("hgptrack: error: " + prefix + "." + ext + ": "), std::string::npos) << err;
    EXPECT_NE(err.find("No space left on device"), std::string::npos) << err;
    if (ext != "jsonl") {
      // The JSON Lines (and the JSON made from them) hold the frames tracked.
      const int64_t n = CompleteFrameLines(prefix + ".jsonl", 1);
      EXPECT_GT(n, 0);
      if (ext != "json") {
        std::ifstream json_in(prefix + ".json");
        EXPECT_EQ(static_cast<int64_t>(nlohmann::json::parse(json_in)["frames"].size()), n);
      }
    }
    if (ext != "bvh") {
      EXPECT_GT(ReadBvh(prefix + ".bvh").frames.rows(), 0);
    }
    if (ext != "csv") {
      EXPECT_GT(CompleteFrameLines(prefix + ".csv", 2), 0);
    }
    if (ext != "mp4") {
      cv::VideoCapture cap(prefix + ".mp4", cv::CAP_FFMPEG);
      EXPECT_TRUE(cap.isOpened());
    }
  }
}


// The output folder deleted mid-run: the run stops with an error naming a
// file instead of writing on into files nobody can open.
TEST(TrackCommand, AnOutputFolderThatDisappearsStopsTheRun) {
  const Scene& scene = TheScene();
  const fs::path dir = testing::TempDir("gone");
  const fs::path out = dir / "out";
  const std::string prefix = (out / "t").string();
  const fs::path settings = dir / "settings.json";
  std::ofstream(settings) << R"({"detector": {"warmup_frames": )" << kWarmup << "}}";
  const pid_t pid = Spawn({"track", scene.long_mp4, "--model", scene.model_path, "-o", prefix, "--view", "90", "10",
                           "--particles", "6000", "--threads", "1", "--settings", settings.string(), "-q"},
                          dir / "stdout.txt", dir / "stderr.txt");
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(5);
  // Mid-run: every file open and frames written.
  while ((!fs::exists(prefix + ".mp4") || CompleteFrameLines(prefix + ".jsonl", 1) < kWarmup + 5) &&
         std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_TRUE(fs::exists(prefix + ".mp4")) << ReadText(dir / "stderr.txt");
  fs::remove_all(out);
  EXPECT_EQ(ExitCode(pid, dir / "stderr.txt"), 1);
  const std::string err = ReadText(dir / "stderr.txt");
  EXPECT_NE(err.find("hgptrack: error: " + prefix + "."), std::string::npos) << err;
  EXPECT_NE(err.find("deleted while being written"), std::string::npos) << err;
}

}  // namespace
}  // namespace hgpt::pipeline
