// libFuzzer target for the hand-marks reader (docs/formats.md: Marks JSON):
// only InputError may escape; anything else is a bug.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "core/common/error.h"
#include "vision/io/marks_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  hgpt::VideoMarks marks;
  try {
    marks = hgpt::vision::ParseMarksJson(text, "fuzz.json");
  } catch (const hgpt::InputError&) {
    return 0;
  }
  // What was read must write and read back to the same frames.
  const hgpt::VideoMarks again = hgpt::vision::ParseMarksJson(hgpt::vision::FormatMarksJson(marks), "again.json");
  if (again.frames.size() != marks.frames.size()) __builtin_trap();
  return 0;
}
