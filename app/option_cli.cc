#include "app/option_cli.h"

#include <algorithm>
#include <map>

#include "core/common/error.h"

namespace hgpt::app {
namespace {

const std::map<std::string, std::string>& GroupNames() {
  static const std::map<std::string, std::string> names = {
      {"tracker", "Tracker (settings section \"tracker\")"},
      {"view_prior", "View prior (settings section \"view_prior\")"},
      {"detector", "Detector (settings section \"detector\")"}};
  return names;
}

}  // namespace

SettingsFlags::SettingsFlags(CLI::App* cmd, const pipeline::AppSettings& shown,
                             const std::vector<std::string>& sections)
    : values_(std::make_unique<pipeline::AppSettings>(shown)) {
  for (const Field& f : pipeline::SettingsFields().fields) {
    if (f.flag.empty() || std::find(sections.begin(), sections.end(), f.section) == sections.end()) continue;
    const std::string name = "--" + f.flag;
    Bound b{&f, nullptr, nullptr};
    if (f.type == OptionType::kChoice) {
      std::vector<std::string> names;
      for (const OptionChoice& c : f.choices) names.push_back(c.name);
      b.choice = &choice_text_.emplace_back(std::get<std::string>(f.get(*values_)));
      b.option = cmd->add_option(name, *b.choice, f.help)->check(CLI::IsMember(names))->capture_default_str();
    } else {
      const OptionStorage storage = f.storage(*values_);
      if (bool* const* p = std::get_if<bool*>(&storage)) {
        // A flag: --name sets true, --name=false sets false.
        b.option = cmd->add_flag(name, **p, f.help + " (default " + (**p ? "true" : "false") + "; --" + f.flag +
                                                "=false to turn off)");
      } else if (int* const* p = std::get_if<int*>(&storage)) {
        b.option = cmd->add_option(name, **p, f.help)->capture_default_str();
      } else if (uint64_t* const* p = std::get_if<uint64_t*>(&storage)) {
        b.option = cmd->add_option(name, **p, f.help)->capture_default_str();
      } else if (double* const* p = std::get_if<double*>(&storage)) {
        b.option = cmd->add_option(name, **p, f.help)->capture_default_str();
      }
    }
    if (b.option == nullptr) continue;
    if (const auto g = GroupNames().find(f.section); g != GroupNames().end()) b.option->group(g->second);
    bound_.push_back(b);
  }
}

pipeline::ExplicitSettings SettingsFlags::Explicit() const {
  pipeline::ExplicitSettings e;
  e.values = *values_;
  for (const Bound& b : bound_) {
    if (b.option->count() == 0) continue;
    if (b.choice != nullptr) b.field->set(e.values, *b.choice);
    e.given.push_back(b.field->Path());
  }
  return e;
}

CLI::Option* SettingsFlags::OptionOf(const std::string& path) const {
  for (const Bound& b : bound_)
    if (b.field->Path() == path) return b.option;
  return nullptr;
}

void AddPrincipalPointOption(CLI::App* cmd, std::vector<double>* principal_point) {
  cmd->add_option("--principal-point", *principal_point,
                  "CX CY in pixels: the camera's principal point, for a cropped or calibrated video (default: the "
                  "image centre; docs/design.md: The camera along the ray)")
      ->expected(2)
      ->check(CLI::Range(-1e6, 1e6));
}

void ApplyPrincipalPoint(const std::vector<double>& principal_point, TrackerOptions* tracker) {
  if (principal_point.size() != 2) return;
  const Vec2 c(principal_point[0], principal_point[1]);
  if (!c.allFinite()) throw OptionsError("--principal-point must be two finite numbers");
  tracker->principal_point_px = c;
}

void AddFrameRangeOption(CLI::App* cmd, std::vector<int64_t>* range) {
  cmd->add_option("--frame-range", *range,
                  "FIRST LAST: track only these frames (inclusive, numbered from 0 as the video's); the outputs "
                  "and marks keep the video's frame numbers (docs/formats.md: Frame ranges)")
      ->expected(2)
      ->check(CLI::Range(int64_t{0}, int64_t{1} << 40));
}

void ApplyFrameRange(const std::vector<int64_t>& range, std::unique_ptr<vision::FrameSource>* source) {
  if (range.size() != 2) return;
  if (range[0] > range[1])
    throw OptionsError("--frame-range: FIRST " + std::to_string(range[0]) + " is after LAST " +
                       std::to_string(range[1]));
  *source = std::make_unique<vision::FrameRangeSource>(std::move(*source), static_cast<uint64_t>(range[0]),
                                                       static_cast<uint64_t>(range[1]));
}

void AddTargetAndBackgroundOptions(CLI::App* cmd, std::vector<double>* target, std::string* background,
                                   const std::string& target_note) {
  cmd->add_option("--background", *background,
                  "a clean plate: an image of the scene without people, of the video's size (default for a file: "
                  "the per-pixel mode of frames sampled over the clip; a camera warms up on its first frames)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--target", *target,
                  "X Y in pixels: follow the person whose blob is nearest this image point (default: the largest "
                  "blob of the first frame with someone in it" + target_note + "; docs/detector.md)")
      ->expected(2)
      ->check(CLI::Range(0.0, 1e6));
}

void AddDataOption(CLI::App* cmd, std::string* data, const std::string& what) {
  cmd->add_option("--data", *data,
                  what + "folder holding mocap/cmu/, or several separated by ':', searched in order "
                         "(default: the repository's assets/)");
}

void AddOutputFormatOptions(CLI::App* cmd, double* bvh_unit_m, std::string* video_codec) {
  cmd->add_option("--bvh-unit-m", *bvh_unit_m,
                  "metres per BVH unit: 0.01 writes centimetres, 1 metres (Blender imports 1 unit as 1 m)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--video-codec", *video_codec,
                  "codec of the MP4s: auto (H.264 when this FFmpeg has it, else MPEG-4), h264, mpeg4")
      ->check(CLI::IsMember({"auto", "h264", "mpeg4"}))
      ->capture_default_str();
}

}  // namespace hgpt::app
