#pragma once
// From other tools' body keypoints (OpenPose BODY_25, MediaPipe Pose) to our
// six tracked points (docs/formats.md: Keypoints of other tools). Our head is
// the head top and our hands the finger tips; those tools give the nose and
// the wrists (or index knuckles). The correction below moves their points to
// ours with a few coefficients measured on rendered CMU bodies
// (bench/keypoint_offsets.cc).

#include <string>

#include "core/common/eigen_types.h"
#include "core/tracking/observation.h"

namespace hgpt::vision {

// One keypoint of another tool, in pixels (u right, v down, integer values
// are pixel centres). present = false: the tool did not find it.
struct Keypoint2D {
  Vec2 px = Vec2::Zero();
  double confidence = 0.0;  // the tool's score, capped to [0, 1] by the readers
  bool present = false;
};

// The keypoints the mapping uses, whatever the tool. neck is OpenPose's Neck
// or the shoulders' midpoint; mid_hip OpenPose's MidHip or the hips' midpoint;
// l_hand / r_hand the wrists (OpenPose) or the index landmarks (MediaPipe);
// l_toe / r_toe the big toes or MediaPipe's foot_index.
struct BodyKeypoints {
  Keypoint2D nose, neck, mid_hip;
  Keypoint2D l_elbow, l_hand, r_elbow, r_hand;
  Keypoint2D l_toe, r_toe;
};

// The corrections, in image vectors of the body itself, so they follow its
// size and its orientation in the image (docs/formats.md: Mapping to our six points):
//   head   = nose + head_up * (neck - mid_hip) + head_along * (nose - neck)
//   hand   = hand + hand_extension * (hand - elbow)
//   pelvis = mid_hip + pelvis_up * (neck - mid_hip)
//   foot   = toe
// A point whose formula uses a keypoint the tool did not find is not seen.
struct KeypointCorrection {
  double head_up = 0.0;         // per unit of (neck - mid_hip); any finite value
  double head_along = 0.0;      // per unit of (nose - neck); any finite value
  double hand_extension = 0.0;  // per unit of (hand - elbow); any finite value
  double pelvis_up = 0.0;       // per unit of (neck - mid_hip); any finite value
  bool Check(std::string* error) const;
};

// The plain mapping: head = nose, hands = wrists / index, pelvis = mid-hip.
KeypointCorrection NoKeypointCorrection();
// OpenPose BODY_25, coefficients fitted by bench/keypoint_offsets on 35_01.
KeypointCorrection MeasuredBody25Correction();
// MediaPipe Pose: the head and pelvis terms of BODY_25 (the same nose, the
// shoulders' and hips' midpoints); its index landmarks are used as the hand
// tips without a correction (not measured).
KeypointCorrection MeasuredMediaPipeCorrection();

// Our six points of one frame from a tool's keypoints (frame_index and
// time_ns are left 0). A point's confidence is the smallest confidence of the
// keypoints its formula uses.
FrameObservation MapToTrackedPoints(const BodyKeypoints& body, const KeypointCorrection& correction);

// How the readers of other tools' files build a sequence.
struct ForeignPointsOptions {
  double fps = 30.0;      // rate of the frames (the files do not hold it); > 0
  int image_width = 0;    // pixels; MediaPipe needs it (> 0) to denormalise; [0, 1000000]
  int image_height = 0;   // pixels; as image_width
  bool correct = true;    // apply the measured correction (false: the plain mapping)
  double min_visibility = 0.5;  // MediaPipe: a landmark below this visibility is not seen; [0, 1]
  bool Check(std::string* error) const;
};

}  // namespace hgpt::vision
