#include "core/gp/optimizer.h"

#include <LBFGS.h>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace hgpt {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The line search we ask LBFGS++ for, and the two constants of its
// acceptance test. Both are LBFGSParam fields we set ourselves, so the
// functor below can apply the same test (see OnEvaluation).
constexpr auto kLineSearchCondition = LBFGSpp::LBFGS_LINESEARCH_BACKTRACKING_STRONG_WOLFE;
constexpr double kArmijoFtol = 1e-4;  // LBFGSParam's default ftol
constexpr double kWolfe = 0.9;        // LBFGSParam's default wolfe

// The functor LBFGS++ sees. It only uses LBFGS++'s public interface
// (LBFGSSolver::minimize with an LBFGSParam), which has no per-iteration
// callback, so the functor works out where iterations end by itself:
//  - it guards non-finite values (returns +inf with a zero gradient, so the
//    line search backs off) and remembers the best point, which is what we
//    return when the line search throws;
//  - every evaluation after the first is a line-search trial from the last
//    accepted point `base_x` along some direction. The strong Wolfe
//    backtracking line search accepts a trial x, and so ends the iteration,
//    exactly when, with d = x - base_x (the step times the direction; both
//    conditions are invariant to that scale),
//        f(x) <= f(base) + ftol * g(base).d        (sufficient decrease)
//        |g(x).d| <= -wolfe * g(base).d            (strong curvature)
//    so the functor applies that test to each trial and, on acceptance,
//    reports the iteration and makes x the new base.
struct GuardedObjective {
  const ObjectiveFunction& f;
  const IterationCallback& on_iteration;
  VecX best_x;
  double best_f = kInf;
  double best_grad_norm = kInf;
  int evaluations = 0;
  int iterations = 0;  // accepted line-search trials seen so far
  VecX base_x;         // the last accepted point (x0 at first)
  VecX base_grad;
  double base_f = kInf;
  double base_grad_norm = kInf;

  double operator()(const VecX& x, VecX& grad) {
    ++evaluations;
    double value = f(x, &grad);
    if (!std::isfinite(value) || !grad.allFinite()) {
      grad.setZero();
      value = kInf;
    } else if (value < best_f) {
      best_f = value;
      best_x = x;
      best_grad_norm = grad.norm();
    }
    OnEvaluation(x, value, grad);
    return value;
  }

  void OnEvaluation(const VecX& x, double value, const VecX& grad) {
    if (evaluations == 1) {  // minimize() evaluates its starting point first
      Accept(x, value, grad);
      return;
    }
    const VecX d = x - base_x;
    const double dg0 = base_grad.dot(d);
    // A real step along a descent direction has g(base).d < 0. When the step
    // has shrunk below the resolution of x (the line search is about to give
    // up), d is 0 or rounding noise and says nothing: not an acceptance.
    if (!(dg0 < 0.0)) return;
    if (!(value <= base_f + kArmijoFtol * dg0)) return;
    const double dg = grad.dot(d);
    if (dg < kWolfe * dg0 || dg > -kWolfe * dg0) return;
    Accept(x, value, grad);
    ++iterations;
    if (on_iteration) on_iteration(iterations, value);
  }

  void Accept(const VecX& x, double value, const VecX& grad) {
    base_x = x;
    base_grad = grad;
    base_f = value;
    base_grad_norm = grad.norm();
  }
};

}  // namespace

std::string StopReasonName(StopReason reason) {
  switch (reason) {
    case StopReason::kGradientTolerance: return "gradient_tolerance";
    case StopReason::kObjectiveStalled: return "objective_stalled";
    case StopReason::kMaxIterations: return "max_iterations";
    case StopReason::kLineSearchFailed: return "line_search_failed";
  }
  return "unknown";
}

bool MinimizeOptions::Check(std::string* error) const {
  std::string local;
  if (error == nullptr) error = &local;
  if (max_iterations <= 0) {
    *error = "max_iterations must be > 0 (got " + std::to_string(max_iterations) + ")";
    return false;
  }
  if (!(gradient_tolerance >= 0.0)) {
    *error = "gradient_tolerance must be >= 0 (got " + std::to_string(gradient_tolerance) + ")";
    return false;
  }
  if (!(objective_tolerance >= 0.0)) {
    *error = "objective_tolerance must be >= 0 (got " + std::to_string(objective_tolerance) + ")";
    return false;
  }
  if (objective_window < 1) {
    *error = "objective_window must be >= 1 (got " + std::to_string(objective_window) + ")";
    return false;
  }
  if (memory < 1) {
    *error = "memory must be >= 1 (got " + std::to_string(memory) + ")";
    return false;
  }
  return true;
}

MinimizeResult Minimize(const ObjectiveFunction& f, const VecX& x0,
                        const MinimizeOptions& options,
                        const IterationCallback& on_iteration) {
  {
    VecX g(x0.size());
    const double f0 = f(x0, &g);
    if (!std::isfinite(f0) || !g.allFinite()) {
      throw std::runtime_error("objective or gradient is not finite at the starting point");
    }
  }
  LBFGSpp::LBFGSParam<double> param;
  param.m = options.memory;
  param.epsilon = options.gradient_tolerance;
  param.epsilon_rel = options.gradient_tolerance;
  param.past = options.objective_window;
  param.delta = options.objective_tolerance;
  param.max_iterations = options.max_iterations;
  param.linesearch = kLineSearchCondition;
  param.max_linesearch = 40;
  param.ftol = kArmijoFtol;
  param.wolfe = kWolfe;
  // The line search is named explicitly: LBFGS++ 0.2 changed the default
  // from backtracking to Nocedal-Wright, which would change every result.
  LBFGSpp::LBFGSSolver<double, LBFGSpp::LineSearchBacktracking> solver(param);

  GuardedObjective guarded{f, on_iteration, x0, kInf, kInf, 0, 0, VecX(), VecX(), kInf, kInf};
  MinimizeResult result;
  VecX x = x0;
  double fx = 0.0;
  try {
    const int k = solver.minimize(guarded, x, fx);
    // minimize() returns 1 when x0 already meets the gradient test, without
    // an iteration; otherwise k iterations, each ending in an accepted trial.
    const int solver_iterations = guarded.evaluations == 1 ? 0 : k;
    // The functor's acceptance test computes the step as x - base rather
    // than step * direction; should rounding ever make it miss the last
    // acceptance, report the iterations it missed so the callback still runs
    // once per iteration.
    while (guarded.iterations < solver_iterations) {
      ++guarded.iterations;
      if (on_iteration) on_iteration(guarded.iterations, fx);
    }
    const double tol = options.gradient_tolerance * std::max(1.0, x.norm());
    if (solver_iterations == 0 || guarded.base_grad_norm <= tol) {
      result.reason = StopReason::kGradientTolerance;
    } else if (k >= options.max_iterations) {
      result.reason = StopReason::kMaxIterations;
    } else {
      result.reason = StopReason::kObjectiveStalled;
    }
    guarded.iterations = solver_iterations;
  } catch (const std::exception& e) {
    result.reason = StopReason::kLineSearchFailed;
    result.message = e.what();
  }
  result.x = guarded.best_x;
  result.objective = guarded.best_f;
  result.iterations = guarded.iterations;
  result.evaluations = guarded.evaluations;
  result.gradient_norm = guarded.best_grad_norm;
  return result;
}

}  // namespace hgpt
