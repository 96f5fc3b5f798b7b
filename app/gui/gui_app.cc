#include "app/gui/gui_app.h"

#include <imgui.h>
#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <cstdio>
#include <optional>
#include <string_view>
#include <vector>

#include "core/common/atomic_file.h"
#include "core/common/error.h"
#include "pipeline/output_files.h"
#include "pipeline/settings_io.h"
#include "render/gui/gl_texture.h"
#include "render/gui/panels.h"

namespace hgpt::app {

using namespace hgpt::pipeline;

namespace {

constexpr ImGuiWindowFlags kPanelFlags =
    ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse | ImGuiWindowFlags_NoSavedSettings;

void PlaceWindow(float x, float y, float w, float h) {
  ImGui::SetNextWindowPos(ImVec2(x, y), ImGuiCond_Always);
  ImGui::SetNextWindowSize(ImVec2(w, h), ImGuiCond_Always);
}

ImVec2 Available() { return ImGui::GetContentRegionAvail(); }

// What the controls edit on the main thread before it goes to the worker.
struct ControlState {
  AppSettings edit;
  std::string error;             // Check() message of the edited settings
  std::string message;           // result of the last Save / Load
  char settings_path[512] = {};
  int seek_frame = 0;
  bool auto_orbit = true;
  int latent_axes = 0;
};

// A slider row that reports true when the user finished an edit.
bool Edited() { return ImGui::IsItemDeactivatedAfterEdit(); }

// The control of one field: a checkbox, or an int or float slider over the
// table's GUI range; true when an edit finished. Fields without a range have
// no control (they stay reachable through the settings file).
bool DrawField(const OptionField<AppSettings>& f, AppSettings* s) {
  const OptionStorage storage = f.storage(*s);
  const std::string label = f.key;
  if (bool* const* b = std::get_if<bool*>(&storage)) {
    if (!f.gui_checkbox) return false;
    const bool changed = ImGui::Checkbox(label.c_str(), *b);
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", f.help.c_str());
    return changed;
  }
  if (!(f.gui.max > f.gui.min)) return false;
  const ImGuiSliderFlags flags = f.gui.logarithmic ? ImGuiSliderFlags_Logarithmic : ImGuiSliderFlags_None;
  if (int* const* i = std::get_if<int*>(&storage)) {
    ImGui::SliderInt(label.c_str(), *i, static_cast<int>(f.gui.min), static_cast<int>(f.gui.max), "%d", flags);
  } else if (double* const* d = std::get_if<double*>(&storage)) {
    float v = static_cast<float>(**d);
    const double span = f.gui.max - f.gui.min;
    const char* format = span >= 100.0 ? "%.0f" : span >= 10.0 ? "%.1f" : span >= 1.0 ? "%.2f" : "%.3f";
    if (ImGui::SliderFloat(label.c_str(), &v, static_cast<float>(f.gui.min), static_cast<float>(f.gui.max), format,
                           flags))
      **d = v;
  } else {
    return false;
  }
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", f.help.c_str());
  return Edited();
}

// The controls panel; returns true when the edited settings should be applied.
bool DrawControls(const HierarchicalModelSet& models, GuiWorker* worker, const GuiWorkerState& state,
                  const GuiFrameResult* last, ControlState* cs) {
  bool apply = false;
  GuiControls controls = worker->Controls();
  ImGui::TextWrapped("%s", state.status.c_str());
  ImGui::Separator();

  if (ImGui::Button(controls.paused ? "Play" : "Pause"))
    worker->EditControls([](GuiControls* c) { c->paused = !c->paused; });
  ImGui::SameLine();
  if (ImGui::Button("Step")) worker->EditControls([](GuiControls* c) {
      c->paused = true;
      ++c->step_count;
    });
  ImGui::SameLine();
  bool realtime = controls.realtime;
  if (ImGui::Checkbox("real time", &realtime)) worker->EditControls([realtime](GuiControls* c) { c->realtime = realtime; });
  const int max_frame = state.frame_count > 0 ? static_cast<int>(state.frame_count - 1) : 10000;
  if (last != nullptr && !ImGui::IsAnyItemActive()) cs->seek_frame = static_cast<int>(last->frame_index);
  ImGui::SetNextItemWidth(-70.0f);
  ImGui::SliderInt("##seek", &cs->seek_frame, 0, max_frame, "frame %d");
  const bool seek_released = Edited();
  ImGui::SameLine();
  if (ImGui::Button("Seek") || seek_released) {
    const int64_t frame = cs->seek_frame;
    worker->EditControls([frame](GuiControls* c) {
      c->seek_frame = frame;
      ++c->seek_generation;
    });
  }

  // One control per settings field that the field tables give a GUI range
  // (core/common/option_table.h), under a header per section.
  const char* headers[][2] = {{"tracker", "Tracker"}, {"view_prior", "View prior"}, {"detector", "Detector"}};
  for (const auto& [section, header] : headers) {
    const bool detector = std::string(section) == "detector";
    if (!ImGui::CollapsingHeader(header, detector ? 0 : ImGuiTreeNodeFlags_DefaultOpen)) continue;
    if (detector) ImGui::TextDisabled("changes restart the background model");
    // Half the panel for the control, half for the key (the longest keys are 27 characters).
    ImGui::PushItemWidth(ImGui::GetContentRegionAvail().x * 0.42f);
    for (const auto& f : SettingsFields().fields) {
      if (f.section != section) continue;
      apply |= DrawField(f, &cs->edit);
    }
    ImGui::PopItemWidth();
  }
  if (ImGui::CollapsingHeader("Settings file", ImGuiTreeNodeFlags_DefaultOpen)) {
    ImGui::SetNextItemWidth(-1.0f);
    ImGui::InputText("##path", cs->settings_path, sizeof(cs->settings_path));
    if (ImGui::Button("Save")) {
      try {
        SaveSettings(cs->edit, cs->settings_path);
        cs->message = std::string("saved ") + cs->settings_path;
      } catch (const std::exception& e) {
        cs->message = e.what();
      }
    }
    ImGui::SameLine();
    if (ImGui::Button("Load")) {
      try {
        cs->edit = LoadSettings(cs->settings_path, cs->edit);
        cs->message = std::string("loaded ") + cs->settings_path;
        apply = true;
      } catch (const std::exception& e) {
        cs->message = e.what();
      }
    }
    if (!cs->message.empty()) ImGui::TextWrapped("%s", cs->message.c_str());
  }
  std::string error;
  cs->error.clear();
  if (!cs->edit.tracker.Check(&error) || !cs->edit.detector.Check(&error)) cs->error = error;
  if (!cs->error.empty()) {
    ImGui::TextColored(ImVec4(1.0f, 0.4f, 0.4f, 1.0f), "%s", cs->error.c_str());
    apply = false;
  }

  if (last != nullptr && ImGui::CollapsingHeader("This frame", ImGuiTreeNodeFlags_DefaultOpen)) {
    ImGui::Text("frame %llu  (%d of %d points)", static_cast<unsigned long long>(last->frame_index),
                last->observation.NumVisibleExtremities(), kNumExtremities);
    ImGui::Text("detector: %s  %.1f ms", vision::DetectionStatusName(last->detection_status), last->detect_ms);
    if (last->tracked) {
      const PoseEstimate& e = last->estimate;
      ImGui::Text("tracker: %.1f ms, ESS %.1f%s", last->track_ms, e.ess, e.resampled ? " (resampled)" : "");
      ImGui::Text("view %.1f, %.1f deg   S %.0f px/m", e.view.theta_deg, e.view.phi_deg, e.scale_px_per_m);
      if (last->true_view)
        ImGui::Text("true view %.1f, %.1f (off by %.1f deg)", last->true_view->theta_deg, last->true_view->phi_deg,
                    ViewDistanceDeg(e.view, *last->true_view));
      ImGui::Text("log evidence %.2f  nearest training frame %d", e.log_evidence, e.nearest_training_frame);
      if (models.NumMotions() > 1) {
        // The motion posterior (docs/method.md: 4. Tracking, Several motions), with a bar per motion.
        ImGui::Text("motion: %s", models.MotionModels(e.motion).motion_label.c_str());
        for (int m = 0; m < models.NumMotions(); ++m) {
          const double p = m < static_cast<int>(e.motion_posterior.size()) ? e.motion_posterior[m] : 0.0;
          ImGui::ProgressBar(static_cast<float>(p), ImVec2(160.0f, 0.0f), models.MotionModels(m).motion_label.c_str());
        }
      }
    } else {
      ImGui::TextDisabled("tracker waits for two visible extremities");
    }
  }
  return apply;
}

}  // namespace

void RunGuiApp(const HierarchicalModelSet& models, GuiWorker* worker, const GuiAppOptions& options) {
  std::optional<std::exception_ptr> gui_error;
  {
    gui::GuiWindow window(options.window);
    gui::GlTexture video;
    std::optional<GuiFrameResult> last;
    ControlState cs;
    cs.edit = worker->Controls().settings;
    std::snprintf(cs.settings_path, sizeof(cs.settings_path), "%s", options.settings_path.c_str());
    gui::OrbitView orbit;
    const gui::LatentProjection projections[] = {
        gui::LatentProjection(models.full.latent(), gui::LatentAxes::kPca),
        gui::LatentProjection(models.full.latent(), gui::LatentAxes::k12),
        gui::LatentProjection(models.full.latent(), gui::LatentAxes::k13),
        gui::LatentProjection(models.full.latent(), gui::LatentAxes::k23)};
    std::vector<ViewAngles> model_views;
    const ViewGrid grid = models.grid();
    for (int k = 0; k < grid.Size() && k < static_cast<int>(models.views.size()); ++k)
      if (!models.views[k].gpdm.empty()) model_views.push_back(grid.View(k));
    const std::vector<int> sequence_starts = models.SequenceStarts();
    const bool screenshot = options.screenshot_frames >= 0;
    int frames_after_done = 0;

    try {
      while (!window.ShouldClose()) {
        // Wait for input or a new result (the worker wakes us); keep
        // animating while the orbit turns.
        window.BeginFrame(screenshot ? 0.01 : (cs.auto_orbit ? 1.0 / 60.0 : 0.25));
        if (std::optional<GuiFrameResult> r = worker->results().Take()) {
          if (!r->image.empty()) video.Upload(r->image);
          last = std::move(r);
        }
        const GuiWorkerState state = worker->State();
        if (worker->Failed()) window.RequestClose();

        const ImVec2 display = ImGui::GetIO().DisplaySize;
        const float controls_w = 360.0f;
        const float rest_w = std::max(display.x - controls_w, 200.0f);
        const float top_h = std::floor(display.y * 0.58f);
        const float video_w = std::floor(rest_w * 0.56f);

        PlaceWindow(0, 0, controls_w, display.y);
        ImGui::Begin("Controls", nullptr, kPanelFlags);
        if (DrawControls(models, worker, state, last ? &*last : nullptr, &cs)) {
          const AppSettings applied = cs.edit;
          worker->EditControls([&applied](GuiControls* c) {
            c->settings = applied;
            ++c->settings_generation;
          });
        }
        ImGui::End();

        PlaceWindow(controls_w, 0, video_w, top_h);
        ImGui::Begin(("Video: " + options.clip_name + "###video").c_str(), nullptr, kPanelFlags);
        if (video.Valid()) {
          gui::ImageFit(video, Available());
        } else {
          ImGui::TextDisabled("waiting for the first frame ...");
        }
        ImGui::End();

        PlaceWindow(controls_w + video_w, 0, rest_w - video_w, top_h);
        ImGui::Begin("3-D skeleton (drag to orbit, wheel to zoom)", nullptr, kPanelFlags);
        ImGui::Checkbox("auto orbit", &cs.auto_orbit);
        if (cs.auto_orbit && !screenshot) orbit.azimuth_deg = WrapDeg360(orbit.azimuth_deg + 20.0 * ImGui::GetIO().DeltaTime);
        if (last && last->tracked) {
          gui::DrawBodyOrbit(last->body, &orbit, Available(), true);
        } else {
          ImGui::TextDisabled("no estimate yet");
        }
        ImGui::End();

        PlaceWindow(controls_w, top_h, std::floor(rest_w * 0.5f), display.y - top_h);
        ImGui::Begin("Latent space (full body): training path, particles, estimate", nullptr, kPanelFlags);
        const char* axes[] = {"PCA", "x1-x2", "x1-x3", "x2-x3"};
        ImGui::SetNextItemWidth(100.0f);
        ImGui::Combo("projection", &cs.latent_axes, axes, 4);
        gui::LatentPlotInput latent;
        latent.training_latent = &models.full.latent();
        latent.sequence_starts = sequence_starts;
        if (last && last->tracked) {
          latent.particles = &last->particles.x_all;
          latent.weights = &last->particles.weight;
          latent.estimate = last->estimate.x_all;
          if (last->estimate.nearest_training_frame >= 0 && last->estimate.nearest_training_frame < models.NumFrames())
            latent.nearest_training = models.full.TrainingLatent(last->estimate.nearest_training_frame);
        }
        gui::DrawLatentPlot(projections[cs.latent_axes], latent, Available());
        ImGui::End();

        PlaceWindow(controls_w + std::floor(rest_w * 0.5f), top_h, rest_w - std::floor(rest_w * 0.5f), display.y - top_h);
        ImGui::Begin("View sphere: theta (x) / phi (y) of the particles", nullptr, kPanelFlags);
        ImGui::TextDisabled("grey: views with models  orange: particles  red: estimate  cyan: view modes  green: truth");
        gui::ViewMapInput views;
        views.model_views = &model_views;
        if (last && last->tracked) {
          views.particles = &last->particles.view;
          views.weights = &last->particles.weight;
          views.estimate = last->estimate.view;
          views.modes = &last->estimate.view_modes;
        }
        if (last) views.truth = last->true_view;
        gui::DrawViewMap(views, Available());
        ImGui::End();

        const bool done = screenshot && ((last && static_cast<int64_t>(last->frames_since_start) >= options.screenshot_frames) ||
                                         state.end_of_stream || !state.running);
        // Two more frames after the last result so every window has its final size.
        if (done && ++frames_after_done >= 3) {
          cv::Mat shot;
          window.EndFrame(&shot);
          MakeParentDirectories(options.screenshot_path);
          // Encoded in memory, then written atomically (core/common/atomic_file.h).
          std::vector<uchar> png;
          if (!cv::imencode(".png", shot, png)) throw InputError(options.screenshot_path, "cannot encode the PNG");
          WriteFileAtomically(options.screenshot_path,
                              std::string_view(reinterpret_cast<const char*>(png.data()), png.size()));
          break;
        }
        window.EndFrame();
      }
    } catch (...) {
      gui_error = std::current_exception();
    }
  }
  worker->Stop();  // rethrows the worker's error
  if (gui_error) std::rethrow_exception(*gui_error);
}

}  // namespace hgpt::app
