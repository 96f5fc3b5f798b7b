#include "core/gp/model_io.h"

#include <initializer_list>
#include <limits>
#include <utility>
#include <vector>

#include "core/common/error.h"
#include "core/common/version.h"

namespace hgpt {
namespace {

// The kernel named by setting `key` with its log-parameters in `block`; it
// must be `expected` unless `any`.
Kernel RecordKernel(const RecordReader& in, const std::string& key, const std::string& block,
                    KernelType expected, bool any) {
  KernelType type = expected;
  const std::string name = in.SettingOr(key, "");
  if (!KernelTypeFromName(name, &type)) {
    in.Fail(-1, "setting " + key + "='" + name + "' is not a known kernel");
  }
  if (!any && type != expected) {
    in.Fail(-1, "setting " + key + "='" + name + "', expected '" + KernelTypeName(expected) + "'");
  }
  return Kernel(type, in.Matrix(block, KernelNumParams(type), 1).col(0));
}

// Fails when a dimension setting disagrees with the blocks (catches a
// hand-edited header); absent settings are not checked.
void CheckDimensionSettings(const RecordReader& in,
                            std::initializer_list<std::pair<const char*, int64_t>> dims) {
  for (const auto& [key, value] : dims) {
    const std::string* s = in.record().FindSetting(key);
    if (s && *s != std::to_string(value)) {
      in.Fail(-1, std::string("setting ") + key + "=" + *s + " does not match the blocks (" +
                      std::to_string(value) + ")");
    }
  }
}

// The "train.*" settings of a record, prefix removed.
std::vector<std::pair<std::string, std::string>> TrainingSettings(const ModelRecord& r) {
  std::vector<std::pair<std::string, std::string>> training;
  for (const auto& [k, v] : r.settings) {
    if (k.rfind("train.", 0) == 0) training.emplace_back(k.substr(6), v);
  }
  return training;
}

}  // namespace

// ---- GPDM -----------------------------------------------------------------------

ModelRecord GpdmToRecord(const GpdmModel& m, const std::string& name) {
  ModelRecord r;
  r.name = name;
  r.type = kGpdmRecordType;
  const GpdmTrainingSummary& t = m.training();
  r.SetSetting("latent_dim", std::to_string(m.LatentDim()));
  r.SetSetting("data_dim", std::to_string(m.DataDim()));
  r.SetSetting("kept_dim", std::to_string(m.kept_columns().size()));
  r.SetSetting("num_frames", std::to_string(m.NumFrames()));
  r.SetSetting("num_sequences", std::to_string(m.NumSequences()));
  r.SetSetting("dynamics_kernel", KernelTypeName(m.dynamics_kernel().type()));
  r.SetSetting("observation_kernel", KernelTypeName(m.observation_kernel().type()));
  r.SetSetting("balanced", t.balanced ? "1" : "0");
  r.SetSetting("objective", FormatSettingDouble(t.objective));
  r.SetSetting("initial_objective", FormatSettingDouble(t.initial_objective));
  r.SetSetting("iterations", std::to_string(t.iterations));
  r.SetSetting("evaluations", std::to_string(t.evaluations));
  r.SetSetting("time_s", FormatSettingDouble(t.time_s));
  r.SetSetting("stop_reason", StopReasonName(t.reason));
  // Absent from files written before it existed (loaded as 0): an old file
  // resaves to the same bytes.
  if (t.gradient_norm > 0.0) r.SetSetting("gradient_norm", FormatSettingDouble(t.gradient_norm));
  for (const auto& [k, v] : t.options) r.SetSetting("train." + k, v);
  r.AddMatrix("X", m.latent());
  r.AddInts("sequence_lengths", m.sequence_lengths());
  r.AddMatrix("log_alpha", m.dynamics_kernel().log_params());
  r.AddMatrix("log_beta", m.observation_kernel().log_params());
  r.AddMatrix("log_w", m.log_w());
  r.AddMatrix("data_mean", m.data_mean());
  r.AddInts("kept_columns", m.kept_columns());
  r.AddMatrix("A_X", m.a_x());
  r.AddMatrix("A_Y", m.a_y());
  r.AddMatrix("jitter", (VecX(2) << m.jitter_x(), m.jitter_y()).finished());
  if (m.sparse()) {
    // docs/formats.md: Model files, sparse records.
    r.SetSetting("approximation", "dtc");
    r.AddInts("inducing_x", m.inducing_x());
    r.AddInts("inducing_y", m.inducing_y());
  }
  return r;
}

GpdmModel GpdmFromRecord(const ModelRecord& r, const std::string& source) {
  using T = ModelBlock::Type;
  const RecordReader in(r, source);
  in.RequireType(kGpdmRecordType);
  const ModelBlock& lengths_b = in.Block("sequence_lengths", T::kInt64, -1, 1);
  if (lengths_b.rows == 0) in.Fail(lengths_b.file_offset, "no sequences");
  const std::vector<int> lengths = in.Ints(lengths_b, 2, 1 << 24);
  int64_t n = 0;
  for (int len : lengths) n += len;
  const ModelBlock& x_b = in.Block("X", T::kFloat64, n, -1);
  const int64_t q = static_cast<int64_t>(x_b.cols);
  if (q < 1) in.Fail(x_b.file_offset, "block 'X' has no columns");
  const ModelBlock& mean_b = in.Block("data_mean", T::kFloat64, -1, 1);
  const int64_t d = static_cast<int64_t>(mean_b.rows);
  const ModelBlock& kept_b = in.Block("kept_columns", T::kInt64, -1, 1);
  const std::vector<int> kept = in.Ints(kept_b, 0, d - 1);
  if (kept.empty()) in.Fail(kept_b.file_offset, "no kept data columns");
  for (size_t i = 1; i < kept.size(); ++i) {
    if (kept[i] <= kept[i - 1]) {
      in.Fail(kept_b.file_offset, "block 'kept_columns' is not strictly increasing");
    }
  }
  const int64_t dk = static_cast<int64_t>(kept.size());
  const Kernel kx = RecordKernel(in, "dynamics_kernel", "log_alpha", KernelType::kGpdmDynamics, false);
  const Kernel ky =
      RecordKernel(in, "observation_kernel", "log_beta", KernelType::kGpdmObservation, false);
  const ModelBlock& w_b = in.Block("log_w", T::kFloat64, dk, 1);
  const int64_t n_in = n - static_cast<int64_t>(lengths.size());
  // Sparse records (approximation=dtc) name their inducing rows; A_X and A_Y
  // then have one row per inducing input. Records without them are exact.
  const std::string approximation = in.SettingOr("approximation", "exact");
  if (approximation != "exact" && approximation != "dtc")
    in.Fail(-1, "setting approximation='" + approximation + "' is not 'exact' or 'dtc'");
  std::vector<int> inducing_x, inducing_y;
  if (approximation == "dtc") {
    for (const auto& [name, rows] : {std::pair<const char*, std::vector<int>*>{"inducing_x", &inducing_x},
                                     std::pair<const char*, std::vector<int>*>{"inducing_y", &inducing_y}}) {
      const ModelBlock& b = in.Block(name, T::kInt64, -1, 1);
      *rows = in.Ints(b, 0, n - 1);
      if (rows->empty()) in.Fail(b.file_offset, std::string("block '") + name + "' is empty");
      for (size_t i = 1; i < rows->size(); ++i)
        if ((*rows)[i] <= (*rows)[i - 1])
          in.Fail(b.file_offset, std::string("block '") + name + "' is not strictly increasing");
    }
  } else if (r.FindBlock("inducing_x") || r.FindBlock("inducing_y")) {
    in.Fail(-1, "inducing blocks in a record without approximation=dtc");
  }
  const int64_t sx = inducing_x.empty() ? n_in : static_cast<int64_t>(inducing_x.size());
  const int64_t sy = inducing_y.empty() ? n : static_cast<int64_t>(inducing_y.size());
  const ModelBlock& ax_b = in.Block("A_X", T::kFloat64, sx, q);
  const ModelBlock& ay_b = in.Block("A_Y", T::kFloat64, sy, dk);
  const ModelBlock& j_b = in.Block("jitter", T::kFloat64, 2, 1);
  if (j_b.f64[0] < 0.0 || j_b.f64[1] < 0.0) in.Fail(j_b.file_offset, "block 'jitter' is negative");
  CheckDimensionSettings(in, {{"latent_dim", q}, {"data_dim", d}, {"kept_dim", dk}, {"num_frames", n}});
  GpdmModel model = GpdmModel::FromParts(x_b.ToMatrix(), lengths, kx, ky, w_b.ToMatrix().col(0),
                                         mean_b.ToMatrix().col(0), kept, ax_b.ToMatrix(),
                                         ay_b.ToMatrix(), j_b.f64[0], j_b.f64[1], inducing_x,
                                         inducing_y);
  GpdmTrainingSummary t;
  t.balanced = in.SettingOr("balanced", "0") == "1";
  t.objective = in.SettingDoubleOr("objective", 0.0);
  t.initial_objective = in.SettingDoubleOr("initial_objective", 0.0);
  // Integers in range, never a cast of whatever double a damaged file holds.
  t.iterations = static_cast<int>(in.SettingIntOr("iterations", 0, 0, std::numeric_limits<int>::max()));
  t.evaluations = static_cast<int>(in.SettingIntOr("evaluations", 0, 0, std::numeric_limits<int>::max()));
  t.time_s = in.SettingDoubleOr("time_s", 0.0);
  t.gradient_norm = in.SettingDoubleOr("gradient_norm", 0.0);
  const std::string reason = in.SettingOr("stop_reason", "");
  for (StopReason s : {StopReason::kGradientTolerance, StopReason::kObjectiveStalled,
                       StopReason::kMaxIterations, StopReason::kLineSearchFailed}) {
    if (StopReasonName(s) == reason) t.reason = s;
  }
  t.options = TrainingSettings(r);
  model.set_training(t);
  return model;
}

// ---- GP regression --------------------------------------------------------------

ModelRecord GpRegressionToRecord(const GpRegression& m, const std::string& name) {
  ModelRecord r;
  r.name = name;
  r.type = kGpRegressionRecordType;
  r.SetSetting("kernel", KernelTypeName(m.kernel().type()));
  r.SetSetting("input_dim", std::to_string(m.InputDim()));
  r.SetSetting("output_dim", std::to_string(m.OutputDim()));
  r.SetSetting("num_train", std::to_string(m.NumTrain()));
  for (const auto& [k, v] : m.training()) r.SetSetting("train." + k, v);
  r.AddMatrix("log_params", m.kernel().log_params());
  r.AddMatrix("inputs", m.inputs());
  r.AddMatrix("outputs", m.outputs());
  r.AddMatrix("output_mean", m.output_mean());
  r.AddMatrix("alpha", m.alpha());
  r.AddMatrix("jitter", (VecX(1) << m.jitter()).finished());
  if (m.sparse()) {
    r.SetSetting("approximation", "dtc");
    r.AddInts("inducing", m.inducing());
  }
  return r;
}

GpRegression GpRegressionFromRecord(const ModelRecord& r, const std::string& source) {
  using T = ModelBlock::Type;
  const RecordReader in(r, source);
  in.RequireType(kGpRegressionRecordType);
  const Kernel kernel = RecordKernel(in, "kernel", "log_params", KernelType::kRbf, true);
  const ModelBlock& in_b = in.Block("inputs", T::kFloat64, -1, -1);
  const int64_t n = static_cast<int64_t>(in_b.rows);
  if (n < 1 || in_b.cols < 1) in.Fail(in_b.file_offset, "block 'inputs' is empty");
  const ModelBlock& out_b = in.Block("outputs", T::kFloat64, n, -1);
  const int64_t q_out = static_cast<int64_t>(out_b.cols);
  if (q_out < 1) in.Fail(out_b.file_offset, "block 'outputs' has no columns");
  const ModelBlock& mean_b = in.Block("output_mean", T::kFloat64, q_out, 1);
  const std::string approximation = in.SettingOr("approximation", "exact");
  if (approximation != "exact" && approximation != "dtc")
    in.Fail(-1, "setting approximation='" + approximation + "' is not 'exact' or 'dtc'");
  std::vector<int> inducing;
  if (approximation == "dtc") {
    const ModelBlock& b = in.Block("inducing", T::kInt64, -1, 1);
    inducing = in.Ints(b, 0, n - 1);
    if (inducing.empty()) in.Fail(b.file_offset, "block 'inducing' is empty");
    for (size_t i = 1; i < inducing.size(); ++i)
      if (inducing[i] <= inducing[i - 1]) in.Fail(b.file_offset, "block 'inducing' is not strictly increasing");
  } else if (r.FindBlock("inducing")) {
    in.Fail(-1, "an inducing block in a record without approximation=dtc");
  }
  const int64_t s_rows = inducing.empty() ? n : static_cast<int64_t>(inducing.size());
  const ModelBlock& alpha_b = in.Block("alpha", T::kFloat64, s_rows, q_out);
  const ModelBlock& j_b = in.Block("jitter", T::kFloat64, 1, 1);
  if (j_b.f64[0] < 0.0) in.Fail(j_b.file_offset, "block 'jitter' is negative");
  CheckDimensionSettings(
      in, {{"input_dim", static_cast<int64_t>(in_b.cols)}, {"output_dim", q_out}, {"num_train", n}});
  GpRegression model =
      GpRegression::FromParts(kernel, in_b.ToMatrix(), out_b.ToMatrix(), mean_b.ToMatrix().col(0),
                              alpha_b.ToMatrix(), j_b.f64[0], inducing);
  model.set_training(TrainingSettings(r));
  return model;
}

// ---- one-model files ------------------------------------------------------------

namespace {

const ModelRecord& SelectRecord(const ModelArchive& a, const std::string& path,
                                const std::string& name) {
  if (!name.empty()) {
    const ModelRecord* r = a.Find(name);
    if (!r) throw InputError(path, "the model file holds no record named '" + name + "'");
    return *r;
  }
  if (a.records().size() != 1) {
    throw InputError(path, "the model file holds " + std::to_string(a.records().size()) +
                               " records; name the one to load");
  }
  return a.records().front();
}

}  // namespace

void SaveGpdm(const GpdmModel& model, const std::string& path) {
  ModelArchive a;
  a.settings().emplace_back("writer", "hgptrack");
  a.settings().emplace_back("hgptrack_version", BuildVersion());
  a.Add(GpdmToRecord(model, kGpdmRecordType));
  a.Save(path);
}

GpdmModel LoadGpdm(const std::string& path, const std::string& name) {
  const ModelArchive a = ModelArchive::Load(path);
  return GpdmFromRecord(SelectRecord(a, path, name), path);
}

void SaveGpRegression(const GpRegression& model, const std::string& path) {
  ModelArchive a;
  a.settings().emplace_back("writer", "hgptrack");
  a.settings().emplace_back("hgptrack_version", BuildVersion());
  a.Add(GpRegressionToRecord(model, kGpRegressionRecordType));
  a.Save(path);
}

GpRegression LoadGpRegression(const std::string& path, const std::string& name) {
  const ModelArchive a = ModelArchive::Load(path);
  return GpRegressionFromRecord(SelectRecord(a, path, name), path);
}

}  // namespace hgpt
