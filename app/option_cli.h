#pragma once
// The command line of the settings fields (pipeline/settings_io.h): one flag
// per field of the field tables that has one, in a help group per section,
// generated rather than written out per command. After parsing, Explicit()
// gives the fields the user gave, for pipeline::ResolveSettings.

#include <CLI/CLI.hpp>

#include <cstdint>
#include <deque>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "pipeline/settings_io.h"
#include "vision/video_source.h"

namespace hgpt::app {

class SettingsFlags {
 public:
  // Adds the flags of the fields in `sections` ("tracker", "view_prior",
  // "detector") to `cmd`; `shown` gives the defaults shown by --help (the
  // defaults the command starts from). The object must outlive parsing.
  SettingsFlags(CLI::App* cmd, const pipeline::AppSettings& shown, const std::vector<std::string>& sections);
  SettingsFlags(const SettingsFlags&) = delete;
  SettingsFlags& operator=(const SettingsFlags&) = delete;

  // The fields given on the command line, with their values.
  pipeline::ExplicitSettings Explicit() const;

  // The option of a field ("tracker.sigma_px"), to change its help text; nullptr when not bound.
  CLI::Option* OptionOf(const std::string& path) const;

 private:
  using Field = OptionField<pipeline::AppSettings>;
  struct Bound {
    const Field* field;
    CLI::Option* option;
    std::string* choice;  // the text of a choice field, else nullptr
  };
  std::unique_ptr<pipeline::AppSettings> values_;  // where parsed values land (stable address)
  std::deque<std::string> choice_text_;
  std::vector<Bound> bound_;
};

// --bvh-unit-m and --video-codec, the output options that track and demo
// share (docs/formats.md: Track output BVH, Overlay video (MP4)).
void AddOutputFormatOptions(CLI::App* cmd, double* bvh_unit_m, std::string* video_codec);

// --data DIR[:DIR...]: the folder(s) holding mocap/cmu/ that demo, gui and
// the mocap evaluations read (pipeline/trials.h: DataFile; docs/formats.md:
// Data folders). `what` prefixes the help ("demo: " for gui).
void AddDataOption(CLI::App* cmd, std::string* data, const std::string& what = "");

// --principal-point CX CY: the camera's principal point in frame pixels
// (default: the image centre; docs/design.md: The camera along the ray).
void AddPrincipalPointOption(CLI::App* cmd, std::vector<double>* principal_point);
// Sets it on the tracker when it was given (two values).
void ApplyPrincipalPoint(const std::vector<double>& principal_point, TrackerOptions* tracker);

// --frame-range FIRST LAST, for track and eval video: only those frames
// (inclusive, numbered from 0 as the video's) are tracked, written and
// scored (docs/formats.md: Frame ranges).
void AddFrameRangeOption(CLI::App* cmd, std::vector<int64_t>* range);
// Wraps *source in a vision::FrameRangeSource when the range was given (two
// values); OptionsError when FIRST > LAST.
void ApplyFrameRange(const std::vector<int64_t>& range, std::unique_ptr<vision::FrameSource>* source);

// --target X Y and --background IMAGE, the detector's input options that
// track, eval video and gui share (docs/detector.md: One person, followed;
// Background); `target_note` is appended to --target's help.
void AddTargetAndBackgroundOptions(CLI::App* cmd, std::vector<double>* target, std::string* background,
                                   const std::string& target_note = "");

}  // namespace hgpt::app
