#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "odamot/common/error.hpp"
#include "odamot/io/kitti_labels.hpp"
#include "odamot_test/shared_data.hpp"
#include "test_files.hpp"

namespace odamot::io {
namespace {

using testing::freshDir;
using ::testing::HasSubstr;
using testing::readText;
using testing::writeText;

std::string errorReading(const std::string& content) {
  return testing::inputErrorOf([](const std::string& path) { readKittiFile(path); }, "0000.txt", content);
}

const char* const kGtRow =
    "3 7 Pedestrian 0 1 0.727451 466.194319 139.161762 557.194320 332.842544 1.744482 0.520582 0.834498 "
    "-0.875495 1.374252 6.816363 0.607547";

TEST(KittiLabels, ReadsAll17ColumnsOfAGroundTruthRow) {
  const auto rows = readKittiFile(writeText(freshDir() / "0000.txt", std::string(kGtRow) + "\n"));
  ASSERT_EQ(rows.size(), 1u);
  const KittiObject& o = rows[0];
  EXPECT_EQ(o.frame, 3);
  EXPECT_EQ(o.id, 7);
  EXPECT_EQ(o.type, "Pedestrian");
  EXPECT_EQ(o.truncated, 0.0);
  EXPECT_EQ(o.occluded, 1);
  EXPECT_DOUBLE_EQ(o.alpha, 0.727451);
  EXPECT_DOUBLE_EQ(o.box.x, 466.194319);
  EXPECT_DOUBLE_EQ(o.box.y, 139.161762);
  EXPECT_DOUBLE_EQ(o.box.x2(), 557.194320);
  EXPECT_DOUBLE_EQ(o.box.y2(), 332.842544);
  EXPECT_DOUBLE_EQ(o.box3d.height, 1.744482);
  EXPECT_DOUBLE_EQ(o.box3d.width, 0.520582);
  EXPECT_DOUBLE_EQ(o.box3d.length, 0.834498);
  EXPECT_DOUBLE_EQ(o.box3d.x, -0.875495);
  EXPECT_DOUBLE_EQ(o.box3d.y, 1.374252);
  EXPECT_DOUBLE_EQ(o.box3d.z, 6.816363);
  EXPECT_DOUBLE_EQ(o.box3d.rotation_y, 0.607547);
  EXPECT_FALSE(o.score.has_value());
}

TEST(KittiLabels, AcceptsTrackerDummyValuesTrailingBlanksCrlfAndBlankLines) {
  const std::string content =
      "0 1 Car -1.000000 -1 -1 298.37 167.34 450.79 287.30 -1 -1 -1 -1 -1 -1 -1 1\r\n"
      "\n"
      "3 0 Pedestrian -1.000000 -1 -5.046892 797.70 162.86 888.06 330.08 1.40 0.66 0.90 2.17 1.47 6.17 "
      "-10.000000 0.481789 \r\n"
      "4 -1 DontCare -1 -1 -10 0 0 10 10 -1000 -1000 -1000 -10 -1 -1 -1\n";
  const auto rows = readKittiFile(writeText(freshDir() / "0000.txt", content));
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[0].truncated, -1.0);
  EXPECT_EQ(rows[0].occluded, -1);
  EXPECT_EQ(rows[0].score, 1.0);
  EXPECT_DOUBLE_EQ(*rows[1].score, 0.481789);
  EXPECT_EQ(rows[1].box3d.rotation_y, -10.0);
  EXPECT_EQ(rows[2].id, -1);
  EXPECT_EQ(rows[2].type, "DontCare");
  EXPECT_FALSE(rows[2].score.has_value());
}

TEST(KittiLabels, MalformedRowsNameFileLineAndField) {
  const std::string good = std::string(kGtRow) + "\n";
  EXPECT_THAT(errorReading(good + "1 2 Car 0 0\n"), HasSubstr("0000.txt:2: expected 17 fields"));
  EXPECT_THAT(errorReading(good + "1 2 Car 0 0\n"), HasSubstr("got 5"));
  EXPECT_THAT(errorReading("0 1 Car 0 0 0 10 abc 20 30 1 1 1 1 1 1 1\n"),
              HasSubstr("0000.txt:1: field 'y1': expected a number, got 'abc'"));
  EXPECT_THAT(errorReading("0 1 Car 0 0 0 10 10 20 30 1 1 1 1 1 1 1 nan\n"),
              HasSubstr("field 'score': expected a finite number, got 'nan'"));
  EXPECT_THAT(errorReading("0 1 Car 0 0 0 10 10 20 30 1 1 1 1 inf 1 1\n"), HasSubstr("field 'Y'"));
  EXPECT_THAT(errorReading("0 1 Car 0 0 0 30 10 20 40 1 1 1 1 1 1 1\n"), HasSubstr("field 'x2': 20 is left of x1 30"));
  EXPECT_THAT(errorReading("0 1 Car 0 0 0 10 50 20 40 1 1 1 1 1 1 1\n"), HasSubstr("field 'y2'"));
  EXPECT_THAT(errorReading("0.5 1 Car 0 0 0 10 10 20 30 1 1 1 1 1 1 1\n"),
              HasSubstr("field 'frame': expected an integer, got '0.5'"));
  EXPECT_THAT(errorReading("-2 1 Car 0 0 0 10 10 20 30 1 1 1 1 1 1 1\n"), HasSubstr("field 'frame': expected >= 0"));
  EXPECT_THAT(errorReading("0 1 Car 0 x 0 10 10 20 30 1 1 1 1 1 1 1\n"), HasSubstr("field 'occluded'"));
}

TEST(KittiLabels, MissingFileIsAnInputError) {
  try {
    readKittiFile("/nonexistent/label_02/0000.txt");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("/nonexistent/label_02/0000.txt: cannot open file"));
  }
}

KittiObject resultRow(int frame, int id, double score) {
  KittiObject o;
  o.frame = frame;
  o.id = id;
  o.type = "Car";
  o.box = Box::fromCorners(10.5, 20.25, 110.125, 80);
  o.score = score;
  return o;
}

TEST(KittiLabels, WritesDevkitResultRowsWithFixedPrecision) {
  // Hand-formatted: 18 fields, single spaces, 6 decimals, KITTI's unknown 3-D values.
  EXPECT_EQ(formatKittiRow(resultRow(4, 2, 0.75), true),
            "4 2 Car -1.000000 -1 -10.000000 10.500000 20.250000 110.125000 80.000000 -1.000000 -1.000000 "
            "-1.000000 -1000.000000 -1000.000000 -1000.000000 -10.000000 0.750000");
  KittiObject tiny = resultRow(0, 0, -1e-9);
  EXPECT_THAT(formatKittiRow(tiny, true), ::testing::EndsWith(" 0.000000"));
  EXPECT_THAT(formatKittiRow(tiny, false), ::testing::EndsWith(" -10.000000"));
}

TEST(KittiLabels, ResultsRoundTripAndAreByteIdenticalWhenRewritten) {
  const auto dir = freshDir();
  std::vector<KittiObject> rows{resultRow(0, 1, 0.5), resultRow(0, 2, 0.25), resultRow(1, 1, 2.0)};
  rows[1].type = "Pedestrian";
  rows[1].occluded = 2;
  rows[1].truncated = 0.5;
  writeKittiResults((dir / "data" / "0003.txt").string(), rows);  // creates data/
  const auto back = readKittiFile((dir / "data" / "0003.txt").string());
  EXPECT_EQ(back, rows);
  writeKittiResults((dir / "again.txt").string(), back);
  EXPECT_EQ(readText(dir / "data" / "0003.txt"), readText(dir / "again.txt"));
  std::istringstream lines(readText(dir / "again.txt"));
  for (std::string line; std::getline(lines, line);) {
    int fields = 0;
    std::istringstream words(line);
    for (std::string w; words >> w;) ++fields;
    EXPECT_EQ(fields, 18) << line;
    EXPECT_EQ(line.find("  "), std::string::npos) << line;
  }
}

TEST(KittiLabels, LabelsAreWrittenWith17Columns) {
  const auto dir = freshDir();
  KittiObject o = resultRow(5, 3, 0.9);
  writeKittiLabels((dir / "0000.txt").string(), {o});
  const auto back = readKittiFile((dir / "0000.txt").string());
  ASSERT_EQ(back.size(), 1u);
  EXPECT_FALSE(back[0].score.has_value());
  o.score.reset();
  EXPECT_EQ(back[0], o);
}

TEST(KittiLabels, WriterRefusesRowsTheDevkitWouldReject) {
  const std::string path = (freshDir() / "r.txt").string();
  EXPECT_THROW(writeKittiResults(path, {resultRow(0, 1, 0.5), resultRow(0, 1, 0.7)}), std::invalid_argument);
  KittiObject no_score = resultRow(0, 1, 0.5);
  no_score.score.reset();
  EXPECT_THROW(writeKittiResults(path, {no_score}), std::invalid_argument);
  KittiObject blank_type = resultRow(0, 1, 0.5);
  blank_type.type = "Big Car";
  EXPECT_THROW(writeKittiResults(path, {blank_type}), std::invalid_argument);
  KittiObject nan_box = resultRow(0, 1, 0.5);
  nan_box.box.w = std::nan("");
  EXPECT_THROW(writeKittiResults(path, {nan_box}), std::invalid_argument);
  EXPECT_THROW(writeKittiResults("/proc/odamot/r.txt", {resultRow(0, 1, 0.5)}), InputError);
}

std::size_t nonBlankLines(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::size_t n = 0;
  for (std::string line; std::getline(in, line);) n += line.find_first_not_of(" \t\r") != std::string::npos;
  return n;
}

TEST(KittiLabels, ReadsEveryRealLabelFile) {
  ODAMOT_REQUIRE_SHARED("data/kitti_tracking/training/label_02/0017.txt");
  const auto dir = odamot::testing::sharedDir() / "data/kitti_tracking/training/label_02";
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    const auto rows = readKittiFile(entry.path().string());
    EXPECT_EQ(rows.size(), nonBlankLines(entry.path())) << entry.path();
    for (const auto& r : rows) {
      ASSERT_FALSE(r.score.has_value()) << entry.path();
      ASSERT_TRUE(r.id >= 0 || r.type == "DontCare") << entry.path() << " frame " << r.frame;
    }
    ++files;
  }
  EXPECT_EQ(files, 21);
  const auto seq17 = readKittiFile((dir / "0017.txt").string());
  EXPECT_EQ(seq17.front().type, "DontCare");
  std::set<std::string> types;
  int last_frame = 0;
  for (const auto& r : seq17) {
    types.insert(r.type);
    last_frame = std::max(last_frame, r.frame);
  }
  EXPECT_EQ(types.count("Car"), 0u);  // sequence 0017 has pedestrians and cyclists only
  EXPECT_EQ(types.count("Pedestrian"), 1u);
  EXPECT_EQ(last_frame, 144);  // 145 frames
}

TEST(KittiLabels, RealTrackerOutputsSurviveARewrite) {
  ODAMOT_REQUIRE_SHARED("data/kitti_tracker_outputs");
  const auto root = odamot::testing::sharedDir() / "data/kitti_tracker_outputs";
  const auto out_dir = freshDir();
  for (const char* tracker : {"CIWT", "YOLO-SORT", "YOLOX-OC-SORT"}) {
    const auto path = root / tracker / "0001.txt";
    const auto rows = readKittiFile(path.string());
    ASSERT_FALSE(rows.empty()) << path;
    for (const auto& r : rows) ASSERT_TRUE(r.score.has_value()) << path;
    const auto rewritten = (out_dir / (std::string(tracker) + ".txt")).string();
    writeKittiResults(rewritten, rows);
    const auto back = readKittiFile(rewritten);
    ASSERT_EQ(back.size(), rows.size());
    for (std::size_t i = 0; i < rows.size(); ++i) {
      EXPECT_EQ(back[i].frame, rows[i].frame);
      EXPECT_EQ(back[i].id, rows[i].id);
      EXPECT_NEAR(back[i].box.x2(), rows[i].box.x2(), 1e-6);
      EXPECT_NEAR(back[i].box.y, rows[i].box.y, 1e-6);
      EXPECT_NEAR(*back[i].score, *rows[i].score, 1e-6);
    }
  }
}

}  // namespace
}  // namespace odamot::io
