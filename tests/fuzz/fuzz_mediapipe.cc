// libFuzzer target for the MediaPipe Pose reader (vision/io/mediapipe_io.h):
// the JSON (first byte odd) or CSV layouts, then the mapping to our points.
// Only InputError may escape.
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/common/error.h"
#include "vision/io/mediapipe_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const std::string text(reinterpret_cast<const char*>(data) + 1, size - 1);
  try {
    hgpt::vision::LooksLikeMediaPipe(text);
    const auto frames = (data[0] & 1) ? hgpt::vision::ParseMediaPipeJson(text, "fuzz.json")
                                      : hgpt::vision::ParseMediaPipeCsv(text, "fuzz.csv");
    hgpt::vision::ForeignPointsOptions options;
    options.image_width = 640;
    options.image_height = 480;
    options.correct = (data[0] & 2) != 0;
    hgpt::vision::MapMediaPipeFrames(frames, options, "fuzz");
  } catch (const hgpt::InputError&) {
  }
  return 0;
}
