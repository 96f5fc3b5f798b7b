#include "pipeline/gui_worker.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <variant>

#include "pipeline/render_trial.h"
#include "pipeline/reprojection.h"
#include "pipeline/video_pipeline.h"
#include "core/common/error.h"
#include "core/mocap/asf_amc.h"
#include "render/body_renderer.h"
#include "render/overlay.h"
#include "vision/clip_background.h"
#include "vision/overlay.h"
#include "vision/silhouette_detector.h"
#include "vision/video_source.h"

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
  VideoClip(std::string spec, std::string background_path, std::optional<GuiFrameRange> range = std::nullopt)
      : spec_(std::move(spec)), background_path_(std::move(background_path)), range_(range) {
    // A range that starts past the clip fails now, naming the clip, not
    // when the window is open.
    if (range_) Open();
    if (background_path_.empty()) return;
    // The plate's errors (missing, unreadable, another size) before the
    // window opens, by the function that seeds the detector later: a probe
    // detector without the clip's samples, so that nothing but the plate is read.
    const cv::Size frame_size = vision::OpenFrameSource(spec_)->Info().frame_size;
    vision::DetectorOptions plate_only;
    plate_only.clip_background = false;
    vision::SilhouetteDetector probe(plate_only);
    vision::SeedBackgroundForSource(&probe, spec_, background_path_, frame_size);
  }
  std::unique_ptr<vision::FrameSource> Open() override {
    std::unique_ptr<vision::FrameSource> source = vision::OpenFrameSource(spec_);
    if (!range_) return source;
    return std::make_unique<vision::FrameRangeSource>(std::move(source), range_->first, range_->last);
  }
  // As `track` seeds its detector (docs/detector.md: Background).
  std::string SeedDetector(vision::SilhouetteDetector* detector, cv::Size frame_size) override {
    return vision::SeedBackgroundForSource(detector, spec_, background_path_, frame_size);
  }
  std::string Description() const override { return spec_; }

 private:
  std::string spec_;
  std::string background_path_;
  std::optional<GuiFrameRange> range_;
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

std::string GuiClip::SeedDetector(vision::SilhouetteDetector* detector, cv::Size) {
  const cv::Mat empty = EmptyScene();
  const int frames = detector->options().warmup_frames;
  if (empty.empty()) return "background: learned from the first " + std::to_string(frames) + " frames";
  for (int i = 0; i < frames; ++i) detector->LearnEmptyScene(empty);
  return "background: the clip's empty scene";
}

std::unique_ptr<GuiClip> MakeVideoClip(const std::string& spec, const std::string& background_path) {
  return std::make_unique<VideoClip>(spec, background_path);
}
std::unique_ptr<GuiClip> MakeVideoClip(const std::string& spec, const std::string& background_path,
                                       const GuiFrameRange& range) {
  if (range.first > range.last)
    throw std::invalid_argument("MakeVideoClip: frame range " + std::to_string(range.first) + " - " +
                                std::to_string(range.last) + " ends before it starts");
  return std::make_unique<VideoClip>(spec, background_path, range);
}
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

void GuiWorker::Retarget(cv::Point2d point_px, uint64_t frame_index) {
  {
    std::lock_guard lock(mutex_);
    controls_.settings.detector.target_x_px = point_px.x;
    controls_.settings.detector.target_y_px = point_px.y;
    ++controls_.settings_generation;
    controls_.retarget_frame = frame_index;
    ++controls_.retarget_generation;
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
  uint64_t applied_settings = 0, applied_seek = 0, applied_steps = 0, applied_retarget = 0;
  bool first = true, ended = false;
  uint64_t since_start = 0, starts = 0;
  vision::GhostTally ghosts;  // since the last start
  uint64_t current_frame = 0;
  cv::Mat last_image;  // the last frame's image since the (re)start, for a frame without one
  std::string detector_key;
  std::unique_ptr<vision::FrameSource> source;
  std::unique_ptr<vision::SilhouetteDetector> detector;
  std::unique_ptr<Tracker> tracker;
  // The clip's size, for the assumed focal and the principal point
  // (docs/design.md: The assumed field of view).
  int frame_width = 0, frame_height = 0;
  // Lives across frames, as in the video pipeline: it remembers the person
  // followed and restarts the tracker for a new one (docs/detector.md: A new
  // person). Made again with each new tracker and each detector restart.
  std::unique_ptr<TrackStage> track;
  StageTiming track_timing;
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
               controls_.settings_generation != applied_settings || controls_.retarget_generation != applied_retarget ||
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
    if (!first && c.retarget_generation != applied_retarget) {
      // A new target: the detector starts again at the frame it was chosen
      // on, where the target point picks the nearest blob.
      restart = true;
      restart_at = static_cast<int64_t>(c.retarget_frame);
    }
    applied_retarget = c.retarget_generation;
    // New settings or a restart build the tracker afresh, once, after the
    // restart has opened the clip and so knows its width.
    bool new_tracker = false;
    if (first || c.settings_generation != applied_settings) {
      new_tracker = true;
      track.reset();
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
      last_image.release();
      const vision::FrameSourceInfo info = source->Info();
      fps = info.fps > 0.0 ? info.fps : 30.0;
      detector = std::make_unique<vision::SilhouetteDetector>(c.settings.detector);
      const std::string background = clip_->SeedDetector(detector.get(), info.frame_size);
      {
        std::lock_guard lock(mutex_);
        state_.first_frame = info.first_frame;
        state_.frame_count = info.frame_count;
        state_.frame_size = info.frame_size;
        state_.fps = fps;
        state_.background = background;
      }
      frame_width = info.frame_size.width;
      frame_height = info.frame_size.height;
      new_tracker = true;
      track.reset();  // the new detector numbers its people from 0 again
      // Skip to the frame (restart_at is the clip's own frame number; the
      // source starts at its first frame); the detector warms up on the
      // first frames it passes.
      const int64_t skip = std::max<int64_t>(0, restart_at - static_cast<int64_t>(info.first_frame));
      vision::VideoFrame skipped;
      for (int64_t k = 0; k < skip; ++k) {
        if (source->Read(&skipped) == vision::FrameStatus::kEndOfStream) break;
        if (!detector->IsWarmedUp()) detector->Process(skipped);
      }
      applied_seek = c.seek_generation;
      since_start = 0;
      ghosts = vision::GhostTally();
      ++starts;
      ended = false;
      first = false;
      deadline = Clock::now();
    }
    if (new_tracker) tracker = MakeTracker(kind_, models_, ForImageSize(c.settings.tracker, frame_width, frame_height));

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
    StageTiming detect_timing;
    DetectStage detect(detector.get(), &detect_timing);
    if (!track) track = std::make_unique<TrackStage>(tracker.get(), models_, &track_timing);
    TrackedFrame f = track->Process(detect.Process(std::move(frame)));
    r.detect_ms = detect_timing.total_ms;
    r.track_ms = f.track_ms;
    r.target_id = f.detection.report.target_id;
    r.tracker_restarted = f.tracker_restarted;
    const vision::DetectorReport& report = f.detection.report;
    r.detection_status = report.status;
    r.observation = f.detection.observation;
    r.num_blobs = report.num_blobs;
    r.target_reason = report.target_reason;
    if (report.status == vision::DetectionStatus::kOk || report.status == vision::DetectionStatus::kSeveralBlobs ||
        report.status == vision::DetectionStatus::kTargetMerged) {
      r.blob_box = report.blob_box;
      r.centroid_px = report.centroid_px;
    }
    if (c.settings.detector.target_x_px >= 0.0 && c.settings.detector.target_y_px >= 0.0)
      r.target_point_px = cv::Point2d(c.settings.detector.target_x_px, c.settings.detector.target_y_px);
    r.starts = starts;
    r.estimate = f.estimate;
    r.tracked = r.estimate.started;
    if (r.tracked) {
      r.particles = tracker->Snapshot();
      r.body = BuildBodyDrawList(f.pose, topology_);
    }
    r.true_view = clip_->TrueView(r.frame_index);
    r.frames_since_start = ++since_start;
    ghosts.Add(report, r.frame_index);
    r.ghosts = ghosts;
    if (decoded && !f.detection.image.empty()) {
      r.image = Annotate(f);
      r.frame_size = f.detection.image.size();
      last_image = f.detection.image;  // held, not copied: Annotate draws on a copy
    } else if (!last_image.empty()) {
      // A frame without an image shows the last one, dimmed, as track's
      // overlay does: every result carries its own picture, since the window
      // may only ever take the results between two images.
      r.image = MissingFrameImage(last_image, r.frame_index);
      r.frame_size = last_image.size();
    }
    results_.Put(std::move(r));
    if (on_result_) on_result_();

    if (c.realtime && !c.paused) {
      const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / fps));
      deadline += period;
      if (deadline < Clock::now() - period) deadline = Clock::now();  // fell behind: do not race to catch up
      std::unique_lock lock(mutex_);
      changed_.wait_until(lock, deadline, [&] {
        return stop_ || controls_.seek_generation != applied_seek || controls_.settings_generation != applied_settings ||
               controls_.retarget_generation != applied_retarget;
      });
    }
  }
}

PanelFit FitFrameInPanel(cv::Size frame, cv::Size2d panel) {
  if (frame.width <= 0 || frame.height <= 0 || !(panel.width > 0.0) || !(panel.height > 0.0))
    throw std::invalid_argument("FitFrameInPanel: empty frame or panel");
  PanelFit fit;
  fit.scale = std::min(panel.width / frame.width, panel.height / frame.height);
  fit.drawn_size = cv::Size2d(frame.width * fit.scale, frame.height * fit.scale);
  fit.offset = cv::Point2d(0.5 * (panel.width - fit.drawn_size.width), 0.5 * (panel.height - fit.drawn_size.height));
  return fit;
}

std::optional<cv::Point2d> PanelToFramePx(const PanelFit& fit, cv::Size frame, cv::Point2d panel_point) {
  const cv::Point2d edge = (panel_point - fit.offset) * (1.0 / fit.scale);  // from the frame's outer edge
  if (!(edge.x >= 0.0 && edge.y >= 0.0 && edge.x <= frame.width && edge.y <= frame.height)) return std::nullopt;
  return edge - cv::Point2d(0.5, 0.5);
}

cv::Point2d FrameToPanelPoint(const PanelFit& fit, cv::Point2d frame_px) {
  return fit.offset + (frame_px + cv::Point2d(0.5, 0.5)) * fit.scale;
}

namespace {

// The settings `current` with one field set to `value` (of the field's type) pass Check().
bool Accepts(const OptionField<AppSettings>& field, const AppSettings& current, const OptionValue& value) {
  AppSettings s = current;
  field.set(s, value);
  return s.Check(nullptr);
}

}  // namespace

GuiFieldControl GuiControlOf(const OptionField<AppSettings>& field, const AppSettings& current, int frame_height_px) {
  GuiFieldControl c;
  const OptionGuiRange& range = field.gui;
  if (field.type == OptionType::kBool) {
    if (field.gui_checkbox) c.kind = GuiFieldControl::Kind::kCheckbox;
    return c;
  }
  if (!(range.max > range.min) || (field.type != OptionType::kInt && field.type != OptionType::kDouble)) return c;
  c.min = range.min;
  c.max = range.max;
  c.logarithmic = range.logarithmic;
  if (field.type == OptionType::kDouble) {
    c.kind = GuiFieldControl::Kind::kFloatSlider;
    return c;
  }
  c.kind = GuiFieldControl::Kind::kIntSlider;
  if (!current.Check(nullptr)) return c;  // nothing to measure against
  // Every int of the table's range against Check() (at most a few thousand
  // cheap calls): the slider keeps the run of accepted values, and a single
  // accepted value below a rejected gap becomes the off checkbox.
  const int lo = static_cast<int>(std::ceil(range.min)), hi = static_cast<int>(std::floor(range.max));
  std::vector<int> accepted;
  for (int v = lo; v <= hi; ++v)
    if (Accepts(field, current, OptionValue(v))) accepted.push_back(v);
  if (accepted.empty()) {
    c.kind = GuiFieldControl::Kind::kNone;
    return c;
  }
  size_t first = 0;
  if (accepted.size() >= 2 && accepted[1] > accepted[0] + 1) {
    c.has_off_value = true;
    c.off_value = accepted[0];
    c.off_label = range.off_label.empty() ? "off" : range.off_label;
    first = 1;
  }
  // The slider is the run of consecutive accepted values from `first`; a
  // second gap would need another control (the walk over the ranges in
  // tests/pipeline/gui_worker_test.cc fails on it).
  size_t last = first;
  while (last + 1 < accepted.size() && accepted[last + 1] == accepted[last] + 1) ++last;
  if (last + 1 != accepted.size()) {
    c.kind = GuiFieldControl::Kind::kNone;
    return c;
  }
  c.min = accepted[first];
  c.max = accepted[last];
  if (field.key == "working_height_px" && frame_height_px > 0) {
    // A working height at or above the frame's is the full size: the slider
    // ends at the frame height, or at the value set when that is taller.
    const int value = std::get<int>(field.get(current));
    c.max = std::clamp<double>(std::max(frame_height_px, value), c.min, c.max);
  }
  return c;
}

std::vector<double> GuiControlValues(const GuiFieldControl& control, int samples) {
  std::vector<double> values;
  switch (control.kind) {
    case GuiFieldControl::Kind::kNone:
      break;
    case GuiFieldControl::Kind::kCheckbox:
      values = {0.0, 1.0};
      break;
    case GuiFieldControl::Kind::kIntSlider:
      if (control.has_off_value) values.push_back(control.off_value);
      for (int v = static_cast<int>(control.min); v <= static_cast<int>(control.max); ++v) values.push_back(v);
      break;
    case GuiFieldControl::Kind::kFloatSlider: {
      // ImGui's SliderFloat holds a float between float(min) and float(max).
      const float lo = static_cast<float>(control.min), hi = static_cast<float>(control.max);
      const int n = std::max(samples, 1);
      for (int k = 0; k <= n; ++k) {
        const double t = static_cast<double>(k) / n;
        const float v = control.logarithmic && lo > 0.0f
                            ? static_cast<float>(lo * std::pow(static_cast<double>(hi) / lo, t))
                            : static_cast<float>(lo + t * (static_cast<double>(hi) - lo));
        values.push_back(std::clamp(v, lo, hi));
      }
      break;
    }
  }
  return values;
}

}  // namespace hgpt::pipeline
