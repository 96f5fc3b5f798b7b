// The hand-marks reader (docs/formats.md: Marks JSON): a round trip, the
// schema as that section gives it, and one test per malformed case,
// each naming the file and the line.
#include "vision/io/marks_io.h"

#include <gtest/gtest.h>

#include <fstream>

#include "core/common/error.h"
#include "core/common/input_limits.h"
#include "tests/test_data.h"

namespace hgpt::vision {
namespace {

VideoMarks Sample() {
  VideoMarks m;
  m.path = "sample.json";
  m.image_width = 640;
  m.image_height = 480;
  m.view = ViewRange{350.0, 10.0, -5.0, 20.0};
  FrameMarks a;
  a.frame = 60;
  a.head_top = Vec2(100.25, 50.5);
  a.pelvis = Vec2(101.0, 200.0);
  a.hands = {Vec2(80.125, 190.0), std::nullopt};
  a.foot_tips = {Vec2(90.0, 330.0), Vec2(0.1 + 0.2, 331.0)};
  FrameMarks b;
  b.frame = 7;
  b.head_top = Vec2(-0.5, 479.5);
  b.view = ViewRange{80.5, 100.0, 12.0, 18.25};
  m.frames = {a, b};
  return m;
}

TEST(MarksIo, RoundTripIsExact) {
  const VideoMarks in = Sample();
  const VideoMarks out = ParseMarksJson(FormatMarksJson(in), "x.json");
  EXPECT_EQ(out.path, "x.json");
  EXPECT_EQ(out.image_width, 640);
  EXPECT_EQ(out.image_height, 480);
  ASSERT_TRUE(out.view.has_value());
  EXPECT_EQ(out.view->theta_lo_deg, 350.0);
  EXPECT_EQ(out.view->theta_hi_deg, 10.0);
  EXPECT_EQ(out.view->phi_lo_deg, -5.0);
  EXPECT_EQ(out.view->phi_hi_deg, 20.0);
  ASSERT_EQ(out.frames.size(), 2u);
  // Frames come out in increasing order whatever the file's order.
  EXPECT_EQ(out.frames[0].frame, 7u);
  EXPECT_EQ(out.frames[1].frame, 60u);
  const FrameMarks& a = out.frames[1];
  EXPECT_EQ(*a.head_top, Vec2(100.25, 50.5));
  EXPECT_EQ(*a.pelvis, Vec2(101.0, 200.0));
  EXPECT_EQ(*a.hands[0], Vec2(80.125, 190.0));
  EXPECT_FALSE(a.hands[1].has_value());
  EXPECT_EQ(a.foot_tips[1]->x(), 0.1 + 0.2);  // 17 significant digits survive
  EXPECT_FALSE(out.frames[0].pelvis.has_value());
  EXPECT_FALSE(out.frames[0].foot_tips[0].has_value());
  // A frame's own view survives; a frame without one has none (the clip's applies).
  ASSERT_TRUE(out.frames[0].view.has_value());
  EXPECT_EQ(out.frames[0].view->theta_lo_deg, 80.5);
  EXPECT_EQ(out.frames[0].view->phi_hi_deg, 18.25);
  EXPECT_FALSE(a.view.has_value());
  EXPECT_GT(a.line, out.frames[0].line);  // each frame knows its line
}

TEST(MarksIo, ReadsTheDocumentedSchema) {
  // The schema's example, with a view range and a frame that omits keys.
  const std::string text =
      "{\"format\": \"hgptrack-marks\", \"version\": 1, \"image_size\": [1768, 994],\n"
      " \"view\": {\"theta_deg\": [80, 100], \"phi_deg\": [0, 20]},\n"
      " \"frames\": {\"60\": {\"head_top\": [500, 100], \"pelvis\": [505, 400],\n"
      "                   \"hands\": [[480, 420], null], \"foot_tips\": [[470, 700], [540, 690]]},\n"
      "            \"61\": {\"head_top\": [501, 101]}}}\n";
  const VideoMarks m = ParseMarksJson(text, "m.json");
  ASSERT_EQ(m.frames.size(), 2u);
  EXPECT_EQ(m.frames[0].line, 3);
  EXPECT_EQ(m.frames[1].line, 5);
  EXPECT_EQ(*m.frames[0].foot_tips[1], Vec2(540, 690));
  EXPECT_FALSE(m.frames[1].hands[0].has_value());
}

TEST(MarksIo, FromAFileAndAMissingFile) {
  const auto dir = testing::TempDir("marks");
  const std::string path = (dir / "m.json").string();
  std::ofstream(path) << FormatMarksJson(Sample());
  EXPECT_EQ(ReadMarks(path).frames.size(), 2u);
  try {
    ReadMarks((dir / "absent.json").string());
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("absent.json: cannot open marks file"), std::string::npos) << e.what();
  }
}

struct BadCase {
  const char* name;
  std::string text;
  const char* expected;  // the message must contain this (it starts with "bad.json:LINE: " when placed)
};

TEST(MarksIo, BadInputNamesFileAndPlace) {
  const std::string head = "{\"format\": \"hgptrack-marks\", \"version\": 1, \"image_size\": [640, 480],\n";
  const std::vector<BadCase> cases = {
      {"syntax", head + " \"frames\": {\"1\": {\"head_top\": [1, 2]\n}", "bad.json:3: malformed JSON"},
      {"not an object", "[1, 2]", "bad.json:1: expected a JSON object"},
      {"format", "{\"format\": \"hgptrack-points\", \"version\": 1}", "bad.json:1: not a marks file"},
      {"version", "{\"format\": \"hgptrack-marks\",\n\"version\": 2}", "bad.json:2: unsupported marks file version"},
      {"no image size", "{\"format\": \"hgptrack-marks\", \"version\": 1, \"frames\": {}}", "missing \"image_size\""},
      {"image size", "{\"format\": \"hgptrack-marks\", \"version\": 1,\n\"image_size\": [640.5, 480], \"frames\": {}}",
       "bad.json:2: image_size[0]: expected an integer"},
      {"huge image", head.substr(0, head.find('[')) + "[100000, 480],\n\"frames\": {}}", "Size limits"},
      {"no frames", head + "\"framez\": {}}", "bad.json:2: unknown key \"framez\""},
      {"frames not an object", head + "\"frames\": []}", "bad.json:2: missing \"frames\" object"},
      {"frame key", head + "\"frames\": {\n\"x1\": {}}}", "bad.json:3: frames: key \"x1\" is not a frame number"},
      {"negative frame", head + "\"frames\": {\n\"-1\": {}}}", "bad.json:3: frames: key \"-1\""},
      {"leading zero", head + "\"frames\": {\n\"07\": {}}}", "bad.json:3: frames: key \"07\""},
      {"frame twice", head + "\"frames\": {\"7\": {},\n\"7\": {}}}", "bad.json:3: frames: key \"7\" appears twice"},
      {"frame twice, escaped", head + "\"frames\": {\"7\": {}, \"\\u0037\": {}}}", "appears twice (spelled differently)"},
      {"frame not an object", head + "\"frames\": {\"7\":\n 3}}", "bad.json:2: frames[\"7\"]: expected an object"},
      {"unknown mark", head + "\"frames\": {\"7\": {\n\"hand\": [1, 2]}}}",
       "bad.json:3: frames[\"7\"]: unknown key \"hand\""},
      {"point shape", head + "\"frames\": {\"7\": {\n\"head_top\": [1, 2, 3]}}}",
       "bad.json:3: frames[\"7\"].head_top: expected [x, y]"},
      {"point text", head + "\"frames\": {\"7\": {\"pelvis\":\n [\"a\", 2]}}}",
       "bad.json:2: frames[\"7\"].pelvis[0]: expected a number"},
      {"infinite", head + "\"frames\": {\"7\": {\n\"pelvis\": [1e400, 2]}}}",
       "bad.json:3: not a finite number"},
      {"outside", head + "\"frames\": {\"7\": {\n\"pelvis\": [640, 2]}}}", "bad.json:3: frames[\"7\"].pelvis: [640, 2] is outside"},
      {"pair of one", head + "\"frames\": {\"7\": {\n\"hands\": [[1, 2]]}}}",
       "bad.json:3: frames[\"7\"].hands: expected two entries"},
      {"pair member", head + "\"frames\": {\"7\": {\n\"foot_tips\": [null, 5]}}}",
       "bad.json:3: frames[\"7\"].foot_tips[1]: expected [x, y]"},
      {"view theta", head + "\"view\": {\"theta_deg\": [0, 400], \"phi_deg\": [0, 0]}, \"frames\": {}}",
       "bad.json:2: view.theta_deg: each end must be in [0, 360]"},
      {"view phi order", head + "\"view\": {\"theta_deg\": [0, 40],\n\"phi_deg\": [10, 0]}, \"frames\": {}}",
       "bad.json:3: view.phi_deg: lo must not exceed hi"},
      {"view missing", head + "\"view\": {\"theta_deg\": [0, 40]}, \"frames\": {}}", "view.phi_deg: missing"},
      {"view key", head + "\"view\": {\"theta\": [0, 40]}, \"frames\": {}}", "view: unknown key \"theta\""},
      {"notes", head + "\"notes\": 3, \"frames\": {}}", "bad.json:2: notes: expected a string"},
      {"frame view theta", head + "\"frames\": {\"7\": {\"head_top\": [1, 2],\n\"view\": {\"theta_deg\": [0, 361], \"phi_deg\": [0, 0]}}}}",
       "bad.json:3: frames[\"7\"].view.theta_deg: each end must be in [0, 360]"},
      {"frame view shape", head + "\"frames\": {\"7\": {\n\"view\": [90, 10]}}}",
       "bad.json:3: frames[\"7\"].view: expected {\"theta_deg\""},
      {"frame view key", head + "\"frames\": {\"7\": {\"view\": {\"theta_deg\": [0, 1], \"phi\": [0, 0]}}}}",
       "frames[\"7\"].view: unknown key \"phi\""},
  };
  for (const BadCase& c : cases) {
    try {
      ParseMarksJson(c.text, "bad.json");
      ADD_FAILURE() << c.name << ": no error";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(c.expected), std::string::npos)
          << c.name << ": got '" << e.what() << "', expected it to contain '" << c.expected << "'";
      EXPECT_EQ(std::string(e.what()).rfind("bad.json", 0), 0u) << c.name << ": " << e.what();
    }
  }
}

TEST(MarksIo, FrameCountLimit) {
  // kMaxPointsFrames + 1 empty frames (12 MB of text): refused, naming the limit.
  std::string text = "{\"format\": \"hgptrack-marks\", \"version\": 1, \"image_size\": [64, 48], \"frames\": {";
  const int64_t n = kMaxPointsFrames + 1;
  text.reserve(static_cast<size_t>(n) * 12);
  for (int64_t i = 0; i < n; ++i) text += (i ? ",\"" : "\"") + std::to_string(i) + "\":{}";
  text += "}}";
  try {
    ParseMarksJson(text, "big.json");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("Size limits"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace hgpt::vision
