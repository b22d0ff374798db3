// MOTChallenge 16/17/20 rules (TrackEval's MotChallenge2DBox preprocessing) on
// cases small enough to count by hand; the cross-check against TrackEval itself
// is tests/eval_crosscheck.

#include <functional>
#include <string>

#include <gtest/gtest.h>

#include "builders.hpp"
#include "odamot/common/error.hpp"

namespace odamot::eval {
namespace {

using testing::expectError;
using testing::freshDir;
using testing::writeText;

void putMot(SequenceBoxes& s, int frame, int id, double x, int cls = mot_class::kPedestrian, bool zero_marked = false) {
  TrackBox b;
  b.id = id;
  b.box = {x, 0, 100, 100};
  b.mot_class = cls;
  b.zero_marked = zero_marked;
  s.add(frame, b);
}

ClearMotCounts clearOf(const SequenceBoxes& gt, const SequenceBoxes& results, Convention c) {
  EvaluationOptions options;
  options.convention = c;
  return evaluateSequence(gt, results, options).clear;
}

// One frame, one result box on each ground truth box, and one on nothing.
struct OneOfEach {
  SequenceBoxes gt = testing::sequence(1), results = testing::sequence(1);
  OneOfEach() {
    putMot(gt, 0, 1, 0);                                     // a pedestrian: TP
    putMot(gt, 0, 2, 200, mot_class::kStaticPerson, true);   // a distractor: its box is removed
    putMot(gt, 0, 3, 400, mot_class::kPedestrian, true);     // a zero-marked pedestrian: its box is an FP
    putMot(gt, 0, 4, 600, 3);                                // a car: not evaluated, its box is an FP
    putMot(gt, 0, 5, 800, mot_class::kNonMotVehicle, true);  // a distractor in MOT20 only
    putMot(gt, 0, 6, 1000, mot_class::kReflection);          // a distractor, even when marked 1
    for (int k = 0; k < 7; ++k) putMot(results, 0, 10 + k, 200.0 * k + 10);  // IoU 0.82 with box k
  }
};

TEST(MotRules, DistractorsZeroMarksAndOtherClassesAsTrackEval) {
  const OneOfEach c;
  const ClearMotCounts mot16 = clearOf(c.gt, c.results, Convention::Mot16);
  EXPECT_EQ(mot16.tp, 1);
  EXPECT_EQ(mot16.fn, 0);
  EXPECT_EQ(mot16.gt, 1);
  EXPECT_EQ(mot16.fp, 4);  // on the zero-marked pedestrian, the car, the non-MOT vehicle, and on nothing
  const ClearMotCounts mot20 = clearOf(c.gt, c.results, Convention::Mot20);
  EXPECT_EQ(mot20.tp, 1);
  EXPECT_EQ(mot20.fp, 3);  // the non-MOT vehicle is a distractor in MOT20
  const ClearMotCounts mot15 = clearOf(c.gt, c.results, Convention::Mot15);
  EXPECT_EQ(mot15.gt, 3);  // no classes: every box that is not zero-marked (ids 1, 4 and 6)
  EXPECT_EQ(mot15.tp, 3);
  EXPECT_EQ(mot15.fp, 4);
}

TEST(MotRules, ADistractorBelowHalfIouDoesNotRemoveTheBox) {
  auto gt = testing::sequence(1), results = testing::sequence(1);
  putMot(gt, 0, 1, 0, mot_class::kDistractor, true);
  putMot(results, 0, 7, 60);  // IoU 40 / 160 = 0.25
  EXPECT_EQ(clearOf(gt, results, Convention::Mot16).fp, 1);
  auto closer = testing::sequence(1);
  putMot(closer, 0, 7, 25);  // IoU 75 / 125 = 0.6
  EXPECT_EQ(clearOf(gt, closer, Convention::Mot16).fp, 0);
}

TEST(MotRules, TheAssignmentDecidesWhichBoxADistractorTakes) {
  // IoU: pedestrian-7 0.90, pedestrian-8 0.54, distractor-7 0.60, distractor-8 0.25.
  // The highest pair alone would keep 7 and leave 8 a false positive; the maximum
  // total (0.54 + 0.60) gives 7 to the distractor (removed) and 8 to the pedestrian.
  auto gt = testing::sequence(1), results = testing::sequence(1);
  putMot(gt, 0, 1, 0);
  putMot(gt, 0, 2, 30, mot_class::kPersonOnVehicle, true);
  putMot(results, 0, 7, 5);
  putMot(results, 0, 8, -30);
  const ClearMotCounts c = clearOf(gt, results, Convention::Mot16);
  EXPECT_EQ(c.tp, 1);
  EXPECT_EQ(c.fp, 0);
  EXPECT_EQ(clearOf(gt, results, Convention::Mot15).fp, 1);  // no preprocessing: 7 takes the pedestrian
}

TEST(MotRules, LoadsClassesAndMarksAndRefusesWhatTrackEvalRefuses) {
  const auto dir = freshDir();
  const SequenceRange range{"s", 0, 2};
  const auto gt_file = writeText(dir / "gt.txt", "1,1,0,0,10,10,1,1,1\n2,2,0,0,10,10,0.4,7,0.5\n");
  const SequenceBoxes gt = loadMotFile(gt_file, range, FileRole::GroundTruth, Convention::Mot16);
  EXPECT_EQ(gt.frames[0][0].mot_class, 1);
  EXPECT_FALSE(gt.frames[0][0].zero_marked);
  EXPECT_EQ(gt.frames[1][0].mot_class, 7);
  EXPECT_TRUE(gt.frames[1][0].zero_marked);  // int(0.4) == 0, as TrackEval casts the mark
  const auto no_class = writeText(dir / "n.txt", "1,1,0,0,10,10,1,1,1\n1,2,0,0,10,10,1\n");
  expectError([&] { loadMotFile(no_class, range, FileRole::GroundTruth, Convention::Mot16); }, no_class + ":2",
              "no class column");
  const auto bad_class = writeText(dir / "b.txt", "\n1,1,0,0,10,10,1,14,1\n");
  expectError([&] { loadMotFile(bad_class, range, FileRole::GroundTruth, Convention::Mot20); }, bad_class + ":2",
              "14 is not a MOTChallenge class");
  const auto car_result = writeText(dir / "r.txt", "1,1,0,0,10,10,0.9,-1,-1,-1\n1,2,0,0,10,10,0.9,3,-1,-1\n");
  expectError([&] { loadMotFile(car_result, range, FileRole::Results, Convention::Mot16); }, car_result + ":2",
              "evaluates pedestrians only");
  EXPECT_NO_THROW(loadMotFile(car_result, range, FileRole::Results, Convention::Mot15));
}

TEST(MotRules, ConventionFromColumnsAndName) {
  const auto dir = freshDir();
  const auto mot16 = writeText(dir / "a.txt", "1,1,0,0,10,10,1,1,1\n");
  const auto mot15 = writeText(dir / "b.txt", "1,1,0,0,10,10,1,-1,-1,-1\n");
  const auto empty = writeText(dir / "c.txt", "");
  EXPECT_EQ(detectMotConvention(mot16, "MOT17-02-FRCNN"), Convention::Mot16);
  EXPECT_EQ(detectMotConvention(mot16, "anything"), Convention::Mot16);
  EXPECT_EQ(detectMotConvention(mot16, "MOT20-01"), Convention::Mot20);
  EXPECT_EQ(detectMotConvention(mot15, "MOT20-01"), Convention::Mot15);  // the columns decide 15 against 16+
  EXPECT_EQ(detectMotConvention(empty, "MOT16-04"), Convention::Mot16);
  EXPECT_EQ(detectMotConvention(empty, "TUD-Campus"), Convention::Mot15);
  const auto mixed = writeText(dir / "m.txt", "1,1,0,0,10,10,1,1,1\n\n2,1,0,0,10,10,1,-1,-1,-1\n");
  expectError([&] { detectMotConvention(mixed, "x"); }, mixed + ":3", "has 10 fields, but line 1 has 9");
  EXPECT_EQ(conventionFromName("mot17"), Convention::Mot16);
  EXPECT_THROW(conventionFromName("mot18"), std::invalid_argument);
}

TEST(MotRules, TheSetFollowsOneConventionFoundFromSeqinfo) {
  const auto dir = freshDir();
  const std::string seqinfo =
      "[Sequence]\nname=MOT20-05\nimDir=img1\nframeRate=25\nseqLength=3\nimWidth=640\nimHeight=480\nimExt=.jpg\n";
  writeText(dir / "mot" / "a" / "gt" / "gt.txt", "1,1,0,0,10,10,1,1,1\n");
  writeText(dir / "mot" / "a" / "seqinfo.ini", seqinfo);
  GroundTruthSet set = findGroundTruth((dir / "mot").string(), FileFormat::Mot, "", {});
  EXPECT_EQ(set.convention, Convention::Mot20);  // seqinfo.ini's name, not the folder's
  EXPECT_EQ(set.sequences[0].range.numFrames(), 3);
  set = findGroundTruth((dir / "mot").string(), FileFormat::Mot, "", {}, Convention::Mot16);
  EXPECT_EQ(set.convention, Convention::Mot16);
  EXPECT_THROW(findGroundTruth((dir / "mot").string(), FileFormat::Mot, "", {}, Convention::Kitti),
               std::invalid_argument);
  writeText(dir / "mot" / "b" / "gt" / "gt.txt", "1,1,0,0,10,10,1,-1,-1,-1\n");
  expectError([&] { findGroundTruth((dir / "mot").string(), FileFormat::Mot, "", {}); }, "gt.txt",
              "sequence b follows mot15 rules, but a follows mot20");
}

}  // namespace
}  // namespace odamot::eval
