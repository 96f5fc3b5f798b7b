#pragma once
// Weights and resampling of the particle filter (paper eq. 16-18). All
// serial and deterministic: these feed decisions (docs/conventions.md).

#include <vector>

namespace hgpt {

// Turns log-weights into normalised weights (sum 1) with the max-shift trick.
// Returns log of the mean unnormalised weight (the frame's evidence). Throws
// std::invalid_argument if a log-weight is NaN or all are -inf.
double NormalizeLogWeights(const std::vector<double>& log_weights, std::vector<double>* weights);

// 1 / sum w_i^2 for normalised weights.
double EffectiveSampleSize(const std::vector<double>& weights);

// Systematic resampling: N survivors at positions (u0 + k) / N of the
// weights' cumulative sum, u0 in [0, 1). Output indices are non-decreasing.
void SystematicResample(const std::vector<double>& weights, double u0, std::vector<int>* indices);

}  // namespace hgpt
