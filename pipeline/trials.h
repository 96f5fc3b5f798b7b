#pragma once
// Loading motion-capture trials named on the command line.

#include <string>
#include <vector>

#include "core/tracking/model_set.h"

namespace hgpt::pipeline {

// Reads the AMC files against one ASF skeleton (or, with no ASF, BVH files).
// Each trial is named after its file. Throws InputError.
std::vector<TrainingTrial> LoadTrials(const std::string& asf, const std::vector<std::string>& motions);

// The user's ASF or BVH (by its extension) gives the bone lengths of every
// motion's output skeleton; the joints, axes and angles stay the model's
// (WithBoneLengthsOf; docs/design.md: Several motions, "Errors that compare
// across subjects"). `track`, `gui` --skeleton. Throws InputError.
void UseBoneLengthsOf(const std::string& path, HierarchicalModelSet* models);

// A file under a data folder (empty: DefaultDataDir()), e.g.
// DataFile(data, "mocap/cmu/35.asf"); throws InputError naming the path when
// it does not exist.
std::string DataFile(const std::string& data_dir, const std::string& relative);

// The folder the commands read their CMU files from by default: the
// repository's assets/ (assets/README.md), looked for beside the executable's
// install prefix (<prefix>/share/hgptrack/assets) and then in the source tree
// it was built from; never the current folder. Throws InputError naming the
// places looked at when neither holds assets/mocap/cmu/35.asf.
std::string DefaultDataDir();

}  // namespace hgpt::pipeline
