#include "vision/detector.h"

namespace hgpt::vision {

const char* DetectionStatusName(DetectionStatus status) {
  switch (status) {
    case DetectionStatus::kOk: return "ok";
    case DetectionStatus::kSeveralBlobs: return "several_blobs";
    case DetectionStatus::kNoPerson: return "no_person";
    case DetectionStatus::kDecodeFailure: return "decode_failure";
    case DetectionStatus::kWarmingUp: return "warming_up";
    case DetectionStatus::kGiven: return "given";
    case DetectionStatus::kTargetMerged: return "target_merged";
  }
  return "unknown";
}

Detector::~Detector() = default;

}  // namespace hgpt::vision
