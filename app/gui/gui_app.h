#pragma once
// The window of `hgptrack gui`: the loop of Dear ImGui's
// example_glfw_opengl3 on the main thread, drawing the latest GuiWorker
// result (video with detections and reprojected skeleton, 3-D skeleton,
// latent space, view sphere) and the live controls.

#include <cstdint>
#include <string>

#include "pipeline/gui_worker.h"
#include "render/gui/gui_window.h"

namespace hgpt::app {

struct GuiAppOptions {
  gui::GuiWindowOptions window;            // size and title
  std::string settings_path = "hgptrack-settings.json";  // file of the Save / Load buttons
  std::string clip_name;                   // shown in the title bar of the video panel
  // Screenshot mode: once the worker has processed screenshot_frames frames
  // (or the clip ended), draw, save the framebuffer to screenshot_path (PNG)
  // and return. Negative: interactive until the window is closed.
  int64_t screenshot_frames = -1;
  std::string screenshot_path;
};

// Runs the window until it is closed (or the screenshot is written), with
// `worker` already started; stops the worker before returning and rethrows
// its error. Throws InputError when the screenshot cannot be written.
void RunGuiApp(const HierarchicalModelSet& models, pipeline::GuiWorker* worker, const GuiAppOptions& options);

}  // namespace hgpt::app
