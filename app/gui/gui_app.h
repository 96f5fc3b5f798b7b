#pragma once
// The window of `hgptrack gui`: the loop of Dear ImGui's
// example_glfw_opengl3 on the main thread, drawing the latest GuiWorker
// result (video with detections and reprojected skeleton, 3-D skeleton,
// latent space, view sphere) and the live controls.

#include <opencv2/core.hpp>

#include <cstdint>
#include <optional>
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
  // Screenshot mode: once screenshot_frames frames were processed, click the
  // video panel where this frame pixel is drawn (the handler of a user's
  // click, from the panel position on), then process screenshot_frames more
  // frames from the clicked one before saving.
  std::optional<cv::Point2d> screenshot_click_px;
};

// What the window last showed, for the caller's summary line.
struct GuiAppResult {
  bool have_frame = false;              // a frame was processed
  uint64_t frame_index = 0;             // the last one
  std::string target_reason;            // its detector report's reason for the target
  std::optional<cv::Point2d> target_point_px;  // the target point it ran with
  std::optional<cv::Point2d> centroid_px;  // the followed blob's centroid; none without a followed blob
  std::optional<cv::Point2d> clicked_px;  // where the last click on the video chose the target, frame pixels
};

// Runs the window until it is closed (or the screenshot is written), with
// `worker` already started; stops the worker before returning and rethrows
// its error. Throws InputError when the screenshot cannot be written and
// OptionsError when screenshot_click_px is outside the frame.
GuiAppResult RunGuiApp(const HierarchicalModelSet& models, pipeline::GuiWorker* worker, const GuiAppOptions& options);

}  // namespace hgpt::app
