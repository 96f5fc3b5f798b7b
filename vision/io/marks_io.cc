// The hand-marks reader and writer (vision/io/marks_io.h; docs/formats.md:
// Marks JSON).
//
// nlohmann::json keeps no source positions and keeps only the last of two
// equal keys, so the reader also scans the (already valid) text once for
// the keys of the objects it reads: that places an error on the line of its
// frame or field, and finds a frame marked twice, which a hand-edited file
// easily has.
#include "vision/io/marks_io.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "core/common/error.h"
#include "core/common/input_limits.h"
#include "vision/io/text_fields.h"

namespace hgpt::vision {
namespace {

using nlohmann::json;

// A key of a JSON object in the text: its raw spelling (between the
// quotes), where it starts and where its value starts.
struct KeyPos {
  std::string key;
  size_t key_offset = 0;
  size_t value_offset = 0;
};

bool IsJsonSpace(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }

size_t SkipSpace(const std::string& t, size_t i) {
  while (i < t.size() && IsJsonSpace(t[i])) ++i;
  return i;
}

// The keys of the object that opens at t[open] ('{'), in document order.
// `t` is valid JSON (nlohmann parsed it), so strings and nesting are sound.
std::vector<KeyPos> ObjectKeys(const std::string& t, size_t open) {
  std::vector<KeyPos> out;
  if (open >= t.size() || t[open] != '{') return out;
  int depth = 0;
  size_t i = open;
  while (i < t.size()) {
    const char c = t[i];
    if (c == '"') {
      const size_t start = i++;
      while (i < t.size() && t[i] != '"') i += t[i] == '\\' ? 2 : 1;
      const size_t end = std::min(i, t.size());
      ++i;
      if (depth == 1) {
        const size_t colon = SkipSpace(t, i);
        if (colon < t.size() && t[colon] == ':') {
          out.push_back({t.substr(start + 1, end - start - 1), start, SkipSpace(t, colon + 1)});
          i = colon + 1;
        }
      }
      continue;
    }
    if (c == '{' || c == '[') {
      ++depth;
    } else if (c == '}' || c == ']') {
      if (--depth == 0) break;
    }
    ++i;
  }
  return out;
}

// Parse state: the text, the file, and where each key of interest is.
class MarksParser {
 public:
  MarksParser(const std::string& text, const std::string& path) : text_(text), path_(path) {}

  VideoMarks Parse() {
    // Valid JSON first (no document built), then the frame count from the
    // text, so an oversized file is refused before its document is built.
    bool valid = false;
    try {
      valid = json::accept(text_);
    } catch (const json::exception&) {  // a number too large for a double
    }
    if (!valid) ParseJson();
    size_t root = SkipSpace(text_, 0);
    if (text_.compare(root, 3, "\xEF\xBB\xBF") == 0) root = SkipSpace(text_, root + 3);
    const std::vector<KeyPos> top = ObjectKeys(text_, root);
    const std::vector<KeyPos> frame_keys = ObjectKeys(text_, ValueOffset(top, "frames"));
    if (static_cast<int64_t>(frame_keys.size()) > kMaxPointsFrames)
      throw InputError(path_, LineOfKey(top, "frames"),
                       "\"frames\" holds " + std::to_string(frame_keys.size()) + " frames; " +
                           LimitText("a marks file", kMaxPointsFrames, "frames"));
    const json doc = ParseJson();
    if (!doc.is_object()) throw InputError(path_, LineAt(root), "expected a JSON object at the top level");
    CheckKeys(top, {"format", "version", "image_size", "view", "frames", "video", "notes", "hgptrack_version"}, "",
              -1);
    if (!doc.contains("format") || !doc["format"].is_string() || doc["format"].get<std::string>() != "hgptrack-marks")
      throw InputError(path_, LineOfKey(top, "format"), "not a marks file (\"format\" must be \"hgptrack-marks\")");
    if (!doc.contains("version") || !doc["version"].is_number_integer() || doc["version"].get<int64_t>() != 1)
      throw InputError(path_, LineOfKey(top, "version"), "unsupported marks file version (this program reads version 1)");
    for (const char* key : {"video", "notes", "hgptrack_version"})
      if (doc.contains(key) && !doc[key].is_string())
        throw InputError(path_, LineOfKey(top, key), std::string(key) + ": expected a string");

    VideoMarks marks;
    marks.path = path_;
    ParseImageSize(doc, top, &marks);
    if (doc.contains("view")) marks.view = ParseView(doc["view"], top, "view");

    if (!doc.contains("frames") || !doc["frames"].is_object())
      throw InputError(path_, LineOfKey(top, "frames"), "missing \"frames\" object (frame number -> marks)");
    const json& frames = doc["frames"];
    CheckKeys(frame_keys, {}, "frames", -1);
    // Two spellings of one key ("7" and "\u0037") are one key to nlohmann.
    if (frame_keys.size() != frames.size())
      throw InputError(path_, LineOfKey(top, "frames"), "frames: a frame number appears twice (spelled differently)");
    for (const auto& [key, value] : frames.items()) {
      const int64_t line = LineOfKey(frame_keys, key);
      FrameMarks m;
      m.frame = ParseFrameNumber(key, line);
      m.line = line;
      const std::string where = "frames[\"" + key + "\"]";
      if (!value.is_object()) throw InputError(path_, line, where + ": expected an object of marks");
      const std::vector<KeyPos> fields = ObjectKeys(text_, ValueOffset(frame_keys, key));
      CheckKeys(fields, {"head_top", "pelvis", "hands", "foot_tips", "view"}, where, line);
      auto field_line = [&](const char* f) {
        const int64_t l = LineOfKey(fields, f);
        return l >= 0 ? l : line;
      };
      if (value.contains("head_top"))
        m.head_top = ParsePoint(value["head_top"], marks, where + ".head_top", field_line("head_top"));
      if (value.contains("pelvis"))
        m.pelvis = ParsePoint(value["pelvis"], marks, where + ".pelvis", field_line("pelvis"));
      if (value.contains("hands")) m.hands = ParsePair(value["hands"], marks, where + ".hands", field_line("hands"));
      if (value.contains("foot_tips"))
        m.foot_tips = ParsePair(value["foot_tips"], marks, where + ".foot_tips", field_line("foot_tips"));
      if (value.contains("view")) m.view = ParseView(value["view"], fields, where + ".view");
      marks.frames.push_back(m);
    }
    std::sort(marks.frames.begin(), marks.frames.end(),
              [](const FrameMarks& a, const FrameMarks& b) { return a.frame < b.frame; });
    return marks;
  }

 private:
  int64_t LineAt(size_t offset) const { return LineOfOffset(text_, offset); }

  // The document; a syntax error placed on its line. A number too large for
  // a double has no position in nlohmann's message, only its text, which
  // places it.
  json ParseJson() const {
    try {
      return json::parse(text_);
    } catch (const json::parse_error& e) {
      throw InputError(path_, LineAt(e.byte > 0 ? e.byte - 1 : 0), std::string("malformed JSON: ") + e.what());
    } catch (const json::out_of_range& e) {
      const std::string what = e.what();
      const size_t open = what.find('\'');
      const size_t close = open == std::string::npos ? open : what.find('\'', open + 1);
      int64_t line = -1;
      if (close != std::string::npos && close > open + 1) {
        const size_t at = text_.find(what.substr(open + 1, close - open - 1));
        if (at != std::string::npos) line = LineAt(at);
      }
      throw InputError(path_, line, "not a finite number (" + what + ")");
    }
  }

  int64_t LineOfKey(const std::vector<KeyPos>& keys, const std::string& key) const {
    for (const KeyPos& k : keys)
      if (k.key == key) return LineAt(k.key_offset);
    return -1;
  }

  size_t ValueOffset(const std::vector<KeyPos>& keys, const std::string& key) const {
    for (const KeyPos& k : keys)
      if (k.key == key) return k.value_offset;
    return text_.size();
  }

  // No key twice, and (when `allowed` is not empty) only the keys allowed.
  void CheckKeys(const std::vector<KeyPos>& keys, const std::set<std::string>& allowed, const std::string& where,
                 int64_t fallback_line) const {
    std::set<std::string> seen;
    const std::string prefix = where.empty() ? "" : where + ": ";
    for (const KeyPos& k : keys) {
      const int64_t line = LineAt(k.key_offset);
      if (!seen.insert(k.key).second)
        throw InputError(path_, line >= 0 ? line : fallback_line, prefix + "key \"" + k.key + "\" appears twice");
      if (!allowed.empty() && allowed.count(k.key) == 0) {
        std::string list;
        for (const std::string& a : allowed) list += (list.empty() ? "" : ", ") + a;
        throw InputError(path_, line, prefix + "unknown key \"" + k.key + "\" (expected " + list + ")");
      }
    }
  }

  uint64_t ParseFrameNumber(const std::string& key, int64_t line) const {
    const bool digits = !key.empty() && std::all_of(key.begin(), key.end(), [](char c) { return c >= '0' && c <= '9'; });
    if (!digits || (key.size() > 1 && key[0] == '0') || key.size() > 18)
      throw InputError(path_, line,
                       "frames: key \"" + key + "\" is not a frame number (decimal digits, no leading zero, from 0)");
    return std::stoull(key);
  }

  double Finite(const json& v, const std::string& where, int64_t line) const {
    if (!v.is_number()) throw InputError(path_, line, where + ": expected a number");
    const double d = v.get<double>();
    if (!std::isfinite(d)) throw InputError(path_, line, where + ": not a finite number");
    return d;
  }

  void ParseImageSize(const json& doc, const std::vector<KeyPos>& top, VideoMarks* marks) const {
    const int64_t line = LineOfKey(top, "image_size");
    if (!doc.contains("image_size")) throw InputError(path_, "missing \"image_size\": [width, height] in pixels");
    const json& s = doc["image_size"];
    if (!s.is_array() || s.size() != 2) throw InputError(path_, line, "image_size: expected [width, height]");
    int size[2] = {0, 0};
    for (int i = 0; i < 2; ++i) {
      const std::string where = "image_size[" + std::to_string(i) + "]";
      const double v = Finite(s[i], where, line);
      if (v < 1.0 || v > static_cast<double>(kMaxFrameSidePx) || v != std::floor(v))
        throw InputError(path_, line, where + ": expected an integer in [1, " + std::to_string(kMaxFrameSidePx) +
                                          "] (got " + s[i].dump() + "); " +
                                          LimitText("a frame side", kMaxFrameSidePx, "px"));
      size[i] = static_cast<int>(v);
    }
    marks->image_width = size[0];
    marks->image_height = size[1];
  }

  // The "view" key of `parent` (the top level or a frame), named `where` in
  // errors ("view", "frames[\"12\"].view").
  ViewRange ParseView(const json& v, const std::vector<KeyPos>& parent, const std::string& label) const {
    const int64_t line = LineOfKey(parent, "view");
    if (!v.is_object())
      throw InputError(path_, line, label + ": expected {\"theta_deg\": [lo, hi], \"phi_deg\": [lo, hi]}");
    const std::vector<KeyPos> keys = ObjectKeys(text_, ValueOffset(parent, "view"));
    CheckKeys(keys, {"theta_deg", "phi_deg"}, label, line);
    double range[2][2];
    const char* names[2] = {"theta_deg", "phi_deg"};
    for (int a = 0; a < 2; ++a) {
      const std::string where = label + "." + names[a];
      const int64_t l = LineOfKey(keys, names[a]) >= 0 ? LineOfKey(keys, names[a]) : line;
      if (!v.contains(names[a])) throw InputError(path_, l, where + ": missing ([lo, hi] in degrees)");
      const json& r = v[names[a]];
      if (!r.is_array() || r.size() != 2) throw InputError(path_, l, where + ": expected [lo, hi] in degrees");
      for (int i = 0; i < 2; ++i) range[a][i] = Finite(r[i], where + "[" + std::to_string(i) + "]", l);
    }
    for (int i = 0; i < 2; ++i) {
      if (range[0][i] < 0.0 || range[0][i] > 360.0)
        throw InputError(path_, LineOfKey(keys, "theta_deg"),
                         label + ".theta_deg: each end must be in [0, 360] (lo > hi wraps through 0)");
      if (range[1][i] < -90.0 || range[1][i] > 90.0)
        throw InputError(path_, LineOfKey(keys, "phi_deg"), label + ".phi_deg: each end must be in [-90, 90]");
    }
    if (range[1][0] > range[1][1])
      throw InputError(path_, LineOfKey(keys, "phi_deg"), label + ".phi_deg: lo must not exceed hi");
    return {range[0][0], range[0][1], range[1][0], range[1][1]};
  }

  // [x, y] in pixels inside the image (pixel centres: [-0.5, W - 0.5]), or null.
  std::optional<Vec2> ParsePoint(const json& p, const VideoMarks& marks, const std::string& where,
                                 int64_t line) const {
    if (p.is_null()) return std::nullopt;
    if (!p.is_array() || p.size() != 2) throw InputError(path_, line, where + ": expected [x, y] in pixels or null");
    const double x = Finite(p[0], where + "[0]", line);
    const double y = Finite(p[1], where + "[1]", line);
    if (x < -0.5 || x > marks.image_width - 0.5 || y < -0.5 || y > marks.image_height - 0.5) {
      std::ostringstream s;
      s << where << ": [" << x << ", " << y << "] is outside the " << marks.image_width << "x" << marks.image_height
        << " image (write null for a point out of view)";
      throw InputError(path_, line, s.str());
    }
    return Vec2(x, y);
  }

  std::array<std::optional<Vec2>, 2> ParsePair(const json& p, const VideoMarks& marks, const std::string& where,
                                               int64_t line) const {
    if (!p.is_array() || p.size() != 2)
      throw InputError(path_, line, where + ": expected two entries, each [x, y] or null (an unordered pair)");
    return {ParsePoint(p[0], marks, where + "[0]", line), ParsePoint(p[1], marks, where + "[1]", line)};
  }

  const std::string& text_;
  const std::string& path_;
};

std::string PointJson(const std::optional<Vec2>& p) {
  if (!p) return "null";
  return "[" + json(p->x()).dump() + ", " + json(p->y()).dump() + "]";
}

std::string ViewJson(const ViewRange& v) {
  return "{\"theta_deg\": [" + json(v.theta_lo_deg).dump() + ", " + json(v.theta_hi_deg).dump() +
         "], \"phi_deg\": [" + json(v.phi_lo_deg).dump() + ", " + json(v.phi_hi_deg).dump() + "]}";
}

}  // namespace

VideoMarks ParseMarksJson(const std::string& text, const std::string& path) {
  try {
    return MarksParser(text, path).Parse();
  } catch (const json::exception& e) {
    throw InputError(path, std::string("bad marks file: ") + e.what());
  }
}

VideoMarks ReadMarks(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "cannot open marks file");
  return ParseMarksJson(ReadStreamWithLimit(in, path, kMaxTextInputBytes, "marks file"), path);
}

std::string FormatMarksJson(const VideoMarks& marks) {
  std::string out = "{\"format\": \"hgptrack-marks\", \"version\": 1, \"image_size\": [" +
                    std::to_string(marks.image_width) + ", " + std::to_string(marks.image_height) + "],\n";
  if (marks.view) out += " \"view\": " + ViewJson(*marks.view) + ",\n";
  std::vector<FrameMarks> frames = marks.frames;
  std::sort(frames.begin(), frames.end(), [](const FrameMarks& a, const FrameMarks& b) { return a.frame < b.frame; });
  out += " \"frames\": {";
  for (size_t i = 0; i < frames.size(); ++i) {
    const FrameMarks& m = frames[i];
    out += (i == 0 ? "\n  \"" : ",\n  \"") + std::to_string(m.frame) + "\": {\"head_top\": " + PointJson(m.head_top) +
           ", \"pelvis\": " + PointJson(m.pelvis) + ", \"hands\": [" + PointJson(m.hands[0]) + ", " +
           PointJson(m.hands[1]) + "], \"foot_tips\": [" + PointJson(m.foot_tips[0]) + ", " +
           PointJson(m.foot_tips[1]) + "]" + (m.view ? ", \"view\": " + ViewJson(*m.view) : std::string()) + "}";
  }
  out += frames.empty() ? "}}\n" : "\n }}\n";
  return out;
}

}  // namespace hgpt::vision
