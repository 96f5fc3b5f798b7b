#include "app/settings_io.h"
#include "app/output_files.h"

#include <nlohmann/json.hpp>

#include <fstream>
#include <set>
#include <sstream>
#include <type_traits>
#include <utility>

#include "core/common/error.h"

namespace hgpt::app {
namespace {

using nlohmann::ordered_json;

// Reads the keys of one JSON object into fields, remembering which keys were
// known so the rest can be reported.
class SectionReader {
 public:
  SectionReader(const ordered_json& object, std::string section, std::string source)
      : object_(object), section_(std::move(section)), source_(std::move(source)) {
    if (!object_.is_object()) throw InputError(source_, "\"" + section_ + "\" must be an object");
  }

  template <typename T>
  void Field(const char* key, T* out) {
    known_.insert(key);
    const auto it = object_.find(key);
    if (it == object_.end()) return;
    const ordered_json& v = *it;
    bool ok = false;
    if constexpr (std::is_same_v<T, bool>) {
      ok = v.is_boolean();
    } else if constexpr (std::is_integral_v<T>) {
      ok = v.is_number_integer();
      // In range of the field: a value that does not fit is an error, never wrapped.
      const bool fits =
          ok && (v.is_number_unsigned() ? std::in_range<T>(v.get<uint64_t>()) : std::in_range<T>(v.get<int64_t>()));
      if (ok && !fits) throw InputError(source_, Where(key) + " is out of range (" + v.dump() + ")");
    } else {
      ok = v.is_number();
    }
    if (!ok) throw InputError(source_, Where(key) + " has the wrong type (" + v.dump() + ")");
    *out = v.get<T>();
  }

  // Marks a key read by the caller itself.
  void Known(const char* key) { known_.insert(key); }

  // Throws for the first key that no Field() call asked for.
  void RejectUnknown() const {
    for (const auto& [key, value] : object_.items())
      if (!known_.count(key)) throw InputError(source_, "unknown key " + Where(key));
  }

  std::string Where(const std::string& key) const { return "\"" + section_ + "." + key + "\""; }

 private:
  const ordered_json& object_;
  std::string section_;
  std::string source_;
  std::set<std::string> known_;
};

const char* BackgroundName(vision::BackgroundMethod m) {
  return m == vision::BackgroundMethod::kKnn ? "knn" : "mog2";
}

ordered_json TrackerJson(const TrackerOptions& t) {
  ordered_json j;
  j["num_particles"] = t.num_particles;
  j["seed"] = t.seed;
  j["latent_noise"] = t.latent_noise;
  j["initial_latent_noise"] = t.initial_latent_noise;
  j["view_noise_deg"] = t.view_noise_deg;
  j["scale_noise"] = t.scale_noise;
  j["sigma_px"] = t.likelihood.sigma_px;
  j["swap_hands"] = t.likelihood.swap_hands;
  j["swap_feet"] = t.likelihood.swap_feet;
  j["resample_threshold"] = t.resample_threshold;
  j["min_points_to_start"] = t.min_points_to_start;
  j["fixed_view"] = t.fixed_view;
  j["view_dynamics"] = t.view_dynamics;
  j["focal_px"] = t.focal_px;
  j["default_scale_px_per_m"] = t.default_scale_px_per_m;
  j["max_threads"] = t.max_threads;
  return j;
}

void ReadTracker(SectionReader& r, TrackerOptions* t) {
  r.Field("num_particles", &t->num_particles);
  r.Field("seed", &t->seed);
  r.Field("latent_noise", &t->latent_noise);
  r.Field("initial_latent_noise", &t->initial_latent_noise);
  r.Field("view_noise_deg", &t->view_noise_deg);
  r.Field("scale_noise", &t->scale_noise);
  r.Field("sigma_px", &t->likelihood.sigma_px);
  r.Field("swap_hands", &t->likelihood.swap_hands);
  r.Field("swap_feet", &t->likelihood.swap_feet);
  r.Field("resample_threshold", &t->resample_threshold);
  r.Field("min_points_to_start", &t->min_points_to_start);
  r.Field("fixed_view", &t->fixed_view);
  r.Field("view_dynamics", &t->view_dynamics);
  r.Field("focal_px", &t->focal_px);
  r.Field("default_scale_px_per_m", &t->default_scale_px_per_m);
  r.Field("max_threads", &t->max_threads);
}

ordered_json DetectorJson(const vision::DetectorOptions& d) {
  ordered_json j;
  j["background_method"] = BackgroundName(d.background_method);
  j["history"] = d.history;
  j["mog2_var_threshold"] = d.mog2_var_threshold;
  j["knn_dist2_threshold"] = d.knn_dist2_threshold;
  j["detect_shadows"] = d.detect_shadows;
  j["warmup_frames"] = d.warmup_frames;
  j["warmup_learning_rate"] = d.warmup_learning_rate;
  j["learning_rate"] = d.learning_rate;
  j["compensate_exposure"] = d.compensate_exposure;
  j["foreground_threshold"] = d.foreground_threshold;
  j["open_kernel_px"] = d.open_kernel_px;
  j["close_kernel_px"] = d.close_kernel_px;
  j["fill_holes"] = d.fill_holes;
  j["min_blob_area_px"] = d.min_blob_area_px;
  j["several_blobs_min_fraction"] = d.several_blobs_min_fraction;
  j["contour_samples"] = d.contour_samples;
  j["smoothing_window"] = d.smoothing_window;
  j["min_peak_prominence"] = d.min_peak_prominence;
  j["full_confidence_prominence"] = d.full_confidence_prominence;
  j["head_min_above_centroid"] = d.head_min_above_centroid;
  j["head_max_axis_offset"] = d.head_max_axis_offset;
  j["head_max_below_top"] = d.head_max_below_top;
  j["feet_min_below_centroid"] = d.feet_min_below_centroid;
  j["hand_min_distance"] = d.hand_min_distance;
  j["hand_min_distance_from_head"] = d.hand_min_distance_from_head;
  j["pelvis_height_fraction"] = d.pelvis_height_fraction;
  j["max_jump"] = d.max_jump;
  j["max_track_gap_frames"] = d.max_track_gap_frames;
  return j;
}

void ReadDetector(const ordered_json& object, SectionReader& r, vision::DetectorOptions* d,
                  const std::string& source) {
  r.Field("history", &d->history);
  r.Field("mog2_var_threshold", &d->mog2_var_threshold);
  r.Field("knn_dist2_threshold", &d->knn_dist2_threshold);
  r.Field("detect_shadows", &d->detect_shadows);
  r.Field("warmup_frames", &d->warmup_frames);
  r.Field("warmup_learning_rate", &d->warmup_learning_rate);
  r.Field("learning_rate", &d->learning_rate);
  r.Field("compensate_exposure", &d->compensate_exposure);
  r.Field("foreground_threshold", &d->foreground_threshold);
  r.Field("open_kernel_px", &d->open_kernel_px);
  r.Field("close_kernel_px", &d->close_kernel_px);
  r.Field("fill_holes", &d->fill_holes);
  r.Field("min_blob_area_px", &d->min_blob_area_px);
  r.Field("several_blobs_min_fraction", &d->several_blobs_min_fraction);
  r.Field("contour_samples", &d->contour_samples);
  r.Field("smoothing_window", &d->smoothing_window);
  r.Field("min_peak_prominence", &d->min_peak_prominence);
  r.Field("full_confidence_prominence", &d->full_confidence_prominence);
  r.Field("head_min_above_centroid", &d->head_min_above_centroid);
  r.Field("head_max_axis_offset", &d->head_max_axis_offset);
  r.Field("head_max_below_top", &d->head_max_below_top);
  r.Field("feet_min_below_centroid", &d->feet_min_below_centroid);
  r.Field("hand_min_distance", &d->hand_min_distance);
  r.Field("hand_min_distance_from_head", &d->hand_min_distance_from_head);
  r.Field("pelvis_height_fraction", &d->pelvis_height_fraction);
  r.Field("max_jump", &d->max_jump);
  r.Field("max_track_gap_frames", &d->max_track_gap_frames);
  r.Known("background_method");
  if (const auto it = object.find("background_method"); it != object.end()) {
    if (!it->is_string() || (*it != "mog2" && *it != "knn"))
      throw InputError(source, r.Where("background_method") + " must be \"mog2\" or \"knn\" (got " + it->dump() + ")");
    d->background_method = *it == "knn" ? vision::BackgroundMethod::kKnn : vision::BackgroundMethod::kMog2;
  }
}

}  // namespace

AppSettings DetectorInputDefaults() {
  AppSettings s;
  s.tracker.pelvis_anchor = false;
  s.tracker.likelihood.sigma_px = 12.0;
  return s;
}

std::string FormatSettingsJson(const AppSettings& s) {
  ordered_json j;
  j["schema"] = "hgptrack-settings";
  j["version"] = kSettingsVersion;
  j["tracker"] = TrackerJson(s.tracker);
  j["view_prior"] = {{"theta_deg", s.tracker.initial_view.theta_deg},
                     {"phi_deg", s.tracker.initial_view.phi_deg},
                     {"spread_deg", s.tracker.initial_view_spread_deg}};
  j["detector"] = DetectorJson(s.detector);
  return j.dump(2) + "\n";
}

namespace {
AppSettings ParseSettingsDocument(const ordered_json& j, const std::string& source, const AppSettings& defaults);
}  // namespace

AppSettings ParseSettingsJson(const std::string& text, const std::string& source, const AppSettings& defaults) {
  ordered_json j;
  try {
    j = ordered_json::parse(text);
  } catch (const ordered_json::exception& e) {  // parse_error, or out_of_range for a number too large
    throw InputError(source, "not valid JSON (" + std::string(e.what()) + ")");
  }
  try {
    return ParseSettingsDocument(j, source, defaults);
  } catch (const ordered_json::exception& e) {
    throw InputError(source, "bad settings file: " + std::string(e.what()));
  }
}

namespace {

AppSettings ParseSettingsDocument(const ordered_json& j, const std::string& source, const AppSettings& defaults) {
  if (!j.is_object()) throw InputError(source, "a settings file is a JSON object");
  if (const auto it = j.find("schema"); it != j.end() && *it != "hgptrack-settings")
    throw InputError(source, "schema is " + it->dump() + ", expected \"hgptrack-settings\"");
  if (const auto it = j.find("version"); it != j.end()) {
    if (!it->is_number_integer() || it->get<int>() < 1 || it->get<int>() > kSettingsVersion)
      throw InputError(source, "settings version " + it->dump() + " is not supported (this build reads 1.." +
                                   std::to_string(kSettingsVersion) + ")");
  }
  AppSettings s = defaults;
  for (const auto& [key, value] : j.items()) {
    if (key == "schema" || key == "version") continue;
    if (key == "tracker") {
      SectionReader r(value, key, source);
      ReadTracker(r, &s.tracker);
      r.RejectUnknown();
    } else if (key == "view_prior") {
      SectionReader r(value, key, source);
      r.Field("theta_deg", &s.tracker.initial_view.theta_deg);
      r.Field("phi_deg", &s.tracker.initial_view.phi_deg);
      r.Field("spread_deg", &s.tracker.initial_view_spread_deg);
      r.RejectUnknown();
    } else if (key == "detector") {
      SectionReader r(value, key, source);
      ReadDetector(value, r, &s.detector, source);
      r.RejectUnknown();
    } else {
      throw InputError(source, "unknown section \"" + key + "\" (expected tracker, view_prior, detector)");
    }
  }
  std::string error;
  if (!s.tracker.Check(&error)) throw InputError(source, "tracker: " + error);
  if (!s.detector.Check(&error)) throw InputError(source, "detector: " + error);
  return s;
}

}  // namespace

void SaveSettings(const AppSettings& settings, const std::string& path) {
  WriteTextFile(path, FormatSettingsJson(settings));
}

AppSettings LoadSettings(const std::string& path, const AppSettings& defaults) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "cannot open");
  std::ostringstream text;
  text << in.rdbuf();
  return ParseSettingsJson(text.str(), path, defaults);
}

}  // namespace hgpt::app
