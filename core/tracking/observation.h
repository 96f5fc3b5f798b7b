#pragma once
// Per-frame 2-D observations of the five extremities and the pelvis: what the
// detector produces and what `hgptrack track --points` reads.

#include <algorithm>
#include <array>
#include <cstdint>
#include <optional>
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

// The product's one palette of the six points, BGR 0-255, in index order
// (detections, rendered truth, the GUI): head yellow, left hand orange, right
// hand blue, left foot red, right foot purple, pelvis green.
inline constexpr std::array<std::array<int, 3>, kNumTrackedPoints> kTrackedPointColorsBgr = {{
    {0, 255, 255}, {0, 96, 255}, {255, 128, 0}, {64, 0, 224}, {224, 64, 160}, {0, 224, 0}}};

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

// The body's height in the image: the distance from the head top to the
// farther of the visible foot tips; empty unless the head top and a foot
// tip are seen.
inline std::optional<double> ObservedBodyHeightPx(const FrameObservation& obs) {
  if (!obs.visible[kHeadIndex]) return std::nullopt;
  std::optional<double> height;
  for (int j : {kLeftFootIndex, kRightFootIndex})
    if (obs.visible[j]) height = std::max(height.value_or(0.0), (obs.points_px[j] - obs.points_px[kHeadIndex]).norm());
  return height;
}

struct ObservationSequence {
  double fps = 30.0;       // frame rate of the observations
  int image_width = 0;     // 0 when unknown
  int image_height = 0;
  std::vector<FrameObservation> frames;
};

}  // namespace hgpt
