#pragma once
// L-BFGS (LBFGS++) driver shared by GP regression and GPDM: keeps the best
// point seen, turns line-search failures into a reported stop reason instead
// of an exception, guards against non-finite objectives and reports every
// iteration.

#include <functional>
#include <string>

#include "core/common/eigen_types.h"

namespace hgpt {

enum class StopReason {
  kGradientTolerance,  // gradient norm below the tolerance
  kObjectiveStalled,   // relative objective change below the tolerance
  kMaxIterations,      // iteration limit reached
  kLineSearchFailed,   // LBFGS++ gave up; the best point so far is kept
};

// "gradient_tolerance", "objective_stalled", "max_iterations", "line_search_failed".
std::string StopReasonName(StopReason reason);

struct MinimizeOptions {
  // Iteration limit (> 0).
  int max_iterations = 500;
  // Stop when |grad| <= gradient_tolerance * max(1, |x|) (>= 0).
  double gradient_tolerance = 1e-6;
  // Stop when the objective changed by less than this, relatively, over
  // objective_window iterations (>= 0).
  double objective_tolerance = 1e-10;
  // Iterations looked back for objective_tolerance (>= 1).
  int objective_window = 10;
  // L-BFGS memory (>= 1).
  int memory = 10;
  bool Check(std::string* error) const;
};

struct MinimizeResult {
  VecX x;                 // best point seen
  double objective = 0;   // objective at x
  int iterations = 0;     // L-BFGS iterations
  int evaluations = 0;    // objective + gradient evaluations
  StopReason reason = StopReason::kMaxIterations;
  std::string message;    // LBFGS++ message when the line search failed
  double gradient_norm = 0;  // |grad| at x (compare gradient_tolerance * max(1, |x|))
};

// f(x, grad) returns the objective and writes the gradient (preallocated to
// x.size()). A non-finite value or gradient is treated as +infinity, so the
// line search backs off.
using ObjectiveFunction = std::function<double(const VecX& x, VecX* grad)>;
// Called after each iteration with the 1-based iteration and objective.
using IterationCallback = std::function<void(int iteration, double objective)>;

// Minimises f from x0. Throws std::runtime_error when f is not finite at x0.
MinimizeResult Minimize(const ObjectiveFunction& f, const VecX& x0,
                        const MinimizeOptions& options,
                        const IterationCallback& on_iteration = {});

}  // namespace hgpt
