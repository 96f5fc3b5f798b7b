// The L-BFGS driver: stop reasons, best-point keeping when LBFGS++ throws,
// and the guard against non-finite objectives.
#include "core/gp/optimizer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace hgpt {
namespace {

double Rosenbrock(const VecX& x, VecX* g) {
  const double a = 1.0 - x[0], b = x[1] - x[0] * x[0];
  (*g)[0] = -2.0 * a - 400.0 * x[0] * b;
  (*g)[1] = 200.0 * b;
  return a * a + 100.0 * b * b;
}

TEST(GpOptimizerTest, ConvergesAndReportsEveryIteration) {
  MinimizeOptions options;
  options.max_iterations = 500;
  int calls = 0, last = 0;
  double last_value = std::numeric_limits<double>::infinity();
  // Each reported objective is an accepted step's, so it satisfies the
  // sufficient-decrease condition: strictly below the one before.
  const MinimizeResult r = Minimize(Rosenbrock, VecX::Constant(2, -1.2), options,
                                    [&](int it, double value) {
                                      ++calls;
                                      EXPECT_EQ(it, last + 1);
                                      EXPECT_LT(value, last_value) << "iteration " << it;
                                      last = it;
                                      last_value = value;
                                    });
  EXPECT_EQ(r.reason, StopReason::kGradientTolerance) << StopReasonName(r.reason);
  EXPECT_NEAR(r.x[0], 1.0, 1e-5);
  EXPECT_NEAR(r.x[1], 1.0, 1e-5);
  EXPECT_EQ(calls, r.iterations);
  EXPECT_GE(r.evaluations, r.iterations);
}

TEST(GpOptimizerTest, StopsAtTheIterationLimit) {
  MinimizeOptions options;
  options.max_iterations = 5;
  const MinimizeResult r = Minimize(Rosenbrock, VecX::Constant(2, -1.2), options);
  EXPECT_EQ(r.reason, StopReason::kMaxIterations);
  EXPECT_EQ(r.iterations, 5);
  VecX g(2);
  EXPECT_EQ(r.objective, Rosenbrock(r.x, &g));
}

TEST(GpOptimizerTest, LineSearchFailureKeepsTheBestPoint) {
  // The gradient points the wrong way: LBFGS++ throws on the first line
  // search; we must return the best point seen, with the reason and message.
  const ObjectiveFunction wrong = [](const VecX& x, VecX* g) {
    *g = -2.0 * x;
    return x.squaredNorm();
  };
  const MinimizeResult r = Minimize(wrong, VecX::Constant(3, 1.0), MinimizeOptions());
  EXPECT_EQ(r.reason, StopReason::kLineSearchFailed);
  EXPECT_FALSE(r.message.empty());
  EXPECT_TRUE(r.x.allFinite());
  EXPECT_LE(r.objective, 3.0);
  EXPECT_EQ(r.objective, r.x.squaredNorm());
}

TEST(GpOptimizerTest, NonFiniteRegionsAreAvoidedAndANonFiniteStartThrows) {
  // NaN beyond x = 0.5 (say, a kernel matrix that stops being positive
  // definite); the minimum of (x - 0.4)^2 lies just inside.
  const ObjectiveFunction f = [](const VecX& x, VecX* g) {
    if (x[0] > 0.5) return std::numeric_limits<double>::quiet_NaN();
    (*g)[0] = 2.0 * (x[0] - 0.4);
    return (x[0] - 0.4) * (x[0] - 0.4);
  };
  const MinimizeResult r = Minimize(f, VecX::Constant(1, -3.0), MinimizeOptions());
  EXPECT_NEAR(r.x[0], 0.4, 1e-6);
  EXPECT_TRUE(std::isfinite(r.objective));
  EXPECT_THROW(Minimize(f, VecX::Constant(1, 2.0), MinimizeOptions()), std::runtime_error);
}

TEST(GpOptimizerTest, OptionsCheckNamesTheField) {
  MinimizeOptions options;
  options.memory = 0;
  std::string error;
  EXPECT_FALSE(options.Check(&error));
  EXPECT_NE(error.find("memory"), std::string::npos) << error;
  EXPECT_TRUE(MinimizeOptions().Check(&error));
}

}  // namespace
}  // namespace hgpt
