#pragma once
// Settings files: the tracker options, the view prior and the detector
// options as one JSON document (docs/formats.md, "Settings"), read by
// `hgptrack track --settings` and `hgptrack gui --settings` and written by the
// GUI's Save button. Reader, writer, the command line and the GUI controls
// are all generated from the field tables (core/tracking/tracker_fields.h,
// vision/detector_fields.h) through SettingsFields().
//
//   { "schema": "hgptrack-settings", "version": 2, "hgptrack_version": "0.1.0 (git ...)",
//     "tracker":    { "num_particles": 100, "seed": 1, "latent_noise": 0.5, ... },
//     "view_prior": { "theta_deg": 0, "phi_deg": 0, "spread_deg": 10 },
//     "detector":   { "background_method": "mog2", "history": 500, ... } }
//
// Every section and key is optional: a missing one keeps the value of the
// defaults given to the reader. An unknown key or a value of the wrong type
// is an InputError naming the file and the key, so a typo never passes
// silently.

#include <string>
#include <vector>

#include "core/common/option_table.h"
#include "core/tracking/tracker.h"
#include "vision/silhouette_detector.h"

namespace hgpt::pipeline {

// 2 added "hgptrack_version" (the writer's build), which version-1 readers
// reject as an unknown section; version-1 files still load.
inline constexpr int kSettingsVersion = 2;

struct AppSettings {
  // Particle filter settings; initial_view and initial_view_spread_deg are
  // the view prior (the "view_prior" section).
  TrackerOptions tracker;
  // Background subtraction, star skeleton and labelling thresholds.
  vision::DetectorOptions detector;

  // Both Check()s; the message names the section ("tracker: ...").
  bool Check(std::string* error) const;
};

// Every field of the settings: the tracker's table, then the detector's.
const OptionTable<AppSettings>& SettingsFields();

// Defaults for tracking the detector's output (track VIDEO, demo, gui): the
// silhouette pelvis is a heuristic, so it is one more point under a free
// translation (pelvis_anchor false), and sigma of eq. 23 is 0.05 of the
// body's observed image height (12 px until a height is seen; docs/design.md:
// Sigma in body heights), the detector's measured error growing with the body.
AppSettings DetectorInputDefaults();

// The defaults of a command that tracks a clip with no view typed in (`track`,
// `eval video`): DetectorInputDefaults() for the detector's output, else the
// library's, with the automatic view start and the motion cue on
// (docs/design.md: Finding the view without a prior). One function, so
// that `eval video` scores the run `track` would make.
AppSettings TrackCommandDefaults(bool detector_input);


// The JSON document of `settings` (pretty-printed, keys in table order).
std::string FormatSettingsJson(const AppSettings& settings);

// Parses a settings document over `defaults`; `source` names it in errors.
// Throws InputError on malformed JSON, unknown keys, wrong types, another
// schema or a newer version, and when the result fails Check().
AppSettings ParseSettingsJson(const std::string& text, const std::string& source,
                              const AppSettings& defaults = {});

// Writes a settings file (atomically: a temporary beside it, then a rename;
// core/common/atomic_file.h) / reads one; InputError when it cannot be
// written or read.
void SaveSettings(const AppSettings& settings, const std::string& path);
AppSettings LoadSettings(const std::string& path, const AppSettings& defaults = {});

// Values given explicitly (on the command line): `values` holds them, `given`
// the "section.key" path of each field that was given.
struct ExplicitSettings {
  AppSettings values;
  std::vector<std::string> given;
  // Gives one more field; std::invalid_argument for an unknown path or a
  // value of another type.
  void Set(const std::string& path, const OptionValue& value);
};

// The one precedence rule: defaults < settings file (when `settings_path` is
// not empty) < explicit values. Throws InputError for a bad file, OptionsError
// when the result fails Check(), std::invalid_argument for an unknown path in
// `explicit_settings.given`.
AppSettings ResolveSettings(const AppSettings& defaults, const std::string& settings_path,
                            const ExplicitSettings& explicit_settings);

// A view typed in (--view THETA PHI): the centre of the view prior, and the
// automatic start off.
void SetTypedView(ExplicitSettings* given, double theta_deg, double phi_deg);
// A target point given (--target X Y, frame pixels): the first target is the
// blob nearest it (docs/detector.md: One person, followed).
void SetTargetPoint(ExplicitSettings* given, double x_px, double y_px);

}  // namespace hgpt::pipeline
