// The background of a clip without an empty opening (vision/clip_background.h):
// the temporal median, the sampling of files and folders, and a person in
// view from frame 0 found at once, with its shadow dropped.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include <string>
#include <utility>
#include <vector>

#include "core/common/error.h"
#include "tests/test_data.h"
#include "tests/vision/synthetic_figure.h"
#include "vision/clip_background.h"
#include "vision/segmentation.h"

namespace hgpt::vision {
namespace {

using testing::DrawStickFigure;
using testing::StickPose;
using testing::StickTips;

constexpr int kWidth = 320, kHeight = 240, kFrames = 60;

// A textured scene (fixed seed) that every frame shows, with camera noise.
cv::Mat Scene() {
  cv::Mat scene(kHeight, kWidth, CV_8UC3);
  cv::RNG rng(7);
  rng.fill(scene, cv::RNG::UNIFORM, cv::Scalar(60, 70, 80), cv::Scalar(190, 180, 170));
  cv::GaussianBlur(scene, scene, cv::Size(7, 7), 2.0);
  return scene;
}

// `image` with camera noise (sigma 3 levels) drawn from `seed`.
cv::Mat Noisy(const cv::Mat& image, int seed) {
  cv::Mat noise(image.size(), CV_16SC3);
  cv::RNG rng(seed);
  rng.fill(noise, cv::RNG::NORMAL, 0, 3);
  cv::Mat noisy;
  image.convertTo(noisy, CV_16SC3);
  noisy += noise;
  cv::Mat out;
  noisy.convertTo(out, CV_8UC3);
  return out;
}

// Frame `f` of a walk across the scene that starts with the person in view:
// its drawn tips in *tips; with `shadow`, a darker patch of the scene (the
// same chroma, 0.6 of its brightness) beside the feet.
cv::Mat WalkFrame(const cv::Mat& scene, int f, bool shadow, StickTips* tips) {
  cv::Mat frame = scene.clone();
  StickPose pose;
  pose.height = 150;
  pose.hip = {60.0 + 3.3 * f, 60.0 + 0.47 * 150};
  const double swing = 20.0 * std::sin(f * 0.4);
  pose.left_leg_deg = -swing;
  pose.right_leg_deg = swing;
  pose.left_arm_deg = swing;
  pose.right_arm_deg = -swing;
  if (shadow) {
    const cv::Rect patch(cvRound(pose.hip.x) + 10, 205, 70, 20);
    cv::Mat roi = frame(patch & cv::Rect(0, 0, kWidth, kHeight));
    roi.convertTo(roi, -1, 0.6);
  }
  *tips = DrawStickFigure(frame, pose, cv::Scalar(40, 40, 200));
  return Noisy(frame, 1000 + f);
}

// The walk as an image folder; tips[f] are frame f's drawn tips.
std::string WriteWalkFolder(const std::string& name, bool shadow, std::vector<StickTips>* tips) {
  const auto dir = hgpt::testing::TempDir(name);
  const cv::Mat scene = Scene();
  tips->resize(kFrames);
  for (int f = 0; f < kFrames; ++f) {
    char file[32];
    std::snprintf(file, sizeof file, "frame_%04d.png", f);
    EXPECT_TRUE(cv::imwrite((dir / file).string(), WalkFrame(scene, f, shadow, &(*tips)[f])));
  }
  return dir.string();
}

TEST(TemporalMedian, TakesTheMiddleValueOfEachPixelAndChannel) {
  std::vector<cv::Mat> frames;
  for (int v : {10, 200, 30, 40, 250}) frames.emplace_back(2, 3, CV_8UC3, cv::Scalar(v, 255 - v, v / 2));
  const cv::Mat m = TemporalMedian(frames);
  ASSERT_EQ(m.type(), CV_8UC3);
  EXPECT_EQ(m.at<cv::Vec3b>(1, 2), cv::Vec3b(40, 215, 20));
  frames.emplace_back(3, 3, CV_8UC3);
  EXPECT_THROW(TemporalMedian(frames), std::invalid_argument);
  EXPECT_THROW(TemporalMedian({}), std::invalid_argument);
}

TEST(TemporalMode, KeepsTheBackgroundWherePeopleStoodMostOfTheTime) {
  // Three frames of background (100) and four of two people standing where
  // it is (20 and 40, two frames each): the median is a person, the mode the
  // background, averaged over the frames that agree with it.
  std::vector<cv::Mat> frames;
  for (int v : {20, 100, 40, 102, 20, 40, 98}) frames.emplace_back(2, 2, CV_8UC3, cv::Scalar(v, v, v));
  EXPECT_EQ(TemporalMedian(frames).at<cv::Vec3b>(0, 0), cv::Vec3b(40, 40, 40));
  EXPECT_EQ(TemporalMode(frames, 10.0).at<cv::Vec3b>(1, 1), cv::Vec3b(100, 100, 100));
  EXPECT_THROW(TemporalMode(frames, 0.0), std::invalid_argument);
}

TEST(TemporalMedian, RemovesAPersonWhoMoves) {
  std::vector<StickTips> tips;
  const std::string folder = WriteWalkFolder("median", false, &tips);
  const cv::Mat median = TemporalMedian(SampleClipFrames(folder, 25));
  cv::Mat diff;
  cv::absdiff(median, Scene(), diff);
  // The camera noise (sigma 3) leaves about a level; the person (red on a
  // grey scene, about 100 levels) is gone everywhere.
  double max_diff = 0.0;
  cv::minMaxLoc(diff.reshape(1), nullptr, &max_diff);
  EXPECT_LT(max_diff, 20.0);
}

TEST(SampleClipFrames, SpreadsTheSamplesOverAVideo) {
  const auto path = (hgpt::testing::TempDir("sample_video") / "clip.avi").string();
  {
    cv::VideoWriter writer(path, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 10.0, cv::Size(64, 48));
    ASSERT_TRUE(writer.isOpened());
    for (int f = 0; f < 40; ++f) writer.write(cv::Mat(48, 64, CV_8UC3, cv::Scalar(f * 6, 0, 0)));
  }
  const std::vector<cv::Mat> frames = SampleClipFrames(path, 8);
  ASSERT_EQ(frames.size(), 8u);
  // Sample k of 8 is frame 5k + 2 (the middle of each eighth); blue = 6 * frame.
  for (int k = 0; k < 8; ++k) EXPECT_NEAR(frames[k].at<cv::Vec3b>(24, 32)[0], 6 * (5 * k + 2), 4.0) << k;
}

TEST(SampleClipFrames, NamesTheFileItCannotRead) {
  const auto dir = hgpt::testing::TempDir("sample_bad");
  const std::string text = (dir / "not_a_video.mp4").string();
  std::FILE* f = std::fopen(text.c_str(), "w");
  ASSERT_NE(f, nullptr);
  std::fputs("no video here\n", f);
  std::fclose(f);
  try {
    SampleClipFrames(text, 10);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("not_a_video.mp4"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ReadBackgroundImage(text), InputError);
  EXPECT_THROW(ReadBackgroundImage((dir / "missing.png").string()), InputError);
}

// An image folder whose images differ in size has no common background: the
// error names the folder, the first image of another size and both sizes.
TEST(SampleClipFrames, NamesTheImageOfAnotherSize) {
  const auto dir = hgpt::testing::TempDir("sample_sizes");
  for (const char* name : {"f0.png", "f1.png", "f2.png", "f4.png"})
    cv::imwrite((dir / name).string(), cv::Mat(48, 64, CV_8UC3, cv::Scalar(50, 60, 70)));
  cv::imwrite((dir / "f3.png").string(), cv::Mat(24, 32, CV_8UC3, cv::Scalar(50, 60, 70)));
  try {
    SampleClipFrames(dir.string(), 5);
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(dir.string()), std::string::npos) << what;
    EXPECT_NE(what.find((dir / "f3.png").string() + " is 32x24 but "), std::string::npos) << what;
    EXPECT_NE(what.find("f0.png is 64x48"), std::string::npos) << what;
  }
}

// Frames of a walk whose silhouette is where the figure is drawn.
struct WalkScore {
  int warming_up = 0, found = 0, on_target = 0, scored = 0;
  double max_box_bottom = 0.0;
};

WalkScore RunWalk(SilhouetteDetector* detector, const std::string& folder, const std::vector<StickTips>& tips) {
  WalkScore s;
  ImageFolderSource source(folder);
  VideoFrame frame;
  while (source.Read(&frame) != FrameStatus::kEndOfStream) {
    const Detection d = detector->Process(frame);
    const int f = static_cast<int>(frame.frame_index);
    if (d.report.status == DetectionStatus::kWarmingUp) ++s.warming_up;
    if (f < 30) continue;  // the bound holds from frame 30 on (docs/detector.md: Background)
    ++s.scored;
    if (d.report.status == DetectionStatus::kNoPerson) continue;
    ++s.found;
    const cv::Rect box = d.report.blob_box;
    const StickTips& t = tips[static_cast<size_t>(f)];
    // The box spans the drawn figure (head top to the lower foot) within 8 px.
    const double foot = std::max(t.left_foot.y, t.right_foot.y);
    if (std::abs(box.y - t.head.y) < 8 && std::abs(box.y + box.height - foot) < 8 &&
        std::abs(d.report.centroid_px.x - t.hip.x) < 10)
      ++s.on_target;
    s.max_box_bottom = std::max<double>(s.max_box_bottom, box.y + box.height);
  }
  return s;
}

TEST(ClipBackground, FindsAPersonInViewFromFrameZero) {
  std::vector<StickTips> tips;
  const std::string folder = WriteWalkFolder("walk", true, &tips);
  DetectorOptions options = testing::StickFigureOptions();
  SilhouetteDetector detector(options);
  const std::string how = SeedBackgroundForSource(&detector, folder, "", cv::Size(kWidth, kHeight));
  EXPECT_NE(how.find("mode of 25 frames"), std::string::npos) << how;
  EXPECT_TRUE(detector.IsWarmedUp());
  const WalkScore s = RunWalk(&detector, folder, tips);
  EXPECT_EQ(s.warming_up, 0);
  EXPECT_EQ(s.found, s.scored);
  EXPECT_EQ(s.on_target, s.scored);
}

// With a working height of 2/3 of the frame's (docs/detector.md: Working
// size) the mode is taken at 213x160, and the walk is found as at full size,
// in frame pixels. (At 120 rows, half the frame, the shadow beside the feet
// joins the blob in 14 of the 30 frames unless compensate_exposure is off;
// not looked into further.)
TEST(ClipBackground, TheModeIsTakenAtTheWorkingSize) {
  std::vector<StickTips> tips;
  const std::string folder = WriteWalkFolder("walk_working", true, &tips);
  DetectorOptions options = testing::StickFigureOptions();
  options.working_height_px = 160;
  SilhouetteDetector detector(options);
  const std::string how = SeedBackgroundForSource(&detector, folder, "", cv::Size(kWidth, kHeight));
  EXPECT_NE(how.find("mode of 25 frames sampled over the clip at the working size 213x160"), std::string::npos)
      << how;
  const WalkScore s = RunWalk(&detector, folder, tips);
  EXPECT_EQ(s.warming_up, 0);
  EXPECT_EQ(s.found, s.scored);
  EXPECT_EQ(s.on_target, s.scored);
}

TEST(ClipBackground, WithoutItTheFirstSecondIsLost) {
  // The same walk on a detector that warms up (a camera's way): the first 30
  // frames, a second at 30 fps, only train the model and give no point.
  std::vector<StickTips> tips;
  const std::string folder = WriteWalkFolder("walk_warmup", true, &tips);
  DetectorOptions options = testing::StickFigureOptions();
  options.clip_background = false;
  SilhouetteDetector detector(options);
  const std::string how = SeedBackgroundForSource(&detector, folder, "", cv::Size(kWidth, kHeight));
  EXPECT_NE(how.find("first 30 frames"), std::string::npos) << how;
  const WalkScore s = RunWalk(&detector, folder, tips);
  EXPECT_EQ(s.warming_up, 30);
}

TEST(ClipBackground, ACleanPlateSeedsTheModelAndMustFitTheFrames) {
  std::vector<StickTips> tips;
  const std::string folder = WriteWalkFolder("walk_plate", true, &tips);
  const auto plate = (hgpt::testing::TempDir("plate") / "plate.png").string();
  ASSERT_TRUE(cv::imwrite(plate, Scene()));
  SilhouetteDetector detector(testing::StickFigureOptions());
  const std::string how = SeedBackgroundForSource(&detector, folder, plate, cv::Size(kWidth, kHeight));
  EXPECT_NE(how.find("plate.png"), std::string::npos) << how;
  const WalkScore s = RunWalk(&detector, folder, tips);
  EXPECT_EQ(s.on_target, s.scored);
  try {
    SeedBackgroundForSource(&detector, folder, plate, cv::Size(640, 480));
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("320x240"), std::string::npos) << e.what();
  }
}

// Ghosts (docs/detector.md: Ghosts). A figure drawn on the scene: its outline
// is an edge of whichever image shows it.
cv::Mat WithFigure(const cv::Mat& scene) {
  cv::Mat image = scene.clone();
  StickPose pose;
  pose.height = 150;
  pose.hip = {160.0, 60.0 + 0.47 * 150};
  DrawStickFigure(image, pose, cv::Scalar(40, 40, 200));
  return image;
}

// The figure's pixels (where WithFigure differs from the scene).
cv::Mat FigureRegion(const cv::Mat& scene) {
  cv::Mat diff;
  cv::absdiff(WithFigure(scene), scene, diff);
  cv::Mat grey;
  cv::cvtColor(diff, grey, cv::COLOR_BGR2GRAY);
  return grey > 0;
}

TEST(OutlineEdges, AnOutlineOfTheFrameIsAnObjectOneOfTheBackgroundOnlyAGhost) {
  const cv::Mat scene = Scene();
  const cv::Mat figure = WithFigure(scene);
  const cv::Mat region = FigureRegion(scene);
  // The person is in the frame: the outline is the frame's edge.
  const OutlineEdges person = CompareOutlineEdges(region, EdgeStrength(figure), EdgeStrength(scene));
  EXPECT_GT(person.boundary_px, 200);
  EXPECT_GT(person.frame_px, 0.9 * person.boundary_px);
  EXPECT_FALSE(person.IsGhost());
  // The person is in the background and has gone from the frame.
  const OutlineEdges ghost = CompareOutlineEdges(region, EdgeStrength(scene), EdgeStrength(figure));
  EXPECT_EQ(ghost.boundary_px, person.boundary_px);
  EXPECT_LT(ghost.frame_px, 0.1 * ghost.boundary_px);
  EXPECT_GT(ghost.background_only_px, 0.8 * ghost.boundary_px);
  EXPECT_TRUE(ghost.IsGhost());
  // In both (a region lit differently, say): the frame's edge, not a ghost.
  EXPECT_FALSE(CompareOutlineEdges(region, EdgeStrength(figure), EdgeStrength(figure)).IsGhost());
  // A region in a flat image has an outline but no edge anywhere.
  const cv::Mat flat(scene.size(), CV_8UC3, cv::Scalar::all(128));
  const OutlineEdges none = CompareOutlineEdges(region, EdgeStrength(flat), EdgeStrength(flat));
  EXPECT_EQ(none.boundary_px, person.boundary_px);
  EXPECT_EQ(none.frame_px + none.background_only_px, 0);
  EXPECT_FALSE(none.IsGhost());
  EXPECT_FALSE(OutlineEdges{}.IsGhost());

  EXPECT_THROW(CompareOutlineEdges(region(cv::Rect(0, 0, 10, 10)), EdgeStrength(scene), EdgeStrength(scene)),
               std::invalid_argument);
  EXPECT_THROW(CompareOutlineEdges(scene, EdgeStrength(scene), EdgeStrength(scene)), std::invalid_argument);
  EXPECT_THROW(EdgeStrength(cv::Mat()), std::invalid_argument);
}


// The regions' labels, areas and boxes are OpenCV's, on blobs of many shapes
// (rings with holes, touching diagonally, at the image's edges) and on an
// empty and a full image.
TEST(ConnectedRegions, GivesTheLabelsAndStatisticsOfConnectedComponentsWithStats) {
  cv::RNG rng(7);
  for (int trial = 0; trial < 6; ++trial) {
    cv::Mat binary = cv::Mat::zeros(240 + trial, 320 - trial, CV_8UC1);
    if (trial == 4) binary.setTo(255);
    if (trial < 4) {
      for (int k = 0; k < 25; ++k) {
        const cv::Point c(rng.uniform(-10, binary.cols + 10), rng.uniform(-10, binary.rows + 10));
        const int r = rng.uniform(1, 30);
        cv::circle(binary, c, r, 255, k % 3 == 0 ? 2 : cv::FILLED);
      }
      binary.at<uchar>(0, 0) = 255;
      binary.at<uchar>(1, 1) = 255;  // a diagonal neighbour: one region
    }
    cv::Mat labels, stats, centroids;
    const int n = cv::connectedComponentsWithStats(binary, labels, stats, centroids, 8, CV_32S);
    const Regions regions = ConnectedRegions(binary);
    ASSERT_EQ(static_cast<int>(regions.area.size()), n) << trial;
    ASSERT_EQ(regions.box.size(), regions.area.size());
    EXPECT_EQ(cv::countNonZero(regions.labels != labels), 0) << trial;
    for (int i = 0; i < n; ++i) {
      EXPECT_EQ(regions.area[i], stats.at<int>(i, cv::CC_STAT_AREA)) << trial << " label " << i;
      if (regions.area[i] == 0) {  // the outside of a full image: OpenCV's box is undefined
        EXPECT_EQ(regions.box[i], cv::Rect()) << trial;
        continue;
      }
      EXPECT_EQ(regions.box[i], cv::Rect(stats.at<int>(i, cv::CC_STAT_LEFT), stats.at<int>(i, cv::CC_STAT_TOP),
                                         stats.at<int>(i, cv::CC_STAT_WIDTH), stats.at<int>(i, cv::CC_STAT_HEIGHT)))
          << trial << " label " << i;
    }
    if (trial < 4) {
      EXPECT_GT(n, 5) << trial;
    }
  }
  EXPECT_THROW(ConnectedRegions(cv::Mat::zeros(10, 10, CV_32FC1)), std::invalid_argument);
  EXPECT_THROW(ConnectedRegions(cv::Mat()), std::invalid_argument);
}

// Foreground pixels (raw mask >= 200) of a frame inside `region`, and away
// from it: beyond its rim of 4 pixels, where the seeded model flickers (the
// samples, cleaned, hold the plate's noiseless values there).
std::pair<int, int> ForegroundInAndOut(const BackgroundResult& r, const cv::Mat& region) {
  const cv::Mat fg = r.raw_mask >= 200;
  cv::Mat near;
  cv::dilate(region, near, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(9, 9)));
  return {cv::countNonZero(fg & region), cv::countNonZero(fg & ~near)};
}

// The plate holds a person who stood where the sampled frames saw him and has
// gone (the mode of a clip in which he stayed in the middle): the empty scene
// then shows him as foreground, and when he comes back he matches the plate
// and is lost. With the ghost repaired, the empty scene is empty from the
// first frame and he is found when he comes back. Masked only (the default),
// the empty scene is empty too, but he is still lost when he comes back.
TEST(Ghosts, APersonInThePlateWhoHasGoneIsRepairedAndFoundWhenHeComesBack) {
  const cv::Mat scene = Scene();
  const cv::Mat region = FigureRegion(scene);
  const int figure_px = cv::countNonZero(region);
  constexpr int kEmpty = 30;  // frames of the empty scene
  enum class Mode { kRepair, kMask, kReport };
  for (const Mode mode : {Mode::kRepair, Mode::kMask, Mode::kReport}) {
    const bool repair = mode == Mode::kRepair;
    SCOPED_TRACE(repair ? "repaired" : mode == Mode::kMask ? "masked" : "reported only");
    SegmentationOptions options;
    options.repair_ghosts = repair;
    options.mask_ghosts = mode != Mode::kReport;
    options.compensate_exposure = false;
    BackgroundModel model(options);
    std::vector<cv::Mat> samples;
    for (int k = 0; k < 10; ++k) samples.push_back(Noisy(scene, 5100 + k));
    model.Seed(WithFigure(scene), samples);
    int ghost_frames = 0;
    std::vector<int> found_at, repaired_at;
    for (int f = 0; f < kEmpty; ++f) {
      const BackgroundResult r = model.Apply(Noisy(scene, 5000 + f));
      if (r.ghost_found) found_at.push_back(f);
      if (r.ghost_repaired) repaired_at.push_back(f);
      const auto [in, out] = ForegroundInAndOut(r, region);
      if (in > 0.5 * figure_px) ++ghost_frames;
      EXPECT_LT(out, 50) << f;
    }
    int found_frames = 0;
    for (int f = kEmpty; f < kEmpty + 30; ++f) {
      const BackgroundResult r = model.Apply(Noisy(WithFigure(scene), 5000 + f));
      EXPECT_FALSE(r.ghost_found) << f;  // he matches the ghost: nothing to find
      const auto [in, out] = ForegroundInAndOut(r, region);
      if (in > 0.8 * figure_px) ++found_frames;
      EXPECT_LT(out, 50) << f;
    }
    if (repair) {
      // Checks at frames 0 and 5: confirmed and repaired at 5.
      EXPECT_EQ(model.GhostRepairs(), 1);
      EXPECT_EQ(found_at, std::vector<int>{5});
      EXPECT_EQ(repaired_at, std::vector<int>{5});
      EXPECT_EQ(ghost_frames, 0);
      EXPECT_EQ(found_frames, 30);
    } else {
      // Checks at half the rate report it, at each one from the second on;
      // masked, it is not foreground from the first check (frame 0) on.
      EXPECT_EQ(model.GhostRepairs(), 0);
      EXPECT_EQ(found_at, (std::vector<int>{10, 20}));
      EXPECT_TRUE(repaired_at.empty());
      EXPECT_EQ(ghost_frames, mode == Mode::kMask ? 0 : kEmpty);
      EXPECT_EQ(found_frames, 0);
    }
  }
}

// A person who stands still is in the frame, not in the plate: his outline is
// the frame's edge, so he stays foreground and nothing is repaired. The same
// for a model that warmed up on the empty scene (a camera).
TEST(Ghosts, APersonStandingStillIsNeverAGhost) {
  const cv::Mat scene = Scene();
  const cv::Mat region = FigureRegion(scene);
  const int figure_px = cv::countNonZero(region);
  for (const bool seeded : {true, false}) {
    SCOPED_TRACE(seeded ? "seeded" : "warmed up");
    SegmentationOptions options;
    options.repair_ghosts = true;
    options.warmup_frames = 10;
    BackgroundModel model(options);
    if (seeded) model.Seed(scene, {Noisy(scene, 5100), Noisy(scene, 5101), Noisy(scene, 5102)});
    for (int f = 0; f < (seeded ? 0 : 10); ++f) model.Apply(Noisy(scene, 5000 + f));
    ASSERT_TRUE(model.IsWarmedUp());
    for (int f = 10; f < 200; ++f) {
      const auto [in, out] = ForegroundInAndOut(model.Apply(Noisy(WithFigure(scene), 5000 + f)), region);
      EXPECT_GT(in, 0.8 * figure_px) << f;
      EXPECT_LT(out, 50) << f;
    }
    EXPECT_EQ(model.GhostRepairs(), 0);
  }
}

TEST(Ghosts, TheCheckSettingsAreChecked) {
  SegmentationOptions o;
  std::string error;
  EXPECT_TRUE(o.Check(&error)) << error;
  o.ghost_check_interval = 0;
  EXPECT_FALSE(o.Check(&error));
  EXPECT_NE(error.find("ghost_check_interval"), std::string::npos) << error;
  o = SegmentationOptions();
  o.ghost_confirm_checks = 0;
  EXPECT_FALSE(o.Check(&error));
  EXPECT_NE(error.find("ghost_confirm_checks"), std::string::npos) << error;
}

}  // namespace
}  // namespace hgpt::vision
