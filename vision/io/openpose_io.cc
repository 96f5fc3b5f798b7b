#include "vision/io/openpose_io.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>

#include "core/common/error.h"
#include "vision/io/text_fields.h"

namespace hgpt::vision {
namespace {

using nlohmann::json;

std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "cannot open OpenPose keypoint file");
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw InputError(path, "read error");
  return ss.str();
}

std::vector<OpenPosePerson> ParseDocument(const json& doc, const std::string& path) {
  if (!doc.is_object()) throw InputError(path, "expected a JSON object at the top level (an OpenPose keypoint file)");
  if (!doc.contains("version") || !doc["version"].is_number())
    throw InputError(path, "not an OpenPose keypoint file (no numeric \"version\")");
  const double version = doc["version"].get<double>();
  // 1.0 to 1.3 (and later 1.x) share the "people" layout read here.
  if (!(version >= 1.0 && version < 2.0))
    throw InputError(path, "unsupported OpenPose JSON version " + std::to_string(version) + " (reads 1.x)");
  if (!doc.contains("people") || !doc["people"].is_array()) throw InputError(path, "missing \"people\" array");
  std::vector<OpenPosePerson> people;
  const json& jp = doc["people"];
  for (size_t p = 0; p < jp.size(); ++p) {
    const std::string where = "people[" + std::to_string(p) + "]";
    if (!jp[p].is_object()) throw InputError(path, where + ": expected an object");
    if (!jp[p].contains("pose_keypoints_2d") || !jp[p]["pose_keypoints_2d"].is_array())
      throw InputError(path, where + ": missing \"pose_keypoints_2d\" array");
    const json& k = jp[p]["pose_keypoints_2d"];
    if (k.size() != 3 * kBody25Count) {
      std::string hint;
      if (k.size() == 54) hint = " (54 values: the COCO model; run OpenPose with --model_pose BODY_25)";
      if (k.size() == 45) hint = " (45 values: the MPI model; run OpenPose with --model_pose BODY_25)";
      throw InputError(path, where + ".pose_keypoints_2d: expected 75 values (BODY_25), got " +
                                 std::to_string(k.size()) + hint);
    }
    OpenPosePerson person;
    for (int i = 0; i < kBody25Count; ++i) {
      double v[3];
      for (int c = 0; c < 3; ++c) {
        const json& x = k[3 * i + c];
        const std::string at = where + ".pose_keypoints_2d[" + std::to_string(3 * i + c) + "]";
        if (!x.is_number()) throw InputError(path, at + ": expected a number");
        v[c] = x.get<double>();
        if (!std::isfinite(v[c])) throw InputError(path, at + ": not a finite number");
      }
      // Pixels beyond a million are no image's; they would overflow the correction.
      for (int c = 0; c < 2; ++c) {
        if (std::abs(v[c]) > 1.0e6)
          throw InputError(path, where + ".pose_keypoints_2d[" + std::to_string(3 * i + c) +
                                     "]: pixel coordinate out of range (|x| > 1e6)");
      }
      if (v[2] < 0.0)
        throw InputError(path, where + ".pose_keypoints_2d[" + std::to_string(3 * i + 2) +
                                   "]: confidence must be >= 0");
      Keypoint2D& kp = person.keypoints[i];
      kp.present = v[2] > 0.0 && !(v[0] == 0.0 && v[1] == 0.0);
      if (kp.present) {
        kp.px = Vec2(v[0], v[1]);
        // OpenPose's scores are heat-map peaks, now and then a little above 1.
        kp.confidence = std::min(v[2], 1.0);
      }
    }
    people.push_back(person);
  }
  return people;
}

}  // namespace

std::vector<OpenPosePerson> ParseOpenPoseFrame(const std::string& text, const std::string& path) {
  const json doc = ParseJsonText(text, path);
  try {
    return ParseDocument(doc, path);
  } catch (const json::exception& e) {
    throw InputError(path, std::string("bad OpenPose keypoint file: ") + e.what());
  }
}

std::string FormatOpenPoseFrame(const std::vector<OpenPosePerson>& people) {
  json doc;
  doc["version"] = 1.3;
  doc["people"] = json::array();
  for (const OpenPosePerson& p : people) {
    json k = json::array();
    for (const Keypoint2D& kp : p.keypoints) {
      if (kp.present) {
        k.push_back(kp.px.x());
        k.push_back(kp.px.y());
        k.push_back(kp.confidence);
      } else {
        for (int c = 0; c < 3; ++c) k.push_back(0);
      }
    }
    json jp;
    jp["person_id"] = json::array({-1});
    jp["pose_keypoints_2d"] = k;
    for (const char* unused : {"face_keypoints_2d", "hand_left_keypoints_2d", "hand_right_keypoints_2d",
                               "pose_keypoints_3d", "face_keypoints_3d", "hand_left_keypoints_3d",
                               "hand_right_keypoints_3d"})
      jp[unused] = json::array();
    doc["people"].push_back(jp);
  }
  return doc.dump() + "\n";
}

std::optional<uint64_t> OpenPoseFrameNumber(const std::string& file_name, const std::string& path) {
  static const std::string kSuffix = "_keypoints.json";
  if (file_name.size() < kSuffix.size() || file_name.compare(file_name.size() - kSuffix.size(), kSuffix.size(), kSuffix) != 0)
    return std::nullopt;
  const size_t end = file_name.size() - kSuffix.size();
  size_t begin = end;
  while (begin > 0 && std::isdigit(static_cast<unsigned char>(file_name[begin - 1]))) --begin;
  if (begin == end || end - begin > 18)
    throw InputError(path, "no frame number before _keypoints.json (OpenPose names files <name>_<12 digits>_keypoints.json)");
  return std::stoull(file_name.substr(begin, end - begin));
}

std::optional<Vec2> OpenPosePersonCentre(const OpenPosePerson& person) {
  Vec2 sum = Vec2::Zero();
  int n = 0;
  for (const Keypoint2D& k : person.keypoints) {
    if (!k.present) continue;
    sum += k.px;
    ++n;
  }
  if (n == 0) return std::nullopt;
  return Vec2(sum / n);
}

int ChooseOpenPosePerson(const std::vector<OpenPosePerson>& people, const std::optional<Vec2>& previous_centre) {
  int best = -1;
  double best_score = 0.0;
  for (size_t p = 0; p < people.size(); ++p) {
    const std::optional<Vec2> centre = OpenPosePersonCentre(people[p]);
    if (!centre) continue;
    double score = 0.0;
    if (previous_centre) {
      score = -(*centre - *previous_centre).norm();  // nearest
    } else {
      Vec2 lo = Vec2::Constant(std::numeric_limits<double>::infinity());
      Vec2 hi = -lo;
      for (const Keypoint2D& k : people[p].keypoints) {
        if (!k.present) continue;
        lo = lo.cwiseMin(k.px);
        hi = hi.cwiseMax(k.px);
      }
      score = (hi - lo).norm();  // largest
    }
    if (best < 0 || score > best_score) {
      best = static_cast<int>(p);
      best_score = score;
    }
  }
  return best;
}

BodyKeypoints Body25Keypoints(const OpenPosePerson& person) {
  const auto& k = person.keypoints;
  BodyKeypoints b;
  b.nose = k[kBody25Nose];
  b.neck = k[kBody25Neck];
  b.mid_hip = k[kBody25MidHip];
  b.l_elbow = k[kBody25LElbow];
  b.l_hand = k[kBody25LWrist];
  b.r_elbow = k[kBody25RElbow];
  b.r_hand = k[kBody25RWrist];
  b.l_toe = k[kBody25LBigToe];
  b.r_toe = k[kBody25RBigToe];
  return b;
}

ObservationSequence MapOpenPoseFrames(const std::vector<std::pair<uint64_t, std::vector<OpenPosePerson>>>& frames,
                                      const ForeignPointsOptions& options) {
  ThrowIfInvalid(options);
  const KeypointCorrection correction = options.correct ? MeasuredBody25Correction() : NoKeypointCorrection();
  ObservationSequence seq;
  seq.fps = options.fps;
  seq.image_width = options.image_width;
  seq.image_height = options.image_height;
  std::optional<Vec2> previous;
  for (const auto& [frame, people] : frames) {
    FrameObservation obs;
    const int chosen = ChooseOpenPosePerson(people, previous);
    if (chosen >= 0) {
      obs = MapToTrackedPoints(Body25Keypoints(people[chosen]), correction);
      previous = OpenPosePersonCentre(people[chosen]);
    }
    obs.frame_index = frame;
    obs.time_ns = static_cast<int64_t>(std::llround(static_cast<double>(frame) * 1e9 / options.fps));
    seq.frames.push_back(obs);
  }
  return seq;
}

ObservationSequence ReadOpenPoseFolder(const std::string& folder, const ForeignPointsOptions& options) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) throw InputError(folder, "not a folder of OpenPose keypoint files");
  std::map<uint64_t, std::string> files;
  for (fs::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec)) {
    const fs::path p = it->path();
    const std::optional<uint64_t> frame = OpenPoseFrameNumber(p.filename().string(), p.string());
    if (!frame) continue;
    const auto [at, inserted] = files.emplace(*frame, p.string());
    if (!inserted)
      throw InputError(p.string(), "frame " + std::to_string(*frame) + " also in " + at->second +
                                       " (one OpenPose run per folder)");
  }
  if (ec) throw InputError(folder, "cannot list the folder: " + ec.message());
  if (files.empty()) throw InputError(folder, "no *_keypoints.json files (OpenPose --write_json output)");
  std::vector<std::pair<uint64_t, std::vector<OpenPosePerson>>> frames;
  for (const auto& [frame, path] : files) frames.emplace_back(frame, ParseOpenPoseFrame(ReadText(path), path));
  return MapOpenPoseFrames(frames, options);
}

void WriteOpenPoseFolder(const std::string& folder, const std::string& name,
                         const std::vector<std::pair<uint64_t, std::vector<OpenPosePerson>>>& frames) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(folder, ec);
  if (ec) throw InputError(folder, "cannot create the folder: " + ec.message());
  for (const auto& [frame, people] : frames) {
    char number[32];
    std::snprintf(number, sizeof number, "%012llu", static_cast<unsigned long long>(frame));
    const std::string path = (fs::path(folder) / (name + "_" + number + "_keypoints.json")).string();
    std::ofstream out(path, std::ios::binary);
    if (!out) throw InputError(path, "cannot create file");
    out << FormatOpenPoseFrame(people);
    if (!out) throw InputError(path, "write error");
  }
}

}  // namespace hgpt::vision
