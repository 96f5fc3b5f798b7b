#pragma once
// The compute of `hgptrack gui`: clip -> detector -> tracker on a worker
// thread, never touching the window. Each processed frame goes into a
// single-slot Mailbox (vision/pipeline.h) that the GUI loop takes from; the
// GUI's controls come back through a mutex-protected GuiControls that the
// worker reads once per frame (docs/conventions.md: Pipeline and threads).

#include <opencv2/core.hpp>

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <exception>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "pipeline/settings_io.h"
#include "core/tracking/model_set.h"
#include "core/tracking/tracker.h"
#include "render/body_draw_list.h"
#include "render/camera.h"
#include "vision/detector.h"
#include "vision/pipeline.h"
#include "vision/silhouette_detector.h"
#include "vision/video_source.h"

namespace hgpt::pipeline {

// A clip the GUI can restart (seek = restart and skip).
class GuiClip {
 public:
  virtual ~GuiClip() = default;
  // Work done once, on the worker thread, before the first frame (the demo
  // clip renders itself here); `status` receives progress lines.
  virtual void Prepare(const std::function<void(const std::string&)>& status) {}
  // A new source at its first frame (FrameSourceInfo::first_frame: 0, or
  // the first of a frame range). Throws InputError when it cannot be opened.
  virtual std::unique_ptr<vision::FrameSource> Open() = 0;
  // An image of the empty scene to train the background model on, or an
  // empty Mat: the detector then warms up on the clip's first frames.
  virtual cv::Mat EmptyScene() const { return {}; }
  // Gives a new detector its background before the first frame (frames of
  // `frame_size`, 0 x 0 when unknown) and returns one line saying how. The
  // default trains it warmup_frames times on EmptyScene(), if any. Throws
  // InputError for a background that does not fit the clip.
  virtual std::string SeedDetector(vision::SilhouetteDetector* detector, cv::Size frame_size);
  // The true relative view of a frame when the clip knows it (demo).
  virtual std::optional<ViewAngles> TrueView(uint64_t frame_index) const { return std::nullopt; }
  // Path or name of the clip, for the window.
  virtual std::string Description() const = 0;
};

// A video file, an image folder or "camera:<index>" (vision/video_source.h).
// Its detector starts as `track`'s does (vision::SeedBackgroundForSource,
// docs/detector.md: Background): from `background_path` when given (a clean
// plate of the frames' size), else a file or folder from the mode of frames
// sampled over it, a camera from its first frames. With a plate, the source
// is opened and the plate checked here: InputError naming the file when it is
// missing, unreadable or of another size than the frames.
std::unique_ptr<GuiClip> MakeVideoClip(const std::string& spec, const std::string& background_path = "");

// Frames FIRST to LAST (inclusive, the video's own numbers) of a video.
struct GuiFrameRange {
  uint64_t first = 0;
  uint64_t last = 0;
};
// As above, played over `range` only (vision::FrameRangeSource, docs/formats.md:
// Frame ranges): each (re)start opens the clip at `range.first` and the seek
// slider spans the range. The background still comes from the whole clip.
// The range is checked here: InputError naming the clip when it starts past
// the clip's last frame; std::invalid_argument when first > last.
std::unique_ptr<GuiClip> MakeVideoClip(const std::string& spec, const std::string& background_path,
                                       const GuiFrameRange& range);

struct DemoClipOptions {
  std::string asf;                          // skeleton of the trial (CMU ASF)
  std::string amc;                          // the trial (CMU AMC, 120 fps)
  std::string trial = "07_01";              // its name, for the window
  ViewAngles view{90.0, 10.0};              // camera view relative to the walker (at the path middle)
  double distance_m = 6.0;                  // pelvis-to-camera distance
  double vertical_fov_deg = 45.0;
  int width = 640;
  int height = 480;
  double fps = 30.0;                        // rendered frame rate (the 120 fps trial is subsampled)
  // Focal length of the rendered camera, pixels.
  double FocalPx() const;
};

// A CMU trial rendered off-screen (OSMesa, app/render_trial.h) into memory
// on the worker thread by Prepare(), with a static camera, its empty scene
// and the true view of every frame.
std::unique_ptr<GuiClip> MakeDemoClip(const DemoClipOptions& options);

// What the GUI sets and the worker reads once per frame.
struct GuiControls {
  AppSettings settings;              // tracker, view prior, detector
  uint64_t settings_generation = 0;  // bumped by the GUI to apply `settings`
  bool paused = false;               // hold at the current frame
  uint64_t step_count = 0;           // bumped by the GUI: one frame while paused
  int64_t seek_frame = 0;            // frame to restart at (the clip's own number) ...
  uint64_t seek_generation = 0;      // ... when this is bumped
  bool realtime = true;              // pace frames at the clip's fps (false: as fast as possible)
  int64_t pause_after_frames = -1;   // >= 0: hold once this many frames were processed since the (re)start
  // Restart the detector and the tracker at retarget_frame when
  // retarget_generation is bumped (GuiWorker::Retarget), so that the
  // settings' target point chooses the target on that frame.
  uint64_t retarget_frame = 0;
  uint64_t retarget_generation = 0;
};

// One processed frame.
struct GuiFrameResult {
  uint64_t frame_index = 0;
  int64_t time_ns = 0;
  uint64_t frames_since_start = 0;  // frames processed since the last (re)start, this one included
  uint64_t starts = 0;              // (re)starts of the clip so far, this run's included (1 = the first)
  cv::Mat image;                    // the frame with the detection and the reprojected skeleton
  cv::Size frame_size;              // of the frame (the image shows all of it); for a frame without an image
                                    // (docs/formats.md: Frames missing from the stream) the last image's, which
                                    // `image` shows dimmed; 0 x 0 before any frame had an image
  vision::DetectionStatus detection_status = vision::DetectionStatus::kNoPerson;
  FrameObservation observation;
  // The followed blob and why (docs/detector.md: One person, followed), in
  // frame pixels: its box and centroid (the prediction when merged) are set
  // when the status has a blob (ok, several_blobs, target_merged).
  int num_blobs = 0;
  cv::Rect blob_box;
  cv::Point2d centroid_px;
  std::string target_reason;
  int target_id = -1;              // the person followed (DetectorReport::target_id)
  bool tracker_restarted = false;  // the tracker started afresh here, for a new person
  vision::GhostTally ghosts;  // in the background since the last (re)start (docs/detector.md: Ghosts)
  // The target point of the detector settings this frame ran with, when set
  // (detector.target_x_px, target_y_px >= 0).
  std::optional<cv::Point2d> target_point_px;
  bool tracked = false;             // estimate, particles and body are set
  PoseEstimate estimate;
  ParticleSnapshot particles;
  BodyDrawList body;                // ReconstructPose of the estimate, heading frame, pelvis at 0
  std::optional<ViewAngles> true_view;
  double detect_ms = 0.0;
  double track_ms = 0.0;
};

// What the worker is doing, for the status line.
struct GuiWorkerState {
  std::string status;               // "rendering 07_01 ...", "playing", "end of stream", ...
  int64_t frame_count = -1;         // frames in the clip (or its frame range), -1 unknown
  uint64_t first_frame = 0;         // the number of its first frame (FrameSourceInfo::first_frame)
  cv::Size frame_size;              // of the clip's frames, 0 x 0 unknown
  double fps = 30.0;                // the clip's frame rate
  std::string background;           // how the detector got its background (GuiClip::SeedDetector)
  bool running = false;             // the thread is alive
  bool end_of_stream = false;
};

class GuiWorker {
 public:
  // `models` must outlive the worker. Throws OptionsError when the initial
  // settings fail Check().
  GuiWorker(const HierarchicalModelSet& models, TrackerKind kind, std::unique_ptr<GuiClip> clip,
            const GuiControls& initial);
  // Stops and joins; an exception of the worker is dropped here (call Stop() to get it).
  ~GuiWorker();
  GuiWorker(const GuiWorker&) = delete;
  GuiWorker& operator=(const GuiWorker&) = delete;

  // Starts the thread. `on_result` runs on the worker after every Put (e.g.
  // to wake the GUI's event wait); it must not block.
  void Start(std::function<void()> on_result = {});
  // Asks the thread to stop, joins it and rethrows its exception, if any.
  void Stop();
  // True when the thread ended by an exception (Stop() rethrows it).
  bool Failed() const { return failed_.load(std::memory_order_acquire); }

  // The latest processed frame.
  vision::Mailbox<GuiFrameResult>& results() { return results_; }
  // A copy of the controls / an edit of them (wakes the worker).
  GuiControls Controls() const;
  void EditControls(const std::function<void(GuiControls*)>& edit);
  // Makes the blob nearest `point_px` (frame pixels; a negative coordinate:
  // the largest blob) the target from frame `frame_index` on: sets the
  // settings' detector.target_x_px / target_y_px and restarts the detector
  // and the tracker at that frame, as a detector settings change does (the
  // detector cannot change its target in place; docs/detector.md: One
  // person, followed).
  void Retarget(cv::Point2d point_px, uint64_t frame_index);
  GuiWorkerState State() const;

 private:
  void Run();
  void SetStatus(const std::string& status);

  const HierarchicalModelSet& models_;
  TrackerKind kind_;
  std::unique_ptr<GuiClip> clip_;
  BodyTopology topology_;
  vision::Mailbox<GuiFrameResult> results_;
  std::function<void()> on_result_;

  mutable std::mutex mutex_;
  std::condition_variable changed_;
  GuiControls controls_;
  GuiWorkerState state_;
  bool stop_ = false;

  std::thread thread_;
  std::exception_ptr error_;
  std::atomic<bool> failed_{false};
};

// Where the video panel draws a frame: scaled to fit the panel with its
// aspect kept and centred in it (bars left and right, or above and below).
struct PanelFit {
  double scale = 1.0;       // panel units per frame pixel, > 0
  cv::Point2d offset;       // panel position of the frame's top-left corner (the edge of pixel (0, 0))
  cv::Size2d drawn_size;    // the frame's size in the panel
};

// The fit of a `frame` sized image into a `panel` (panel units, both > 0);
// throws std::invalid_argument for an empty size.
PanelFit FitFrameInPanel(cv::Size frame, cv::Size2d panel);

// A panel point (relative to the panel's top-left) in frame pixels, pixel
// centres at integers as everywhere (docs/detector.md: Working size): the
// pixel's edge at panel offset + i s is frame coordinate i - 0.5. Empty for a
// point outside the drawn frame (on a bar).
std::optional<cv::Point2d> PanelToFramePx(const PanelFit& fit, cv::Size frame, cv::Point2d panel_point);
// The inverse: where frame point `frame_px` is drawn in the panel.
cv::Point2d FrameToPanelPoint(const PanelFit& fit, cv::Point2d frame_px);

// The control the GUI offers for one settings field: the field table's GUI
// range (core/common/option_table.h) narrowed to values Check() accepts.
struct GuiFieldControl {
  enum class Kind { kNone, kCheckbox, kIntSlider, kFloatSlider };
  Kind kind = Kind::kNone;
  double min = 0.0;          // slider range
  double max = 0.0;
  bool logarithmic = false;
  // An int field whose range holds one valid value below a gap that Check()
  // rejects (detector.working_height_px: 0 = full size, then 1-119 invalid;
  // detector.background_height_px: 0 = the working size, then 1-59 invalid):
  // a checkbox that sets `off_value`, beside a slider over [min, max].
  bool has_off_value = false;
  int off_value = 0;
  std::string off_label;     // the checkbox's text: the field table's OptionGuiRange::off_label, else "off"
};

// The control of `field` for the settings `current` (the range of a field
// can depend on another field, e.g. predicted_frames <= max_track_gap_frames).
// Int ranges keep the values at which `current` with that value passes
// AppSettings::Check(); a float slider keeps the table's range. The working
// height's slider ends at the frame height (`frame_height_px` > 0; taller is
// the full size too). Fields without a GUI range, choices, and (when
// `current` itself fails Check()) every field keep the table's control.
GuiFieldControl GuiControlOf(const OptionField<AppSettings>& field, const AppSettings& current, int frame_height_px);

// The values `control` can give its field, for tests: every int of a slider
// (and the off value), a float slider's ends and `samples` points between
// (as the float ImGui stores, converted back), a checkbox's two states.
std::vector<double> GuiControlValues(const GuiFieldControl& control, int samples = 64);

}  // namespace hgpt::pipeline
