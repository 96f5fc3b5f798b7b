#include "vision/io/keypoint_mapping.h"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <tuple>
#include <utility>

#include "core/common/check_option.h"

namespace hgpt::vision {

bool KeypointCorrection::Check(std::string* error) const {
  for (const auto& [name, value] : {std::pair<const char*, double>{"head_up", head_up},
                                    {"head_along", head_along},
                                    {"hand_extension", hand_extension},
                                    {"pelvis_up", pelvis_up}}) {
    if (!std::isfinite(value)) return FailField(error, name, "finite", value);
  }
  return true;
}

bool ForeignPointsOptions::Check(std::string* error) const {
  if (!(fps > 0.0) || !std::isfinite(fps)) return FailField(error, "fps", "> 0", fps);
  if (image_width < 0 || image_width > 1000000) return FailField(error, "image_width", "in [0, 1000000]", image_width);
  if (image_height < 0 || image_height > 1000000)
    return FailField(error, "image_height", "in [0, 1000000]", image_height);
  if (!(min_visibility >= 0.0 && min_visibility <= 1.0))
    return FailField(error, "min_visibility", "in [0, 1]", min_visibility);
  return true;
}

KeypointCorrection NoKeypointCorrection() { return {}; }

KeypointCorrection MeasuredBody25Correction() {
  // Least squares over 35_01 rendered at 16 views (`keypoint_offsets fit`,
  // bench/keypoint_offsets.cc). Mean error on 35_02 at the same views, plain
  // -> corrected: head 11.5 -> 1.1 px, hands 15.1 / 16.8 -> 2.1 / 2.8 px,
  // pelvis 12.1 -> 2.1 px, for a torso of 57 px (docs/formats.md: Mapping to
  // our six points).
  KeypointCorrection c;
  c.head_up = 0.3635;
  c.head_along = -0.6189;
  c.hand_extension = 0.7231;
  c.pelvis_up = 0.2090;
  return c;
}

KeypointCorrection MeasuredMediaPipeCorrection() {
  KeypointCorrection c = MeasuredBody25Correction();
  c.hand_extension = 0.0;
  return c;
}

namespace {

// Sets point j from `px` when every keypoint it needs is present.
void SetPoint(FrameObservation* obs, int j, const Vec2& px, std::initializer_list<const Keypoint2D*> needs) {
  double confidence = 1.0;
  for (const Keypoint2D* k : needs) {
    if (!k->present) return;
    confidence = std::min(confidence, k->confidence);
  }
  obs->points_px[j] = px;
  obs->visible[j] = true;
  obs->confidence[j] = std::clamp(confidence, 0.0, 1.0);
}

}  // namespace

FrameObservation MapToTrackedPoints(const BodyKeypoints& b, const KeypointCorrection& c) {
  FrameObservation obs;
  const Vec2 torso_up = b.neck.px - b.mid_hip.px;
  // Head.
  {
    const bool uses_torso = c.head_up != 0.0;
    const bool uses_neck = c.head_up != 0.0 || c.head_along != 0.0;
    const Vec2 head = b.nose.px + c.head_up * torso_up + c.head_along * (b.nose.px - b.neck.px);
    if (uses_torso) {
      SetPoint(&obs, kHeadIndex, head, {&b.nose, &b.neck, &b.mid_hip});
    } else if (uses_neck) {
      SetPoint(&obs, kHeadIndex, head, {&b.nose, &b.neck});
    } else {
      SetPoint(&obs, kHeadIndex, head, {&b.nose});
    }
  }
  // Hands.
  for (const auto& [j, hand, elbow] : {std::tuple<int, const Keypoint2D*, const Keypoint2D*>{kLeftHandIndex, &b.l_hand, &b.l_elbow},
                                       {kRightHandIndex, &b.r_hand, &b.r_elbow}}) {
    if (c.hand_extension != 0.0) {
      SetPoint(&obs, j, hand->px + c.hand_extension * (hand->px - elbow->px), {hand, elbow});
    } else {
      SetPoint(&obs, j, hand->px, {hand});
    }
  }
  SetPoint(&obs, kLeftFootIndex, b.l_toe.px, {&b.l_toe});
  SetPoint(&obs, kRightFootIndex, b.r_toe.px, {&b.r_toe});
  if (c.pelvis_up != 0.0) {
    SetPoint(&obs, kPelvisIndex, b.mid_hip.px + c.pelvis_up * torso_up, {&b.mid_hip, &b.neck});
  } else {
    SetPoint(&obs, kPelvisIndex, b.mid_hip.px, {&b.mid_hip});
  }
  return obs;
}

}  // namespace hgpt::vision
