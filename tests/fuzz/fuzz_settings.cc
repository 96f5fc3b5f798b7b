// libFuzzer target for the settings reader (`track --settings`, the GUI's
// Load): only InputError may escape; anything else is a bug.
#include <cstddef>
#include <cstdint>
#include <string>

#include "pipeline/settings_io.h"
#include "core/common/error.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    hgpt::pipeline::ParseSettingsJson(text, "fuzz.json");
  } catch (const hgpt::InputError&) {
  }
  return 0;
}
