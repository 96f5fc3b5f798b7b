// libFuzzer target for the OpenPose BODY_25 reader (vision/io/openpose_io.h):
// a frame file, then its people chosen and mapped as a folder's would be; or
// (first byte odd) a file name's frame number. Only InputError may escape.
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/common/error.h"
#include "vision/io/openpose_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const std::string text(reinterpret_cast<const char*>(data) + 1, size - 1);
  try {
    if (data[0] & 1) {
      hgpt::vision::OpenPoseFrameNumber(text, "fuzz");
      return 0;
    }
    const auto people = hgpt::vision::ParseOpenPoseFrame(text, "fuzz_000000000000_keypoints.json");
    hgpt::vision::ForeignPointsOptions options;
    options.correct = (data[0] & 2) != 0;
    hgpt::vision::MapOpenPoseFrames({{0, people}, {1, people}}, options);
  } catch (const hgpt::InputError&) {
  }
  return 0;
}
