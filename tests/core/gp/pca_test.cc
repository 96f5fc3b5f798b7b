// The PCA latent start (core/gp/pca.h) against an independent reference, the
// SVD of the standardised data: same subspace and components up to sign,
// orthogonal columns that explain the variance in order, the documented sign
// rule, unit RMS, determinism.
#include "core/gp/pca.h"

#include <gtest/gtest.h>

#include <Eigen/SVD>

#include <cmath>
#include <stdexcept>

#include "tests/core/gp/gp_test_util.h"

namespace hgpt {
namespace {

// N x 7 data: six columns mixed from three latent dimensions of distinct
// spread plus noise, one of them (index 6) 40 times larger and offset, and a
// constant column (index 2).
MatX TestData(uint64_t key, int n = 60) {
  GpRandom random = test::TestRandom(key);
  const MatX latent = random.NormalMatrix(n, 3) * Eigen::Vector3d(3.0, 1.5, 0.7).asDiagonal();
  const MatX mix = random.NormalMatrix(3, 6);
  const MatX varying = latent * mix + 0.05 * random.NormalMatrix(n, 6);
  MatX y(n, 7);
  y.col(0) = varying.col(0);
  y.col(1) = varying.col(1);
  y.col(2).setConstant(4.25);
  y.col(3) = varying.col(2);
  y.col(4) = varying.col(3);
  y.col(5) = varying.col(4);
  y.col(6) = (40.0 * varying.col(5)).array() + 12.0;
  return y;
}

// The reference: standardise the varying columns, take the right singular
// vectors of the largest singular values, project, scale to unit RMS.
struct Reference {
  MatX standardised;  // N x kept
  MatX x;             // N x q, signs as the SVD gives them
  VecX top_variance;  // variance along each of the q components
};

Reference SvdReference(const MatX& y, int q) {
  std::vector<int> kept;
  for (Eigen::Index c = 0; c < y.cols(); ++c) {
    const double sd = std::sqrt((y.col(c).array() - y.col(c).mean()).square().mean());
    if (sd > 1e-9) kept.push_back(static_cast<int>(c));
  }
  Reference ref;
  ref.standardised.resize(y.rows(), static_cast<Eigen::Index>(kept.size()));
  for (size_t j = 0; j < kept.size(); ++j) {
    const VecX c = y.col(kept[j]).array() - y.col(kept[j]).mean();
    ref.standardised.col(static_cast<Eigen::Index>(j)) = c / std::sqrt(c.squaredNorm() / y.rows());
  }
  const Eigen::JacobiSVD<MatX> svd(ref.standardised, Eigen::ComputeThinV);
  ref.x = ref.standardised * svd.matrixV().leftCols(q);
  ref.top_variance = svd.singularValues().head(q).array().square() / y.rows();
  ref.x /= std::sqrt(ref.x.array().square().mean());
  return ref;
}

TEST(PcaLatentStartTest, MatchesTheSvdOfTheStandardisedDataUpToSign) {
  const MatX y = TestData(501);
  const int q = 3;
  const Reference ref = SvdReference(y, q);
  for (PcaColumnScaling scaling : {PcaColumnScaling::kGpdmWeights, PcaColumnScaling::kInverseStd}) {
    PcaLatentOptions options;
    options.scaling = scaling;
    const MatX x = PcaLatentStart(y, q, options);
    ASSERT_EQ(x.rows(), y.rows());
    ASSERT_EQ(x.cols(), q);
    for (int k = 0; k < q; ++k) {
      const double sign = x.col(k).dot(ref.x.col(k)) >= 0.0 ? 1.0 : -1.0;
      EXPECT_LT((x.col(k) - sign * ref.x.col(k)).cwiseAbs().maxCoeff(), 1e-9) << "component " << k;
    }
  }
}

TEST(PcaLatentStartTest, ColumnsAreOrthogonalAndExplainTheVarianceInOrder) {
  const MatX y = TestData(502);
  const int q = 3;
  const MatX x = PcaLatentStart(y, q);
  const Reference ref = SvdReference(y, q);
  EXPECT_NEAR(std::sqrt(x.array().square().mean()), 1.0, 1e-12);  // unit RMS
  const MatX gram = x.transpose() * x;
  for (int a = 0; a < q; ++a) {
    EXPECT_NEAR(x.col(a).mean(), 0.0, 1e-12);
    for (int b = 0; b < q; ++b) {
      if (a != b) {
        EXPECT_NEAR(gram(a, b) / std::sqrt(gram(a, a) * gram(b, b)), 0.0, 1e-10);
      }
    }
    if (a > 0) {
      EXPECT_GT(gram(a - 1, a - 1), gram(a, a));
    }
  }
  // Share of the projected variance per component = the reference's
  // eigenvalue share (the RMS scaling is common to all columns).
  const VecX share = gram.diagonal() / gram.trace();
  const VecX expected = ref.top_variance / ref.top_variance.sum();
  EXPECT_LT((share - expected).cwiseAbs().maxCoeff(), 1e-10);
  // The three components hold nearly all the variance of this data.
  EXPECT_GT(ref.top_variance.sum() / ref.standardised.cols(), 0.99);
}

// Sign rule: the direction of component k in the standardised data space,
// standardised^T x_k (a positive multiple of the eigenvector), has its entry
// of largest magnitude positive.
TEST(PcaLatentStartTest, SignRuleMakesTheLargestDirectionEntryPositive) {
  for (uint64_t key : {503u, 504u, 505u}) {
    const MatX y = TestData(key);
    const Reference ref = SvdReference(y, 3);
    const MatX x = PcaLatentStart(y, 3);
    for (int k = 0; k < 3; ++k) {
      const VecX direction = ref.standardised.transpose() * x.col(k);
      Eigen::Index arg = 0;
      direction.cwiseAbs().maxCoeff(&arg);
      EXPECT_GT(direction[arg], 0.0) << "key " << key << " component " << k;
    }
    // The rule fixes the direction, not the latent values: negated data
    // have the same directions, so their start is exactly the negated start.
    EXPECT_EQ(PcaLatentStart(-y, 3), -x) << key;
  }
}

TEST(PcaLatentStartTest, IsDeterministicAndTheTwoScalingsAgreeToRounding) {
  const MatX y = TestData(506);
  EXPECT_EQ(PcaLatentStart(y, 3), PcaLatentStart(y, 3));
  PcaLatentOptions inverse_std;
  inverse_std.scaling = PcaColumnScaling::kInverseStd;
  EXPECT_LT((PcaLatentStart(y, 3) - PcaLatentStart(y, 3, inverse_std)).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(PcaLatentStartTest, ConstantColumnsAreDroppedAndExtraDimensionsAreZero) {
  const MatX y = TestData(507);
  const VaryingColumns columns = FindVaryingColumns(y, 1e-10);
  EXPECT_EQ(columns.kept, (std::vector<int>{0, 1, 3, 4, 5, 6}));
  EXPECT_EQ(columns.centred.cols(), 6);
  EXPECT_NEAR(columns.mean[2], 4.25, 1e-15);
  EXPECT_EQ(columns.variance[2], 0.0);
  const VecX log_w = UnitVarianceLogWeights(columns);
  for (Eigen::Index j = 0; j < log_w.size(); ++j) {
    EXPECT_NEAR((columns.centred.col(j) * std::exp(log_w[j])).squaredNorm() / y.rows(), 1.0, 1e-12);
  }
  // A tolerance above the other columns' share of the largest variance
  // (column 6's, 1600 times theirs in scale) drops them.
  EXPECT_LT(FindVaryingColumns(y, 0.9).kept.size(), columns.kept.size());

  // Two varying columns, four latent dimensions: the last two are zero.
  MatX two(30, 3);
  for (int i = 0; i < 30; ++i) two.row(i) << std::sin(0.3 * i), 1.0, std::cos(0.7 * i);
  const MatX x = PcaLatentStart(two, 4);
  ASSERT_EQ(x.cols(), 4);
  EXPECT_GT(x.col(1).norm(), 0.0);
  EXPECT_EQ(x.col(2).norm(), 0.0);
  EXPECT_EQ(x.col(3).norm(), 0.0);
}

TEST(PcaLatentStartTest, BadInputIsRejected) {
  const MatX y = TestData(508);
  EXPECT_THROW(PcaLatentStart(y, 0), std::invalid_argument);
  EXPECT_THROW(PcaLatentStart(MatX(), 3), std::invalid_argument);
  EXPECT_THROW(PcaLatentStart(MatX::Constant(10, 3, 2.0), 3), std::invalid_argument);
  MatX bad = y;
  bad(3, 1) = std::nan("");
  EXPECT_THROW(PcaLatentStart(bad, 3), std::invalid_argument);
  PcaLatentOptions options;
  options.constant_column_tolerance = -1.0;
  std::string error;
  EXPECT_FALSE(options.Check(&error));
  EXPECT_NE(error.find("constant_column_tolerance must be >= 0 (got -1"), std::string::npos) << error;
  EXPECT_THROW(PcaLatentStart(y, 3, options), std::invalid_argument);
}

}  // namespace
}  // namespace hgpt
