// libFuzzer target for the GP model loader (core/gp/model_io) and the model
// set loader (core/tracking/model_set_io): arbitrary bytes must either load
// or raise InputError, never crash, hang or read out of bounds; whatever
// loads must predict and survive a save/parse round trip.
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/common/error.h"
#include "core/gp/model_io.h"
#include "core/tracking/model_set_io.h"

namespace {

void Exercise(const hgpt::ModelRecord& record) {
  using namespace hgpt;
  if (record.type == kGpdmRecordType) {
    const GpdmModel m = GpdmFromRecord(record, "<fuzz>");
    const VecX x = VecX::Constant(m.LatentDim(), 0.25);
    VecX x_next(m.LatentDim()), y(m.DataDim());
    m.MeanDynamicsAnyDim(x, x_next);
    m.MeanObservationAnyDim(x, y);
  } else if (record.type == kGpRegressionRecordType) {
    const GpRegression r = GpRegressionFromRecord(record, "<fuzz>");
    const VecX x = VecX::Constant(r.InputDim(), 0.25);
    VecX out(r.OutputDim());
    r.PredictMeanAnyDim(x, out);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  // Twice: as a real file (CRC checked) and with the CRC check off, so that
  // mutations inside the payload reach the parser and the record readers.
  for (bool verify_crc : {true, false}) {
    try {
      const hgpt::ModelArchive archive =
          hgpt::ModelArchive::Parse(data, size, "<fuzz>", verify_crc);
      const std::string bytes = archive.Serialize();
      const hgpt::ModelArchive again = hgpt::ModelArchive::Parse(
          reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size(), "<fuzz>");
      if (again.Serialize() != bytes) __builtin_trap();  // round trip must be exact
      if (archive.Find("set") != nullptr) {
        try {
          const hgpt::HierarchicalModelSet set = hgpt::ModelSetFromArchive(archive, "<fuzz>");
          if (set.NumFrames() < 2) __builtin_trap();  // the loader checks every sequence has >= 2
        } catch (const hgpt::InputError&) {
        }
      }
      for (const hgpt::ModelRecord& record : archive.records()) {
        try {
          Exercise(record);
        } catch (const hgpt::InputError&) {
        }
      }
    } catch (const hgpt::InputError&) {
    }
  }
  return 0;
}
