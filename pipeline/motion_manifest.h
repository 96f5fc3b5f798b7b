#pragma once
// Which trials train which motion of a model set (docs/formats.md: Motion
// manifest): `train --motion LABEL=TRIAL,TRIAL,...` on the command line, or
// the same in a small JSON file (`train --manifest FILE`).

#include <string>
#include <vector>

#include "core/tracking/model_set.h"

namespace hgpt::pipeline {

// One motion's trials as given: a label and trial names or paths.
struct MotionSpec {
  std::string label;
  std::vector<std::string> trials;
};

// A whole manifest: the skeleton (may be empty: BVH trials) and the motions.
struct MotionManifest {
  std::string asf;
  std::vector<MotionSpec> motions;
};

// Parses "LABEL=TRIAL,TRIAL,..." (the value of one --motion). Throws
// InputError naming `where` for an empty label, an empty trial list or an
// empty item. A value without '=' is not a labelled group: returns false.
bool ParseMotionSpec(const std::string& value, const std::string& where, MotionSpec* spec);

// Reads a manifest (JSON, format "hgptrack-motions" version 1) from text;
// `source` names it in errors (with the line). Relative paths stay as
// written; ResolveManifestPaths makes them relative to the file's folder.
MotionManifest ParseMotionManifest(const std::string& text, const std::string& source);

// ParseMotionManifest on a file, with its relative paths (asf and trials
// that are paths) made relative to the file's folder.
MotionManifest ReadMotionManifest(const std::string& path);

// The trial file a manifest item names: the item itself when it is an
// existing file, else "<asf folder>/<item>.amc" with an ASF (or
// "<item>.bvh" beside the manifest without one). Throws InputError naming
// the item and the places looked at when none exists.
std::string ResolveTrialFile(const std::string& item, const std::string& asf);

// Loads every motion's trials (LoadTrials) into groups for TrainMotionSet;
// labels must be distinct and groups non-empty (InputError naming `source`).
// Notes about trials of other subjects (OtherSubjectNote) go to *notes.
std::vector<MotionGroup> LoadMotionGroups(const MotionManifest& manifest, const std::string& source,
                                          std::vector<std::string>* notes = nullptr);

}  // namespace hgpt::pipeline
