// Loading rules and bad input: every error names file:line and what is wrong.

#include <functional>
#include <string>

#include <gtest/gtest.h>

#include "builders.hpp"
#include "odamot/common/error.hpp"
#include "odamot/eval/result_files.hpp"

namespace odamot::eval {
namespace {

using testing::expectError;
using testing::freshDir;
using testing::writeText;

const SequenceRange kRange{"0000", 0, 3};

std::string row(int frame, int id, const std::string& type, const std::string& box, bool score = true) {
  return std::to_string(frame) + " " + std::to_string(id) + " " + type + " 0 0 -10 " + box +
         " -1 -1 -1 -1000 -1000 -1000 -10" + (score ? " 0.9" : "") + "\n";
}

TEST(KittiLoading, KeepsTheClassItsNeighbourAndDontCareBySubstring) {
  const auto file =
      writeText(freshDir() / "r.txt", row(0, 1, "Car", "0 0 10 10") + row(0, 2, "VAN", "0 0 10 10") +
                                          row(0, 3, "Pedestrian", "0 0 10 10") + row(1, 1, "SuperCar", "0 0 10 10") +
                                          row(1, -1, "Car", "0 0 10 10") + row(1, -1, "DontCare", "0 0 10 10"));
  const SequenceBoxes s = loadKittiFile(file, kRange, KittiClass::Car, FileRole::Results);
  ASSERT_EQ(s.frames[0].size(), 2u);
  EXPECT_EQ(s.frames[0][1].type, "van");
  ASSERT_EQ(s.frames[1].size(), 2u);  // "supercar" by the substring test; the id -1 Car is dropped
  EXPECT_EQ(s.frames[1][0].type, "supercar");
  EXPECT_EQ(s.frames[1][1].type, "dontcare");
}

TEST(KittiLoading, MalformedLineIsAnError) {
  const auto file = writeText(freshDir() / "r.txt", row(0, 1, "Car", "0 0 10 10") + "0 2 Car 0 0 -10 1 2 3\n");
  expectError([&] { loadKittiFile(file, kRange, KittiClass::Car, FileRole::Results); }, file + ":2",
              "expected 17 or 18 fields");
  const auto bad_number = writeText(freshDir() / "n.txt", row(0, 1, "Car", "0 0 ten 10"));
  expectError([&] { loadKittiFile(bad_number, kRange, KittiClass::Car, FileRole::Results); }, bad_number + ":1",
              "field 'x2'");
}

TEST(KittiLoading, FrameBeyondTheSequenceIsAnError) {
  const auto file =
      writeText(freshDir() / "r.txt", "\n" + row(0, 1, "Car", "0 0 10 10") + row(3, 1, "Car", "0 0 10 10"));
  expectError([&] { loadKittiFile(file, kRange, KittiClass::Car, FileRole::Results); }, file + ":3",
              "frame 3 is beyond the end of sequence 0000 (3 frames");
  expectError([&] { loadKittiFile(file, kRange, KittiClass::Car, FileRole::GroundTruth); }, file + ":3",
              "frame 3 is beyond");
}

TEST(KittiLoading, DuplicateFrameAndIdInAResultIsAnError) {
  const auto file = writeText(freshDir() / "r.txt", row(1, 4, "Car", "0 0 10 10") + row(1, 4, "Van", "20 0 30 10"));
  expectError([&] { loadKittiFile(file, kRange, KittiClass::Car, FileRole::Results); }, file + ":2",
              "id 4 appears twice in frame 1 (first at " + file + ":1)");
  // A row of another class does not count: the devkit skips it before its check.
  const auto other =
      writeText(freshDir() / "o.txt", row(1, 4, "Car", "0 0 10 10") + row(1, 4, "Pedestrian", "0 0 1 1"));
  EXPECT_NO_THROW(loadKittiFile(other, kRange, KittiClass::Car, FileRole::Results));
}

TEST(KittiLoading, NanIsAnErrorAnInvertedResultBoxAWarning) {
  const auto nan = writeText(freshDir() / "r.txt", row(0, 1, "Car", "0 nan 10 10"));
  expectError([&] { loadKittiFile(nan, kRange, KittiClass::Car, FileRole::Results); }, nan + ":1", "field 'y1'");
  const auto inverted = writeText(freshDir() / "i.txt", row(0, 1, "Car", "20 0 10 10"));
  const SequenceBoxes s = loadKittiFile(inverted, kRange, KittiClass::Car, FileRole::Results);
  ASSERT_EQ(s.warnings.size(), 1u);
  EXPECT_NE(s.warnings[0].find(inverted + ":1: inverted box"), std::string::npos);
  expectError([&] { loadKittiFile(inverted, kRange, KittiClass::Car, FileRole::GroundTruth); }, inverted + ":1",
              "left of x1");
}

TEST(KittiLoading, EmptyResultFileMissesEveryGroundTruth) {
  const auto dir = freshDir();
  const auto gt_file =
      writeText(dir / "gt.txt", row(0, 1, "Car", "0 0 100 100", false) + row(2, 1, "Car", "0 0 100 100", false));
  const auto empty = writeText(dir / "r.txt", "");
  const auto gt = loadKittiFile(gt_file, kRange, KittiClass::Car, FileRole::GroundTruth);
  const auto s = evaluateSequence(gt, loadKittiFile(empty, kRange, KittiClass::Car, FileRole::Results), {});
  EXPECT_EQ(s.clear.fn, 2);
  EXPECT_EQ(s.clear.tp, 0);
  EXPECT_EQ(s.clear.mostly_lost, 1);
  EXPECT_DOUBLE_EQ(computeFigures(s).clear.mota, 0.0);
  EXPECT_DOUBLE_EQ(computeFigures(s).hota.mean_hota, 0.0);
}

TEST(Seqmap, ReadsTheDevkitFormat) {
  const auto file = writeText(freshDir() / "seqmap", "0000 empty 000000 000154\n\n0001 empty 000000 000447\n");
  const auto ranges = readSeqmap(file);
  ASSERT_EQ(ranges.size(), 2u);
  EXPECT_EQ(ranges[0].name, "0000");
  EXPECT_EQ(ranges[0].numFrames(), 154);
  EXPECT_EQ(ranges[1].end_frame, 447);
}

TEST(Seqmap, MalformedLinesAreErrors) {
  const auto dir = freshDir();
  const auto short_line = writeText(dir / "a", "0000 empty 000000\n");
  expectError([&] { readSeqmap(short_line); }, short_line + ":1", "expected 4 fields");
  const auto bad = writeText(dir / "b", "0000 empty 000000 000154\n0001 empty 10 5\n");
  expectError([&] { readSeqmap(bad); }, bad + ":2", "expected 0 <= first < end");
  const auto twice = writeText(dir / "c", "0000 empty 0 5\n0000 empty 0 5\n");
  expectError([&] { readSeqmap(twice); }, twice + ":2", "listed twice");
}

TEST(MotLoading, OneBasedFramesAndIgnoredGroundTruth) {
  const auto dir = freshDir();
  const auto gt_file = writeText(dir / "gt.txt", "1,1,10,10,20,40,1,-1,-1,-1\n2,1,10,10,20,40,0,-1,-1,-1\n");
  const SequenceBoxes gt = loadMotFile(gt_file, {"s", 0, 2}, FileRole::GroundTruth, Convention::Mot15);
  ASSERT_EQ(gt.frames[0].size(), 1u);
  ASSERT_EQ(gt.frames[1].size(), 1u);
  EXPECT_FALSE(gt.frames[0][0].zero_marked);
  EXPECT_TRUE(gt.frames[1][0].zero_marked);  // conf 0: kept for the matching, not evaluated
  EXPECT_EQ(gt.frames[0][0].box, (Box{10, 10, 20, 40}));
  EXPECT_EQ(gt.frames[0][0].mot_class, -1);  // MOT15 has no classes
  const auto beyond = writeText(dir / "r.txt", "3,1,10,10,20,40,1,-1,-1,-1\n");
  expectError(
      [&] {
        loadMotFile(beyond, {"s", 0, 2}, FileRole::Results, Convention::Mot15);
      },
      beyond + ":1", "frame 2 is beyond the end of sequence s");
  const auto dup = writeText(dir / "d.txt", "1,1,10,10,20,40,1\n1,1,50,10,20,40,1\n");
  expectError(
      [&] {
        loadMotFile(dup, {"s", 0, 2}, FileRole::Results, Convention::Mot15);
      },
      dup + ":2", "id 1 appears twice");
}

TEST(Dataset, FindsKittiFoldersAndResultFiles) {
  const auto dir = freshDir();
  writeText(dir / "gt" / "0001.txt", row(4, 1, "Car", "0 0 10 10", false));
  writeText(dir / "gt" / "0000.txt", row(1, 1, "Car", "0 0 10 10", false));
  writeText(dir / "res" / "0000.txt", "");
  EXPECT_EQ(detectFormat((dir / "gt").string()), FileFormat::Kitti);
  const GroundTruthSet set = findGroundTruth((dir / "gt").string(), FileFormat::Kitti, "", {});
  ASSERT_EQ(set.sequences.size(), 2u);
  EXPECT_EQ(set.sequences[0].range.name, "0000");
  EXPECT_EQ(set.sequences[1].range.numFrames(), 5);  // last labelled frame + 1
  EXPECT_EQ(resultFileFor((dir / "res").string(), "0000", 2), (dir / "res" / "0000.txt").string());
  expectError([&] { resultFileFor((dir / "res").string(), "0001", 2); }, (dir / "res" / "0001.txt").string(),
              "no result file for sequence 0001");
  expectError([&] { findGroundTruth((dir / "gt").string(), FileFormat::Kitti, "", {"0009"}); }, "gt",
              "sequence 0009 is not in the ground truth");
}

TEST(Dataset, MaxFramesScoresTheFirstFramesOfGroundTruthAndResultsAlike) {
  // Ground truth in frames 0, 1 and 4; a result file of a run stopped after 2 frames.
  const auto dir = freshDir();
  const auto gt =
      writeText(dir / "gt" / "0000.txt", row(0, 1, "Car", "0 0 50 50", false) + row(1, 1, "Car", "0 0 50 50", false) +
                                             row(4, 1, "Car", "0 0 50 50", false));
  const auto res = writeText(dir / "res" / "0000.txt", row(0, 7, "Car", "0 0 50 50") + row(1, 7, "Car", "0 0 50 50"));
  const GroundTruthSet set = findGroundTruth(gt, FileFormat::Kitti, "", {});
  std::vector<std::string> warnings;
  const MethodScores all = scoreResultFiles(set, res, {"m", KittiClass::Car, -1}, warnings);
  EXPECT_EQ(all.combined.clear.frames, 5);
  EXPECT_EQ(all.combined.clear.tp, 2);
  EXPECT_EQ(all.combined.clear.fn, 1);
  const MethodScores first = scoreResultFiles(set, res, {"m", KittiClass::Car, 2}, warnings);
  EXPECT_EQ(first.combined.clear.frames, 2);
  EXPECT_EQ(first.combined.clear.tp, 2);
  EXPECT_EQ(first.combined.clear.fn, 0);
  EXPECT_EQ(first.method, "m");
  EXPECT_EQ(scoreResultFiles(set, res, {"m", KittiClass::Car, 9}, warnings).combined.clear.frames, 5);
  const SequenceBoxes cut = firstFrames(loadGroundTruth(set, set.sequences[0], KittiClass::Car), 2);
  EXPECT_EQ(cut.range.end_frame, 2);
  EXPECT_EQ(cut.frames.size(), 2u);
}

}  // namespace
}  // namespace odamot::eval
