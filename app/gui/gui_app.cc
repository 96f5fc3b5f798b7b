#include "app/gui/gui_app.h"

#include <imgui.h>
#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string_view>
#include <vector>

#include "core/common/atomic_file.h"
#include "core/common/error.h"
#include "pipeline/latent_plot.h"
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
  int latent_motion = -1;        // motion whose latent space is drawn; -1: the estimate's
};

// A slider row that reports true when the user finished an edit.
bool Edited() { return ImGui::IsItemDeactivatedAfterEdit(); }

// The control of one field (pipeline::GuiControlOf: the table's GUI range
// narrowed to what Check() accepts): a checkbox, an int slider (with an off
// checkbox when the field has one valid value below a rejected gap, as the
// working height's 0 = full size), or a float slider; true when an edit
// finished. Fields without a control stay reachable through the settings
// file. Typed values (Ctrl+click) are clamped to the range too.
bool DrawField(const OptionField<AppSettings>& f, AppSettings* s, int frame_height_px) {
  const GuiFieldControl control = GuiControlOf(f, *s, frame_height_px);
  const OptionStorage storage = f.storage(*s);
  const std::string label = f.key;
  const auto tooltip = [&f] {
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", f.help.c_str());
  };
  switch (control.kind) {
    case GuiFieldControl::Kind::kNone:
      return false;
    case GuiFieldControl::Kind::kCheckbox: {
      bool* const* b = std::get_if<bool*>(&storage);
      if (b == nullptr) return false;
      const bool changed = ImGui::Checkbox(label.c_str(), *b);
      tooltip();
      return changed;
    }
    case GuiFieldControl::Kind::kIntSlider: {
      int* const* i = std::get_if<int*>(&storage);
      if (i == nullptr) return false;
      const int lo = static_cast<int>(control.min), hi = static_cast<int>(control.max);
      const ImGuiSliderFlags flags = ImGuiSliderFlags_AlwaysClamp |
                                     (control.logarithmic ? ImGuiSliderFlags_Logarithmic : ImGuiSliderFlags_None);
      bool off = control.has_off_value && **i == control.off_value;
      bool edited = false;
      if (off) {
        int shown = hi;
        ImGui::BeginDisabled();
        ImGui::SliderInt(label.c_str(), &shown, lo, hi, control.off_label.c_str(), flags);
        ImGui::EndDisabled();
      } else {
        ImGui::SliderInt(label.c_str(), *i, lo, hi, "%d", flags);
        tooltip();
        edited = Edited();
      }
      if (control.has_off_value) {
        ImGui::Indent();
        if (ImGui::Checkbox((control.off_label + "##" + label).c_str(), &off)) {
          // Back from the off value: the default when it is on the slider, else its top.
          AppSettings defaults;
          const int fallback = std::get<int>(f.get(defaults));
          **i = off ? control.off_value : (fallback >= lo && fallback <= hi ? fallback : hi);
          edited = true;
        }
        tooltip();
        ImGui::Unindent();
      }
      return edited;
    }
    case GuiFieldControl::Kind::kFloatSlider: {
      double* const* d = std::get_if<double*>(&storage);
      if (d == nullptr) return false;
      const ImGuiSliderFlags flags = ImGuiSliderFlags_AlwaysClamp |
                                     (control.logarithmic ? ImGuiSliderFlags_Logarithmic : ImGuiSliderFlags_None);
      float v = static_cast<float>(**d);
      const double span = control.max - control.min;
      const char* format = span >= 100.0 ? "%.0f" : span >= 10.0 ? "%.1f" : span >= 1.0 ? "%.2f" : "%.3f";
      if (ImGui::SliderFloat(label.c_str(), &v, static_cast<float>(control.min), static_cast<float>(control.max), format,
                             flags))
        **d = v;
      tooltip();
      return Edited();
    }
  }
  return false;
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
  // The clip's own frame numbers (a frame range starts above 0).
  const int min_frame = static_cast<int>(state.first_frame);
  const int max_frame = state.frame_count > 0 ? min_frame + static_cast<int>(state.frame_count - 1) : min_frame + 10000;
  if (last != nullptr && !ImGui::IsAnyItemActive()) cs->seek_frame = static_cast<int>(last->frame_index);
  ImGui::SetNextItemWidth(-70.0f);
  ImGui::SliderInt("##seek", &cs->seek_frame, min_frame, max_frame, "frame %d");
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
    if (detector) {
      ImGui::TextDisabled("changes restart the background model");
      if (!state.background.empty()) {
        ImGui::PushStyleColor(ImGuiCol_Text, ImGui::GetStyle().Colors[ImGuiCol_TextDisabled]);
        ImGui::TextWrapped("%s", state.background.c_str());
        ImGui::PopStyleColor();
      }
      // The target point (docs/detector.md: One person, followed): a click
      // on the video sets it and restarts the detector at that frame.
      const vision::DetectorOptions& d = controls.settings.detector;
      if (d.target_x_px >= 0.0 && d.target_y_px >= 0.0) {
        ImGui::Text("target point (%.0f, %.0f)", d.target_x_px, d.target_y_px);
        ImGui::SameLine();
        if (ImGui::Button("largest blob") && last != nullptr) {
          worker->Retarget(cv::Point2d(-1.0, -1.0), last->frame_index);
          cs->edit.detector.target_x_px = cs->edit.detector.target_y_px = -1.0;
        }
      } else {
        ImGui::Text("target: the largest blob at the start");
      }
      ImGui::TextDisabled("click a person in the video to follow them");
    }
    // Half the panel for the control, half for the key (the longest keys are 27 characters).
    ImGui::PushItemWidth(ImGui::GetContentRegionAvail().x * 0.42f);
    for (const auto& f : SettingsFields().fields) {
      if (f.section != section) continue;
      apply |= DrawField(f, &cs->edit, state.frame_size.height);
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
    ImGui::Text("detector: %s  %.1f ms, %d blobs", vision::DetectionStatusName(last->detection_status), last->detect_ms,
                last->num_blobs);
    if (!last->blob_box.empty())
      ImGui::Text("followed blob at (%.0f, %.0f), %d x %d px", last->centroid_px.x, last->centroid_px.y,
                  last->blob_box.width, last->blob_box.height);
    if (!last->target_reason.empty()) ImGui::TextWrapped("why: %s", last->target_reason.c_str());
    if (last->ghosts.repairs > 0) {
      ImGui::Text("background: %lld ghosts made background", static_cast<long long>(last->ghosts.repairs));
    } else if (last->ghosts.checks > 0) {
      // docs/detector.md: Ghosts. The repair is off: say so, and how to turn it on.
      ImGui::TextColored(ImVec4(1.0f, 0.6f, 0.2f, 1.0f), "background: a ghost since frame %lld",
                         static_cast<long long>(last->ghosts.first_frame));
      ImGui::TextWrapped("someone who stayed in one place has gone; tick repair_ghosts (Detector) to make it "
                         "background");
    }
    if (last->tracked) {
      const PoseEstimate& e = last->estimate;
      ImGui::Text("tracker: %.1f ms, ESS %.1f%s", last->track_ms, e.ess, e.resampled ? " (resampled)" : "");
      ImGui::Text("view %.1f, %.1f deg   S %.0f px/m", e.view.theta_deg, e.view.phi_deg, e.scale_px_per_m);
      if (last->true_view)
        ImGui::Text("true view %.1f, %.1f (off by %.1f deg)", last->true_view->theta_deg, last->true_view->phi_deg,
                    ViewDistanceDeg(e.view, *last->true_view));
      ImGui::Text("log evidence %.2f  nearest training frame %d", e.log_evidence, e.nearest_training_frame);
      if (models.NumMotions() > 1) {
        // The motion posterior (docs/design.md: 4. Tracking, Several motions), with a bar per motion.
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

// The video panel: the frame scaled to fit and centred (FitFrameInPanel),
// the followed blob's box and the target point drawn over it. A click on the
// frame (or `scripted_click_px`, a frame point clicked for the screenshot
// mode) is mapped back to frame pixels and returned.
std::optional<cv::Point2d> DrawVideo(const gui::GlTexture& video, cv::Size frame_size, const GuiFrameResult* last,
                                     const std::optional<cv::Point2d>& scripted_click_px) {
  if (last != nullptr && !last->target_reason.empty())
    ImGui::TextColored(ImVec4(1.0f, 0.9f, 0.0f, 1.0f), "target: %s", last->target_reason.c_str());
  const ImVec2 available = Available();
  if (!video.Valid() || frame_size.area() <= 0 || available.x <= 1.0f || available.y <= 1.0f) return std::nullopt;
  const ImVec2 origin = ImGui::GetCursorScreenPos();
  const PanelFit fit = FitFrameInPanel(frame_size, cv::Size2d(available.x, available.y));
  const auto to_screen = [&](cv::Point2d frame_px) {
    const cv::Point2d p = FrameToPanelPoint(fit, frame_px);
    return ImVec2(origin.x + static_cast<float>(p.x), origin.y + static_cast<float>(p.y));
  };
  ImGui::SetCursorScreenPos(ImVec2(origin.x + static_cast<float>(fit.offset.x), origin.y + static_cast<float>(fit.offset.y)));
  ImGui::Image(video.Id(), ImVec2(static_cast<float>(fit.drawn_size.width), static_cast<float>(fit.drawn_size.height)));
  std::optional<cv::Point2d> panel_click;
  if (ImGui::IsItemClicked(ImGuiMouseButton_Left)) {
    const ImVec2 mouse = ImGui::GetMousePos();
    panel_click = cv::Point2d(mouse.x - origin.x, mouse.y - origin.y);
  }
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("click a person to follow them from this frame on");
  if (scripted_click_px) {
    const ImVec2 at = to_screen(*scripted_click_px);
    panel_click = cv::Point2d(at.x - origin.x, at.y - origin.y);
  }

  ImDrawList* dl = ImGui::GetWindowDrawList();
  if (last != nullptr && !last->blob_box.empty()) {
    // The box covers its pixels: from the edge of the first to the edge of the last.
    const cv::Rect& b = last->blob_box;
    const ImVec2 p0 = to_screen(cv::Point2d(b.x - 0.5, b.y - 0.5));
    const ImVec2 p1 = to_screen(cv::Point2d(b.x + b.width - 0.5, b.y + b.height - 0.5));
    const bool merged = last->detection_status == vision::DetectionStatus::kTargetMerged;
    const ImU32 colour = merged ? IM_COL32(255, 140, 0, 255) : IM_COL32(255, 230, 0, 255);
    dl->AddRect(p0, p1, colour, 0.0f, 0, 2.0f);
    // Left of the box's top, clear of the head's label above it.
    const char* text = merged ? "target (merged)" : "target";
    dl->AddText(ImVec2(p0.x - ImGui::CalcTextSize(text).x - 4.0f, p0.y), colour, text);
  }
  if (last != nullptr && last->target_point_px) {
    const ImVec2 p = to_screen(*last->target_point_px);
    dl->AddCircle(p, 7.0f, IM_COL32(0, 255, 255, 255), 0, 2.0f);
    dl->AddLine(ImVec2(p.x - 10.0f, p.y), ImVec2(p.x + 10.0f, p.y), IM_COL32(0, 255, 255, 255), 1.0f);
    dl->AddLine(ImVec2(p.x, p.y - 10.0f), ImVec2(p.x, p.y + 10.0f), IM_COL32(0, 255, 255, 255), 1.0f);
  }
  if (!panel_click) return std::nullopt;
  return PanelToFramePx(fit, frame_size, *panel_click);
}

}  // namespace

GuiAppResult RunGuiApp(const HierarchicalModelSet& models, GuiWorker* worker, const GuiAppOptions& options) {
  std::optional<std::exception_ptr> gui_error;
  GuiAppResult result;
  {
    gui::GuiWindow window(options.window);
    gui::GlTexture video;
    cv::Size video_frame_size;     // of the frame the texture shows
    uint64_t video_frame_index = 0;
    std::optional<GuiFrameResult> last;
    ControlState cs;
    cs.edit = worker->Controls().settings;
    std::snprintf(cs.settings_path, sizeof(cs.settings_path), "%s", options.settings_path.c_str());
    gui::OrbitView orbit;
    // Every motion's own latent space (docs/design.md: Several motions): its
    // projections, its training sequences.
    const int num_motions = models.NumMotions();
    std::vector<std::array<gui::LatentProjection, 4>> projections;
    std::vector<std::vector<int>> sequence_starts;
    std::vector<std::string> motion_labels;
    for (int m = 0; m < num_motions; ++m) {
      const HierarchicalModelSet& motion = models.MotionModels(m);
      const MatX& latent = motion.full.latent();
      projections.push_back({gui::LatentProjection(latent, gui::LatentAxes::kPca),
                             gui::LatentProjection(latent, gui::LatentAxes::k12),
                             gui::LatentProjection(latent, gui::LatentAxes::k13),
                             gui::LatentProjection(latent, gui::LatentAxes::k23)});
      sequence_starts.push_back(motion.SequenceStarts());
      motion_labels.push_back(motion.motion_label.empty() ? "motion " + std::to_string(m) : motion.motion_label);
    }
    std::vector<ViewAngles> model_views;
    const ViewGrid grid = models.grid();
    for (int k = 0; k < grid.Size() && k < static_cast<int>(models.views.size()); ++k)
      if (!models.views[k].gpdm.empty()) model_views.push_back(grid.View(k));
    const bool screenshot = options.screenshot_frames >= 0;
    int frames_after_done = 0;
    // Screenshot mode's click: made once the first frames are done; the
    // screenshot then waits for the frames of the restart it causes.
    bool clicked = false;
    uint64_t starts_at_click = 0;

    try {
      while (!window.ShouldClose()) {
        // Wait for input or a new result (the worker wakes us); keep
        // animating while the orbit turns.
        window.BeginFrame(screenshot ? 0.01 : (cs.auto_orbit ? 1.0 / 60.0 : 0.25));
        if (std::optional<GuiFrameResult> r = worker->results().Take()) {
          if (!r->image.empty()) {
            video.Upload(r->image);
            video_frame_size = r->frame_size.area() > 0 ? r->frame_size : r->image.size();
            video_frame_index = r->frame_index;
          }
          last = std::move(r);
        }
        const GuiWorkerState state = worker->State();
        if (worker->Failed()) window.RequestClose();
        const bool reached = last && static_cast<int64_t>(last->frames_since_start) >= options.screenshot_frames;
        std::optional<cv::Point2d> scripted_click;
        if (screenshot && options.screenshot_click_px && !clicked && reached && state.running) {
          scripted_click = options.screenshot_click_px;
          clicked = true;
          starts_at_click = last->starts;
        }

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
          const GuiFrameResult* shown = last && last->frame_index == video_frame_index ? &*last : nullptr;
          const std::optional<cv::Point2d> click = DrawVideo(video, video_frame_size, shown, scripted_click);
          if (click) {
            // docs/detector.md: One person, followed: the blob nearest the
            // click is the target from the frame shown on.
            worker->Retarget(*click, video_frame_index);
            cs.edit.detector.target_x_px = click->x;
            cs.edit.detector.target_y_px = click->y;
            result.clicked_px = click;
          } else if (scripted_click) {
            throw OptionsError("--click " + FormatNumber(scripted_click->x) + " " + FormatNumber(scripted_click->y) +
                               " is outside the frame (" + std::to_string(video_frame_size.width) + "x" +
                               std::to_string(video_frame_size.height) + ")");
          }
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

        // The latent space of one motion with only its particles: each
        // particle's x_all is in its own motion's latent space.
        const bool tracked = last && last->tracked;
        const int estimate_motion = tracked ? std::clamp(last->estimate.motion, 0, num_motions - 1) : 0;
        const int shown_motion = cs.latent_motion >= 0 && cs.latent_motion < num_motions ? cs.latent_motion : estimate_motion;
        PlaceWindow(controls_w, top_h, std::floor(rest_w * 0.5f), display.y - top_h);
        const std::string latent_title = num_motions > 1 ? "Latent space of " + motion_labels[shown_motion] + " (full body)"
                                                         : std::string("Latent space (full body)");
        ImGui::Begin((latent_title + ": training path, particles, estimate###latent").c_str(), nullptr, kPanelFlags);
        const char* axes[] = {"PCA", "x1-x2", "x1-x3", "x2-x3"};
        ImGui::SetNextItemWidth(100.0f);
        ImGui::Combo("projection", &cs.latent_axes, axes, 4);
        if (num_motions > 1) {
          ImGui::SameLine();
          const std::string current =
              cs.latent_motion < 0 ? "estimate's (" + motion_labels[shown_motion] + ")" : motion_labels[shown_motion];
          ImGui::SetNextItemWidth(140.0f);
          if (ImGui::BeginCombo("motion", current.c_str())) {
            if (ImGui::Selectable("the estimate's", cs.latent_motion < 0)) cs.latent_motion = -1;
            for (int m = 0; m < num_motions; ++m)
              if (ImGui::Selectable(motion_labels[m].c_str(), cs.latent_motion == m)) cs.latent_motion = m;
            ImGui::EndCombo();
          }
        }
        const HierarchicalModelSet& motion = models.MotionModels(shown_motion);
        gui::LatentPlotInput latent;
        latent.training_latent = &motion.full.latent();
        latent.sequence_starts = sequence_starts[shown_motion];
        MotionParticles particles;
        if (tracked) {
          particles = ParticlesOfMotion(last->particles, shown_motion);
          latent.particles = &particles.x_all;
          if (!particles.weight.empty()) latent.weights = &particles.weight;
          if (shown_motion == estimate_motion) {
            // The estimate and its nearest training frame are in the estimate's motion.
            latent.estimate = last->estimate.x_all;
            if (last->estimate.nearest_training_frame >= 0 && last->estimate.nearest_training_frame < motion.NumFrames())
              latent.nearest_training = motion.full.TrainingLatent(last->estimate.nearest_training_frame);
          }
          if (num_motions > 1)
            ImGui::Text("%d particles in %s; %d in other motions (weight %.0f %%)%s",
                        static_cast<int>(particles.x_all.size()), motion_labels[shown_motion].c_str(), particles.num_other,
                        100.0 * particles.other_weight, shown_motion == estimate_motion ? "" : "; the estimate is not in it");
        }
        gui::DrawLatentPlot(projections[shown_motion][cs.latent_axes], latent, Available());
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

        const bool click_done = !options.screenshot_click_px || (clicked && last && last->starts > starts_at_click);
        const bool done = screenshot && ((reached && click_done) || state.end_of_stream || !state.running);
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
    if (last) {
      result.have_frame = true;
      result.frame_index = last->frame_index;
      result.target_reason = last->target_reason;
      result.target_point_px = last->target_point_px;
      if (!last->blob_box.empty()) result.centroid_px = last->centroid_px;
    }
  }
  worker->Stop();  // rethrows the worker's error
  if (gui_error) std::rethrow_exception(*gui_error);
  return result;
}

}  // namespace hgpt::app
