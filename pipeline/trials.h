#pragma once
// Loading motion-capture trials named on the command line.

#include <string>
#include <vector>

#include "core/tracking/model_set.h"

namespace hgpt::pipeline {

// Reads the AMC files against one ASF skeleton (or, with no ASF, BVH files).
// Each trial is named after its file. Throws InputError.
std::vector<TrainingTrial> LoadTrials(const std::string& asf, const std::vector<std::string>& motions);

// A file under the shared data folder, e.g. DataFile(data, "mocap/cmu/35.asf");
// throws InputError naming the path when it does not exist.
std::string DataFile(const std::string& data_dir, const std::string& relative);

}  // namespace hgpt::pipeline
