#pragma once
// `track --save-points FILE`: every frame's detections (the six points with
// their visibility and confidence) written as the run goes, in our points
// schema (docs/formats.md: Points JSON, Points CSV), so a user can correct
// them by hand and run `track --points FILE` again.

#include <cstdio>
#include <memory>
#include <string>

#include "pipeline/sinks.h"

namespace hgpt::pipeline {

class PointsFileSink : public FrameSink {
 public:
  // Opens `path` (.json or .csv, any case; folders made first) and writes the
  // header with the rate and image size (0 when unknown). Throws InputError
  // naming the file for another extension or a file that cannot be made.
  PointsFileSink(std::string path, double fps, int image_width, int image_height);
  ~PointsFileSink() override;
  // Appends the frame's detection (and flushes, so an interrupted run keeps it).
  void Write(const TrackedFrame& frame) override;
  // Closes the JSON's frame list and the file. Throws InputError on a write error.
  void Close() override;

 private:
  void Put(const std::string& text);
  std::string path_;
  bool json_ = true;
  bool first_frame_ = true;
  std::FILE* file_ = nullptr;
};

}  // namespace hgpt::pipeline
