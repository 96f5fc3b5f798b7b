#pragma once
// Finishing the track files of a run that died (a crash, SIGKILL, a power
// cut): `hgptrack recover PREFIX` (docs/formats.md: Track output JSON Lines,
// "Streaming and crashes"). The streaming sink (pipeline/sinks.h) leaves the files valid up to
// their last flush except for three things: the BVH frame count is still the
// placeholder, the last line of each file may be cut off mid-write, and the
// JSON document was never made. Recovery keeps the frames every file holds
// complete (the JSON Lines are flushed last, so normally all of theirs),
// cuts each file to that count, sets the BVH count and writes the JSON from
// the JSON Lines.

#include <cstdint>
#include <string>
#include <vector>

#include "pipeline/sinks.h"

namespace hgpt::pipeline {

struct RecoverReport {
  int64_t frames = 0;                // frames kept in every file
  int64_t jsonl_frames = -1;         // complete frames found per file (-1: no file)
  int64_t csv_frames = -1;
  int64_t bvh_frames = -1;
  std::vector<std::string> written;  // the files rewritten or made
};

// Recovers the files of `paths` that exist (the JSON Lines must). Throws
// InputError naming the file and line when a file is damaged other than at
// its end, or is not a track file.
RecoverReport RecoverTrackFiles(const TrackFilePaths& paths);

}  // namespace hgpt::pipeline
