#include "pipeline/gui_worker.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <utility>

#include "pipeline/render_trial.h"
#include "pipeline/reprojection.h"
#include "pipeline/video_pipeline.h"
#include "core/common/error.h"
#include "core/mocap/asf_amc.h"
#include "render/body_renderer.h"
#include "render/overlay.h"
#include "vision/overlay.h"
#include "vision/silhouette_detector.h"

namespace hgpt::pipeline {
namespace {

using Clock = std::chrono::steady_clock;


// Frames held in memory, served as a frame source.
class MemoryFrameSource : public vision::FrameSource {
 public:
  MemoryFrameSource(const std::vector<cv::Mat>* frames, double fps, std::string name)
      : frames_(frames), fps_(fps), name_(std::move(name)) {}

  vision::FrameStatus Read(vision::VideoFrame* frame) override {
    if (next_ >= frames_->size()) {
      frame->status = vision::FrameStatus::kEndOfStream;
      frame->image = cv::Mat();
      return Count(frame->status);
    }
    frame->frame_index = next_;
    frame->time_ns = static_cast<int64_t>(std::llround(next_ * 1e9 / fps_));
    frame->status = vision::FrameStatus::kOk;
    frame->image = (*frames_)[next_];  // shared: the frames are never written
    ++next_;
    return Count(frame->status);
  }
  vision::FrameSourceInfo Info() const override {
    vision::FrameSourceInfo info;
    info.fps = fps_;
    if (!frames_->empty()) info.frame_size = frames_->front().size();
    info.frame_count = static_cast<int64_t>(frames_->size());
    return info;
  }
  std::string Description() const override { return name_; }

 private:
  const std::vector<cv::Mat>* frames_;
  double fps_;
  std::string name_;
  size_t next_ = 0;
};

class VideoClip : public GuiClip {
 public:
  explicit VideoClip(std::string spec) : spec_(std::move(spec)) {}
  std::unique_ptr<vision::FrameSource> Open() override { return vision::OpenFrameSource(spec_); }
  std::string Description() const override { return spec_; }

 private:
  std::string spec_;
};

class DemoClip : public GuiClip {
 public:
  explicit DemoClip(const DemoClipOptions& options) : options_(options) {}

  void Prepare(const std::function<void(const std::string&)>& status) override {
    const std::string& amc = options_.amc;
    status("reading " + amc);
    const Skeleton skeleton = ReadAsf(options_.asf);
    std::vector<int> kept;
    const Motion motion = Subsample(ReadAmc(amc, skeleton), options_.fps, &kept);
    const int step = kept.size() > 1 ? kept[1] - kept[0] : 1;

    RenderTrialOptions render;
    render.rig.view = options_.view;
    render.rig.distance_m = options_.distance_m;
    render.rig.vertical_fov_deg = options_.vertical_fov_deg;
    render.rig.width = options_.width;
    render.rig.height = options_.height;
    render.anchor_at_path_middle = true;  // a static camera that keeps the whole walk in view
    BodyRenderer renderer(render.renderer);
    const RenderedFrameSink sink = [this](const cv::Mat& image, const FrameTruth&) { frames_.push_back(image.clone()); };
    const ProgressCallback progress = [&](const ProgressEvent& e) {
      status("rendering " + options_.trial + ": frame " + std::to_string(e.done) + " of " + std::to_string(e.total));
    };
    const TrialTruth truth = RenderMocapTrial(motion, step, render, &renderer, sink, progress);
    for (const FrameTruth& f : truth.frames) views_.push_back(f.view);
    if (!truth.frames.empty()) empty_scene_ = renderer.Render(BodyDrawList{}, truth.frames.front().camera);
  }
  std::unique_ptr<vision::FrameSource> Open() override {
    return std::make_unique<MemoryFrameSource>(&frames_, options_.fps, Description());
  }
  cv::Mat EmptyScene() const override { return empty_scene_; }
  std::optional<ViewAngles> TrueView(uint64_t frame) const override {
    if (frame >= views_.size()) return std::nullopt;
    return views_[frame];
  }
  std::string Description() const override {
    return "demo: CMU " + options_.trial + " rendered from view " + std::to_string(std::lround(options_.view.theta_deg)) +
           "," + std::to_string(std::lround(options_.view.phi_deg));
  }

 private:
  DemoClipOptions options_;
  std::vector<cv::Mat> frames_;
  std::vector<ViewAngles> views_;
  cv::Mat empty_scene_;
};

// The detector options as text, to tell whether an edit needs a new
// background model.
std::string DetectorKey(const vision::DetectorOptions& options) {
  AppSettings s;
  s.detector = options;
  return FormatSettingsJson(s);
}

// The frame with its detection and the reprojected estimate (the overlay's
// own drawing, pipeline/reprojection.h).
cv::Mat Annotate(const TrackedFrame& f) {
  cv::Mat image = vision::ToBgr8(f.detection.image).clone();
  vision::DrawDetection(image, f.detection);
  DrawEstimate(f.detection, f.estimate, f.pose, &image);
  return image;
}

}  // namespace

double DemoClipOptions::FocalPx() const { return 0.5 * height / std::tan(0.5 * vertical_fov_deg * M_PI / 180.0); }

std::unique_ptr<GuiClip> MakeVideoClip(const std::string& spec) { return std::make_unique<VideoClip>(spec); }
std::unique_ptr<GuiClip> MakeDemoClip(const DemoClipOptions& options) { return std::make_unique<DemoClip>(options); }

GuiWorker::GuiWorker(const HierarchicalModelSet& models, TrackerKind kind, std::unique_ptr<GuiClip> clip,
                     const GuiControls& initial)
    : models_(models), kind_(kind), clip_(std::move(clip)), topology_(TopologyFromSkeleton(models.skeleton)),
      controls_(initial) {
  ThrowIfInvalid(initial.settings.tracker);
  ThrowIfInvalid(initial.settings.detector);
}

GuiWorker::~GuiWorker() {
  try {
    Stop();
  } catch (...) {  // a destructor must not throw; Stop() was the place to see it
  }
}

void GuiWorker::Start(std::function<void()> on_result) {
  on_result_ = std::move(on_result);
  {
    std::lock_guard lock(mutex_);
    state_.running = true;
  }
  thread_ = std::thread([this] {
    try {
      Run();
    } catch (...) {
      error_ = std::current_exception();
      failed_.store(true, std::memory_order_release);
    }
    {
      std::lock_guard lock(mutex_);
      state_.running = false;
      if (failed_.load()) state_.status = "stopped by an error";
    }
    if (on_result_) on_result_();
  });
}

void GuiWorker::Stop() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  changed_.notify_all();
  if (thread_.joinable()) thread_.join();
  if (error_) {
    std::exception_ptr e = std::exchange(error_, nullptr);
    std::rethrow_exception(e);
  }
}

GuiControls GuiWorker::Controls() const {
  std::lock_guard lock(mutex_);
  return controls_;
}

void GuiWorker::EditControls(const std::function<void(GuiControls*)>& edit) {
  {
    std::lock_guard lock(mutex_);
    edit(&controls_);
  }
  changed_.notify_all();
}

GuiWorkerState GuiWorker::State() const {
  std::lock_guard lock(mutex_);
  return state_;
}

void GuiWorker::SetStatus(const std::string& status) {
  std::lock_guard lock(mutex_);
  state_.status = status;
}

void GuiWorker::Run() {
  clip_->Prepare([this](const std::string& s) { SetStatus(s); });

  GuiControls c;
  uint64_t applied_settings = 0, applied_seek = 0, applied_steps = 0;
  bool first = true, ended = false;
  uint64_t since_start = 0;
  uint64_t current_frame = 0;
  std::string detector_key;
  std::unique_ptr<vision::FrameSource> source;
  std::unique_ptr<vision::Detector> detector;
  std::unique_ptr<Tracker> tracker;
  Clock::time_point deadline = Clock::now();
  double fps = 30.0;

  while (true) {
    {
      std::unique_lock lock(mutex_);
      auto held = [&] {
        return controls_.paused ||
               (controls_.pause_after_frames >= 0 && static_cast<int64_t>(since_start) >= controls_.pause_after_frames);
      };
      auto runnable = [&] {
        return stop_ || first || controls_.seek_generation != applied_seek ||
               controls_.settings_generation != applied_settings ||
               (!ended && (!held() || controls_.step_count != applied_steps));
      };
      if (!runnable())
        state_.status = ended              ? "end of stream (seek to play again)"
                        : controls_.paused ? "paused"
                                           : "holding after " + std::to_string(since_start) + " frames";
      changed_.wait(lock, runnable);
      if (stop_) return;
      c = controls_;
      applied_steps = c.step_count;  // when held, this frame is the step
      state_.status = held() ? "stepping" : "playing";
    }
    bool restart = first || c.seek_generation != applied_seek;
    int64_t restart_at = c.seek_generation != applied_seek ? c.seek_frame : 0;
    if (first || c.settings_generation != applied_settings) {
      tracker = MakeTracker(kind_, models_, c.settings.tracker);
      const std::string key = DetectorKey(c.settings.detector);
      if (!first && key != detector_key && !restart) {
        // A new background model must learn again: restart where we are.
        restart = true;
        restart_at = static_cast<int64_t>(current_frame);
      }
      detector_key = key;
      applied_settings = c.settings_generation;
    }
    if (restart) {
      SetStatus("opening " + clip_->Description());
      source = clip_->Open();
      const vision::FrameSourceInfo info = source->Info();
      fps = info.fps > 0.0 ? info.fps : 30.0;
      {
        std::lock_guard lock(mutex_);
        state_.frame_count = info.frame_count;
        state_.fps = fps;
      }
      detector = vision::MakeSilhouetteDetector(c.settings.detector);
      const cv::Mat empty = clip_->EmptyScene();
      if (!empty.empty())
        for (int i = 0; i < c.settings.detector.warmup_frames; ++i) detector->LearnEmptyScene(empty);
      tracker->Reset();
      // Skip to the frame; the detector warms up on the first frames it passes.
      vision::VideoFrame skipped;
      for (int64_t k = 0; k < restart_at; ++k) {
        if (source->Read(&skipped) == vision::FrameStatus::kEndOfStream) break;
        if (!detector->IsWarmedUp()) detector->Process(skipped);
      }
      applied_seek = c.seek_generation;
      since_start = 0;
      ended = false;
      first = false;
      deadline = Clock::now();
    }

    vision::VideoFrame frame;
    if (source->Read(&frame) == vision::FrameStatus::kEndOfStream) {
      ended = true;
      std::lock_guard lock(mutex_);
      state_.end_of_stream = true;
      continue;
    }
    {
      std::lock_guard lock(mutex_);
      state_.end_of_stream = false;
    }
    current_frame = frame.frame_index;
    GuiFrameResult r;
    r.frame_index = frame.frame_index;
    r.time_ns = frame.time_ns;
    const bool decoded = frame.status == vision::FrameStatus::kOk;
    // The pipeline's own stages, stepped here one frame at a time. The filter
    // waits for the first frame that shows enough of the person
    // (TrackerOptions::min_points_to_start), then steps on every frame
    // (prediction only when nothing is seen).
    StageTiming detect_timing, track_timing;
    DetectStage detect(detector.get(), &detect_timing);
    TrackStage track(tracker.get(), models_, &track_timing);
    TrackedFrame f = track.Process(detect.Process(std::move(frame)));
    r.detect_ms = detect_timing.total_ms;
    r.track_ms = track_timing.total_ms;
    r.detection_status = f.detection.report.status;
    r.observation = f.detection.observation;
    r.estimate = f.estimate;
    r.tracked = r.estimate.started;
    if (r.tracked) {
      r.particles = tracker->Snapshot();
      r.body = BuildBodyDrawList(f.pose, topology_);
    }
    r.true_view = clip_->TrueView(r.frame_index);
    r.frames_since_start = ++since_start;
    if (decoded && !f.detection.image.empty()) r.image = Annotate(f);
    results_.Put(std::move(r));
    if (on_result_) on_result_();

    if (c.realtime && !c.paused) {
      const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / fps));
      deadline += period;
      if (deadline < Clock::now() - period) deadline = Clock::now();  // fell behind: do not race to catch up
      std::unique_lock lock(mutex_);
      changed_.wait_until(lock, deadline, [&] {
        return stop_ || controls_.seek_generation != applied_seek || controls_.settings_generation != applied_settings;
      });
    }
  }
}

}  // namespace hgpt::pipeline
