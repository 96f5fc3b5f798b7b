#include "pipeline/regression_report.h"

#include <cmath>
#include <cstdio>

namespace hgpt::pipeline {

nlohmann::json MatrixJson(const MatX& m) {
  nlohmann::json rows = nlohmann::json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    nlohmann::json row = nlohmann::json::array();
    for (Eigen::Index j = 0; j < m.cols(); ++j) row.push_back(m(i, j));
    rows.push_back(row);
  }
  return rows;
}

nlohmann::json GpdmJson(const GpdmModel& m) {
  const GpdmTrainingSummary& t = m.training();
  return {{"data_dim", m.DataDim()},          {"kept_dims", m.kept_columns().size()},
          {"objective", t.objective},         {"initial_objective", t.initial_objective},
          {"iterations", t.iterations},       {"time_s", t.time_s},
          {"stop_reason", StopReasonName(t.reason)}, {"smoothness", m.LatentSmoothness()}};
}

nlohmann::json PaperJson(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

std::vector<LatentPanel> MotionPanels(const MotionRun& run) {
  const RegressionEvalResult& r = run.result;
  const cv::Scalar train_all(200, 120, 40), train_part(60, 140, 60), simulated(30, 30, 220), grey(190, 190, 190);
  const cv::Scalar kernel_color[3] = {cv::Scalar(0, 120, 240), cv::Scalar(200, 0, 160), cv::Scalar(140, 90, 0)};
  std::vector<LatentPanel> panels;
  panels.push_back({"(a) X_all training", "full-body GPDM (Fig. 2a)", {{r.full.latent(), train_all, 1, true, false}}});
  panels.push_back(
      {"(b) X_part training", "extremity-angle GPDM (Fig. 2b)", {{r.partial.latent(), train_part, 1, true, false}}});
  panels.push_back({"(c) X_part* simulated", std::to_string(r.simulated_partial_latent.rows()) + " frames, eq. 19 (Fig. 3a)",
                    {{r.partial.latent(), grey, 1, false, false}, {r.simulated_partial_latent, simulated, 2, true, true}}});
  for (size_t k = 0; k < r.rows.size(); ++k) {
    const RegressionKernelResult& row = r.rows[k];
    char caption[96];
    if (std::isfinite(row.paper_rms_error_deg) && run.label == "walk")
      std::snprintf(caption, sizeof(caption), "error %.1f deg (paper %.1f)", row.rms_error_deg,
                    row.paper_rms_error_deg);
    else
      std::snprintf(caption, sizeof(caption), "error %.1f deg", row.rms_error_deg);
    const char letter = static_cast<char>('d' + k);
    panels.push_back({std::string("(") + letter + ") X_all* = r(X_part*), " + KernelTypeName(row.kernel),
                      caption,
                      {{r.full.latent(), grey, 1, false, false},
                       {row.predicted_full_latent, kernel_color[k % 3], 2, true, true}}});
  }
  return panels;
}

}  // namespace hgpt::pipeline
