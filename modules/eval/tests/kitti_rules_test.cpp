// One hand-computable case per rule of ../shared/design/KITTI_EVAL.md.

#include <cmath>

#include <gtest/gtest.h>

#include "builders.hpp"

namespace odamot::eval {
namespace {

using testing::kittiCar;
using testing::put;
using testing::sequence;

TEST(KittiRules, VanResultNearACarIsIgnoredNotAFalsePositive) {
  auto gt = sequence(1), results = sequence(1);
  put(gt, 0, 1, "car", 100, 100, 200, 200);
  put(results, 0, 5, "car", 100, 100, 200, 200);  // the match
  put(results, 0, 6, "van", 150, 100, 250, 200);  // beside it, IoU 1/3: unmatched
  const ClearMotCounts c = kittiCar(gt, results);
  EXPECT_EQ(c.tp, 1);
  EXPECT_EQ(c.fp, 0);
  EXPECT_EQ(c.ignored_results, 1);

  auto as_car = sequence(1);
  put(as_car, 0, 5, "car", 100, 100, 200, 200);
  put(as_car, 0, 6, "car", 150, 100, 250, 200);
  EXPECT_EQ(kittiCar(gt, as_car).fp, 1);  // the same box typed Car is a false positive
}

TEST(KittiRules, VanResultMatchingACarIsATruePositive) {
  auto gt = sequence(1), results = sequence(1);
  put(gt, 0, 1, "car", 100, 100, 200, 200);
  put(results, 0, 5, "van", 100, 100, 200, 200);
  const ClearMotCounts c = kittiCar(gt, results);
  EXPECT_EQ(c.tp, 1);
  EXPECT_EQ(c.fp, 0);
  EXPECT_EQ(c.fn, 0);
}

TEST(KittiRules, ResultMoreThanHalfInsideDontCareIsIgnored) {
  auto gt = sequence(1), inside = sequence(1), half = sequence(1);
  put(gt, 0, -1, "dontcare", 0, 0, 100, 100);
  put(inside, 0, 5, "car", 10, 10, 60, 60);  // all of it inside
  put(half, 0, 5, "car", 50, 10, 150, 60);   // exactly half inside: not more than half
  const ClearMotCounts in = kittiCar(gt, inside), at_half = kittiCar(gt, half);
  EXPECT_EQ(in.fp, 0);
  EXPECT_EQ(in.ignored_results, 1);
  EXPECT_EQ(at_half.fp, 1);
  EXPECT_EQ(at_half.ignored_results, 0);
  EXPECT_EQ(in.gt, 0);  // DontCare regions are not ground truth
}

TEST(KittiRules, ResultsAtMost25PixelsHighAreIgnored) {
  auto gt = sequence(1), results = sequence(1);
  put(results, 0, 5, "car", 0, 0, 100, 25);     // 25 px: ignored
  put(results, 0, 6, "car", 200, 0, 300, 26);   // 26 px: a false positive
  put(results, 0, 7, "car", 400, 40, 500, 15);  // inverted, |y2 - y1| = 25: ignored
  const ClearMotCounts c = kittiCar(gt, results);
  EXPECT_EQ(c.ignored_results, 2);
  EXPECT_EQ(c.fp, 1);
}

TEST(KittiRules, TruncatedOrOccludedGroundTruthIsIgnored) {
  auto gt = sequence(1), results = sequence(1);
  put(gt, 0, 1, "car", 0, 0, 100, 100, /*truncation=*/1);
  put(gt, 0, 2, "car", 200, 0, 300, 100, /*truncation=*/1);
  put(gt, 0, 3, "car", 400, 0, 500, 100, 0, /*occlusion=*/3);
  put(gt, 0, 4, "car", 600, 0, 700, 100, 0, /*occlusion=*/2);  // occlusion 2 still counts
  put(results, 0, 11, "car", 0, 0, 100, 100);                  // matches the truncated car: an ignored TP
  put(results, 0, 14, "car", 600, 0, 700, 100);                // matches car 4
  const ClearMotCounts c = kittiCar(gt, results);
  EXPECT_EQ(c.ignored_tp, 1);
  EXPECT_EQ(c.ignored_fn, 2);  // cars 2 and 3, unmatched and ignored
  EXPECT_EQ(c.fn, 0);
  EXPECT_EQ(c.fp, 0);
  EXPECT_EQ(c.gt, 1);  // only car 4 counts
  // The devkit's quirk: the global TP includes the ignored TP.
  EXPECT_EQ(c.tp, 2);
  EXPECT_DOUBLE_EQ(clearMotFigures(c).recall, 1.0);
  EXPECT_DOUBLE_EQ(clearMotFigures(c).mota, 1.0);
  // Trajectories ignored in all their frames are left out of MT/PT/ML.
  EXPECT_EQ(c.mostly_tracked + c.partly_tracked + c.mostly_lost, 1);
}

TEST(KittiRules, VanGroundTruthIsIgnored) {
  auto gt = sequence(1), results = sequence(1);
  put(gt, 0, 1, "van", 0, 0, 100, 100);
  put(gt, 0, 2, "van", 200, 0, 300, 100);
  put(results, 0, 5, "car", 0, 0, 100, 100);
  const ClearMotCounts c = kittiCar(gt, results);
  EXPECT_EQ(c.ignored_tp, 1);
  EXPECT_EQ(c.ignored_fn, 1);
  EXPECT_EQ(c.fp, 0);
  EXPECT_EQ(c.gt, 0);
  EXPECT_TRUE(std::isnan(clearMotFigures(c).mota));  // no ground truth that counts
}

TEST(KittiRules, MatchingIsGatedAtIouHalf) {
  auto gt = sequence(1), at_half = sequence(1), below = sequence(1);
  put(gt, 0, 1, "car", 0, 0, 100, 100);
  put(at_half, 0, 5, "car", 0, 0, 100, 50);  // IoU 0.5: allowed (cost 0.5 is not above 0.5)
  put(below, 0, 5, "car", 0, 0, 100, 49);    // IoU 0.49
  EXPECT_EQ(kittiCar(gt, at_half).tp, 1);
  EXPECT_DOUBLE_EQ(kittiCar(gt, at_half).iou_sum, 0.5);
  const ClearMotCounts c = kittiCar(gt, below);
  EXPECT_EQ(c.tp, 0);
  EXPECT_EQ(c.fn, 1);
  EXPECT_EQ(c.fp, 1);
}

// Ground truth id 1 in every frame, matched by the result ids given (-1: no result).
SequenceBoxes resultsWithIds(const std::vector<int>& ids) {
  auto results = sequence(static_cast<int>(ids.size()));
  for (int f = 0; f < static_cast<int>(ids.size()); ++f) {
    if (ids[f] >= 0) put(results, f, ids[f], "car", 100, 100, 200, 200);
  }
  return results;
}

SequenceBoxes oneCar(int frames) {
  auto gt = sequence(frames);
  for (int f = 0; f < frames; ++f) put(gt, f, 1, "car", 100, 100, 200, 200);
  return gt;
}

TEST(KittiRules, IdChangeAfterAGapIsNotASwitchButAFragmentation) {
  const ClearMotCounts c = kittiCar(oneCar(5), resultsWithIds({10, 10, -1, 11, 11}));
  EXPECT_EQ(c.id_switches, 0);
  EXPECT_EQ(c.fragmentations, 1);
  EXPECT_EQ(c.tp, 4);
  EXPECT_EQ(c.fn, 1);
}

TEST(MotChallengeRules, IdChangeAfterAGapIsASwitch) {
  const SequenceBoxes gt = oneCar(5);
  SequenceBoxes results = resultsWithIds({10, 10, -1, 11, 11});
  put(results, 2, 99, "car", 600, 0, 700, 100);  // a false positive elsewhere in the gap frame
  const ClearMotCounts c = motChallengeClearMot(motChallengeFrames(gt, results, Convention::Mot15));
  EXPECT_EQ(c.id_switches, 1);
  EXPECT_EQ(c.fragmentations, 1);  // tracked from frame 0 and again from frame 3
  EXPECT_EQ(c.tp, 4);
  EXPECT_EQ(c.fn, 1);
  EXPECT_EQ(c.fp, 1);
}

TEST(MotChallengeRules, FrameWithoutTrackerBoxesDoesNotEndTheTrackedRun) {
  // TrackEval skips such a frame before it resets "tracked in the previous
  // frame", so the gap is neither a fragmentation nor a reason to prefer a new match.
  const ClearMotCounts c =
      motChallengeClearMot(motChallengeFrames(oneCar(5), resultsWithIds({10, 10, -1, 11, 11}), Convention::Mot15));
  EXPECT_EQ(c.id_switches, 1);
  EXPECT_EQ(c.fragmentations, 0);
}

TEST(MotChallengeRules, LastFramesMatchIsKeptWhileStillValid) {
  // Frame 1: result 11 fits better (IoU 1) than 10 (IoU 0.8), but 10 continues the track.
  auto gt = oneCar(2), results = sequence(2);
  put(results, 0, 10, "car", 100, 100, 200, 200);
  put(results, 1, 10, "car", 100, 100, 200, 180);
  put(results, 1, 11, "car", 100, 100, 200, 200);
  const ClearMotCounts mot = motChallengeClearMot(motChallengeFrames(gt, results, Convention::Mot15));
  EXPECT_EQ(mot.id_switches, 0);
  EXPECT_DOUBLE_EQ(mot.iou_sum, 1.8);
  // The devkit matches afresh and takes the better box: a switch.
  EXPECT_EQ(kittiCar(gt, results).id_switches, 1);
}

TEST(KittiRules, ImmediateIdChangeIsASwitchAndAFragmentation) {
  const ClearMotCounts c = kittiCar(oneCar(2), resultsWithIds({10, 11}));
  EXPECT_EQ(c.id_switches, 1);
  EXPECT_EQ(c.fragmentations, 1);  // counted by the after-the-loop rule at the last frame
}

TEST(KittiRules, FragmentationAtTheLastFrame) {
  const ClearMotCounts c = kittiCar(oneCar(4), resultsWithIds({10, 10, -1, 10}));
  EXPECT_EQ(c.fragmentations, 1);
  EXPECT_EQ(c.id_switches, 0);

  // The same when the last frame's ground truth is ignored: no fragmentation.
  auto gt = sequence(4);
  for (int f = 0; f < 4; ++f) put(gt, f, 1, "car", 100, 100, 200, 200, f == 3 ? 1 : 0);
  EXPECT_EQ(kittiCar(gt, resultsWithIds({10, 10, -1, 10})).fragmentations, 0);
}

TEST(KittiRules, RecoveryBeforeTheLastFrameIsAFragmentation) {
  const ClearMotCounts c = kittiCar(oneCar(5), resultsWithIds({10, -1, 10, 10, 10}));
  EXPECT_EQ(c.fragmentations, 1);
  EXPECT_EQ(c.id_switches, 0);
}

TEST(KittiRules, MostlyTrackedPartlyTrackedMostlyLost) {
  auto gt = sequence(10), results = sequence(10);
  for (int f = 0; f < 10; ++f) {
    put(gt, f, 1, "car", 0, 0, 100, 100);
    put(gt, f, 2, "car", 200, 0, 300, 100);
    put(gt, f, 3, "car", 400, 0, 500, 100);
    if (f < 9) put(results, f, 11, "car", 0, 0, 100, 100);    // 90 %: mostly tracked
    if (f < 5) put(results, f, 12, "car", 200, 0, 300, 100);  // 50 %: partly tracked
    if (f < 1) put(results, f, 13, "car", 400, 0, 500, 100);  // 10 %: mostly lost
  }
  const ClearMotCounts c = kittiCar(gt, results);
  EXPECT_EQ(c.mostly_tracked, 1);
  EXPECT_EQ(c.partly_tracked, 1);
  EXPECT_EQ(c.mostly_lost, 1);
  const ClearMotFigures f = clearMotFigures(c);
  EXPECT_DOUBLE_EQ(f.mt, 1.0 / 3);
  EXPECT_DOUBLE_EQ(f.far, 0.0);
  EXPECT_DOUBLE_EQ(f.recall, 15.0 / 30);
  EXPECT_DOUBLE_EQ(f.mota, 1 - 15.0 / 30);
}

TEST(KittiRules, FiguresFollowTheDevkitFormulas) {
  ClearMotCounts c;
  c.tp = 80;
  c.fp = 10;
  c.fn = 20;
  c.id_switches = 10;
  c.gt = 95;  // 5 ignored TPs are in tp but not in gt
  c.frames = 50;
  c.iou_sum = 60;
  const ClearMotFigures f = clearMotFigures(c);
  EXPECT_DOUBLE_EQ(f.mota, 1 - 40.0 / 95);
  EXPECT_DOUBLE_EQ(f.moda, 1 - 30.0 / 95);
  EXPECT_DOUBLE_EQ(f.motal, 1 - 31.0 / 95);  // log10(10) = 1 in place of the 10 switches
  EXPECT_DOUBLE_EQ(f.motp, 0.75);
  EXPECT_DOUBLE_EQ(f.recall, 0.8);
  EXPECT_DOUBLE_EQ(f.precision, 80.0 / 90);
  EXPECT_DOUBLE_EQ(f.far, 0.2);
}

TEST(KittiRules, PedestrianUsesPersonSittingAsNeighbour) {
  auto gt = sequence(1), results = sequence(1);
  put(gt, 0, 1, "pedestrian", 0, 0, 50, 100);
  put(results, 0, 5, "pedestrian", 0, 0, 50, 100);
  put(results, 0, 6, "person_sitting", 300, 0, 350, 100);
  const ClearMotCounts c = kittiClearMot(gt, results, KittiClass::Pedestrian);
  EXPECT_EQ(c.tp, 1);
  EXPECT_EQ(c.fp, 0);
  EXPECT_EQ(c.ignored_results, 1);
  EXPECT_TRUE(devkitKeepsType("Person_sitting", KittiClass::Pedestrian));
  EXPECT_FALSE(devkitKeepsType("Person", KittiClass::Pedestrian));
  EXPECT_TRUE(devkitKeepsType("DontCare", KittiClass::Pedestrian));
  EXPECT_FALSE(devkitKeepsType("Truck", KittiClass::Car));
}

}  // namespace
}  // namespace odamot::eval
