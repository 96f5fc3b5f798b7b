#include "vision/io/points_io.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string_view>
#include <vector>

#include "core/common/error.h"
#include "vision/io/text_fields.h"
#include "core/common/input_limits.h"
#include "core/mocap/extremities.h"

namespace hgpt::vision {
namespace {

using nlohmann::json;

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "cannot open points file");
  return ReadStreamWithLimit(in, path, kMaxTextInputBytes, "points file");
}

bool EndsWith(const std::string& s, std::string_view suffix) {
  if (s.size() < suffix.size()) return false;
  std::string tail = s.substr(s.size() - suffix.size());
  std::transform(tail.begin(), tail.end(), tail.begin(), [](unsigned char c) { return std::tolower(c); });
  return tail == suffix;
}

double FiniteNumber(const json& v, const std::string& path, const std::string& where) {
  if (!v.is_number()) throw InputError(path, where + ": expected a number");
  const double d = v.get<double>();
  if (!std::isfinite(d)) throw InputError(path, where + ": not a finite number");
  return d;
}

void CheckHeader(const ObservationSequence& s, const std::string& path, int64_t line) {
  if (!(s.fps > 0.0) || !std::isfinite(s.fps))
    throw InputError(path, line, "fps must be a positive number (got " + std::to_string(s.fps) + ")");
  if (s.image_width < 0 || s.image_height < 0)
    throw InputError(path, line, "image size must not be negative");
}

}  // namespace

namespace {
ObservationSequence ParsePointsJsonDocument(const json& doc, const std::string& path);
}  // namespace

ObservationSequence ParsePointsJson(const std::string& text, const std::string& path) {
  const json doc = ParseJsonText(text, path);
  try {
    return ParsePointsJsonDocument(doc, path);
  } catch (const json::exception& e) {
    throw InputError(path, std::string("bad points file: ") + e.what());
  }
}

namespace {

ObservationSequence ParsePointsJsonDocument(const json& doc, const std::string& path) {
  if (!doc.is_object()) throw InputError(path, "expected a JSON object at the top level");
  if (doc.value("format", std::string()) != "hgptrack-points")
    throw InputError(path, "not a points file (\"format\" must be \"hgptrack-points\")");
  if (!doc.contains("version") || !doc["version"].is_number_integer() || doc["version"].get<int>() != 1)
    throw InputError(path, "unsupported points file version (this program reads version 1)");
  ObservationSequence seq;
  try {
    seq.fps = FiniteNumber(doc.value("fps", json(30.0)), path, "fps");
    for (const char* key : {"image_width", "image_height"}) {
      if (!doc.contains(key)) continue;
      const double v = FiniteNumber(doc[key], path, key);
      if (v < 0.0 || v > 1.0e6 || v != std::floor(v))
        throw InputError(path, std::string(key) + " must be an integer in [0, 1000000]");
      (std::string(key) == "image_width" ? seq.image_width : seq.image_height) = static_cast<int>(v);
    }
  } catch (const json::type_error& e) {
    throw InputError(path, std::string("bad header field: ") + e.what());
  }
  CheckHeader(seq, path, -1);
  if (doc.contains("point_names")) {
    const json& names = doc["point_names"];
    if (!names.is_array() || names.size() != kNumTrackedPoints)
      throw InputError(path, "point_names must list the six tracked points");
    for (int j = 0; j < kNumTrackedPoints; ++j) {
      if (!names[j].is_string() || names[j].get<std::string>() != kExtremityNames[j])
        throw InputError(path, "point_names[" + std::to_string(j) + "] must be \"" +
                                   kExtremityNames[j] + "\"");
    }
  }
  if (!doc.contains("frames") || !doc["frames"].is_array())
    throw InputError(path, "missing \"frames\" array");
  const json& frames = doc["frames"];
  if (static_cast<int64_t>(frames.size()) > kMaxPointsFrames)
    throw InputError(path, "\"frames\" holds " + std::to_string(frames.size()) + " frames; " +
                               LimitText("a points file", kMaxPointsFrames, "frames"));
  seq.frames.reserve(frames.size());
  for (size_t f = 0; f < frames.size(); ++f) {
    const std::string where = "frames[" + std::to_string(f) + "]";
    const json& jf = frames[f];
    if (!jf.is_object()) throw InputError(path, where + ": expected an object");
    FrameObservation obs;
    if (!jf.contains("frame") || !jf["frame"].is_number_integer() || jf["frame"].get<int64_t>() < 0)
      throw InputError(path, where + ".frame: expected a non-negative integer");
    obs.frame_index = jf["frame"].get<uint64_t>();
    if (jf.contains("time_ns")) {
      if (!jf["time_ns"].is_number_integer()) throw InputError(path, where + ".time_ns: expected an integer");
      obs.time_ns = jf["time_ns"].get<int64_t>();
    } else {
      obs.time_ns = static_cast<int64_t>(std::llround(obs.frame_index * 1e9 / seq.fps));
    }
    if (!seq.frames.empty() && obs.frame_index <= seq.frames.back().frame_index)
      throw InputError(path, where + ".frame: frame numbers must increase (got " +
                                 std::to_string(obs.frame_index) + " after " +
                                 std::to_string(seq.frames.back().frame_index) + ")");
    if (!jf.contains("points") || !jf["points"].is_array() || jf["points"].size() != kNumTrackedPoints)
      throw InputError(path, where + ".points: expected six entries");
    for (int j = 0; j < kNumTrackedPoints; ++j) {
      const json& p = jf["points"][j];
      const std::string pw = where + ".points[" + std::to_string(j) + "]";
      if (p.is_null()) continue;  // missing
      if (!p.is_array() || p.size() < 2 || p.size() > 4)
        throw InputError(path, pw + ": expected [u, v, visible, confidence]");
      obs.points_px[j] = Vec2(FiniteNumber(p[0], path, pw + "[0]"), FiniteNumber(p[1], path, pw + "[1]"));
      bool visible = true;
      if (p.size() >= 3) {
        if (p[2].is_boolean()) {
          visible = p[2].get<bool>();
        } else {
          const double v = FiniteNumber(p[2], path, pw + "[2]");
          if (v != 0.0 && v != 1.0) throw InputError(path, pw + "[2]: visible must be 0 or 1");
          visible = v != 0.0;
        }
      }
      double conf = visible ? 1.0 : 0.0;
      if (p.size() == 4) {
        conf = FiniteNumber(p[3], path, pw + "[3]");
        if (conf < 0.0 || conf > 1.0) throw InputError(path, pw + "[3]: confidence must be in [0, 1]");
      }
      obs.visible[j] = visible;
      obs.confidence[j] = conf;
    }
    seq.frames.push_back(obs);
  }
  return seq;
}

}  // namespace

namespace {

std::vector<std::string> CsvHeader() {
  std::vector<std::string> h = {"frame", "time_ns"};
  for (const char* name : kExtremityNames) {
    for (const char* field : {"_u", "_v", "_visible", "_confidence"}) h.push_back(std::string(name) + field);
  }
  return h;
}

}  // namespace

ObservationSequence ParsePointsCsv(const std::string& text, const std::string& path) {
  ObservationSequence seq;
  const std::vector<std::string> header = CsvHeader();
  std::istringstream in(text);
  std::string raw;
  int64_t line_no = 0;
  bool have_header = false;
  while (std::getline(in, raw)) {
    ++line_no;
    if (!raw.empty() && raw.back() == '\r') raw.pop_back();
    if (raw.find('\0') != std::string::npos) throw InputError(path, line_no, "binary data in a CSV file");
    std::string_view line(raw);
    if (line.empty()) continue;
    if (line.front() == '#') {
      std::istringstream kv{std::string(line.substr(1))};
      std::string item;
      while (kv >> item) {
        const size_t eq = item.find('=');
        if (eq == std::string::npos) continue;
        const std::string key = item.substr(0, eq);
        const std::string value = item.substr(eq + 1);
        if (key == "fps") seq.fps = ParseCsvNumber(value, path, line_no, "fps");
        if (key == "image_width" || key == "image_height") {
          const double v = ParseCsvNumber(value, path, line_no, key);
          if (v < 0.0 || v > 1.0e6 || v != std::floor(v))
            throw InputError(path, line_no, key + " must be an integer in [0, 1000000] (got '" + value + "')");
          (key == "image_width" ? seq.image_width : seq.image_height) = static_cast<int>(v);
        }
      }
      CheckHeader(seq, path, line_no);
      continue;
    }
    const std::vector<std::string_view> cells = SplitCsv(line);
    if (!have_header) {
      if (cells.size() != header.size())
        throw InputError(path, line_no, "expected a header of " + std::to_string(header.size()) +
                                            " columns (frame,time_ns,head_u,...), got " +
                                            std::to_string(cells.size()));
      for (size_t c = 0; c < header.size(); ++c) {
        if (cells[c] != header[c])
          throw InputError(path, line_no, "header column " + std::to_string(c + 1) + " must be '" + header[c] +
                                              "' (got '" + std::string(cells[c]) + "')");
      }
      have_header = true;
      continue;
    }
    if (cells.size() != header.size())
      throw InputError(path, line_no, "expected " + std::to_string(header.size()) + " values, got " +
                                          std::to_string(cells.size()));
    FrameObservation obs;
    const double frame = ParseCsvNumber(cells[0], path, line_no, "frame");
    if (frame < 0 || frame != std::floor(frame) || frame > 9.0e15)
      throw InputError(path, line_no, "frame must be a non-negative integer");
    obs.frame_index = static_cast<uint64_t>(frame);
    const double t = ParseCsvNumber(cells[1], path, line_no, "time_ns");
    if (t != std::floor(t) || std::abs(t) > 9.0e18) throw InputError(path, line_no, "time_ns must be an integer");
    obs.time_ns = static_cast<int64_t>(t);
    if (!seq.frames.empty() && obs.frame_index <= seq.frames.back().frame_index)
      throw InputError(path, line_no, "frame numbers must increase");
    if (static_cast<int64_t>(seq.frames.size()) >= kMaxPointsFrames)
      throw InputError(path, line_no, "too many frames; " + LimitText("a points file", kMaxPointsFrames, "frames"));
    for (int j = 0; j < kNumTrackedPoints; ++j) {
      const size_t c = 2 + 4 * j;
      const double vis = ParseCsvNumber(cells[c + 2], path, line_no, header[c + 2]);
      if (vis != 0.0 && vis != 1.0) throw InputError(path, line_no, header[c + 2] + " must be 0 or 1");
      obs.visible[j] = vis != 0.0;
      obs.confidence[j] = ParseCsvNumber(cells[c + 3], path, line_no, header[c + 3]);
      if (obs.confidence[j] < 0.0 || obs.confidence[j] > 1.0)
        throw InputError(path, line_no, header[c + 3] + " must be in [0, 1]");
      if (obs.visible[j]) {
        obs.points_px[j] = Vec2(ParseCsvNumber(cells[c], path, line_no, header[c]),
                                ParseCsvNumber(cells[c + 1], path, line_no, header[c + 1]));
      }
    }
    seq.frames.push_back(obs);
  }
  if (!have_header) throw InputError(path, line_no, "empty points file (no header row)");
  return seq;
}

ObservationSequence ReadPoints(const std::string& path) {
  const std::string text = ReadFile(path);
  if (EndsWith(path, ".json")) return ParsePointsJson(text, path);
  if (EndsWith(path, ".csv")) return ParsePointsCsv(text, path);
  throw InputError(path, "unknown points file type (expected .json or .csv)");
}

std::string FormatPointsJson(const ObservationSequence& seq) {
  json doc;
  doc["format"] = "hgptrack-points";
  doc["version"] = 1;
  doc["fps"] = seq.fps;
  doc["image_width"] = seq.image_width;
  doc["image_height"] = seq.image_height;
  doc["point_names"] = json::array();
  for (const char* n : kExtremityNames) doc["point_names"].push_back(n);
  json frames = json::array();
  for (const FrameObservation& f : seq.frames) {
    json jf;
    jf["frame"] = f.frame_index;
    jf["time_ns"] = f.time_ns;
    json pts = json::array();
    for (int j = 0; j < kNumTrackedPoints; ++j) {
      pts.push_back(json::array({f.points_px[j].x(), f.points_px[j].y(), f.visible[j] ? 1 : 0, f.confidence[j]}));
    }
    jf["points"] = pts;
    frames.push_back(jf);
  }
  doc["frames"] = frames;
  return doc.dump(1) + "\n";
}

std::string FormatPointsCsv(const ObservationSequence& seq) {
  std::ostringstream out;
  out.precision(10);
  out << "# fps=" << seq.fps << " image_width=" << seq.image_width << " image_height=" << seq.image_height << "\n";
  const std::vector<std::string> header = CsvHeader();
  for (size_t c = 0; c < header.size(); ++c) out << (c ? "," : "") << header[c];
  out << "\n";
  for (const FrameObservation& f : seq.frames) {
    out << f.frame_index << "," << f.time_ns;
    for (int j = 0; j < kNumTrackedPoints; ++j) {
      out << "," << f.points_px[j].x() << "," << f.points_px[j].y() << "," << (f.visible[j] ? 1 : 0) << ","
          << f.confidence[j];
    }
    out << "\n";
  }
  return out.str();
}

void WritePoints(const ObservationSequence& seq, const std::string& path) {
  std::string text;
  if (EndsWith(path, ".json")) {
    text = FormatPointsJson(seq);
  } else if (EndsWith(path, ".csv")) {
    text = FormatPointsCsv(seq);
  } else {
    throw InputError(path, "unknown points file type (expected .json or .csv)");
  }
  std::ofstream out(path, std::ios::binary);
  if (!out) throw InputError(path, "cannot create file");
  out << text;
  if (!out) throw InputError(path, "write error");
}

}  // namespace hgpt::vision
