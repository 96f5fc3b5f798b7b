// The motion manifest and --motion LABEL=TRIALS (pipeline/motion_manifest.h,
// docs/formats.md: Motion manifest): what they accept, and the clear errors
// for unknown trials, empty groups, bad labels and mismatched skeletons.
#include "pipeline/motion_manifest.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/common/error.h"
#include "core/mocap/asf_amc.h"
#include "core/mocap/skeleton.h"
#include "pipeline/trials.h"
#include "tests/test_data.h"

namespace hgpt::pipeline {
namespace {

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(MotionManifest, ParsesLabelledGroupsFromTheCommandLine) {
  MotionSpec spec;
  ASSERT_TRUE(ParseMotionSpec("jog= 35_17 ,35_18", "--motion", &spec));
  EXPECT_EQ(spec.label, "jog");
  EXPECT_EQ(spec.trials, (std::vector<std::string>{"35_17", "35_18"}));
  EXPECT_FALSE(ParseMotionSpec("35_17.amc", "--motion", &spec));  // a plain file: not a group
  EXPECT_NE(ErrorOf([&] { ParseMotionSpec("walk=", "--motion", &spec); }).find("has no trials"), std::string::npos);
  EXPECT_NE(ErrorOf([&] { ParseMotionSpec("walk=35_01,,35_02", "--motion", &spec); }).find("empty trial"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] { ParseMotionSpec("=35_01", "--motion", &spec); }).find("label is empty"), std::string::npos);
  EXPECT_NE(ErrorOf([&] { ParseMotionSpec("a b=35_01", "--motion", &spec); }).find("letters, digits"),
            std::string::npos);
}

TEST(MotionManifest, ReadsTheJsonFormAndRefusesBadOnes) {
  const MotionManifest m = ParseMotionManifest(
      R"({"format": "hgptrack-motions", "version": 1, "asf": "35.asf",
          "motions": [{"label": "walk", "trials": ["35_01", "35_03"]}, {"label": "jog", "trials": ["35_17"]}]})",
      "m.json");
  EXPECT_EQ(m.asf, "35.asf");
  ASSERT_EQ(m.motions.size(), 2u);
  EXPECT_EQ(m.motions[0].label, "walk");  // the file's order: motion 0 first
  EXPECT_EQ(m.motions[1].trials, std::vector<std::string>{"35_17"});
  const auto error = [](const std::string& text) { return ErrorOf([&] { ParseMotionManifest(text, "m.json"); }); };
  EXPECT_NE(error("{\n\"format\": \"hgptrack-motions\",\n  oops}").find("m.json:3"), std::string::npos);
  EXPECT_NE(error(R"({"format": "other", "version": 1, "motions": []})").find("\"format\""), std::string::npos);
  // A number no double holds (the JSON library's out_of_range, not a parse error).
  EXPECT_NE(error(R"({"format": "hgptrack-motions", "version": 1e999, "motions": []})").find("malformed JSON"),
            std::string::npos);
  EXPECT_NE(error(R"({"format": "hgptrack-motions", "version": 2, "motions": []})").find("\"version\""),
            std::string::npos);
  EXPECT_NE(error(R"({"format": "hgptrack-motions", "version": 1, "motions": []})").find("non-empty array"),
            std::string::npos);
  EXPECT_NE(error(R"({"format": "hgptrack-motions", "version": 1, "motions": [{"label": "walk", "trials": []}]})")
                .find("motion 'walk') needs a non-empty \"trials\""),
            std::string::npos);
  EXPECT_NE(error(R"({"format": "hgptrack-motions", "version": 1,
                      "motions": [{"label": "walk", "trials": ["a"]}, {"label": "walk", "trials": ["b"]}]})")
                .find("used twice"),
            std::string::npos);
  EXPECT_NE(error(R"({"format": "hgptrack-motions", "version": 1, "motions": [{"label": "walk", "trials": [3]}]})")
                .find("not a non-empty string"),
            std::string::npos);
}

TEST(MotionManifest, ResolvesTrialNamesBesideTheAsfAndNamesUnknownOnes) {
  const std::string asf = testing::DataPath("mocap/cmu/35.asf");
  const std::string file = ResolveTrialFile("35_01", asf);
  EXPECT_EQ(std::filesystem::path(file).filename(), "35_01.amc");
  EXPECT_EQ(ResolveTrialFile(file, asf), file);
  const std::string err = ErrorOf([&] { ResolveTrialFile("35_99", asf); });
  EXPECT_NE(err.find("35_99: unknown trial"), std::string::npos) << err;
  EXPECT_NE(err.find("35_99.amc"), std::string::npos) << err;
}

TEST(MotionManifest, AFileResolvesItsPathsFromItsOwnFolderAndLoadsTheGroups) {
  const std::filesystem::path dir = testing::TempDir("manifest");
  const std::filesystem::path data = std::filesystem::path(testing::DataPath("mocap/cmu/35.asf")).parent_path();
  const std::filesystem::path asf = dir / "35.asf";
  const std::filesystem::path amc = dir / "35_01.amc";
  std::filesystem::copy_file(data / "35.asf", asf, std::filesystem::copy_options::overwrite_existing);
  std::filesystem::copy_file(data / "35_01.amc", amc, std::filesystem::copy_options::overwrite_existing);
  std::filesystem::copy_file(data / "35_17.amc", dir / "35_17.amc", std::filesystem::copy_options::overwrite_existing);
  std::ofstream(dir / "m.json") << R"({"format": "hgptrack-motions", "version": 1, "asf": "35.asf",
      "motions": [{"label": "walk", "trials": ["35_01.amc"]}, {"label": "jog", "trials": ["35_17"]}]})";
  const MotionManifest m = ReadMotionManifest((dir / "m.json").string());
  EXPECT_EQ(m.asf, asf.string());
  const std::vector<MotionGroup> groups = LoadMotionGroups(m, "m.json");
  ASSERT_EQ(groups.size(), 2u);
  EXPECT_EQ(groups[0].label, "walk");
  EXPECT_EQ(groups[0].trials.front().name, "35_01");
  EXPECT_EQ(groups[1].trials.front().name, "35_17");
  MotionManifest unknown = m;
  unknown.motions[1].trials = {"35_55"};
  EXPECT_NE(ErrorOf([&] { LoadMotionGroups(unknown, "m.json"); }).find("unknown trial"), std::string::npos);
  MotionManifest empty = m;
  empty.motions[1].trials.clear();
  EXPECT_NE(ErrorOf([&] { LoadMotionGroups(empty, "m.json"); }).find("has no trials"), std::string::npos);
  EXPECT_NE(ErrorOf([&] { ReadMotionManifest((dir / "missing.json").string()); }).find("cannot open"),
            std::string::npos);
}

// docs/design.md: Subjects. Another CMU subject's AMC read against 35.asf
// gets a note; one whose own ASF has other axes is refused, naming the joint.
TEST(OtherSubjectTrials, AreNotedWhenTheAxesAgreeAndRefusedWhenTheyDoNot) {
  const std::string asf = testing::DataPath("mocap/cmu/35.asf");
  const Skeleton sk = ReadAsf(asf);
  const std::string amc07 = testing::DataPath("mocap/cmu/07_01.amc");
  EXPECT_EQ(OtherSubjectNote(asf, sk, testing::DataPath("mocap/cmu/35_01.amc")), "");
  const std::string note = OtherSubjectNote(asf, sk, amc07);
  EXPECT_NE(note.find("07_01 (subject 07) is read against 35.asf"), std::string::npos) << note;
  EXPECT_NE(note.find("07.asf has the same joints and axes"), std::string::npos) << note;
  std::vector<std::string> notes;
  const std::vector<TrainingTrial> trials = LoadTrials(asf, {amc07}, &notes);
  ASSERT_EQ(notes.size(), 1u);
  EXPECT_EQ(notes[0], note);
  EXPECT_EQ(trials[0].motion.skeleton.NumJoints(), sk.NumJoints());
  // Trials of one subject read alike share a note, in the order given;
  // another subject gets its own (subjects 02 and 16 are in assets/).
  notes.clear();
  LoadTrials(asf,
             {testing::DataPath("mocap/cmu/02_01.amc"), testing::DataPath("mocap/cmu/16_15.amc"),
              testing::DataPath("mocap/cmu/02_02.amc")},
             &notes);
  ASSERT_EQ(notes.size(), 2u);
  EXPECT_EQ(notes[0],
            "02_01, 02_02 (subject 02) are read against 35.asf: their joint angles drive 35's bones; 02.asf has the "
            "same joints and axes");
  EXPECT_EQ(notes[1], OtherSubjectNote(asf, sk, testing::DataPath("mocap/cmu/16_15.amc")));
  // Subject 08 has no ASF in assets/: the note says its axes went unchecked.
  notes.clear();
  LoadTrials(asf, {testing::DataPath("mocap/cmu/08_01.amc"), testing::DataPath("mocap/cmu/08_02.amc")}, &notes);
  ASSERT_EQ(notes.size(), 1u);
  EXPECT_EQ(notes[0],
            "08_01, 08_02 (subject 08) are read against 35.asf: their joint angles drive 35's bones (no 08.asf "
            "beside them to check the axes)");

  // A copy of 07's files whose ASF turns lfemur's axis.
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / "other_subject";
  std::filesystem::create_directories(dir);
  std::filesystem::copy_file(amc07, dir / "07_01.amc", std::filesystem::copy_options::overwrite_existing);
  std::ifstream in(testing::DataPath("mocap/cmu/07.asf"));
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const size_t at = text.find("name lfemur");
  ASSERT_NE(at, std::string::npos);
  const size_t axis = text.find("axis 0 0 20", at);
  ASSERT_NE(axis, std::string::npos);
  text.replace(axis, 11, "axis 0 9 20");
  std::ofstream(dir / "07.asf") << text;
  const std::string error = ErrorOf([&] { LoadTrials(asf, {(dir / "07_01.amc").string()}); });
  EXPECT_NE(error.find("07_01.amc"), std::string::npos) << error;
  EXPECT_NE(error.find("joint lfemur has other axes"), std::string::npos) << error;
}


// docs/formats.md: Data folders. --data lists folders separated by ':',
// searched in order; a file in none of them names every path looked at.
TEST(DataFile, SearchesTheFoldersInOrderAndNamesEveryPathLookedAt) {
  namespace fs = std::filesystem;
  const fs::path a = testing::TempDir("a"), b = testing::TempDir("b");
  fs::create_directories(a / "mocap/cmu");
  fs::create_directories(b / "mocap/cmu");
  std::ofstream(b / "mocap/cmu/02_01.amc") << "b";
  std::ofstream(a / "mocap/cmu/35.asf") << "a";
  std::ofstream(b / "mocap/cmu/35.asf") << "b";
  const std::string both = a.string() + ":" + b.string();
  EXPECT_EQ(DataFile(both, "mocap/cmu/02_01.amc"), (b / "mocap/cmu/02_01.amc").string());
  EXPECT_EQ(DataFile(both, "mocap/cmu/35.asf"), (a / "mocap/cmu/35.asf").string());  // the first folder wins
  EXPECT_EQ(DataFile(b.string(), "mocap/cmu/35.asf"), (b / "mocap/cmu/35.asf").string());
  const std::string missing = ErrorOf([&] { DataFile(both, "mocap/cmu/09_01.amc"); });
  EXPECT_NE(missing.find((a / "mocap/cmu/09_01.amc").string()), std::string::npos) << missing;
  EXPECT_NE(missing.find((b / "mocap/cmu/09_01.amc").string()), std::string::npos) << missing;
  const std::string one = ErrorOf([&] { DataFile(a.string(), "mocap/cmu/09_01.amc"); });
  EXPECT_NE(one.find((a / "mocap/cmu/09_01.amc").string()), std::string::npos) << one;
  std::string leading = ":";
  leading += b.string();
  for (const std::string& bad : {a.string() + "::" + b.string(), a.string() + ":", leading}) {
    const std::string error = ErrorOf([&] { DataFile(bad, "mocap/cmu/35.asf"); });
    EXPECT_NE(error.find("empty folder"), std::string::npos) << bad << ": " << error;
  }
}

// `track --skeleton` and eval motions' "its bones" row: every motion of the
// set takes the body's bone lengths, so that the tracker's own full-body
// shapes (the baseline's, the refined pose's) are the body's, not only the
// scored output.
TEST(UseBoneLengthsOf, GivesEveryMotionTheBodysBonesAndNamesABadFile) {
  const Skeleton sk35 = ReadAsf(testing::DataPath("mocap/cmu/35.asf"));
  const Skeleton sk07 = ReadAsf(testing::DataPath("mocap/cmu/07.asf"));
  HierarchicalModelSet models;
  models.skeleton = sk35;
  models.other_motions.resize(2);
  for (HierarchicalModelSet& m : models.other_motions) m.skeleton = sk35;
  UseBoneLengthsOf(sk07, "07.asf", &models);
  const Skeleton expected = WithBoneLengthsOf(sk35, sk07, "07.asf");
  for (int m = 0; m < models.NumMotions(); ++m) {
    const Skeleton& got = models.MotionModels(m).skeleton;
    ASSERT_EQ(got.NumJoints(), sk35.NumJoints()) << m;
    for (int j = 0; j < got.NumJoints(); ++j)
      EXPECT_LT((got.joint(j).tip_offset_m - expected.joint(j).tip_offset_m).norm(), 1e-12) << m << " " << j;
  }
  // The file form reads the ASF by its extension and gives the same bones.
  HierarchicalModelSet from_file;
  from_file.skeleton = sk35;
  UseBoneLengthsOf(testing::DataPath("mocap/cmu/07.asf"), &from_file);
  for (int j = 0; j < sk35.NumJoints(); ++j)
    EXPECT_LT((from_file.skeleton.joint(j).tip_offset_m - expected.joint(j).tip_offset_m).norm(), 1e-12) << j;
  const std::string missing = (testing::TempDir("bones") / "nobody.bvh").string();
  const std::string error = ErrorOf([&] { UseBoneLengthsOf(missing, &from_file); });
  EXPECT_NE(error.find("nobody.bvh"), std::string::npos) << error;
}

}  // namespace
}  // namespace hgpt::pipeline
