#pragma once
// A hierarchical model set in one model file (core/gp/model_archive.h): records
// "set" (training data and settings), "skeleton", "full/gpdm", and for every
// view index k "view/k/gpdm" and "view/k/lift".

#include <string>

#include "core/gp/model_io.h"
#include "core/tracking/model_set.h"

namespace hgpt {

// Version 2 holds several motions (header num_motions, records of motion
// m > 0 under "motion/m/"); version 1 files still load, as one motion
// labelled HierarchicalModelSet::kDefaultMotionLabel.
inline constexpr int kModelSetVersion = 2;
inline constexpr int kOldestModelSetVersion = 1;
// Most motions a set file may hold (docs/formats.md: Size limits).
inline constexpr int kMaxMotions = 64;

// The archive of a model set.
ModelArchive ModelSetToArchive(const HierarchicalModelSet& set);
// Rebuilds a model set; `source` names the file in errors. Throws InputError
// when a record is missing or inconsistent.
HierarchicalModelSet ModelSetFromArchive(const ModelArchive& archive, const std::string& source);

// Name of the optional record holding the extremity-angle partial GPDM
// (paper 4.1) of a model set; its setting "y_all_columns" lists the columns.
inline constexpr const char* kPartialAnglesRecordName = "partial_angles/gpdm";

// Appends the extremity-angle partial GPDM to a model set archive as record
// kPartialAnglesRecordName; throws std::invalid_argument if it is there.
void AddPartialAnglesRecord(const PartialAnglesModel& model, ModelArchive* archive);
// Reads the extremity-angle partial GPDM of an archive into *model; returns
// false (model untouched) when the record is absent. Throws InputError
// naming `source` when it is present but inconsistent.
bool FindPartialAnglesModel(const ModelArchive& archive, const std::string& source, PartialAnglesModel* model);

// Saves / loads a model set file.
void SaveModelSet(const HierarchicalModelSet& set, const std::string& path);
HierarchicalModelSet LoadModelSet(const std::string& path);

// Skeleton <-> record (exact: offsets, tips, pre-rotations, channels).
ModelRecord SkeletonToRecord(const Skeleton& skeleton, const std::string& name);
Skeleton SkeletonFromRecord(const ModelRecord& record, const std::string& source);

}  // namespace hgpt
