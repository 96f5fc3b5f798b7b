#include "vision/io/mediapipe_io.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string_view>

#include "core/common/error.h"
#include "vision/io/text_fields.h"

namespace hgpt::vision {
namespace {

using nlohmann::json;

double Unit(double v, const std::string& path, int64_t line, const std::string& where) {
  if (!(v >= 0.0 && v <= 1.0)) throw InputError(path, line, where + " must be in [0, 1]");
  return v;
}

// Normalised coordinates beyond a thousand image sizes are no landmark's;
// they would overflow the denormalisation and the correction.
double Coordinate(double v, const std::string& path, int64_t line, const std::string& where) {
  if (std::abs(v) > 1.0e3) throw InputError(path, line, where + " out of range (|x| > 1000 image sizes)");
  return v;
}

double JsonNumber(const json& v, const std::string& path, const std::string& where) {
  if (!v.is_number()) throw InputError(path, where + ": expected a number");
  const double d = v.get<double>();
  if (!std::isfinite(d)) throw InputError(path, where + ": not a finite number");
  return d;
}

std::vector<MediaPipeFrame> ParseJsonDocument(const json& doc, const std::string& path) {
  if (!doc.is_array())
    throw InputError(path, "expected a JSON array of frames ([{\"frame\": 0, \"landmarks\": [...]}, ...])");
  std::vector<MediaPipeFrame> frames;
  for (size_t f = 0; f < doc.size(); ++f) {
    const std::string where = "frames[" + std::to_string(f) + "]";
    const json& jf = doc[f];
    if (!jf.is_object()) throw InputError(path, where + ": expected an object");
    if (!jf.contains("frame") || !jf["frame"].is_number_integer() || jf["frame"].get<int64_t>() < 0)
      throw InputError(path, where + ".frame: expected a non-negative integer");
    MediaPipeFrame frame;
    frame.frame = jf["frame"].get<uint64_t>();
    if (!frames.empty() && frame.frame <= frames.back().frame)
      throw InputError(path, where + ".frame: frame numbers must increase (got " + std::to_string(frame.frame) +
                                 " after " + std::to_string(frames.back().frame) + ")");
    if (!jf.contains("landmarks")) throw InputError(path, where + ": missing \"landmarks\"");
    const json& jl = jf["landmarks"];
    if (!jl.is_null() && !jl.is_array()) throw InputError(path, where + ".landmarks: expected an array or null");
    if (jl.is_array() && !jl.empty()) {
      if (jl.size() != kMediaPipePoseCount)
        throw InputError(path, where + ".landmarks: expected 33 landmarks (MediaPipe Pose), got " +
                                   std::to_string(jl.size()));
      std::array<MediaPipeLandmark, kMediaPipePoseCount> lm;
      for (int i = 0; i < kMediaPipePoseCount; ++i) {
        const std::string at = where + ".landmarks[" + std::to_string(i) + "]";
        const json& l = jl[i];
        if (!l.is_object()) throw InputError(path, at + ": expected an object {x, y, z, visibility}");
        if (!l.contains("x") || !l.contains("y")) throw InputError(path, at + ": needs x and y");
        lm[i].x = Coordinate(JsonNumber(l["x"], path, at + ".x"), path, -1, at + ".x");
        lm[i].y = Coordinate(JsonNumber(l["y"], path, at + ".y"), path, -1, at + ".y");
        if (l.contains("z")) lm[i].z = JsonNumber(l["z"], path, at + ".z");
        if (l.contains("visibility"))
          lm[i].visibility = Unit(JsonNumber(l["visibility"], path, at + ".visibility"), path, -1, at + ".visibility");
        if (l.contains("presence"))
          lm[i].presence = Unit(JsonNumber(l["presence"], path, at + ".presence"), path, -1, at + ".presence");
        lm[i].given = true;
      }
      frame.landmarks = lm;
    }
    frames.push_back(frame);
  }
  return frames;
}

uint64_t CsvFrame(std::string_view cell, const std::string& path, int64_t line) {
  const double f = ParseCsvNumber(cell, path, line, "frame");
  if (f < 0 || f != std::floor(f) || f > 9.0e15) throw InputError(path, line, "frame must be a non-negative integer");
  return static_cast<uint64_t>(f);
}

// The lines of a CSV that carry data: comments (#) and empty lines dropped.
struct CsvLine {
  int64_t number;
  std::string text;
};
std::vector<CsvLine> CsvLines(const std::string& text, const std::string& path) {
  std::vector<CsvLine> lines;
  std::istringstream in(text);
  std::string raw;
  int64_t n = 0;
  while (std::getline(in, raw)) {
    ++n;
    if (!raw.empty() && raw.back() == '\r') raw.pop_back();
    if (raw.find('\0') != std::string::npos) throw InputError(path, n, "binary data in a CSV file");
    if (raw.empty() || raw.front() == '#') continue;
    lines.push_back({n, raw});
  }
  return lines;
}

std::vector<std::string> LongHeader(bool presence) {
  std::vector<std::string> h = {"frame", "landmark", "x", "y", "z", "visibility"};
  if (presence) h.push_back("presence");
  return h;
}

std::vector<std::string> WideHeader(int base) {
  std::vector<std::string> h = {"frame"};
  for (int i = 0; i < kMediaPipePoseCount; ++i) {
    for (const char* c : {"x", "y", "z", "v"}) h.push_back(c + std::to_string(i + base));
  }
  return h;
}

bool HeaderIs(const std::vector<std::string_view>& cells, const std::vector<std::string>& header) {
  if (cells.size() != header.size()) return false;
  for (size_t c = 0; c < header.size(); ++c) {
    if (cells[c] != header[c]) return false;
  }
  return true;
}

std::vector<MediaPipeFrame> ParseLong(const std::vector<CsvLine>& lines, bool presence, const std::string& path) {
  std::vector<MediaPipeFrame> frames;
  const std::vector<std::string> header = LongHeader(presence);
  for (size_t r = 1; r < lines.size(); ++r) {
    const int64_t line = lines[r].number;
    const std::vector<std::string_view> cells = SplitCsv(lines[r].text);
    if (cells.size() != header.size())
      throw InputError(path, line, "expected " + std::to_string(header.size()) + " values, got " +
                                       std::to_string(cells.size()));
    const uint64_t frame = CsvFrame(cells[0], path, line);
    if (frames.empty() || frame != frames.back().frame) {
      if (!frames.empty() && frame < frames.back().frame)
        throw InputError(path, line, "frame numbers must not decrease (got " + std::to_string(frame) + " after " +
                                         std::to_string(frames.back().frame) + ")");
      MediaPipeFrame f;
      f.frame = frame;
      f.landmarks.emplace();
      frames.push_back(f);
    }
    const double index = ParseCsvNumber(cells[1], path, line, "landmark");
    if (index < 0 || index >= kMediaPipePoseCount || index != std::floor(index))
      throw InputError(path, line, "landmark must be an integer in [0, 32]");
    MediaPipeLandmark& lm = (*frames.back().landmarks)[static_cast<int>(index)];
    if (lm.given)
      throw InputError(path, line, "landmark " + std::to_string(static_cast<int>(index)) + " given twice in frame " +
                                       std::to_string(frame));
    lm.x = Coordinate(ParseCsvNumber(cells[2], path, line, "x"), path, line, "x");
    lm.y = Coordinate(ParseCsvNumber(cells[3], path, line, "y"), path, line, "y");
    lm.z = ParseCsvNumber(cells[4], path, line, "z");
    lm.visibility = Unit(ParseCsvNumber(cells[5], path, line, "visibility"), path, line, "visibility");
    if (presence) lm.presence = Unit(ParseCsvNumber(cells[6], path, line, "presence"), path, line, "presence");
    lm.given = true;
  }
  return frames;
}

std::vector<MediaPipeFrame> ParseWide(const std::vector<CsvLine>& lines, const std::vector<std::string>& header,
                                      const std::string& path) {
  std::vector<MediaPipeFrame> frames;
  for (size_t r = 1; r < lines.size(); ++r) {
    const int64_t line = lines[r].number;
    const std::vector<std::string_view> cells = SplitCsv(lines[r].text);
    if (cells.size() != header.size())
      throw InputError(path, line, "expected " + std::to_string(header.size()) + " values, got " +
                                       std::to_string(cells.size()));
    MediaPipeFrame f;
    f.frame = CsvFrame(cells[0], path, line);
    if (!frames.empty() && f.frame <= frames.back().frame)
      throw InputError(path, line, "frame numbers must increase (got " + std::to_string(f.frame) + " after " +
                                       std::to_string(frames.back().frame) + ")");
    std::array<MediaPipeLandmark, kMediaPipePoseCount> lm;
    bool any = false;
    for (int i = 0; i < kMediaPipePoseCount; ++i) {
      const size_t c = 1 + 4 * i;
      const int empty = (cells[c].empty() ? 1 : 0) + (cells[c + 1].empty() ? 1 : 0) + (cells[c + 2].empty() ? 1 : 0) +
                        (cells[c + 3].empty() ? 1 : 0);
      if (empty == 4) continue;  // landmark not given
      if (empty != 0)
        throw InputError(path, line, "columns " + header[c] + ".." + header[c + 3] +
                                         ": give all four values of a landmark or none");
      lm[i].x = Coordinate(ParseCsvNumber(cells[c], path, line, header[c]), path, line, header[c]);
      lm[i].y = Coordinate(ParseCsvNumber(cells[c + 1], path, line, header[c + 1]), path, line, header[c + 1]);
      lm[i].z = ParseCsvNumber(cells[c + 2], path, line, header[c + 2]);
      lm[i].visibility = Unit(ParseCsvNumber(cells[c + 3], path, line, header[c + 3]), path, line, header[c + 3]);
      lm[i].given = true;
      any = true;
    }
    if (any) f.landmarks = lm;
    frames.push_back(f);
  }
  return frames;
}

}  // namespace

std::vector<MediaPipeFrame> ParseMediaPipeJson(const std::string& text, const std::string& path) {
  const json doc = ParseJsonText(text, path);
  try {
    return ParseJsonDocument(doc, path);
  } catch (const json::exception& e) {
    throw InputError(path, std::string("bad MediaPipe landmark file: ") + e.what());
  }
}

std::vector<MediaPipeFrame> ParseMediaPipeCsv(const std::string& text, const std::string& path) {
  const std::vector<CsvLine> lines = CsvLines(text, path);
  if (lines.empty()) throw InputError(path, 1, "empty MediaPipe landmark file (no header row)");
  const std::vector<std::string_view> head = SplitCsv(lines[0].text);
  if (HeaderIs(head, LongHeader(false))) return ParseLong(lines, false, path);
  if (HeaderIs(head, LongHeader(true))) return ParseLong(lines, true, path);
  for (int base : {0, 1}) {
    const std::vector<std::string> wide = WideHeader(base);
    if (HeaderIs(head, wide)) return ParseWide(lines, wide, path);
  }
  throw InputError(path, lines[0].number,
                   "not a MediaPipe landmark CSV header: expected frame,landmark,x,y,z,visibility[,presence] or "
                   "frame,x0,y0,z0,v0,...,v32 (or x1..v33)");
}

std::string FormatMediaPipeJson(const std::vector<MediaPipeFrame>& frames) {
  json doc = json::array();
  for (const MediaPipeFrame& f : frames) {
    json jf;
    jf["frame"] = f.frame;
    jf["landmarks"] = json::array();
    if (f.landmarks) {
      for (const MediaPipeLandmark& l : *f.landmarks)
        jf["landmarks"].push_back({{"x", l.x}, {"y", l.y}, {"z", l.z}, {"visibility", l.visibility}, {"presence", l.presence}});
    }
    doc.push_back(jf);
  }
  return doc.dump(1) + "\n";
}

std::string FormatMediaPipeCsv(const std::vector<MediaPipeFrame>& frames, bool wide) {
  std::ostringstream out;
  out.precision(17);
  const std::vector<std::string> header = wide ? WideHeader(0) : LongHeader(true);
  for (size_t c = 0; c < header.size(); ++c) out << (c ? "," : "") << header[c];
  out << "\n";
  for (const MediaPipeFrame& f : frames) {
    if (wide) {
      out << f.frame;
      for (int i = 0; i < kMediaPipePoseCount; ++i) {
        if (f.landmarks && (*f.landmarks)[i].given) {
          const MediaPipeLandmark& l = (*f.landmarks)[i];
          out << "," << l.x << "," << l.y << "," << l.z << "," << l.visibility;
        } else {
          out << ",,,,";
        }
      }
      out << "\n";
      continue;
    }
    if (!f.landmarks) continue;  // the long layout has no row for nobody
    for (int i = 0; i < kMediaPipePoseCount; ++i) {
      const MediaPipeLandmark& l = (*f.landmarks)[i];
      if (!l.given) continue;
      out << f.frame << "," << i << "," << l.x << "," << l.y << "," << l.z << "," << l.visibility << "," << l.presence
          << "\n";
    }
  }
  return out.str();
}

bool LooksLikeMediaPipe(const std::string& text) {
  const size_t first = text.find_first_not_of(" \t\r\n");
  if (first == std::string::npos) return false;
  if (text[first] == '[') return true;
  if (text[first] == '{') return false;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line.front() == '#') continue;
    const std::vector<std::string_view> cells = SplitCsv(line);
    return cells.size() >= 2 && cells[0] == "frame" && (cells[1] == "landmark" || cells[1] == "x0" || cells[1] == "x1");
  }
  return false;
}

BodyKeypoints MediaPipeKeypoints(const std::array<MediaPipeLandmark, kMediaPipePoseCount>& lm, int width, int height,
                                 double min_visibility) {
  auto at = [&](int i) {
    Keypoint2D k;
    const MediaPipeLandmark& l = lm[i];
    const double score = std::min(l.visibility, l.presence);
    if (!l.given || score < min_visibility) return k;
    // Normalised 0 and 1 are the image edges; our integers are pixel centres.
    k.px = Vec2(l.x * width - 0.5, l.y * height - 0.5);
    k.confidence = std::clamp(score, 0.0, 1.0);
    k.present = true;
    return k;
  };
  auto mid = [](const Keypoint2D& a, const Keypoint2D& b) {
    Keypoint2D k;
    if (!a.present || !b.present) return k;
    k.px = 0.5 * (a.px + b.px);
    k.confidence = std::min(a.confidence, b.confidence);
    k.present = true;
    return k;
  };
  BodyKeypoints b;
  b.nose = at(kMpNose);
  b.neck = mid(at(kMpLeftShoulder), at(kMpRightShoulder));
  b.mid_hip = mid(at(kMpLeftHip), at(kMpRightHip));
  b.l_elbow = at(kMpLeftElbow);
  b.l_hand = at(kMpLeftIndex);
  b.r_elbow = at(kMpRightElbow);
  b.r_hand = at(kMpRightIndex);
  b.l_toe = at(kMpLeftFootIndex);
  b.r_toe = at(kMpRightFootIndex);
  return b;
}

ObservationSequence MapMediaPipeFrames(const std::vector<MediaPipeFrame>& frames, const ForeignPointsOptions& options,
                                       const std::string& path) {
  ThrowIfInvalid(options);
  if (options.image_width <= 0 || options.image_height <= 0)
    throw InputError(path, "MediaPipe landmarks are normalised: give the image size (--points-image-size W H, or a VIDEO)");
  const KeypointCorrection correction = options.correct ? MeasuredMediaPipeCorrection() : NoKeypointCorrection();
  ObservationSequence seq;
  seq.fps = options.fps;
  seq.image_width = options.image_width;
  seq.image_height = options.image_height;
  for (const MediaPipeFrame& f : frames) {
    if (!seq.frames.empty() && f.frame <= seq.frames.back().frame_index)
      throw InputError(path, "frame " + std::to_string(f.frame) + ": frame numbers must increase");
    FrameObservation obs;
    if (f.landmarks)
      obs = MapToTrackedPoints(
          MediaPipeKeypoints(*f.landmarks, options.image_width, options.image_height, options.min_visibility), correction);
    obs.frame_index = f.frame;
    obs.time_ns = static_cast<int64_t>(std::llround(static_cast<double>(f.frame) * 1e9 / options.fps));
    seq.frames.push_back(obs);
  }
  return seq;
}

ObservationSequence ReadMediaPipe(const std::string& path, const ForeignPointsOptions& options) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "cannot open MediaPipe landmark file");
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw InputError(path, "read error");
  const std::string text = ss.str();
  std::string ext = path.size() >= 5 ? path.substr(path.size() - 5) : path;
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  bool is_json = ext == ".json";
  if (!is_json && ext.substr(1) != ".csv") {
    const size_t first = text.find_first_not_of(" \t\r\n");
    is_json = first != std::string::npos && text[first] == '[';
  }
  return MapMediaPipeFrames(is_json ? ParseMediaPipeJson(text, path) : ParseMediaPipeCsv(text, path), options, path);
}

}  // namespace hgpt::vision
