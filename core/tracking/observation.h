#pragma once
// Per-frame 2-D observations of the five extremities and the pelvis: what the
// detector produces and what `hgptrack track --points` reads.

#include <array>
#include <cstdint>
#include <vector>

#include "core/common/eigen_types.h"

namespace hgpt {

// Index order of kExtremityNames (core/mocap/extremities.h): head, left hand,
// right hand, left foot, right foot, pelvis.
inline constexpr int kHeadIndex = 0;
inline constexpr int kLeftHandIndex = 1;
inline constexpr int kRightHandIndex = 2;
inline constexpr int kLeftFootIndex = 3;
inline constexpr int kRightFootIndex = 4;
inline constexpr int kPelvisIndex = 5;

// Six image points at (0, 0): Eigen's vectors are not zeroed by `{}`.
inline std::array<Vec2, kNumTrackedPoints> ZeroTrackedPoints() {
  std::array<Vec2, kNumTrackedPoints> points;
  points.fill(Vec2::Zero());
  return points;
}

struct FrameObservation {
  uint64_t frame_index = 0;  // frame number in the source, from 0
  int64_t time_ns = 0;       // timestamp of the frame
  std::array<Vec2, kNumTrackedPoints> points_px = ZeroTrackedPoints();  // image pixels, u right, v down; (0, 0) when not visible
  std::array<bool, kNumTrackedPoints> visible{};          // false: the point was not observed
  std::array<double, kNumTrackedPoints> confidence{};     // detector confidence in [0, 1]

  int NumVisibleExtremities() const {
    int n = 0;
    for (int j = 0; j < kNumExtremities; ++j) n += visible[j] ? 1 : 0;
    return n;
  }
};

struct ObservationSequence {
  double fps = 30.0;       // frame rate of the observations
  int image_width = 0;     // 0 when unknown
  int image_height = 0;
  std::vector<FrameObservation> frames;
};

}  // namespace hgpt
