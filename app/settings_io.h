#pragma once
// Settings files: the tracker options, the view prior and the detector
// options as one JSON document, read by `hgptrack track --settings` and
// `hgptrack gui --settings` and written by the GUI's Save button.
//
//   { "schema": "hgptrack-settings", "version": 1,
//     "tracker":    { "num_particles": 100, "seed": 1, "latent_noise": 0.5, ... },
//     "view_prior": { "theta_deg": 0, "phi_deg": 0, "spread_deg": 10 },
//     "detector":   { "background_method": "mog2", "history": 500, ... } }
//
// Every section and key is optional: a missing one keeps the value of the
// defaults given to the reader. An unknown key or a value of the wrong type
// is an InputError naming the file and the key, so a typo never passes
// silently.

#include <string>

#include "core/tracking/tracker.h"
#include "vision/silhouette_detector.h"

namespace hgpt::app {

inline constexpr int kSettingsVersion = 1;

struct AppSettings {
  // Particle filter settings; initial_view and initial_view_spread_deg are
  // the view prior (the "view_prior" section).
  TrackerOptions tracker;
  // Background subtraction, star skeleton and labelling thresholds.
  vision::DetectorOptions detector;
};

// Defaults for tracking the detector's output (track VIDEO, demo, gui): the
// silhouette pelvis is a heuristic, so it is one more point under a free
// translation (pelvis_anchor false), and sigma of eq. 23 is 12 px, against
// the detector's measured 5-9 px mean error on rendered walks.
AppSettings DetectorInputDefaults();

// The JSON document of `settings` (pretty-printed, keys in a fixed order).
std::string FormatSettingsJson(const AppSettings& settings);

// Parses a settings document over `defaults`; `source` names it in errors.
// Throws InputError on malformed JSON, unknown keys, wrong types, another
// schema or a newer version, and when the result fails Check().
AppSettings ParseSettingsJson(const std::string& text, const std::string& source,
                              const AppSettings& defaults = {});

// Writes / reads a settings file; InputError when it cannot be written or read.
void SaveSettings(const AppSettings& settings, const std::string& path);
AppSettings LoadSettings(const std::string& path, const AppSettings& defaults = {});

}  // namespace hgpt::app
