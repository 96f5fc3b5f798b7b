#pragma once
// The silhouette detector under the name the pipeline uses for it: the
// background-subtraction and star-skeleton detector of vision/detector.h.
#include "vision/detector.h"

namespace hgpt::vision {

using SilhouetteDetector = ExtremityDetector;

}  // namespace hgpt::vision
