#pragma once
// The parts of `hgptrack eval regression`'s report (experiment E1,
// docs/design.md 5; docs/formats.md): the JSON of matrices and GPDMs, and the
// latent-space panels of paper Fig. 2 and 3.

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "core/eval/regression_eval.h"
#include "core/gp/gpdm.h"
#include "pipeline/latent_plot.h"

namespace hgpt::pipeline {

// One motion of the experiment.
struct MotionRun {
  std::string label;  // "walk" / "jog"
  std::string trial;  // "35_01"
  RegressionEvalResult result;
};

// A matrix as rows of numbers.
nlohmann::json MatrixJson(const MatX& m);
// A GPDM's size and training summary (objective, iterations, stop reason, smoothness).
nlohmann::json GpdmJson(const GpdmModel& m);
// A paper figure, or null where the paper gives none.
nlohmann::json PaperJson(double v);
// Fig. 2 (a, b) and Fig. 3 (a-d) for one motion.
std::vector<LatentPanel> MotionPanels(const MotionRun& run);

}  // namespace hgpt::pipeline
