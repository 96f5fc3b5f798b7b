#pragma once
// OpenPose BODY_25 keypoint files (docs/formats.md: OpenPose BODY_25 JSON):
// a folder of per-frame `<name>_<frame>_keypoints.json` as OpenPose's
// --write_json writes them, read into our six points through
// vision/io/keypoint_mapping.h; and the writer of that layout (tests, the
// bench that measures the mapping on our renders).

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/tracking/observation.h"
#include "vision/io/keypoint_mapping.h"

namespace hgpt::vision {

// BODY_25 indices.
inline constexpr int kBody25Count = 25;
enum Body25 : int {
  kBody25Nose = 0, kBody25Neck = 1, kBody25RShoulder = 2, kBody25RElbow = 3, kBody25RWrist = 4,
  kBody25LShoulder = 5, kBody25LElbow = 6, kBody25LWrist = 7, kBody25MidHip = 8, kBody25RHip = 9,
  kBody25RKnee = 10, kBody25RAnkle = 11, kBody25LHip = 12, kBody25LKnee = 13, kBody25LAnkle = 14,
  kBody25REye = 15, kBody25LEye = 16, kBody25REar = 17, kBody25LEar = 18, kBody25LBigToe = 19,
  kBody25LSmallToe = 20, kBody25LHeel = 21, kBody25RBigToe = 22, kBody25RSmallToe = 23, kBody25RHeel = 24};

// One person of a frame: the 25 keypoints (present = OpenPose's (x, y, c)
// is not (0, 0, 0) and c > 0).
struct OpenPosePerson {
  std::array<Keypoint2D, kBody25Count> keypoints;
};

// One frame file's people. Throws InputError naming `path` (and the person
// and value) for anything but a BODY_25 file.
std::vector<OpenPosePerson> ParseOpenPoseFrame(const std::string& text, const std::string& path);

// The file OpenPose would write for these people (version 1.3, person_id -1,
// the unused face, hand and 3-D arrays empty); missing keypoints as 0, 0, 0.
std::string FormatOpenPoseFrame(const std::vector<OpenPosePerson>& people);

// The frame number of `<name>_<digits>_keypoints.json`; empty for a file that
// does not end in `_keypoints.json`. Throws InputError when it does but has
// no frame number before it.
std::optional<uint64_t> OpenPoseFrameNumber(const std::string& file_name, const std::string& path);

// The person the tracker follows: in the first frame (previous empty) the
// largest (diagonal of the box around its present keypoints), then the one
// whose keypoints' centre is nearest the previous choice's. -1 when nobody
// has a present keypoint.
int ChooseOpenPosePerson(const std::vector<OpenPosePerson>& people, const std::optional<Vec2>& previous_centre);
// The centre of a person's present keypoints (the tracking key above).
std::optional<Vec2> OpenPosePersonCentre(const OpenPosePerson& person);

// The body keypoints the mapping uses.
BodyKeypoints Body25Keypoints(const OpenPosePerson& person);

// Our six points from the frames of a folder, in frame order: one person per
// frame (ChooseOpenPosePerson), mapped with MeasuredBody25Correction() (or the
// plain mapping when !options.correct). A frame with nobody has no point seen.
// time_ns = frame / fps.
ObservationSequence MapOpenPoseFrames(const std::vector<std::pair<uint64_t, std::vector<OpenPosePerson>>>& frames,
                                      const ForeignPointsOptions& options);

// Reads every `*_keypoints.json` of `folder` (other files are ignored).
// Throws InputError naming the file for a bad file, a repeated frame number,
// or a folder without keypoint files.
ObservationSequence ReadOpenPoseFolder(const std::string& folder, const ForeignPointsOptions& options);

// Writes one file per frame, `<folder>/<name>_<12-digit frame>_keypoints.json`,
// making the folder. Throws InputError naming a file that cannot be written.
void WriteOpenPoseFolder(const std::string& folder, const std::string& name,
                         const std::vector<std::pair<uint64_t, std::vector<OpenPosePerson>>>& frames);

}  // namespace hgpt::vision
