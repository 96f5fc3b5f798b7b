#pragma once
// Loading motion-capture trials named on the command line.

#include <string>
#include <vector>

#include "core/tracking/model_set.h"

namespace hgpt::pipeline {

// Reads the AMC files against one ASF skeleton (or, with no ASF, BVH files).
// Each trial is named after its file. Throws InputError. AMCs of another
// CMU subject (OtherSubjectNote) add a note to *notes when given: one for all
// the trials of a subject that were read alike, naming them.
std::vector<TrainingTrial> LoadTrials(const std::string& asf, const std::vector<std::string>& motions,
                                      std::vector<std::string>* notes = nullptr);

// An AMC named in CMU's way after another subject than the ASF ("07_02.amc"
// against "35.asf") is read against that ASF: its joint angles drive the
// ASF's bones (docs/design.md: Subjects). When the subject's own ASF lies
// beside the AMC ("07.asf"), the two must agree on joints and axes
// (SameJointsAndAxes), else InputError naming both files and the joint.
// Returns a note for the log saying what was done; "" for a trial of the
// ASF's own subject or a name that is not CMU's SS_TT.
std::string OtherSubjectNote(const std::string& asf, const Skeleton& skeleton, const std::string& amc);

// The user's ASF or BVH (by its extension) gives the bone lengths of every
// motion's output skeleton; the joints, axes and angles stay the model's
// (WithBoneLengthsOf; docs/design.md: Several motions, "Errors that compare
// across subjects"). `track`, `gui` --skeleton. Throws InputError.
void UseBoneLengthsOf(const std::string& path, HierarchicalModelSet* models);
// The same for a body already read; `source` names it in errors.
void UseBoneLengthsOf(const Skeleton& body, const std::string& source, HierarchicalModelSet* models);

// A file under a data folder (empty: DefaultDataDir()), e.g.
// DataFile(data, "mocap/cmu/35.asf"). `data_dir` may list several folders
// separated by ':' ("../shared/data:assets"), searched in order, so that
// trials of the development set and of assets/ can be read in one run
// (docs/formats.md: Data folders). Throws InputError naming every path looked
// at when none exists, and for an empty entry in the list.
std::string DataFile(const std::string& data_dir, const std::string& relative);

// The folder the commands read their CMU files from by default: the
// repository's assets/ (assets/README.md), looked for beside the executable's
// install prefix (<prefix>/share/hgptrack/assets) and then in the source tree
// it was built from; never the current folder. Throws InputError naming the
// places looked at when neither holds assets/mocap/cmu/35.asf.
std::string DefaultDataDir();

}  // namespace hgpt::pipeline
