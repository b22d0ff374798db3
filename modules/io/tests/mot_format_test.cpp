#include <filesystem>
#include <set>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "odamot/common/error.hpp"
#include "odamot/io/mot_format.hpp"
#include "odamot_test/shared_data.hpp"
#include "test_files.hpp"

namespace odamot::io {
namespace {

using testing::freshDir;
using ::testing::HasSubstr;
using testing::readText;
using testing::writeText;

std::string errorReading(const std::string& content) {
  return testing::inputErrorOf([](const std::string& path) { readMotFile(path); }, "gt.txt", content);
}

TEST(MotFormat, ReadsRowsOfEveryLayout) {
  const std::string content =
      "1,1,399,182,121,229,1,-1,-1,-1\n"            // MOT15 gt
      "2, -1, 198, 203, 62.22, 141.19, 42.848\r\n"  // a det row with blanks and CRLF, 7 fields
      "\n"
      "3,4,10.5,20,30,40,1,1,0.75\n";  // MOT16+ gt: class, visibility
  const auto rows = readMotFile(writeText(freshDir() / "gt.txt", content));
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[0].frame, 1);
  EXPECT_EQ(rows[0].id, 1);
  EXPECT_EQ(rows[0].box, (Box{399, 182, 121, 229}));
  EXPECT_EQ(rows[0].extra, (std::vector<double>{-1, -1, -1}));
  EXPECT_EQ(rows[1].id, -1);
  EXPECT_DOUBLE_EQ(rows[1].box.h, 141.19);
  EXPECT_DOUBLE_EQ(rows[1].confidence, 42.848);
  EXPECT_TRUE(rows[1].extra.empty());
  EXPECT_EQ(rows[2].extra, (std::vector<double>{1, 0.75}));
}

TEST(MotFormat, MalformedRowsNameFileLineAndField) {
  EXPECT_THAT(errorReading("1,1,2,3,4,5,1\n1,2,3\n"), HasSubstr("gt.txt:2: expected 7 to 10 comma-separated fields"));
  EXPECT_THAT(errorReading("1,1,2,3,4,5,1,1,1,1,1\n"), HasSubstr("got 11"));
  EXPECT_THAT(errorReading("1,1,2,x,4,5,1\n"), HasSubstr("gt.txt:1: field 'y': expected a number, got 'x'"));
  EXPECT_THAT(errorReading("1,1,2,3,NaN,5,1\n"), HasSubstr("field 'w': expected a finite number"));
  EXPECT_THAT(errorReading("1,1,2,3,4,-5,1\n"), HasSubstr("field 'h': expected >= 0, got -5"));
  EXPECT_THAT(errorReading("0,1,2,3,4,5,1\n"), HasSubstr("field 'frame': expected >= 1 (frames are 1-based)"));
  EXPECT_THAT(errorReading("1,1.5,2,3,4,5,1\n"), HasSubstr("field 'id': expected an integer"));
  EXPECT_THAT(errorReading("1,1,2,3,4,5,\n"), HasSubstr("field 'conf': expected a number, got ''"));
  EXPECT_THROW(readMotFile("/nonexistent/gt.txt"), InputError);
}

TEST(MotFormat, ResultsRoundTripWithFixedFormatting) {
  const auto dir = freshDir();
  std::vector<MotObject> rows(2);
  rows[0] = {1, 3, {113.84, 274.5, 57.307, 130.05}, 0.5, {}};
  rows[1] = {2, 3, {-4.25, 0, 10, 20}, 1, {}};
  const auto path = (dir / "res" / "TUD-Campus.txt").string();
  writeMotResults(path, rows);
  EXPECT_EQ(readText(path),
            "1,3,113.840,274.500,57.307,130.050,0.500000,-1,-1,-1\n"
            "2,3,-4.250,0.000,10.000,20.000,1.000000,-1,-1,-1\n");
  auto back = readMotFile(path);
  for (auto& r : back) r.extra.clear();
  EXPECT_EQ(back, rows);
  rows.push_back(rows[1]);
  EXPECT_THROW(writeMotResults(path, rows), std::invalid_argument);
  rows.pop_back();
  rows[0].frame = 0;
  EXPECT_THROW(writeMotResults(path, rows), std::invalid_argument);
}

TEST(MotFormat, ReadsSeqinfo) {
  const auto path = writeText(freshDir() / "seqinfo.ini",
                              "[Sequence]\r\nname=MOT16-02\nimDir=img1\nframeRate=30\nseqLength=600\n"
                              "imWidth=1920\nimHeight=1080\nimExt=.jpg\n");
  const auto info = readMotSequenceInfo(path);
  EXPECT_EQ(info.name, "MOT16-02");
  EXPECT_EQ(info.frame_rate, 30);
  EXPECT_EQ(info.length, 600);
  EXPECT_EQ(info.width, 1920);
  EXPECT_EQ(info.height, 1080);
  EXPECT_EQ(info.image_dir, "img1");
  EXPECT_EQ(info.image_ext, ".jpg");
}

std::string seqinfoError(const std::string& content) {
  const auto path = writeText(freshDir() / "seqinfo.ini", content);
  try {
    readMotSequenceInfo(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(MotFormat, BadSeqinfoNamesTheKey) {
  const std::string head = "[Sequence]\nname=A\n";
  EXPECT_THAT(seqinfoError(head + "frameRate=25\nseqLength=3\nimWidth=640\n"),
              HasSubstr("seqinfo.ini: [Sequence] key 'imHeight' is missing"));
  EXPECT_THAT(seqinfoError(head + "frameRate=fast\nseqLength=3\nimWidth=640\nimHeight=480\n"),
              HasSubstr("seqinfo.ini:3: field 'frameRate': expected a number, got 'fast'"));
  EXPECT_THAT(seqinfoError(head + "frameRate=25\nseqLength=0\nimWidth=640\nimHeight=480\n"),
              HasSubstr("seqinfo.ini:4: field 'seqLength': expected > 0"));
  EXPECT_THAT(seqinfoError(head + "frameRate 25\n"), HasSubstr("seqinfo.ini:3: expected key=value"));
  EXPECT_THAT(seqinfoError("[Other]\nname=A\n"), HasSubstr("key 'name' is missing"));
}

TEST(MotFormat, ReadsRealTudCampus) {
  ODAMOT_REQUIRE_SHARED("data/mot15/TUD-Campus");
  const auto seq = odamot::testing::sharedDir() / "data/mot15/TUD-Campus";
  const auto info = readMotSequenceInfo((seq / "seqinfo.ini").string());
  EXPECT_EQ(info.name, "TUD-Campus");
  EXPECT_EQ(info.frame_rate, 25);
  EXPECT_EQ(info.length, 71);
  EXPECT_EQ(info.width, 640);
  EXPECT_EQ(info.height, 480);

  const auto gt = readMotFile((seq / "gt/gt.txt").string());
  const auto det = readMotFile((seq / "det/det.txt").string());
  ASSERT_FALSE(gt.empty());
  ASSERT_FALSE(det.empty());
  std::set<int> ids;
  for (const auto& r : gt) {
    ASSERT_GE(r.frame, 1);
    ASSERT_LE(r.frame, info.length);
    ASSERT_GE(r.id, 1);
    ASSERT_EQ(r.extra, (std::vector<double>{-1, -1, -1}));  // MOT15: no class or visibility columns
    ids.insert(r.id);
  }
  EXPECT_EQ(ids.size(), 8u);  // the 8 GT trajectories of the py-motmetrics reference
  for (const auto& r : det) {
    ASSERT_EQ(r.id, -1);
    ASSERT_LE(r.frame, info.length);
  }
}

TEST(MotFormat, ReadsTheMotmetricsReferencePair) {
  ODAMOT_REQUIRE_SHARED("reference/motmetrics_tud_campus/test.txt");
  const auto dir = odamot::testing::sharedDir() / "reference/motmetrics_tud_campus";
  const auto gt = readMotFile((dir / "gt.txt").string());
  const auto test = readMotFile((dir / "test.txt").string());
  EXPECT_EQ(gt.size(), 359u);  // Recall 0.582173 = 209 / 359 and FN 150 in the reference
  EXPECT_FALSE(test.empty());
  // Writing the tracker output and reading it back keeps every box to 1e-3 px.
  const auto path = (freshDir() / "test.txt").string();
  writeMotResults(path, test);
  const auto back = readMotFile(path);
  ASSERT_EQ(back.size(), test.size());
  for (std::size_t i = 0; i < test.size(); ++i) {
    EXPECT_EQ(back[i].frame, test[i].frame);
    EXPECT_EQ(back[i].id, test[i].id);
    EXPECT_NEAR(back[i].box.x, test[i].box.x, 5e-4);
    EXPECT_NEAR(back[i].box.h, test[i].box.h, 5e-4);
  }
}

}  // namespace
}  // namespace odamot::io
