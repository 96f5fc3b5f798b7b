#pragma once
// The field table of DetectorOptions (core/common/option_table.h): the
// "detector" section of the settings file, the --detector-* flags and the
// GUI's ranges.

#include "core/common/option_table.h"
#include "vision/silhouette_detector.h"

namespace hgpt::vision {

// The table, built once; the order is the settings file's.
const OptionTable<DetectorOptions>& DetectorFields();

}  // namespace hgpt::vision
