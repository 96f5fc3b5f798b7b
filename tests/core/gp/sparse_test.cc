// The DTC sparse approximation (core/gp/sparse.h; docs/design.md: Sparse
// approximation): analytic gradients against central differences, M = N
// equal to the exact model, and sparse models through the model file.
#include "core/gp/sparse.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "core/gp/gp_regression.h"
#include "core/common/error.h"
#include "core/gp/gpdm.h"
#include "core/gp/model_io.h"
#include "tests/core/gp/gp_test_util.h"

namespace hgpt {
namespace {

double RelDiff(double a, double b) { return std::abs(a - b) / std::max({std::abs(a), std::abs(b), 1e-300}); }

std::vector<int> AllRows(int n) { return EvenlySpacedIndices(n, n); }

TEST(SparseTest, EvenlySpacedIndices) {
  EXPECT_EQ(EvenlySpacedIndices(10, 4), (std::vector<int>{1, 3, 6, 8}));
  EXPECT_EQ(EvenlySpacedIndices(3, 5), (std::vector<int>{0, 1, 2}));
  EXPECT_TRUE(EvenlySpacedIndices(0, 5).empty());
}

TEST(SparseTest, CrossKernelGradientsMatchFiniteDifferences) {
  GpRandom random = test::TestRandom(501);
  for (KernelType type : {KernelType::kGpdmDynamics, KernelType::kGpdmObservation, KernelType::kRbf}) {
    VecX lp(KernelNumParams(type));
    for (Eigen::Index i = 0; i < lp.size(); ++i) lp[i] = random.Uniform(-0.7, 0.7);
    const MatX a = random.NormalMatrix(4, 3), b = random.NormalMatrix(6, 3);
    const MatX g = random.NormalMatrix(4, 6);
    const auto f = [&](const MatX& aa, const MatX& bb, const VecX& pp) {
      MatX k;
      Kernel(type, pp).CrossMatrix(aa, bb, &k);
      return (g.array() * k.array()).sum();
    };
    const Kernel kernel(type, lp);
    MatX da = MatX::Zero(4, 3), db = MatX::Zero(6, 3);
    kernel.AddCrossInputGradient(a, b, g, &da, &db);
    const VecX gp = kernel.CrossLogParamGradient(a, b, g);
    const VecX na = test::NumericGradient(
        [&](const VecX& v) { return f(Eigen::Map<const MatX>(v.data(), 4, 3), b, lp); }, test::Flatten(a));
    const VecX nb = test::NumericGradient(
        [&](const VecX& v) { return f(a, Eigen::Map<const MatX>(v.data(), 6, 3), lp); }, test::Flatten(b));
    const VecX np = test::NumericGradient([&](const VecX& v) { return f(a, b, v); }, lp);
    EXPECT_LT(test::RelativeError(test::Flatten(da), na), 1e-7) << KernelTypeName(type);
    EXPECT_LT(test::RelativeError(test::Flatten(db), nb), 1e-7) << KernelTypeName(type);
    EXPECT_LT(test::RelativeError(gp, np), 1e-7) << KernelTypeName(type);
    // The fused form from the kept parts gives the same.
    MatX d2, e, k, k2;
    kernel.CrossMatrixParts(a, b, &d2, &e, &k);
    kernel.CrossMatrix(a, b, &k2);
    EXPECT_LT((k - k2).norm(), 1e-14 * k2.norm());
    MatX fa = MatX::Zero(4, 3), fb = MatX::Zero(6, 3);
    VecX fp = VecX::Zero(lp.size());
    kernel.AddCrossGradient(a, b, d2, e, g, &fa, &fb, &fp);
    EXPECT_LT((fa - da).norm(), 1e-12 * da.norm());
    EXPECT_LT((fb - db).norm(), 1e-12 * db.norm());
    EXPECT_LT((fp - gp).norm(), 1e-12 * gp.norm());
  }
}

struct GpdmCase {
  std::vector<int> lengths;
  bool balanced;
  int m;
};

TEST(SparseTest, GpdmObjectiveGradientMatchesFiniteDifferences) {
  GpRandom random = test::TestRandom(502);
  const GpdmCase cases[] = {{{14}, false, 5}, {{8, 6, 5}, true, 6}, {{8, 6, 5}, false, 19}};
  for (const GpdmCase& c : cases) {
    int n = 0;
    for (int len : c.lengths) n += len;
    const int d = 4, q = 3;
    const MatX y = random.NormalMatrix(n, d);
    std::vector<int> in;
    int start = 0;
    for (int len : c.lengths) {
      for (int k = 1; k < len; ++k) in.push_back(start + k - 1);
      start += len;
    }
    std::vector<int> ix;
    for (int k : EvenlySpacedIndices(static_cast<int>(in.size()), c.m)) ix.push_back(in[k]);
    const GpdmObjective objective(y, c.lengths, q, c.balanced ? double(d) / q : 1.0, {},
                                  EvenlySpacedIndices(n, c.m), ix);
    const MatX x = random.NormalMatrix(n, q);
    VecX la(4), lb(3), lw(d);
    for (int i = 0; i < 4; ++i) la[i] = random.Uniform(-1.0, 1.0);
    for (int i = 0; i < 3; ++i) lb[i] = random.Uniform(-1.0, 1.0);
    for (int i = 0; i < d; ++i) lw[i] = random.Uniform(-0.5, 0.5);
    const VecX p = objective.Pack(x, la, lb, lw);
    VecX analytic;
    const double value = objective.Evaluate(p, &analytic);
    ASSERT_TRUE(std::isfinite(value));
    const VecX numeric =
        test::NumericGradient([&](const VecX& pp) { return objective.Evaluate(pp, nullptr); }, p);
    const std::string what = "M = " + std::to_string(c.m) + " of N = " + std::to_string(n);
    EXPECT_LT(test::RelativeError(analytic, numeric), 1e-5) << what;
    EXPECT_LT(test::MaxEntryRelativeError(analytic, numeric), 1e-4) << what;
    const Eigen::Index nx = n * q;
    const std::pair<Eigen::Index, Eigen::Index> blocks[] = {{0, nx}, {nx, 4}, {nx + 4, 3}, {nx + 7, d}};
    for (const auto& [b0, len] : blocks) {
      EXPECT_LT(test::RelativeError(analytic.segment(b0, len), numeric.segment(b0, len)), 1e-5)
          << what << " block at " << b0;
    }
  }
}

TEST(SparseTest, GpdmWithEveryPointEqualsTheExactModel) {
  GpRandom random = test::TestRandom(503);
  const std::vector<int> lengths{9, 7};
  const int n = 16, d = 4, q = 3;
  const MatX y = random.NormalMatrix(n, d);
  std::vector<int> in;
  for (int k = 0; k < 8; ++k) in.push_back(k);
  for (int k = 9; k < 15; ++k) in.push_back(k);
  // Without the floor under K_uu (JitterOptions::inducing_relative), which
  // is a deliberate change of the model (tested below).
  JitterOptions no_floor;
  no_floor.inducing_relative = 0.0;
  const GpdmObjective exact(y, lengths, q, 1.0);
  const GpdmObjective sparse(y, lengths, q, 1.0, no_floor, AllRows(n), in);
  const MatX x = 1.5 * random.NormalMatrix(n, q);
  VecX la(4), lb(3), lw(d);
  la << 0.2, -0.5, -1.0, 1.0;
  lb << 0.1, -0.3, 1.5;
  lw = 0.2 * random.NormalMatrix(d, 1).col(0);
  const VecX p = exact.Pack(x, la, lb, lw);
  VecX ge, gs;
  const double fe = exact.Evaluate(p, &ge), fs = sparse.Evaluate(p, &gs);
  EXPECT_LT(RelDiff(fe, fs), 1e-8) << fe << " " << fs;
  EXPECT_LT(test::RelativeError(ge, gs), 1e-7);

  const Kernel kx(KernelType::kGpdmDynamics, la), ky(KernelType::kGpdmObservation, lb);
  const VecX mean = VecX::Zero(d);
  const std::vector<int> kept{0, 1, 2, 3};
  GpdmModel me(x, lengths, kx, ky, lw, mean, kept, y);
  GpdmModel ms(x, lengths, kx, ky, lw, mean, kept, y, no_floor, in, AllRows(n));
  ASSERT_TRUE(ms.sparse());
  VecX ye(d), ys(d), oe(q), os(q), w;
  for (int t = 0; t < 5; ++t) {
    const VecX xs = random.NormalMatrix(q, 1).col(0);
    me.MeanObservationAnyDim(xs, ye);
    ms.MeanObservationAnyDim(xs, ys);
    me.MeanDynamicsAnyDim(xs, oe);
    ms.MeanDynamicsAnyDim(xs, os);
    EXPECT_LT((ye - ys).norm() / ye.norm(), 1e-8);
    EXPECT_LT((oe - os).norm() / oe.norm(), 1e-8);
    EXPECT_LT(RelDiff(me.ObservationVariance(xs, &w), ms.ObservationVariance(xs, &w)), 1e-8);
    EXPECT_LT(RelDiff(me.DynamicsVariance(xs, &w), ms.DynamicsVariance(xs, &w)), 1e-8);
  }
}

TEST(SparseTest, CholeskyWithJitterAddsTheFloorAndStepsOnlyWhenItMust) {
  // Two equal inducing inputs: K_uu is singular.
  const MatX xu = (MatX(3, 2) << 0.1, -0.4, 0.1, -0.4, 1.2, 0.3).finished();
  const Kernel ky(KernelType::kGpdmObservation, (VecX(3) << 0.3, -0.2, 1.0).finished());
  MatX kuu;
  ky.CrossMatrix(xu, xu, &kuu);
  const JitterOptions jitter;
  Eigen::LLT<MatX> llt;
  const double ladder = CholeskyWithJitter(kuu, jitter, &llt, 0.0);
  EXPECT_GT(ladder, 0.0) << "a singular K_uu needs a ladder step without a floor";
  const double floor = 1e-3;
  ASSERT_EQ(CholeskyWithJitter(kuu, jitter, &llt, floor), floor);
  MatX expected = kuu;
  expected.diagonal().array() += floor;
  EXPECT_LT((llt.reconstructedMatrix() - expected).norm(), 1e-14 * expected.norm());
  EXPECT_LT(CholeskyWithJitter(kuu, jitter, &llt, -1.0), 0.0);
  EXPECT_LT(CholeskyWithJitter(kuu, jitter, &llt, std::nan("")), 0.0);
  JitterOptions bad;
  bad.inducing_relative = -1e-6;
  std::string error;
  EXPECT_FALSE(bad.Check(&error));
  EXPECT_NE(error.find("inducing_relative"), std::string::npos) << error;
}

// The failure the floor removes: on 12 CMU walks two inducing latent points
// of repeated poses met, K_uu turned singular, the jitter ladder made L jump
// between evaluations and the line search failed (docs/design.md: Sparse
// approximation). With the floor, L and its gradient stay consistent where
// two inducing points meet, and the floor's own gradient (through ln a1 and
// ln b1) matches central differences.
TEST(SparseTest, AFloorUnderKuuKeepsMeetingInducingPointsSmooth) {
  GpRandom random = test::TestRandom(505);
  const std::vector<int> lengths{8, 6, 5};
  const int n = 19, d = 4, q = 3, m = 6;
  const MatX y = random.NormalMatrix(n, d);
  std::vector<int> in;
  int start = 0;
  for (int len : lengths) {
    for (int k = 1; k < len; ++k) in.push_back(start + k - 1);
    start += len;
  }
  std::vector<int> ix;
  for (int k : EvenlySpacedIndices(static_cast<int>(in.size()), m)) ix.push_back(in[k]);
  const std::vector<int> iy = EvenlySpacedIndices(n, m);
  MatX x = random.NormalMatrix(n, q);
  // Two inducing rows of each mapping at the same point (the second pair
  // closer than the finite-difference step, as the CMU walks' were).
  x.row(iy[3]) = x.row(iy[1]);
  x.row(ix[4]) = x.row(ix[2]) + 1e-9 * VecX::Ones(q).transpose();
  VecX la(4), lb(3), lw(d);
  la << 0.3, -0.2, -1.0, 1.2;
  lb << 0.2, 0.1, 1.0;
  lw = 0.2 * random.NormalMatrix(d, 1).col(0);
  for (double rel : {1e-8, 1e-6, 0.05}) {
    JitterOptions jitter;
    jitter.inducing_relative = rel;
    const GpdmObjective objective(y, lengths, q, 1.0, jitter, iy, ix);
    const VecX p = objective.Pack(x, la, lb, lw);
    VecX analytic;
    ASSERT_TRUE(std::isfinite(objective.Evaluate(p, &analytic)));
    // Near two meeting inducing points L curves on the scale of the floor's
    // square root, so the difference step shrinks with it.
    const double h = std::min(1e-5, 1e-2 * std::sqrt(rel));
    const VecX numeric =
        test::NumericGradient([&](const VecX& pp) { return objective.Evaluate(pp, nullptr); }, p, h);
    EXPECT_LT(test::RelativeError(analytic, numeric), 1e-5) << "floor " << rel;
    const Eigen::Index nx = n * q;
    EXPECT_LT(test::RelativeError(analytic.segment(nx, 7), numeric.segment(nx, 7)), 1e-5)
        << "hyperparameters, floor " << rel;
  }
  // The model built from these points factors with the floor and no step.
  JitterOptions jitter;
  const Kernel kx(KernelType::kGpdmDynamics, la), ky(KernelType::kGpdmObservation, lb);
  const GpdmModel model(x, lengths, kx, ky, lw, VecX::Zero(d), {0, 1, 2, 3}, y, jitter, ix, iy);
  EXPECT_EQ(model.jitter_y(), jitter.inducing_relative * ky.rbf_scale());
  EXPECT_EQ(model.jitter_x(), jitter.inducing_relative * kx.rbf_scale());
}

TEST(SparseTest, GpRegressionGradientAndEveryPointEqualsExact) {
  GpRandom random = test::TestRandom(504);
  const MatX x = random.NormalMatrix(18, 3);
  const MatX y = x.array().sin().matrix() + 0.05 * random.NormalMatrix(18, 3);
  for (KernelType type : {KernelType::kRbf, KernelType::kLinearRbf}) {
    VecX lp(KernelNumParams(type));
    for (Eigen::Index i = 0; i < lp.size(); ++i) lp[i] = random.Uniform(-0.5, 0.5);
    const std::vector<int> sub = EvenlySpacedIndices(18, 6);
    VecX analytic;
    GpSparseNegLogLikelihood(type, lp, x, y, sub, {}, &analytic);
    const VecX numeric = test::NumericGradient(
        [&](const VecX& p) { return GpSparseNegLogLikelihood(type, p, x, y, sub, {}, nullptr); }, lp);
    EXPECT_LT(test::RelativeError(analytic, numeric), 1e-6) << KernelTypeName(type);

    VecX ge, gs;
    const double fe = GpNegLogLikelihood(type, lp, x, y, {}, &ge);
    const double fs = GpSparseNegLogLikelihood(type, lp, x, y, AllRows(18), {}, &gs);
    EXPECT_LT(RelDiff(fe, fs), 1e-8) << KernelTypeName(type);
    EXPECT_LT(test::RelativeError(ge, gs), 1e-7) << KernelTypeName(type);
    GpRegression re(Kernel(type, lp), x, y, true), rs(Kernel(type, lp), x, y, true, {}, AllRows(18));
    VecX oe(3), os(3), w;
    for (int t = 0; t < 5; ++t) {
      const VecX xs = random.NormalMatrix(3, 1).col(0);
      re.PredictMeanAnyDim(xs, oe);
      rs.PredictMeanAnyDim(xs, os);
      EXPECT_LT((oe - os).norm() / oe.norm(), 1e-8);
      EXPECT_LT(RelDiff(re.PredictVariance(xs, &w), rs.PredictVariance(xs, &w)), 1e-8);
    }
  }
}

TEST(SparseTest, TrainedSparseModelsRoundTripThroughTheFile) {
  GpRandom random = test::TestRandom(505);
  std::vector<MatX> seqs;
  for (int len : {40, 30}) {
    MatX y(len, 6);
    for (int i = 0; i < len; ++i) {
      const double t = 0.3 * i;
      y.row(i) << std::cos(t), std::sin(t), std::sin(2 * t), std::cos(t) * 0.5, 0.2 * t, 4.0;
    }
    y.leftCols(5) += 0.02 * random.NormalMatrix(len, 5);
    seqs.push_back(y);
  }
  GpdmOptions o;
  o.inducing_points = 12;
  o.minimize.max_iterations = 40;
  const GpdmModel m = TrainGpdm(seqs, o);
  ASSERT_TRUE(m.sparse());
  EXPECT_EQ(m.inducing_y().size(), 12u);
  EXPECT_EQ(m.a_y().rows(), 12);
  const std::string dir = ::testing::TempDir();
  const std::string path = (std::filesystem::path(dir) / "hgpt_sparse_gpdm.hgpm").string();
  SaveGpdm(m, path);
  GpdmModel back = LoadGpdm(path);
  EXPECT_TRUE(back.sparse());
  EXPECT_EQ(back.inducing_x(), m.inducing_x());
  EXPECT_EQ(back.inducing_y(), m.inducing_y());
  VecX a(6), b(6), w;
  const LatentPoint x = m.TrainingLatent(17) + LatentPoint(0.05, -0.02, 0.01);
  m.MeanObservation(x, a);
  back.MeanObservation(x, b);
  EXPECT_EQ(a, b);
  EXPECT_EQ(m.MeanDynamics(x), back.MeanDynamics(x));
  EXPECT_EQ(m.NearestTrainingFrame(x), back.NearestTrainingFrame(x));
  back.PrepareVariance();
  EXPECT_EQ(m.ObservationVariance(x, &w), back.ObservationVariance(x, &w));

  GpRegressionOptions ro;
  ro.inducing_points = 10;
  ro.num_restarts = 1;
  const GpRegression r = FitGpRegression(m.latent(), random.NormalMatrix(70, 3), ro).model;
  ASSERT_TRUE(r.sparse());
  const std::string rpath = (std::filesystem::path(dir) / "hgpt_sparse_gpr.hgpm").string();
  SaveGpRegression(r, rpath);
  const GpRegression rb = LoadGpRegression(rpath);
  EXPECT_EQ(rb.inducing(), r.inducing());
  EXPECT_EQ(r.PredictMean(x), rb.PredictMean(x));
}

// A tiny sparse GPDM is a seed of fuzz_model (HGPT_WRITE_FUZZ_CORPUS=1
// rewrites it), and damaged sparse records are InputErrors.
TEST(SparseTest, FuzzSeedAndDamagedSparseRecords) {
  const std::string path = std::string(HGPT_SOURCE_DIR) + "/tests/fuzz/corpus/model/tiny_sparse_gpdm.hgm";
  if (std::getenv("HGPT_WRITE_FUZZ_CORPUS")) {
    MatX y(8, 2);
    for (int i = 0; i < 8; ++i) y.row(i) << std::cos(0.8 * i), std::sin(0.8 * i);
    GpdmOptions options;
    options.minimize.max_iterations = 3;
    options.inducing_points = 3;
    SaveGpdm(TrainGpdm(y, options), path);
  }
  ASSERT_TRUE(std::filesystem::exists(path)) << path;
  const GpdmModel m = LoadGpdm(path);
  ASSERT_TRUE(m.sparse());
  EXPECT_EQ(m.inducing_y(), (std::vector<int>{1, 4, 6}));
  EXPECT_EQ(m.a_y().rows(), 3);

  const ModelRecord good = GpdmToRecord(m, "gpdm");
  const auto expect_bad = [&](const std::function<void(ModelRecord*)>& damage, const std::string& what) {
    ModelRecord r = good;
    damage(&r);
    try {
      GpdmFromRecord(r, "f.hgpm");
      ADD_FAILURE() << "accepted: " << what;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("f.hgpm"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  expect_bad([](ModelRecord* r) { r->SetSetting("approximation", "fitc"); }, "approximation");
  expect_bad([](ModelRecord* r) {
    for (ModelBlock& b : r->blocks)
      if (b.name == "inducing_y") b.i64[2] = 8;
  }, "inducing_y");
  expect_bad([](ModelRecord* r) {
    for (ModelBlock& b : r->blocks)
      if (b.name == "inducing_x") b.i64 = {2, 1, 3};
  }, "strictly increasing");
  expect_bad([](ModelRecord* r) { r->SetSetting("approximation", "exact"); }, "inducing");
}

}  // namespace
}  // namespace hgpt
