#pragma once
// The compute of `hgptrack gui`: clip -> detector -> tracker on a worker
// thread, never touching the window. Each processed frame goes into a
// single-slot Mailbox (vision/pipeline.h) that the GUI loop takes from; the
// GUI's controls come back through a mutex-protected GuiControls that the
// worker reads once per frame (docs/style.md: Pipeline and threads).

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
#include "vision/video_source.h"

namespace hgpt::pipeline {

// A clip the GUI can restart (seek = restart and skip).
class GuiClip {
 public:
  virtual ~GuiClip() = default;
  // Work done once, on the worker thread, before the first frame (the demo
  // clip renders itself here); `status` receives progress lines.
  virtual void Prepare(const std::function<void(const std::string&)>& status) {}
  // A new source at frame 0. Throws InputError when it cannot be opened.
  virtual std::unique_ptr<vision::FrameSource> Open() = 0;
  // An image of the empty scene to train the background model on, or an
  // empty Mat: the detector then warms up on the clip's first frames.
  virtual cv::Mat EmptyScene() const { return {}; }
  // The true relative view of a frame when the clip knows it (demo).
  virtual std::optional<ViewAngles> TrueView(uint64_t frame_index) const { return std::nullopt; }
  // Path or name of the clip, for the window.
  virtual std::string Description() const = 0;
};

// A video file, an image folder or "camera:<index>" (vision/video_source.h).
std::unique_ptr<GuiClip> MakeVideoClip(const std::string& spec);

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
  int64_t seek_frame = 0;            // frame to restart at ...
  uint64_t seek_generation = 0;      // ... when this is bumped
  bool realtime = true;              // pace frames at the clip's fps (false: as fast as possible)
  int64_t pause_after_frames = -1;   // >= 0: hold once this many frames were processed since the (re)start
};

// One processed frame.
struct GuiFrameResult {
  uint64_t frame_index = 0;
  int64_t time_ns = 0;
  uint64_t frames_since_start = 0;  // frames processed since the last (re)start, this one included
  cv::Mat image;                    // the frame with the detection and the reprojected skeleton
  vision::DetectionStatus detection_status = vision::DetectionStatus::kNoPerson;
  FrameObservation observation;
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
  int64_t frame_count = -1;         // frames in the clip, -1 unknown
  double fps = 30.0;                // the clip's frame rate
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

}  // namespace hgpt::pipeline
