#pragma once
// The person's silhouette in a frame of a static camera: a background model
// (MOG2 or KNN, with a warm-up on the empty scene and exposure compensation)
// gives a raw foreground mask; the mask is cleaned (threshold, opening,
// closing) and its largest blob is the person (docs/design.md 6). The result is a
// DetectorReport without star-skeleton peaks.

#include <opencv2/core.hpp>

#include <string>
#include <vector>

#include "vision/detector.h"

namespace cv {
class BackgroundSubtractor;
}

namespace hgpt::vision {

enum class BackgroundMethod { kMog2, kKnn };

struct SegmentationOptions {
  // --- Background subtraction ---
  // cv::BackgroundSubtractorMOG2 or cv::BackgroundSubtractorKNN.
  BackgroundMethod background_method = BackgroundMethod::kMog2;
  // Frames of history of the background model (> 0).
  int history = 500;
  // MOG2: squared Mahalanobis distance for a pixel to match the model (> 0).
  double mog2_var_threshold = 16.0;
  // KNN: squared distance for a pixel to match a sample (> 0).
  double knn_dist2_threshold = 400.0;
  // Mark shadows (grey in the raw mask) so that they are dropped.
  bool detect_shadows = true;
  // With detect_shadows, a pixel darker than its background by a brightness
  // ratio in [shadow_threshold, 1], at about the background's chroma, is
  // shadow (OpenCV's tau, in (0, 1); its default 0.5: down to half as
  // bright). docs/detector.md: Shadows.
  double shadow_threshold = 0.5;
  // The first frames given to Detect() (BackgroundModel::Apply) only train
  // the background and report kWarmingUp (>= 0). Point the camera at the
  // empty scene for them.
  int warmup_frames = 30;
  // Learning rate during the warm-up: -1 automatic (1 / frames so far), else in [0, 1].
  double warmup_learning_rate = -1.0;
  // Learning rate after the warm-up: -1 automatic (1 / history), else in [0, 1].
  // Small, so that a person standing still for a minute is not absorbed into
  // the background (MOG2 absorbs a static object after about
  // 0.1 / learning_rate frames).
  double learning_rate = 0.0002;
  // A video file or image folder starts from its own background: the
  // per-pixel temporal mode of clip_background_frames frames spread evenly
  // over the clip, so there is no warm-up on an empty scene and a person in
  // view from frame 0 is found at once (docs/detector.md: Background). Off:
  // the first warmup_frames frames train the model (a camera always does).
  bool clip_background = true;
  // Frames sampled for the clip's median background, in [3, 200]. Each is
  // decoded once (a seek); they are held in memory until the model is seeded.
  int clip_background_frames = 25;
  // A sampled frame's pixel that differs from the median background by more
  // than this (largest channel difference, 0-255 levels; the person, a
  // shadow) is replaced by the median before the frame trains the model, so
  // the model learns the scene's noise but not the people, in (0, 255].
  double clip_background_clean_threshold = 30.0;
  // Undo a global change of brightness (camera auto-exposure and white
  // balance react to a dark-clothed person filling the view) before
  // subtraction: each channel of the frame goes through the brightness
  // transfer function that maps it onto the background image (medians per
  // intensity bin over a sparse grid of pixels).
  bool compensate_exposure = true;
  // Ghosts (docs/detector.md: Ghosts): a foreground region whose outline is
  // an edge of the background image but not of the frame is a ghost (the
  // background holds something that has gone: a person who stood where the
  // sampled frames saw them). Every ghost_check_interval frames (>= 1) the
  // regions are checked; one found a ghost at ghost_confirm_checks (>= 1)
  // checks in a row becomes background: the model is seeded again from its
  // background image with the frame's pixels there. Off by default: it mends
  // the front and back renders but costs the Intel clip a man whose grey
  // shirt the ghost of dark clothes behind him made visible (docs/detector.md:
  // Ghosts).
  bool repair_ghosts = false;
  // A region the ghost check found a ghost is not foreground until the next
  // check, repaired or not: it is not a person in the frame, and a detector
  // that took it for one followed the ghost through an empty opening and
  // started its track there (docs/detector.md: Ghosts).
  bool mask_ghosts = true;
  int ghost_check_interval = 5;
  int ghost_confirm_checks = 2;
  // The background model runs on the working image scaled down (cv::INTER_AREA)
  // to at most this many rows, and its raw mask is scaled back up (nearest
  // neighbour, so the foreground/shadow labels stay exact): the subtraction,
  // most of the detector's cost, costs about (this / working rows)^2 of its
  // full-size cost, for a silhouette edge coarser by working rows / this
  // pixels (docs/detector.md: Working size). 0: the working size itself;
  // else >= 60. Images at most this tall are not scaled.
  int background_height_px = 240;

  // --- Silhouette ---
  // Raw-mask values of at least this are foreground (MOG2/KNN write 255 for
  // foreground and 127 for shadow), in [1, 255].
  int foreground_threshold = 200;
  // Side of the square opening kernel that removes specks, in pixels (0 = off).
  int open_kernel_px = 3;
  // Side of the square closing kernel that joins fragments of one body (0 = off).
  int close_kernel_px = 9;
  // Fill holes inside blobs (a person in clothes of the background's colour).
  bool fill_holes = true;
  // Blobs smaller than this many pixels are noise (> 0).
  double min_blob_area_px = 400.0;
  // The status is kSeveralBlobs when the second largest blob has at least this
  // fraction of the largest one's area (another person, or a body cut in
  // two); smaller blobs are counted in num_blobs but are clutter. In (0, 1].
  double several_blobs_min_fraction = 0.2;

  // False (with the field and value in *error unless error is null) when a field is out of range.
  bool Check(std::string* error) const;
};

// How the silhouette detector's working image maps onto the frame
// (docs/detector.md: Working size): the frame, scaled down by `x` and `y`
// (frame pixels per working pixel, >= 1), is the working image, so working
// pixel i covers frame pixels [i * x, (i + 1) * x). Integer coordinates are
// pixel centres (docs/design.md 6: Rendering), hence the half pixels.
struct WorkingScale {
  double x = 1.0;
  double y = 1.0;

  // True when the frame is not scaled (x = y = 1).
  bool IsIdentity() const { return x == 1.0 && y == 1.0; }
  // A working-image point in frame pixels.
  cv::Point2d ToFrame(const cv::Point2d& p) const { return {(p.x + 0.5) * x - 0.5, (p.y + 0.5) * y - 0.5}; }
  // A frame point in working-image pixels.
  cv::Point2d ToWorking(const cv::Point2d& p) const { return {(p.x + 0.5) / x - 0.5, (p.y + 0.5) / y - 0.5}; }
  // The frame pixels covered by a box of working pixels, clipped to `frame`.
  cv::Rect ToFrame(const cv::Rect& box, cv::Size frame) const;
  // An area in working pixels as frame pixels (x * y frame pixels each).
  double AreaToFrame(double area_px) const { return area_px * x * y; }
};

// The working size of a frame of `frame` size: `frame` itself when
// working_height_px is 0 or the frame is at most that tall, else
// working_height_px rows and the width that keeps the aspect (rounded, >= 1).
// Throws std::invalid_argument for a negative height.
cv::Size WorkingSize(cv::Size frame, int working_height_px);

// The scale of `frame` onto `working` (frame over working size per axis).
WorkingScale ScaleOf(cv::Size frame, cv::Size working);

// `image` scaled down to `size` (at most its own on each axis): cv::resize
// INTER_AREA (each pixel the mean of those it covers) by the whole factor
// min(floor(cols / width), floor(rows / height)), then INTER_LINEAR for what
// remains (a factor below 2, so every pixel still counts). OpenCV's INTER_AREA
// at a fractional factor took 29-40 ms per 1920x1080 frame, the two steps
// 5-8 ms (docs/detector.md: Working size). `image` itself (not copied) when
// it has that size. Throws std::invalid_argument for a larger or empty size.
cv::Mat ScaleDown(const cv::Mat& image, cv::Size size);

// `options` with its pixel lengths and areas, given in frame pixels, in
// working pixels (docs/detector.md: Working size): min_blob_area_px divided
// by x * y, the kernels (open_kernel_px, close_kernel_px) divided by y and
// rounded to the nearest odd size, at least 1 (0 stays off). Unchanged for
// an identity scale.
SegmentationOptions InWorkingPixels(const SegmentationOptions& options, const WorkingScale& scale);

// A foreground mask (CV_8UC1, 0/255) from a caller's mask: non-zero in any
// channel is foreground. Any depth, 1 to 4 channels; throws
// std::invalid_argument for an empty mask or more channels.
cv::Mat MaskToBinary(const cv::Mat& mask);

// The cleaned foreground (CV_8UC1, 0/255) of a raw CV_8UC1 mask: values of at
// least foreground_threshold, opened with open_kernel_px and closed with
// close_kernel_px (elliptic kernels).
cv::Mat CleanForeground(const cv::Mat& raw_mask, const SegmentationOptions& options);

// One blob of a cleaned foreground: an outer contour of at least
// min_blob_area_px.
struct Blob {
  double area_px = 0.0;
  cv::Rect box;
  cv::Point2d centroid_px;
  std::vector<cv::Point> contour;
};

// The blobs of a cleaned foreground (CV_8UC1, 0/255) in contour order; with
// `kept_foreground`, the foreground of every blob kept (holes filled when
// fill_holes). Throws std::invalid_argument for another image type.
std::vector<Blob> FindBlobs(const cv::Mat& foreground, const SegmentationOptions& options,
                            cv::Mat* kept_foreground = nullptr);

// The report for blob `chosen` of `blobs` (-1: none, kNoPerson): status kOk,
// or kSeveralBlobs when another blob has several_blobs_min_fraction of its
// area; the fields as SelectPersonBlob fills them. Throws
// std::invalid_argument for an index out of range.
DetectorReport ReportForBlob(const cv::Mat& foreground, std::vector<Blob> blobs, int chosen,
                             const cv::Mat& kept_foreground, const SegmentationOptions& options);

// The person in a cleaned foreground (CV_8UC1, 0/255): the blobs (outer
// contours) of at least min_blob_area_px, the largest one chosen. Fills
// status (kOk, kSeveralBlobs or kNoPerson), num_blobs, the foreground of
// every kept blob and, with a person, the chosen blob's area, box, centroid,
// contour and silhouette (holes filled when fill_holes); never the peaks.
// Throws std::invalid_argument for another image type.
DetectorReport SelectPersonBlob(const cv::Mat& foreground, const SegmentationOptions& options);

// CleanForeground, then SelectPersonBlob.
DetectorReport SegmentForeground(const cv::Mat& raw_mask, const SegmentationOptions& options);

// `bgr` with each channel mapped onto `reference_bgr` (both CV_8UC3 of one
// size) by a monotone brightness transfer function: the median frame value
// of the sparse-grid pixels whose reference value falls in each of 32 bins,
// interpolated into a lookup table. Returns `bgr` itself when a channel has
// fewer than two usable bins. Throws std::invalid_argument for other images.
cv::Mat MatchExposure(const cv::Mat& bgr, const cv::Mat& reference_bgr);

// The edge strength of an image for the ghost test (docs/detector.md:
// Ghosts): the Sobel gradient magnitude of its grey levels (CV_32FC1; a step
// of h levels gives about 4 h), each pixel the largest in its 3 x 3
// neighbourhood so that an outline one pixel off still meets its edge. Any
// depth, 1, 3 or 4 channels (ToBgr8); throws std::invalid_argument for an
// empty image.
cv::Mat EdgeStrength(const cv::Mat& image);

// The 8-connected regions of a binary image (CV_8UC1, non-zero inside): the
// label image (CV_32S, 0 outside, 1..n-1 for the regions, as
// cv::connectedComponents numbers them) and each label's area and bounding
// box (index 0, the outside, included; an empty box where the outside has no
// pixel). The same labels and statistics as
// cv::connectedComponentsWithStats, which the ghost check does not call:
// its statistics are allocated inside OpenCV's parallel loop, where
// ThreadSanitizer cannot see the join, and it reports them as a race
// (docs/conventions.md: ThreadSanitizer). Throws std::invalid_argument for
// an empty image or another type.
struct Regions {
  cv::Mat labels;
  std::vector<int> area;
  std::vector<cv::Rect> box;
};
Regions ConnectedRegions(const cv::Mat& binary);

// How the outline of a foreground region is seen in the frame and in the
// background image (docs/detector.md: Ghosts).
struct OutlineEdges {
  int boundary_px = 0;         // pixels of the region with a neighbour outside it
  int frame_px = 0;            // of them, on an edge of the frame (at least half the background's)
  int background_only_px = 0;  // on an edge of the background image, with the frame under half of it
  // A ghost: at least 40 % of the outline is an edge of the background only,
  // and at most a quarter is an edge of the frame.
  bool IsGhost() const;
};

// The outline of `region` (CV_8UC1, non-zero inside) against the edge
// strengths (EdgeStrength) of the frame and of the background image, all of
// one size. An edge is a strength of at least 32 (a step of 8 levels).
// Throws std::invalid_argument for images of other types or sizes.
OutlineEdges CompareOutlineEdges(const cv::Mat& region, const cv::Mat& frame_edges, const cv::Mat& background_edges);

// What the background model made of one frame.
struct BackgroundResult {
  bool restarted = false;   // the model started afresh at this frame (the first one, or a new frame size)
  bool warming_up = false;  // the frame trained the model only; raw_mask is empty
  bool ghost_found = false;     // a ghost was confirmed at this frame, repaired or not (docs/detector.md: Ghosts)
  bool ghost_repaired = false;  // a ghost became background at this frame (repair_ghosts)
  cv::Mat raw_mask;         // CV_8UC1: 255 foreground, 127 shadow (detect_shadows), 0 background
};

// The background model of a static camera: trained on the empty scene (the
// warm-up), then learning slowly while it separates the person.
class BackgroundModel {
 public:
  // Throws OptionsError when options.Check() fails.
  explicit BackgroundModel(const SegmentationOptions& options = {});
  ~BackgroundModel();
  BackgroundModel(BackgroundModel&&) noexcept;
  BackgroundModel& operator=(BackgroundModel&&) noexcept;

  // Trains on a frame known to show the empty scene (learning_rate -1:
  // automatic); counts towards the warm-up. Any depth, 1, 3 or 4 channels
  // (ToBgr8). Returns true when the frame restarted the model (see
  // BackgroundResult::restarted). Throws std::invalid_argument for an empty
  // image or a learning rate outside -1 or [0, 1].
  bool Learn(const cv::Mat& image, double learning_rate = -1.0);

  // Starts the model from a known background `plate` (CV_8UC3): the model
  // restarts at the plate's size, learns the plate, then each of `samples`
  // (frames of the same scene, same size) with its pixels that differ from
  // the plate by more than clip_background_clean_threshold replaced by the
  // plate's, and counts as warmed up. Throws std::invalid_argument for an
  // empty plate or a sample of another size.
  void Seed(const cv::Mat& plate, const std::vector<cv::Mat>& samples);

  // One frame (any depth, 1, 3 or 4 channels): during the warm-up
  // (warmup_frames frames learned) it trains the model at
  // warmup_learning_rate; after it, the raw mask of the frame (exposure
  // matched to the background image when compensate_exposure), the model
  // learning at learning_rate. A frame of another size than the previous
  // ones restarts the model and its warm-up. Throws std::invalid_argument for
  // an empty image.
  BackgroundResult Apply(const cv::Mat& image);

  // True once warmup_frames frames have trained the model.
  bool IsWarmedUp() const;

  // Frames that trained the model since it started.
  int FramesLearned() const { return frames_learned_; }

  // Ghosts made background since the model started (docs/detector.md: Ghosts).
  int GhostRepairs() const { return ghost_repairs_; }

  // Forgets the model and the warm-up count.
  void Reset();

 private:
  // Restarts the model unless it is of the frame's size; true when it did.
  bool EnsureModel(const cv::Mat& bgr);
  // The image the model sees: `bgr` scaled down to at most background_height_px rows.
  cv::Mat ToModelSize(const cv::Mat& bgr) const;
  cv::Mat CompensateExposure(const cv::Mat& bgr);
  // The model's background image of `size` (model size, CV_8UC3): taken
  // afresh every 100 frames (Apply counts them) and after the model is
  // trained again, kept otherwise; empty when the model has none of that
  // size. Exposure matching and the ghost check share it.
  const cv::Mat& BackgroundImage(cv::Size size);
  // `sample` with its pixels that differ from `plate` (same size, CV_8UC3)
  // by more than clip_background_clean_threshold, widened a little, replaced
  // by the plate's: a person or a shadow gone from it.
  cv::Mat CleanSample(const cv::Mat& sample, const cv::Mat& plate) const;
  // Trains the model afresh on `plate` (model size) and then samples_, each
  // cleaned against the plate first when `clean_samples` (Seed's training),
  // and each with the pixels of `repaired` (CV_8UC1; may be empty) from one
  // of recent_ in turn.
  void Train(const cv::Mat& plate, bool clean_samples, const cv::Mat& repaired);
  // The ghost check of one frame (model size, exposure matched) and its raw
  // mask (docs/detector.md: Ghosts): votes for the regions found ghosts;
  // *found says whether one was confirmed, and with repair_ghosts it is made
  // background (Train) and cleared from `raw`; true when that was done.
  bool CheckGhosts(const cv::Mat& frame, cv::Mat& raw, bool* found);

  SegmentationOptions options_;
  cv::Ptr<cv::BackgroundSubtractor> model_;
  cv::Size model_size_;
  int frames_learned_ = 0;
  cv::Mat background_image_;  // BackgroundImage(): exposure matching's reference, the ghost check's background
  cv::Mat background_edges_;  // its EdgeStrength, when the ghost check has needed it
  int frames_since_background_ = 0;
  std::vector<cv::Mat> samples_;  // of the scene at model size: Seed's, then a frame now and then
  bool seeded_ = false;  // by Seed(), not warmed up
  std::vector<cv::Mat> recent_;  // the last frames at model size, exposure matched
  int frames_since_sample_ = 0;
  cv::Mat ghost_votes_;  // CV_8UC1 at model size: checks in a row each pixel was in a ghost
  int frames_since_ghost_check_ = 0;
  int ghost_repairs_ = 0;
};

}  // namespace hgpt::vision
