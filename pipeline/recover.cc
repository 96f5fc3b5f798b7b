#include "pipeline/recover.h"

#include <nlohmann/json.hpp>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/common/error.h"

namespace hgpt::pipeline {
namespace {

std::string ReadWhole(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, std::string("cannot open: ") + std::strerror(errno));
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Replaces `path` by `text` through a temporary file in its folder.
void ReplaceFile(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (f == nullptr) throw InputError(path, std::string("cannot write ") + tmp + ": " + std::strerror(errno));
  const bool ok = std::fwrite(text.data(), 1, text.size(), f) == text.size() && std::fflush(f) == 0 &&
                  fsync(fileno(f)) == 0;
  const int err = errno;
  if (std::fclose(f) != 0 || !ok) {
    std::remove(tmp.c_str());
    throw InputError(path, std::string("cannot write ") + tmp + ": " + std::strerror(err));
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const int e = errno;
    std::remove(tmp.c_str());
    throw InputError(path, "cannot replace it: " + std::string(std::strerror(e)));
  }
}

// The complete lines of a text (each ended by '\n'): their end offsets.
std::vector<size_t> LineEnds(const std::string& text) {
  std::vector<size_t> ends;
  for (size_t i = 0; i < text.size(); ++i)
    if (text[i] == '\n') ends.push_back(i + 1);
  return ends;
}

size_t CountFields(const std::string& text, size_t begin, size_t end, char separator) {
  size_t n = 1;
  for (size_t i = begin; i < end; ++i) n += text[i] == separator ? 1 : 0;
  return n;
}

size_t CountTokens(const std::string& text, size_t begin, size_t end) {
  size_t n = 0;
  bool in_token = false;
  for (size_t i = begin; i < end; ++i) {
    const bool space = text[i] == ' ' || text[i] == '\t' || text[i] == '\n' || text[i] == '\r';
    if (!space && !in_token) ++n;
    in_token = !space;
  }
  return n;
}

}  // namespace

RecoverReport RecoverTrackFiles(const TrackFilePaths& paths) {
  namespace fs = std::filesystem;
  RecoverReport report;
  if (paths.jsonl.empty() || !fs::exists(paths.jsonl))
    throw InputError(paths.jsonl, "no JSON Lines to recover from (the run wrote none, or another prefix)");

  // JSON Lines: the header, then complete frame lines; a cut-off last line is
  // dropped, a damaged line before it is an error.
  const std::string jsonl = ReadWhole(paths.jsonl);
  const std::vector<size_t> jl = LineEnds(jsonl);
  if (jl.empty()) throw InputError(paths.jsonl, 1, "no complete header line");
  const nlohmann::json header = nlohmann::json::parse(jsonl.substr(0, jl[0]), nullptr, false);
  if (!header.is_object() || header.value("format", "") != "hgptrack-track-lines")
    throw InputError(paths.jsonl, 1, "not an hgptrack-track-lines header");
  int64_t jsonl_frames = 0;
  for (size_t i = 1; i < jl.size(); ++i) {
    if (!nlohmann::json::accept(jsonl.begin() + static_cast<std::ptrdiff_t>(jl[i - 1]),
                                jsonl.begin() + static_cast<std::ptrdiff_t>(jl[i])))
      throw InputError(paths.jsonl, static_cast<int64_t>(i) + 1, "a frame line that does not parse");
    ++jsonl_frames;
  }
  report.jsonl_frames = jsonl_frames;
  int64_t keep = jsonl_frames;

  // CSV: an optional "# hgptrack" line, the header row, complete rows with
  // the header's number of fields.
  std::string csv;
  std::vector<size_t> cl;
  size_t csv_header = 0;  // index in cl of the header row's end
  const bool have_csv = !paths.csv.empty() && fs::exists(paths.csv);
  if (have_csv) {
    csv = ReadWhole(paths.csv);
    cl = LineEnds(csv);
    if (!cl.empty() && csv[0] == '#') csv_header = 1;
    if (cl.size() <= csv_header) throw InputError(paths.csv, 1, "no complete header row");
    const size_t header_begin = csv_header == 0 ? 0 : cl[0];
    const size_t fields = CountFields(csv, header_begin, cl[csv_header], ',');
    int64_t rows = 0;
    for (size_t i = csv_header + 1; i < cl.size(); ++i) {
      if (CountFields(csv, cl[i - 1], cl[i], ',') != fields)
        throw InputError(paths.csv, static_cast<int64_t>(i) + 1, "a row without the header's " +
                                                                     std::to_string(fields) + " fields");
      ++rows;
    }
    report.csv_frames = rows;
    keep = std::min(keep, rows);
  }

  // BVH: the header up to "Frame Time", then complete lines with the first
  // line's number of values.
  std::string bvh;
  std::vector<size_t> bl;
  size_t motion_line = 0;  // index in bl of the "Frame Time" line
  size_t count_offset = 0;
  const bool have_bvh = !paths.bvh.empty() && fs::exists(paths.bvh);
  if (have_bvh) {
    bvh = ReadWhole(paths.bvh);
    bl = LineEnds(bvh);
    const size_t frames_at = bvh.find("\nFrames: ");
    const size_t time_at = bvh.find("\nFrame Time:");
    if (bvh.rfind("HIERARCHY", 0) != 0 || frames_at == std::string::npos || time_at == std::string::npos ||
        time_at < frames_at)
      throw InputError(paths.bvh, "not a BVH written by hgptrack (no MOTION header)");
    count_offset = frames_at + 9;
    const auto it = std::upper_bound(bl.begin(), bl.end(), time_at + 1);
    if (it == bl.end()) throw InputError(paths.bvh, "the header is cut off");
    motion_line = static_cast<size_t>(it - bl.begin());
    int64_t lines = 0;
    size_t values = 0;
    for (size_t i = motion_line + 1; i < bl.size(); ++i) {
      const size_t n = CountTokens(bvh, bl[i - 1], bl[i]);
      if (values == 0) values = n;
      if (n != values)
        throw InputError(paths.bvh, static_cast<int64_t>(i) + 1,
                         "a frame with " + std::to_string(n) + " values, the first " + std::to_string(values));
      ++lines;
    }
    report.bvh_frames = lines;
    keep = std::min(keep, lines);
  }
  report.frames = keep;
  if (keep < 1) throw InputError(paths.jsonl, "no frame was written completely: nothing to recover");

  // Rewrite each file with `keep` frames.
  ReplaceFile(paths.jsonl, jsonl.substr(0, jl[static_cast<size_t>(keep)]));
  report.written.push_back(paths.jsonl);
  if (have_csv) {
    ReplaceFile(paths.csv, csv.substr(0, cl[csv_header + static_cast<size_t>(keep)]));
    report.written.push_back(paths.csv);
  }
  if (have_bvh) {
    std::string text = bvh.substr(0, bl[motion_line + static_cast<size_t>(keep)]);
    const size_t line_end = text.find('\n', count_offset);
    std::string count = std::to_string(keep);
    // The placeholder's width when it is there (in place), else the line as is.
    count.resize(std::max(count.size(), line_end - count_offset), ' ');
    text.replace(count_offset, line_end - count_offset, count);
    ReplaceFile(paths.bvh, text);
    report.written.push_back(paths.bvh);
  }
  if (!paths.json.empty()) {
    WriteTrackJsonFromLines(paths.jsonl, paths.json, keep);
    report.written.push_back(paths.json);
  }
  return report;
}

}  // namespace hgpt::pipeline
