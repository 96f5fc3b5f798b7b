// The extremity-angle partial GPDM beside a model set (paper 4.1): trained on
// the set's frames, stored as an optional record, absent records tolerated.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "core/common/error.h"
#include "core/common/version.h"
#include "core/mocap/asf_amc.h"
#include "core/tracking/model_set.h"
#include "core/tracking/model_set_io.h"
#include "tests/test_data.h"

namespace hgpt {
namespace {

// Two short trials, one view, small budgets: a real but quick model set.
HierarchicalModelSet SmallSet() {
  const Skeleton sk = ReadAsf(testing::DataPath("mocap/cmu/35.asf"));
  Motion walk = ReadAmc(testing::DataPath("mocap/cmu/35_01.amc"), sk);
  Motion second = walk;
  walk.frames.conservativeResize(120, Eigen::NoChange);
  second.frames = second.frames.bottomRows(100).eval();
  ModelSetOptions o;
  o.grid.theta_step_deg = 360.0;
  o.grid.phi_min_deg = o.grid.phi_max_deg = 0.0;
  o.full_gpdm.minimize.max_iterations = 15;
  o.view_gpdm.minimize.max_iterations = 10;
  o.lift.num_restarts = 1;
  o.lift.minimize.max_iterations = 20;
  return TrainModelSet({{"a", walk}, {"b", second}}, o);
}

TEST(PartialAngles, TrainedOnTheSetsExtremityColumnsAndSequences) {
  const HierarchicalModelSet set = SmallSet();
  GpdmOptions po;
  po.minimize.max_iterations = 15;
  const PartialAnglesModel m = TrainPartialAnglesModel(set, po);
  EXPECT_EQ(m.y_all_columns, ExtremityAngleColumns(set.layout));
  EXPECT_EQ(m.gpdm.DataDim(), static_cast<int>(m.y_all_columns.size()));
  EXPECT_EQ(m.gpdm.sequence_lengths(), set.sequence_lengths);
  ASSERT_EQ(set.sequence_lengths.size(), 2u);
  // The data it learned are those columns of the set's frames.
  const int c = m.y_all_columns.front();
  EXPECT_NEAR(m.gpdm.data_mean()[0], set.y_all.col(c).mean(), 1e-9);

  ModelArchive archive = ModelSetToArchive(set);
  PartialAnglesModel found;
  EXPECT_FALSE(FindPartialAnglesModel(archive, "plain.hgpm", &found));
  EXPECT_TRUE(found.empty());
  const std::string plain = archive.Serialize();
  EXPECT_NO_THROW(ModelSetFromArchive(
      ModelArchive::Parse(reinterpret_cast<const uint8_t*>(plain.data()), plain.size(), "plain.hgpm"), "plain.hgpm"));

  AddPartialAnglesRecord(m, &archive);
  EXPECT_THROW(AddPartialAnglesRecord(m, &archive), std::invalid_argument);
  const std::string bytes = archive.Serialize();
  const ModelArchive back =
      ModelArchive::Parse(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size(), "with.hgpm");
  const HierarchicalModelSet loaded = ModelSetFromArchive(back, "with.hgpm");
  EXPECT_EQ(loaded.NumFrames(), set.NumFrames());
  // The writer's build is recorded and read back (docs/formats.md: Model set file).
  EXPECT_TRUE(set.hgptrack_version.empty());
  EXPECT_EQ(loaded.hgptrack_version, BuildVersion());
  ASSERT_TRUE(FindPartialAnglesModel(back, "with.hgpm", &found));
  EXPECT_EQ(found.y_all_columns, m.y_all_columns);
  EXPECT_EQ(found.gpdm.latent(), m.gpdm.latent());
  VecX y1(m.gpdm.DataDim()), y2(m.gpdm.DataDim());
  const LatentPoint x = m.gpdm.TrainingLatent(5);
  m.gpdm.MeanObservation(x, y1);
  found.gpdm.MeanObservation(x, y2);
  EXPECT_EQ(y1, y2);
}

TEST(PartialAngles, BadColumnsAreAnInputErrorNamingTheFile) {
  GpdmOptions po;
  po.minimize.max_iterations = 5;
  MatX y(12, 2);
  for (int i = 0; i < 12; ++i) y.row(i) << std::sin(0.5 * i), std::cos(0.5 * i);
  PartialAnglesModel m;
  m.gpdm = TrainGpdm(y, po);
  m.y_all_columns = {3, 7};
  ModelArchive archive;
  AddPartialAnglesRecord(m, &archive);
  ModelRecord r = *archive.Find(kPartialAnglesRecordName);
  r.SetSetting("y_all_columns", "3,x");
  ModelArchive bad;
  bad.Add(r);
  PartialAnglesModel out;
  try {
    FindPartialAnglesModel(bad, "broken.hgpm", &out);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("broken.hgpm"), std::string::npos) << e.what();
  }
  r.SetSetting("y_all_columns", "3");
  ModelArchive short_list;
  short_list.Add(r);
  EXPECT_THROW(FindPartialAnglesModel(short_list, "broken.hgpm", &out), InputError);
  EXPECT_TRUE(out.empty());
}

}  // namespace
}  // namespace hgpt
