#pragma once
// TEMPORARY SHIM until the vision-detector branch lands.
#include "vision/detector.h"
namespace hgpt::vision {
using SilhouetteDetector = ExtremityDetector;
}
