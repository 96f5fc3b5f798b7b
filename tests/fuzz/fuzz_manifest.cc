// libFuzzer target for the motion manifest reader (`train --manifest`,
// docs/formats.md: Motion manifest) and the --motion LABEL=TRIALS parser:
// only InputError may escape; anything else is a bug.
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/common/error.h"
#include "pipeline/motion_manifest.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    hgpt::pipeline::ParseMotionManifest(text, "fuzz.json");
  } catch (const hgpt::InputError&) {
  }
  try {
    hgpt::pipeline::MotionSpec spec;
    hgpt::pipeline::ParseMotionSpec(text, "--motion", &spec);
  } catch (const hgpt::InputError&) {
  }
  return 0;
}
