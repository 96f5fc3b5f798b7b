#include "core/gp/pca.h"

#include <Eigen/Eigenvalues>

#include <cmath>
#include <stdexcept>

#include "core/common/error.h"

namespace hgpt {

bool PcaLatentOptions::Check(std::string* error) const {
  if (!(constant_column_tolerance >= 0.0)) {
    if (error) {
      *error = "PcaLatentOptions: constant_column_tolerance must be >= 0 (got " +
               std::to_string(constant_column_tolerance) + ")";
    }
    return false;
  }
  return true;
}

VaryingColumns FindVaryingColumns(const MatX& y, double constant_column_tolerance) {
  if (y.rows() < 1 || y.cols() < 1) throw std::invalid_argument("FindVaryingColumns: empty data");
  VaryingColumns out;
  out.mean = y.colwise().mean().transpose();
  const MatX centred_all = y.rowwise() - out.mean.transpose();
  out.variance = centred_all.array().square().colwise().mean().transpose();
  const double max_var = out.variance.maxCoeff();
  for (Eigen::Index c = 0; c < y.cols(); ++c) {
    if (out.variance[c] > constant_column_tolerance * max_var && out.variance[c] > 0.0) {
      out.kept.push_back(static_cast<int>(c));
    }
  }
  out.centred.resize(y.rows(), static_cast<Eigen::Index>(out.kept.size()));
  for (size_t j = 0; j < out.kept.size(); ++j) {
    out.centred.col(static_cast<Eigen::Index>(j)) = centred_all.col(out.kept[j]);
  }
  return out;
}

VecX UnitVarianceLogWeights(const VaryingColumns& columns) {
  VecX log_w(static_cast<Eigen::Index>(columns.kept.size()));
  for (Eigen::Index j = 0; j < log_w.size(); ++j) log_w[j] = -0.5 * std::log(columns.variance[columns.kept[j]]);
  return log_w;
}

MatX PcaLatentStart(const MatX& y, int latent_dims, const PcaLatentOptions& options) {
  std::string error;
  if (!options.Check(&error)) throw std::invalid_argument(error);
  if (latent_dims < 1) {
    throw std::invalid_argument("PcaLatentStart: latent_dims must be >= 1 (got " +
                                std::to_string(latent_dims) + ")");
  }
  if (y.size() == 0) throw std::invalid_argument("PcaLatentStart: empty data");
  if (!y.allFinite()) throw std::invalid_argument("PcaLatentStart: data contain non-finite values");
  const VaryingColumns columns = FindVaryingColumns(y, options.constant_column_tolerance);
  if (columns.kept.empty()) throw std::invalid_argument("PcaLatentStart: every data column is constant");
  const Eigen::Index d = columns.centred.cols();

  MatX scaled(columns.centred.rows(), d);
  if (options.scaling == PcaColumnScaling::kGpdmWeights) {
    scaled = columns.centred * UnitVarianceLogWeights(columns).array().exp().matrix().asDiagonal();
  } else {
    for (Eigen::Index j = 0; j < d; ++j) {
      scaled.col(j) = columns.centred.col(j) / std::sqrt(columns.variance[columns.kept[j]]);
    }
  }

  // Eigenvectors of the scatter matrix; SelfAdjointEigenSolver sorts the
  // eigenvalues ascending, so component k is column d - 1 - k.
  const Eigen::SelfAdjointEigenSolver<MatX> eig(scaled.transpose() * scaled);
  MatX basis = MatX::Zero(d, latent_dims);
  for (int k = 0; k < latent_dims && k < d; ++k) {
    VecX v = eig.eigenvectors().col(d - 1 - k);
    Eigen::Index arg = 0;
    v.cwiseAbs().maxCoeff(&arg);
    if (v[arg] < 0) v = -v;  // deterministic sign
    basis.col(k) = v;
  }
  MatX x = scaled * basis;
  const double x_rms = std::sqrt(x.array().square().mean());
  if (x_rms > 0.0) x /= x_rms;
  return x;
}

}  // namespace hgpt
