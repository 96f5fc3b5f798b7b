#pragma once
// GPDM and GP regression models as records of a model file (the container:
// core/gp/model_archive.h), and one-model files.
//
// A "gpdm" record holds X, the sequence layout, kernels, W, the mean, the
// kept columns, A_X, A_Y, the jitters and the training summary; a
// "gp_regression" record the kernel, the training inputs and outputs, the
// output mean, alpha and the jitter. Settings carry the dimensions (checked
// against the blocks on loading) and the training settings ("train.*").
// A record of the wrong type or with inconsistent blocks raises InputError
// naming the file, the record, the block and its byte offset.

#include <string>

#include "core/gp/gp_regression.h"
#include "core/gp/gpdm.h"
#include "core/gp/model_archive.h"

namespace hgpt {

inline constexpr const char* kGpdmRecordType = "gpdm";
inline constexpr const char* kGpRegressionRecordType = "gp_regression";

// GPDM <-> record. The record keeps X, the sequence layout, kernels, W, the
// mean, kept columns, A_X, A_Y, the jitters and the training summary.
ModelRecord GpdmToRecord(const GpdmModel& model, const std::string& name);
// Rebuilds a GPDM from a record; `source` names the file in errors. Throws
// InputError when the record is not a GPDM or is inconsistent.
GpdmModel GpdmFromRecord(const ModelRecord& record, const std::string& source);

// GP regression <-> record.
ModelRecord GpRegressionToRecord(const GpRegression& model, const std::string& name);
// Rebuilds a GP regression from a record; throws InputError like GpdmFromRecord.
GpRegression GpRegressionFromRecord(const ModelRecord& record, const std::string& source);

// One-model files: a single record named "gpdm" / "gp_regression".
// Saves a GPDM as such a file; throws InputError when it cannot be written.
void SaveGpdm(const GpdmModel& model, const std::string& path);
// Loads the record `name` (or, when empty, the file's only record) as a GPDM.
GpdmModel LoadGpdm(const std::string& path, const std::string& name = "");
// Saves a GP regression as a one-model file; throws InputError like SaveGpdm.
void SaveGpRegression(const GpRegression& model, const std::string& path);
// Loads the record `name` (or the only record) as a GP regression.
GpRegression LoadGpRegression(const std::string& path, const std::string& name = "");

}  // namespace hgpt
