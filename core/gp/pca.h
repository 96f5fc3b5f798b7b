#pragma once
// The PCA start of a latent space (paper 3.1: "X initialised by PCA"): the
// columns of the data that vary, centred and scaled to unit variance, are
// projected on their top principal directions, and the projection is scaled
// to unit RMS. TrainGpdm starts X here; the E1 evaluation rotates or
// perturbs this start (core/eval/regression_eval.h).

#include <string>
#include <vector>

#include "core/common/eigen_types.h"

namespace hgpt {

// How PcaLatentStart scales each kept column to unit variance. Both give
// (column - mean) / std; they differ in the last bits only, and each keeps
// the results of its caller as they were.
enum class PcaColumnScaling {
  // Times exp(log_w) with log_w = -0.5 log(variance): the GPDM's weights W,
  // so the start is the PCA of exactly the W Y that TrainGpdm models.
  kGpdmWeights,
  // Divided by sqrt(variance) (RunRegressionEval's starts).
  kInverseStd,
};

struct PcaLatentOptions {
  // A column is kept when its variance exceeds this fraction of the largest
  // column variance (and zero); the default is GpdmOptions'. >= 0.
  double constant_column_tolerance = 1e-10;
  // See PcaColumnScaling.
  PcaColumnScaling scaling = PcaColumnScaling::kGpdmWeights;

  // Validates every field; the message names the field and the value.
  bool Check(std::string* error) const;
};

// The columns of an N x D data matrix that vary, as TrainGpdm models them.
struct VaryingColumns {
  VecX mean;              // mean of every column (D)
  VecX variance;          // population variance of every column (D)
  std::vector<int> kept;  // ascending indices of the columns with variance
                          // > tolerance * max variance and > 0
  MatX centred;           // the kept columns minus their means (N x kept.size())
};

// The mean, variance and varying columns of `y` (N x D, N >= 1, D >= 1);
// `kept` may come back empty (every column constant).
VaryingColumns FindVaryingColumns(const MatX& y, double constant_column_tolerance);

// The log-weights -0.5 log(variance) of the kept columns (one per column of
// `centred`): exp(log_w) scales each to unit variance (the GPDM's log W).
VecX UnitVarianceLogWeights(const VaryingColumns& columns);

// The N x latent_dims PCA start of `y` (N x D): the kept columns of
// FindVaryingColumns, scaled to unit variance, times the eigenvectors of
// their scatter matrix with the largest eigenvalues (column k: the k-th
// largest), then divided by the RMS of all entries. Column k is the k-th
// principal component, so the columns are orthogonal and each explains as
// much variance as it can. Sign: each eigenvector is flipped so that its
// entry of largest magnitude is positive, which makes the result
// deterministic (when two entries tie to rounding, rounding decides). When latent_dims exceeds the kept
// columns the extra columns are zero. Throws std::invalid_argument for
// latent_dims < 1, an empty or non-finite y, bad options or when every
// column is constant.
MatX PcaLatentStart(const MatX& y, int latent_dims, const PcaLatentOptions& options = {});

}  // namespace hgpt
