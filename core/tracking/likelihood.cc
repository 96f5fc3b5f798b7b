#include "core/tracking/likelihood.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <string>

namespace hgpt {

bool LikelihoodOptions::Check(std::string* error) const {
  if (!(sigma_px > 0.0) || !std::isfinite(sigma_px)) {
    if (error) *error = "sigma_px must be > 0 (got " + std::to_string(sigma_px) + ")";
    return false;
  }
  if (!(confidence_power >= 0.0 && confidence_power <= 4.0)) {
    if (error) *error = "confidence_power must be in [0, 4] (got " + std::to_string(confidence_power) + ")";
    return false;
  }
  return true;
}

namespace {

// Label permutations: identity, hands swapped, feet swapped, both.
constexpr int kPerm[4][kNumExtremities] = {{0, 1, 2, 3, 4}, {0, 2, 1, 3, 4}, {0, 1, 2, 4, 3}, {0, 2, 1, 4, 3}};

template <bool kFreePelvis>
LikelihoodTerm Evaluate(const Extremities2D& predicted_rel_px, const FrameObservation& obs, const Vec2& pelvis_px,
                        const LikelihoodOptions& options) {
  LikelihoodTerm best;
  best.sum_sq_px = std::numeric_limits<double>::infinity();
  // pow(c, 0) is 1 for every c, 0 included: power 0 is the unweighted eq. 23.
  std::array<double, kNumTrackedPoints> weight;
  for (int j = 0; j < kNumTrackedPoints; ++j) weight[j] = std::pow(obs.confidence[j], options.confidence_power);
  for (int p = 0; p < 4; ++p) {
    const bool hs = (p & 1) != 0;
    const bool fs = (p & 2) != 0;
    if ((hs && !options.swap_hands) || (fs && !options.swap_feet)) continue;
    double sum = 0.0;
    double total_weight = 0.0;
    int n = 0;
    Vec2 weighted_sum = Vec2::Zero();
    const auto add = [&](const Vec2& r, double w) {
      sum += w * r.squaredNorm();
      weighted_sum += w * r;
      total_weight += w;
      ++n;
    };
    for (int j = 0; j < kNumExtremities; ++j) {
      if (!obs.visible[j]) continue;
      // Observed point j is compared with the prediction it is assigned to.
      add((obs.points_px[j] - pelvis_px) - predicted_rel_px.col(kPerm[p][j]), weight[j]);
    }
    if (kFreePelvis && obs.visible[kPelvisIndex]) {
      add(obs.points_px[kPelvisIndex] - pelvis_px, weight[kPelvisIndex]);  // predicted at the origin
    }
    // The translation that minimises sum w |r - t|^2 is the weighted mean
    // m = sum w r / W, and sum w |r - m|^2 = sum w |r|^2 - W |m|^2.
    if (kFreePelvis && total_weight > 0.0)
      sum = std::max(0.0, sum - weighted_sum.squaredNorm() / total_weight);
    const std::optional<Vec2> fitted_pelvis =
        !kFreePelvis ? std::optional<Vec2>(pelvis_px)
                     : (total_weight > 0.0 ? std::optional<Vec2>(weighted_sum / total_weight) : std::nullopt);
    // Rescaling every weight by n / W rescales the (translation-minimised)
    // sum by the same factor.
    if (options.confidence_relative && total_weight > 0.0) {
      sum *= n / total_weight;
      total_weight = n;
    }
    if (sum < best.sum_sq_px) {
      best.pelvis_px = fitted_pelvis;
      best.sum_sq_px = sum;
      best.sum_weight = total_weight;
      best.num_points = n;
      best.hands_swapped = hs;
      best.feet_swapped = fs;
    }
  }
  best.log_likelihood = -best.sum_sq_px / (2.0 * options.sigma_px * options.sigma_px);
  return best;
}

}  // namespace

LikelihoodTerm EvaluateLikelihood(const Extremities2D& predicted_rel_px, const FrameObservation& obs,
                                  const Vec2& pelvis_px, const LikelihoodOptions& options) {
  return Evaluate<false>(predicted_rel_px, obs, pelvis_px, options);
}

LikelihoodTerm EvaluateLikelihoodFreePelvis(const Extremities2D& predicted_rel_px, const FrameObservation& obs,
                                            const LikelihoodOptions& options) {
  return Evaluate<true>(predicted_rel_px, obs, Vec2::Zero(), options);
}

std::optional<FrameRay> RayOfFrame(const FrameObservation& obs, double focal_px, const Vec2& principal_point_px) {
  FrameRay ray{focal_px, principal_point_px, Vec2::Zero()};
  if (obs.visible[kPelvisIndex]) {
    ray.anchor_px = obs.points_px[kPelvisIndex];
    return ray;
  }
  int n = 0;
  for (int j = 0; j < kNumExtremities; ++j) {
    if (!obs.visible[j]) continue;
    ray.anchor_px += obs.points_px[j];
    ++n;
  }
  if (n == 0) return std::nullopt;
  ray.anchor_px /= n;
  return ray;
}

FrameObservation SeenBy(const FrameObservation& obs, const RayCamera& camera) {
  FrameObservation out = obs;
  for (int j = 0; j < kNumTrackedPoints; ++j) {
    if (!obs.visible[j]) continue;
    if (!camera.ToVirtual(obs.points_px[j], &out.points_px[j])) {
      out.visible[j] = false;
      out.points_px[j] = Vec2::Zero();
    }
  }
  return out;
}

}  // namespace hgpt
