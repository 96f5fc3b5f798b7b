// GPDM (paper 3.1, eq. 6-9, 19-22; objective of docs/design.md section 3).
#include "core/gp/gpdm.h"

#include <gtest/gtest.h>
#include <tbb/parallel_for.h>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include <cmath>
#include <cstdio>

#include "core/common/error.h"
#include "tests/core/gp/gp_test_util.h"

namespace hgpt {
namespace {

constexpr double kPi = 3.141592653589793;

// A figure-eight (with a third coordinate so the crossing is not a crossing
// in 3-D), `laps` laps of `per_lap` frames, embedded in `dim` dimensions by a
// random linear map plus noise, and two constant columns appended.
struct Synthetic {
  MatX clean;  // N x (dim + 2), noise-free
  MatX noisy;  // N x (dim + 2)
};
Synthetic MakeFigureEight(int per_lap, int laps, int dim, double noise, GpRandom* random) {
  const int n = per_lap * laps;
  MatX z(n, 3);
  for (int i = 0; i < n; ++i) {
    const double t = 2 * kPi * i / per_lap;
    z.row(i) << std::sin(t), std::sin(t) * std::cos(t), 0.5 * std::cos(t);
  }
  const MatX map = random->NormalMatrix(3, dim);
  Synthetic s;
  s.clean.resize(n, dim + 2);
  s.clean.leftCols(dim) = z * map;
  s.clean.col(dim).setConstant(3.5);
  s.clean.col(dim + 1).setConstant(-1.25);
  s.noisy = s.clean;
  s.noisy.leftCols(dim) += noise * random->NormalMatrix(n, dim);
  return s;
}

// L of docs/design.md section 3 written out independently: dense kernels from
// the printed eq. 8, 9, determinants by LU.
double DirectObjective(const MatX& y, const std::vector<int>& lengths, const MatX& x,
                       const VecX& la, const VecX& lb, const VecX& lw, double lambda) {
  const VecX a = la.array().exp(), b = lb.array().exp(), w = lw.array().exp();
  const int n = static_cast<int>(x.rows());
  const int q = static_cast<int>(x.cols());
  const int d = static_cast<int>(y.cols());
  MatX ky(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      ky(i, j) = b[0] * std::exp(-b[1] / 2 * (x.row(i) - x.row(j)).squaredNorm()) +
                 (i == j ? 1.0 / b[2] : 0.0);
  std::vector<int> in, out, first;
  int start = 0;
  for (int len : lengths) {
    first.push_back(start);
    for (int k = 1; k < len; ++k) {
      in.push_back(start + k - 1);
      out.push_back(start + k);
    }
    start += len;
  }
  const int m = static_cast<int>(in.size());
  MatX kx(m, m), xout(m, q);
  for (int i = 0; i < m; ++i) {
    xout.row(i) = x.row(out[i]);
    for (int j = 0; j < m; ++j)
      kx(i, j) = a[0] * std::exp(-a[1] / 2 * (x.row(in[i]) - x.row(in[j])).squaredNorm()) +
                 a[2] * x.row(in[i]).dot(x.row(in[j])) + (i == j ? 1.0 / a[3] : 0.0);
  }
  const Eigen::FullPivLU<MatX> lu_y(ky), lu_x(kx);
  const MatX yw = y * w.asDiagonal();
  double l = 0.5 * d * std::log(lu_y.determinant()) +
             0.5 * (yw.transpose() * lu_y.solve(yw)).trace() - n * lw.sum();
  l += lambda * (0.5 * q * std::log(lu_x.determinant()) +
                 0.5 * (xout.transpose() * lu_x.solve(xout)).trace());
  for (int f : first) l += 0.5 * x.row(f).squaredNorm();
  return l + la.sum() + lb.sum();
}

struct ObjectiveCase {
  std::vector<int> lengths;
  bool balanced;
};

TEST(GpdmTest, ObjectiveAndGradientMatchDirectFormulaAndFiniteDifferences) {
  GpRandom random = test::TestRandom(301);
  const ObjectiveCase cases[] = {{{12}, false}, {{12}, true}, {{7, 5, 4}, false}, {{7, 5, 4}, true}};
  for (const ObjectiveCase& c : cases) {
    int n = 0;
    for (int len : c.lengths) n += len;
    const int d = 5, q = 3;
    const MatX y = random.NormalMatrix(n, d);
    const double lambda = c.balanced ? double(d) / q : 1.0;
    const GpdmObjective objective(y, c.lengths, q, lambda);
    for (int trial = 0; trial < 2; ++trial) {
      const MatX x = random.NormalMatrix(n, q);
      VecX la(4), lb(3), lw(d);
      for (int i = 0; i < 4; ++i) la[i] = random.Uniform(-1.0, 1.0);
      for (int i = 0; i < 3; ++i) lb[i] = random.Uniform(-1.0, 1.0);
      for (int i = 0; i < d; ++i) lw[i] = random.Uniform(-0.5, 0.5);
      const VecX p = objective.Pack(x, la, lb, lw);
      VecX analytic;
      const double value = objective.Evaluate(p, &analytic);
      EXPECT_NEAR(value, DirectObjective(y, c.lengths, x, la, lb, lw, lambda),
                  1e-9 * std::abs(value));
      const VecX numeric = test::NumericGradient(
          [&](const VecX& pp) { return objective.Evaluate(pp, nullptr); }, p);
      const std::string what = std::string(c.balanced ? "balanced" : "standard") + ", " +
                               std::to_string(c.lengths.size()) + " sequence(s)";
      EXPECT_LT(test::RelativeError(analytic, numeric), 1e-5) << what;
      EXPECT_LT(test::MaxEntryRelativeError(analytic, numeric), 1e-5) << what;
      // Each block separately (X, ln alpha, ln beta, ln W), so a wrong small
      // block cannot hide behind a large one.
      const Eigen::Index nx = n * q;
      const std::pair<Eigen::Index, Eigen::Index> blocks[] = {
          {0, nx}, {nx, 4}, {nx + 4, 3}, {nx + 7, d}};
      for (const auto& [start, len] : blocks) {
        EXPECT_LT(test::RelativeError(analytic.segment(start, len), numeric.segment(start, len)),
                  1e-5)
            << what << " block at " << start;
      }
    }
  }
}

// The soft box on ln alpha4 and ln beta3 (docs/design.md: Convergence):
// zero inside, N D/2 (excess)^2 beyond, with its gradient checked like the
// rest of L, in the exact and the sparse objective.
TEST(GpdmTest, NoisePrecisionBoxAddsItsPenaltyAndGradient) {
  GpRandom random = test::TestRandom(303);
  const std::vector<int> lengths{9, 7};
  const int n = 16, d = 4, q = 3;
  const MatX y = random.NormalMatrix(n, d);
  for (bool sparse : {false, true}) {
    GpdmObjective free(y, lengths, q, 1.0, {}, sparse ? std::vector<int>{1, 5, 9, 13} : std::vector<int>{},
                       sparse ? std::vector<int>{0, 4, 10, 12} : std::vector<int>{});
    GpdmObjective boxed = free;
    boxed.SetNoiseBox(0.5, 0.25);
    const MatX x = random.NormalMatrix(n, q);
    VecX la(4), lb(3), lw = VecX::Zero(d);
    la << 0.1, -0.2, -1.0, 1.5;  // ln alpha4 1 over its bound
    lb << 0.2, 0.1, 0.75;        // ln beta3 0.5 over
    const VecX p = boxed.Pack(x, la, lb, lw);
    VecX analytic;
    const double value = boxed.Evaluate(p, &analytic);
    EXPECT_NEAR(value - free.Evaluate(p, nullptr), 0.5 * n * d * (1.0 + 0.25), 1e-9 * std::abs(value));
    const VecX numeric = test::NumericGradient([&](const VecX& pp) { return boxed.Evaluate(pp, nullptr); }, p);
    EXPECT_LT(test::RelativeError(analytic, numeric), 1e-6) << (sparse ? "sparse" : "exact");
    EXPECT_LT(test::MaxEntryRelativeError(analytic, numeric), 1e-5) << (sparse ? "sparse" : "exact");
    // Inside the box nothing changes.
    la[3] = 0.4;
    lb[2] = 0.2;
    const VecX inside = boxed.Pack(x, la, lb, lw);
    EXPECT_EQ(boxed.Evaluate(inside, nullptr), free.Evaluate(inside, nullptr));
  }
}

// The shape box (docs/design.md: Convergence): inverse widths ln alpha2,
// ln beta2 bounded above, variances ln alpha1, ln alpha3, ln beta1 below,
// the same N D/2 (excess)^2 as the noise box, with its gradient.
TEST(GpdmTest, ShapeBoxAddsItsPenaltyAndGradient) {
  GpRandom random = test::TestRandom(304);
  const std::vector<int> lengths{9, 7};
  const int n = 16, d = 4, q = 3;
  const MatX y = random.NormalMatrix(n, d);
  for (bool sparse : {false, true}) {
    GpdmObjective free(y, lengths, q, 1.0, {}, sparse ? std::vector<int>{1, 5, 9, 13} : std::vector<int>{},
                       sparse ? std::vector<int>{0, 4, 10, 12} : std::vector<int>{});
    GpdmObjective boxed = free;
    boxed.SetShapeBox(/*max_log_inverse_width=*/0.5, /*min_log_variance=*/-1.0);
    const MatX x = random.NormalMatrix(n, q);
    VecX la(4), lb(3), lw = VecX::Zero(d);
    la << -1.5, 1.0, -1.25, 1.5;  // alpha1 0.5 under, alpha2 0.5 over, alpha3 0.25 under; alpha4 free
    lb << -2.0, 0.75, 3.0;        // beta1 1 under, beta2 0.25 over; beta3 free
    const VecX p = boxed.Pack(x, la, lb, lw);
    VecX analytic;
    const double value = boxed.Evaluate(p, &analytic);
    const double squares = 0.25 + 0.25 + 0.0625 + 1.0 + 0.0625;
    EXPECT_NEAR(value - free.Evaluate(p, nullptr), 0.5 * n * d * squares, 1e-9 * std::abs(value));
    const VecX numeric = test::NumericGradient([&](const VecX& pp) { return boxed.Evaluate(pp, nullptr); }, p);
    EXPECT_LT(test::RelativeError(analytic, numeric), 1e-6) << (sparse ? "sparse" : "exact");
    EXPECT_LT(test::MaxEntryRelativeError(analytic, numeric), 1e-5) << (sparse ? "sparse" : "exact");
    la << -0.5, 0.4, -0.9, 5.0;
    lb << 0.0, 0.5, 5.0;
    const VecX inside = boxed.Pack(x, la, lb, lw);
    EXPECT_EQ(boxed.Evaluate(inside, nullptr), free.Evaluate(inside, nullptr));
  }
}

TEST(GpdmTest, TransitionsStayWithinSequences) {
  const MatX y = MatX::Random(9, 2);
  const GpdmObjective objective(y, {4, 2, 3}, 3, 1.0);
  EXPECT_EQ(objective.in_index(), (std::vector<int>{0, 1, 2, 4, 6, 7}));
  EXPECT_EQ(objective.out_index(), (std::vector<int>{1, 2, 3, 5, 7, 8}));
  EXPECT_EQ(objective.first_index(), (std::vector<int>{0, 4, 6}));
  EXPECT_THROW(GpdmObjective(y, {4, 1, 4}, 3, 1.0), std::invalid_argument);
  EXPECT_THROW(GpdmObjective(y, {4, 4}, 3, 1.0), std::invalid_argument);
}

class GpdmTrainedTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    GpRandom random = test::TestRandom(302);
    data_ = new Synthetic(MakeFigureEight(40, 2, 30, 0.05, &random));
    GpdmOptions options;
    events_ = new std::vector<ProgressEvent>();
    model_ = new GpdmModel(TrainGpdm(data_->noisy, options, [](const ProgressEvent& e) {
      events_->push_back(e);
    }));
  }
  static void TearDownTestSuite() {
    delete model_;
    delete data_;
    delete events_;
  }
  static Synthetic* data_;
  static GpdmModel* model_;
  static std::vector<ProgressEvent>* events_;
};
Synthetic* GpdmTrainedTest::data_ = nullptr;
GpdmModel* GpdmTrainedTest::model_ = nullptr;
std::vector<ProgressEvent>* GpdmTrainedTest::events_ = nullptr;

TEST_F(GpdmTrainedTest, RolloutFromFirstPointReproducesTheData) {
  const GpdmModel& m = *model_;
  const GpdmTrainingSummary& t = m.training();
  std::printf("objective %.3f -> %.3f, %d iterations, %s, %.2f s, smoothness %.4f\n",
              t.initial_objective, t.objective, t.iterations, StopReasonName(t.reason).c_str(),
              t.time_s, m.LatentSmoothness());
  EXPECT_LT(t.objective, t.initial_objective);
  const int n = m.NumFrames();
  const MatX path = m.SimulateLatent(m.latent().row(0).transpose(), n);  // eq. 19
  const MatX y = m.Reconstruct(path);                                    // eq. 20, 22
  const double signal_rms = std::sqrt(
      (data_->clean.leftCols(30).rowwise() - data_->clean.leftCols(30).colwise().mean())
          .array()
          .square()
          .mean());
  const double rms = std::sqrt((y - data_->clean).array().square().mean());
  std::printf("rollout rms %.4f signal rms %.4f\n", rms, signal_rms);
  EXPECT_LT(rms, 0.1 * signal_rms);
}

TEST_F(GpdmTrainedTest, ConstantColumnsAreKeptAsConstants) {
  const GpdmModel& m = *model_;
  EXPECT_EQ(m.DataDim(), 32);
  EXPECT_EQ(m.constant_columns(), (std::vector<int>{30, 31}));
  EXPECT_EQ(m.kept_columns().size(), 30u);
  EXPECT_TRUE(m.log_w().allFinite());
  EXPECT_LT(m.log_w().cwiseAbs().maxCoeff(), 10.0);
  VecX y(32);
  m.MeanObservation(LatentPoint(0.3, -2.0, 1.0), y);
  EXPECT_EQ(y[30], 3.5);
  EXPECT_EQ(y[31], -1.25);
}

TEST_F(GpdmTrainedTest, ReportsEveryIteration) {
  const GpdmTrainingSummary& t = model_->training();
  ASSERT_EQ(events_->size(), static_cast<size_t>(t.iterations));
  for (size_t i = 0; i < events_->size(); ++i) {
    EXPECT_EQ((*events_)[i].done, static_cast<int64_t>(i + 1));
    EXPECT_EQ((*events_)[i].value_name, "objective");
  }
  EXPECT_GE(events_->back().value, t.objective);
  EXPECT_GT(t.time_s, 0.0);
  EXPECT_GE(t.evaluations, t.iterations);
}

TEST_F(GpdmTrainedTest, MeansFromPrecomputedAEqualDirectCholeskySolves) {
  const GpdmModel& m = *model_;
  const MatX& x = m.latent();
  MatX x_in(m.in_index().size(), 3), x_out(m.out_index().size(), 3);
  for (size_t i = 0; i < m.in_index().size(); ++i) {
    x_in.row(i) = x.row(m.in_index()[i]);
    x_out.row(i) = x.row(m.out_index()[i]);
  }
  MatX kx, ky;
  m.dynamics_kernel().Matrix(x_in, &kx);
  kx.diagonal().array() += m.jitter_x();
  m.observation_kernel().Matrix(x, &ky);
  ky.diagonal().array() += m.jitter_y();
  const Eigen::LLT<MatX> llt_x(kx), llt_y(ky);
  // The two evaluation orders (A^T k versus Y^T (K^-1 k)) round differently
  // by about eps * cond(K); learned K_Y are often ill-conditioned (cond ~1e8
  // here), so the tolerance follows the condition number.
  const auto cond = [](const MatX& k) {
    const Eigen::SelfAdjointEigenSolver<MatX> eig(k);
    return eig.eigenvalues().maxCoeff() / eig.eigenvalues().minCoeff();
  };
  const double tol_x = 100 * 2.2e-16 * cond(kx);
  const double tol_y = 100 * 2.2e-16 * cond(ky);
  const MatX y_centred = data_->noisy.leftCols(30).rowwise() - m.data_mean().head(30).transpose();
  GpRandom random = test::TestRandom(303);
  for (int k = 0; k < 10; ++k) {
    const LatentPoint xs = x.row(5 * k).transpose() + 0.2 * random.NormalMatrix(3, 1).col(0);
    VecX kv(x_in.rows()), ku(x.rows());
    m.dynamics_kernel().CrossVector(xs, x_in, kv);
    m.observation_kernel().CrossVector(xs, x, ku);
    // eq. 21: mu_X = X_out^T K_X^-1 k_X(x); eq. 22: mu_Y = mean + Y^T K_Y^-1 k_Y(x).
    const VecX mu_x = x_out.transpose() * llt_x.solve(kv);
    const VecX mu_y = m.data_mean().head(30) + y_centred.transpose() * llt_y.solve(ku);
    const LatentPoint fast_x = m.MeanDynamics(xs);
    EXPECT_LT((fast_x - mu_x).norm(), tol_x * std::max(1.0, mu_x.norm()));
    VecX fast_y(32), any_y(32), any_x(3);
    m.MeanObservation(xs, fast_y);
    EXPECT_LT((fast_y.head(30) - mu_y).norm(), tol_y * std::max(1.0, mu_y.norm()));
    m.MeanObservationAnyDim(xs, any_y);
    m.MeanDynamicsAnyDim(xs, any_x);
    EXPECT_EQ(any_y, fast_y);
    EXPECT_LT((LatentPoint(any_x) - fast_x).norm(), 1e-14 * std::max(1.0, fast_x.norm()));
  }
}

TEST_F(GpdmTrainedTest, SimulationNearestFrameAndVariances) {
  const GpdmModel& m = *model_;
  const LatentPoint start = m.TrainingLatent(7);
  const MatX path = m.SimulateLatent(start, 5);
  ASSERT_EQ(path.rows(), 5);
  EXPECT_EQ(LatentPoint(path.row(0).transpose()), start);
  for (int n = 1; n < 5; ++n) {
    EXPECT_LT((LatentPoint(path.row(n).transpose()) - m.MeanDynamics(path.row(n - 1).transpose()))
                  .norm(),
              1e-12);
  }
  for (int f = 0; f < m.NumFrames(); f += 9) EXPECT_EQ(m.NearestTrainingFrame(m.TrainingLatent(f)), f);
  ASSERT_TRUE(m.HasVariance());
  VecX ws;
  const double near = m.ObservationVariance(m.TrainingLatent(10), &ws);
  // Far enough for any learned width (the learned b2 can be ~1e-4).
  const LatentPoint far = m.TrainingLatent(10) + LatentPoint::Constant(1e4);
  const double prior = m.observation_kernel().PriorVariance(far);
  EXPECT_GT(near, 0.0);
  EXPECT_LT(near, 0.5 * prior);
  EXPECT_NEAR(m.ObservationVariance(far, &ws), prior, 1e-9 * prior);
  EXPECT_GT(m.DynamicsVariance(m.TrainingLatent(10), &ws), 0.0);
}

TEST_F(GpdmTrainedTest, ParallelPredictionsEqualSerial) {
  const GpdmModel& m = *model_;
  const int count = 2000;
  GpRandom random = test::TestRandom(304);
  const MatX points = random.NormalMatrix(count, 3);
  MatX serial_x(count, 3), parallel_x(count, 3), serial_y(count, 32), parallel_y(count, 32);
  for (int i = 0; i < count; ++i) {
    serial_x.row(i) = m.MeanDynamics(points.row(i).transpose()).transpose();
    VecX y(32);
    m.MeanObservation(points.row(i).transpose(), y);
    serial_y.row(i) = y.transpose();
  }
  tbb::parallel_for(0, count, [&](int i) {
    parallel_x.row(i) = m.MeanDynamics(points.row(i).transpose()).transpose();
    VecX y(32);
    m.MeanObservation(points.row(i).transpose(), y);
    parallel_y.row(i) = y.transpose();
  });
  EXPECT_EQ(serial_x, parallel_x);
  EXPECT_EQ(serial_y, parallel_y);
}

TEST(GpdmTest, SeveralSequencesBalancedLearnsEachLap) {
  GpRandom random = test::TestRandom(305);
  const Synthetic a = MakeFigureEight(30, 1, 20, 0.05, &random);
  // The second sequence is the same lap (same map) started 7 frames later,
  // with its own noise: its first point gets its own x_1 prior.
  Synthetic b;
  b.clean = (MatX(30, 22) << a.clean.bottomRows(23), a.clean.topRows(7)).finished();
  b.noisy = b.clean;
  b.noisy.leftCols(20) += 0.05 * random.NormalMatrix(30, 20);
  for (bool balanced : {false, true}) {
    GpdmOptions options;
    options.balanced = balanced;
    options.minimize.max_iterations = 600;
    const GpdmModel m = TrainGpdm(std::vector<MatX>{a.noisy, b.noisy}, options);
    ASSERT_EQ(m.NumSequences(), 2);
    EXPECT_EQ(m.SequenceStart(1), 30);
    EXPECT_EQ(m.in_index().size(), 58u);
    EXPECT_TRUE(m.training().balanced == balanced);
    const double signal_rms = std::sqrt(
        (a.clean.leftCols(20).rowwise() - a.clean.leftCols(20).colwise().mean()).array().square().mean());
    for (int s = 0; s < 2; ++s) {
      const MatX& clean = s == 0 ? a.clean : b.clean;
      const MatX path = m.SimulateLatent(m.latent().row(m.SequenceStart(s)).transpose(), 30);
      const double rms = std::sqrt((m.Reconstruct(path) - clean).array().square().mean());
      EXPECT_LT(rms, 0.15 * signal_rms) << "balanced " << balanced << " sequence " << s;
    }
  }
}

TEST(GpdmTest, SameSeedSameModelAndBadInputIsRejected) {
  GpRandom random = test::TestRandom(306);
  const Synthetic data = MakeFigureEight(20, 1, 8, 0.05, &random);
  GpdmOptions options;
  options.minimize.max_iterations = 40;
  options.init_noise = 0.01;
  options.seed = 11;
  const GpdmModel a = TrainGpdm(data.noisy, options);
  const GpdmModel b = TrainGpdm(data.noisy, options);
  EXPECT_EQ(a.latent(), b.latent());
  EXPECT_EQ(a.a_y(), b.a_y());
  options.seed = 12;
  EXPECT_NE(TrainGpdm(data.noisy, options).latent(), a.latent());

  GpdmOptions bad;
  bad.latent_dim = 0;
  try {
    TrainGpdm(data.noisy, bad);
    FAIL() << "expected OptionsError";
  } catch (const OptionsError& e) {
    EXPECT_NE(std::string(e.what()).find("latent_dim"), std::string::npos) << e.what();
  }
  bad = GpdmOptions();
  bad.init_beta3 = -1.0;
  EXPECT_THROW(TrainGpdm(data.noisy, bad), OptionsError);
  EXPECT_THROW(TrainGpdm(MatX::Constant(10, 4, 2.0), GpdmOptions()), std::invalid_argument);
  EXPECT_THROW(TrainGpdm(std::vector<MatX>{data.noisy, data.noisy.leftCols(3)}, GpdmOptions()),
               std::invalid_argument);
}

TEST(GpdmTest, WarmStartBeginsAtTheGivenLatentAndRejectsAWrongShape) {
  GpRandom random = test::TestRandom(307);
  const Synthetic data = MakeFigureEight(20, 1, 8, 0.05, &random);
  GpdmOptions options;
  options.initial_latent = 0.5 * random.NormalMatrix(data.noisy.rows(), 3);
  options.minimize.max_iterations = 30;
  // The initial objective is L at the given X (and the default hyperparameters,
  // W from the column variances), computed here independently.
  const MatX centred = data.noisy.rowwise() - data.noisy.colwise().mean();
  const VecX log_w = (-0.5 * centred.array().square().colwise().mean().log()).transpose();
  const GpdmObjective objective(centred, {static_cast<int>(centred.rows())}, 3, 1.0);
  const VecX log_alpha = (VecX(4) << std::log(options.init_alpha1), std::log(options.init_alpha2),
                          std::log(options.init_alpha3), std::log(options.init_alpha4)).finished();
  const VecX log_beta =
      (VecX(3) << std::log(options.init_beta1), std::log(options.init_beta2), std::log(options.init_beta3)).finished();
  const double expected = objective.Evaluate(objective.Pack(options.initial_latent, log_alpha, log_beta, log_w), nullptr);
  const GpdmModel trained = TrainGpdm(data.noisy, options);
  EXPECT_NEAR(trained.training().initial_objective, expected, 1e-9 * std::abs(expected));
  EXPECT_LT(trained.training().objective, trained.training().initial_objective);
  options.initial_latent = MatX::Zero(data.noisy.rows() - 1, 3);
  EXPECT_THROW(TrainGpdm(data.noisy, options), std::invalid_argument);
}

}  // namespace
}  // namespace hgpt
