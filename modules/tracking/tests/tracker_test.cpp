#include <algorithm>
#include <cmath>
#include <memory>
#include <set>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "odamot/common/random.hpp"
#include "odamot/tracking/tracker.hpp"

namespace odamot::tracking {
namespace {

// Scores windows by their overlap with the frame's visible objects, as a
// perfect detector would; the tracker's logic is tested against it.
class OverlapScorer : public AppearanceScorer {
 public:
  std::vector<Box> visible;
  int requests_served = 0;

  static double probability(const std::vector<Box>& objects, const Box& b) {
    double best = 0;
    for (const Box& o : objects) best = std::max(best, iou(o, b));
    return 1.0 / (1.0 + std::exp(-20.0 * (best - 0.5)));
  }
  std::vector<CategoryScore> scoreCategory(const std::vector<Box>& boxes, const std::vector<int>&) const override {
    std::vector<CategoryScore> out;
    for (const Box& b : boxes) out.push_back({probability(visible, b), 0});
    return out;
  }
  std::vector<TargetScores> scoreTargets(const std::vector<ScoringRequest>& requests) const override {
    std::vector<TargetScores> out;
    for (const auto& r : requests) {
      TargetScores s;
      for (const Box& b : r.boxes) {
        s.target.push_back(probability(visible, b));
        s.category.push_back(probability(visible, b));
      }
      out.push_back(std::move(s));
    }
    return out;
  }
};

flow::FlowField uniformFlow(float dx, float dy) {
  flow::FlowField f;
  f.image_width = 640;
  f.image_height = 240;
  f.step = 8;
  f.vectors = cv::Mat(240 / 8, 640 / 8, CV_32FC2, cv::Scalar(dx, dy));
  return f;
}

// Proposals: the objects, jittered copies, and clutter.
std::vector<Box> proposalsFor(const std::vector<Box>& objects, int frame) {
  Rng rng = Rng::forStream(99, static_cast<uint64_t>(frame));
  std::vector<Box> out = objects;
  for (const Box& o : objects) {
    for (int k = 0; k < 5; ++k) out.push_back({o.x + rng.normal() * 3, o.y + rng.normal() * 3, o.w, o.h});
  }
  for (int k = 0; k < 40; ++k)
    out.push_back({rng.uniform() * 560, rng.uniform() * 160, 20 + rng.uniform() * 60, 40 + rng.uniform() * 40});
  return out;
}

struct ScriptRun {
  std::vector<FrameOutput> frames;
  std::set<int> idsTracking(int frame) const {
    std::set<int> ids;
    for (const auto& t : frames[frame].tracks) {
      if (t.state == TrackState::kTracked) ids.insert(t.id);
    }
    return ids;
  }
  TrackState stateOf(int frame, int id) const {
    for (const auto& t : frames[frame].tracks) {
      if (t.id == id) return t.state;
    }
    return TrackState::kEnded;
  }
};

// Objects move right 4 px/frame; `hidden(frame, index)` hides an object from
// the detector. After frame `restart_after` (if >= 0) the tracker is replaced
// by a new one that restores the old one's saved state, as a restarted
// process does from its checkpoint.
template <class Hidden>
ScriptRun runScript(TrackerParams params, std::vector<Box> objects, int frames, Hidden hidden, int restart_after = -1) {
  Tracker tracker(params);
  OverlapScorer scorer;
  const auto flow = uniformFlow(4, 0);
  ScriptRun run;
  for (int f = 0; f < frames; ++f) {
    if (f > 0) {
      for (Box& o : objects) o.x += 4;
    }
    scorer.visible.clear();
    for (std::size_t i = 0; i < objects.size(); ++i) {
      if (!hidden(f, static_cast<int>(i))) scorer.visible.push_back(objects[i]);
    }
    FrameInput in{f, 640, 240, proposalsFor(scorer.visible, f), f > 0 ? &flow : nullptr, {}, {}};
    run.frames.push_back(tracker.update(in, scorer));
    if (f == restart_after) {
      CheckpointWriter saved;
      tracker.saveState(saved);
      Tracker restarted(params);
      CheckpointReader reader(saved.payload(), "tracker state");
      restarted.restoreState(reader);
      reader.finish();
      tracker = std::move(restarted);
    }
  }
  return run;
}

void expectSameFrames(const ScriptRun& a, const ScriptRun& b, const std::string& what) {
  ASSERT_EQ(a.frames.size(), b.frames.size());
  for (std::size_t f = 0; f < a.frames.size(); ++f) {
    EXPECT_EQ(a.frames[f].tracks, b.frames[f].tracks) << what << ", frame " << f;
    ASSERT_EQ(a.frames[f].samples.size(), b.frames[f].samples.size()) << what << ", frame " << f;
    for (std::size_t k = 0; k < a.frames[f].samples.size(); ++k) {
      const SampleBoxes &x = a.frames[f].samples[k], &y = b.frames[f].samples[k];
      EXPECT_EQ(x.target_id, y.target_id) << what << ", frame " << f;
      EXPECT_EQ(x.is_new, y.is_new) << what << ", frame " << f;
      EXPECT_EQ(x.has_ended, y.has_ended) << what << ", frame " << f;
      EXPECT_EQ(x.component, y.component) << what << ", frame " << f;
      EXPECT_EQ(x.positives, y.positives) << what << ", frame " << f;
      EXPECT_EQ(x.negatives, y.negatives) << what << ", frame " << f;
    }
  }
}

// A tracker restored from its saved state after any frame goes on exactly as
// the uninterrupted one: through losses, re-finds, ends and merges (two
// scripts), so a state the checkpoint forgets shows up here.
TEST(Tracker, RestoredAfterAnyFrameGoesOnExactlyAsTheUninterruptedOne) {
  const std::vector<Box> objects{{20, 40, 40, 80}, {300, 60, 50, 100}, {450, 30, 40, 90}};
  // Object 0 is hidden in frames 5-6 (lost, re-found), object 1 from frame 9 on (ended).
  auto hidden = [](int f, int i) { return (i == 0 && (f == 5 || f == 6)) || (i == 1 && f >= 9) || (i == 2 && f < 3); };
  TrackerParams duplicates;  // jittered copies of an object start tracks of their own, which merge
  duplicates.new_target_max_iou = 1.0;
  duplicates.detection_nms_iou = 1.0;
  TrackerParams supported;  // detections lead the association
  supported.support_iou = 0.3;
  supported.support_box_weight = 0.5;
  for (const TrackerParams& params : {TrackerParams{}, duplicates, supported}) {
    const ScriptRun uninterrupted = runScript(params, objects, 18, hidden);
    for (int after = 0; after < 17; ++after) {
      expectSameFrames(uninterrupted, runScript(params, objects, 18, hidden, after),
                       "restored after frame " + std::to_string(after));
    }
  }
}

TEST(Tracker, ARestoredStateSavesToTheSameBytesAndABadOneIsACheckpointError) {
  Tracker tracker(TrackerParams{});
  OverlapScorer scorer;
  scorer.visible = {{100, 40, 40, 80}, {300, 60, 50, 100}};
  const auto flow = uniformFlow(0, 0);
  for (int f = 0; f < 3; ++f)
    tracker.update({f, 640, 240, proposalsFor(scorer.visible, f), f ? &flow : nullptr, {}, {}}, scorer);
  CheckpointWriter saved;
  tracker.saveState(saved);
  Tracker restored(TrackerParams{});
  CheckpointReader in(saved.payload(), "state");
  restored.restoreState(in);
  CheckpointWriter again;
  restored.saveState(again);
  EXPECT_EQ(again.payload(), saved.payload());

  // Cut short anywhere: an error naming the field, never a crash.
  for (std::size_t size = 0; size < saved.payload().size(); size += 7) {
    std::vector<uint8_t> cut(saved.payload().begin(), saved.payload().begin() + static_cast<std::ptrdiff_t>(size));
    CheckpointReader reader(cut, "cut state");
    Tracker target(TrackerParams{});
    EXPECT_THROW(target.restoreState(reader), CheckpointError) << size << " bytes";
  }
  // Particles of another profile.
  TrackerParams fewer;
  fewer.particle_filter.num_particles = 10;
  Tracker other(fewer);
  CheckpointReader reader(saved.payload(), "state");
  try {
    other.restoreState(reader);
    ADD_FAILURE() << "a state of 100 particles restored into a tracker of 10";
  } catch (const CheckpointError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("expected 10 particles"));
  }
}

TEST(Tracker, KeepsStableIdsAndFollowsTheObjects) {
  const ScriptRun run =
      runScript(TrackerParams{}, {{20, 40, 40, 80}, {300, 60, 50, 100}}, 25, [](int, int) { return false; });
  EXPECT_EQ(run.idsTracking(0), (std::set<int>{1, 2}));
  for (int f = 0; f < 25; ++f) EXPECT_EQ(run.idsTracking(f), (std::set<int>{1, 2})) << "frame " << f;
  const Box last = run.frames[24].tracks[0].box;
  EXPECT_GT(iou(last, Box{20 + 24 * 4, 40, 40, 80}), 0.7);
}

TEST(Tracker, LostThenRefoundKeepsItsId) {
  // Object 0 is invisible to the detector in frames 5 and 6.
  const ScriptRun run = runScript(TrackerParams{}, {{20, 40, 40, 80}}, 12, [](int f, int) { return f == 5 || f == 6; });
  EXPECT_EQ(run.stateOf(4, 1), TrackState::kTracked);
  EXPECT_EQ(run.stateOf(5, 1), TrackState::kLost);
  EXPECT_EQ(run.stateOf(6, 1), TrackState::kLost);
  EXPECT_EQ(run.stateOf(7, 1), TrackState::kTracked);
  EXPECT_EQ(run.idsTracking(11), (std::set<int>{1}));
}

TEST(Tracker, EndsAfterMoreThanTFailedFramesAndNeverReusesTheId) {
  TrackerParams params;
  params.max_lost_frames = 3;
  // Invisible in frames 5..10: lost at 5, failed re-finds 6, 7, 8, 9 (> T) -> ended at 9.
  const ScriptRun run = runScript(params, {{20, 40, 40, 80}}, 14, [](int f, int) { return f >= 5 && f <= 10; });
  EXPECT_EQ(run.stateOf(5, 1), TrackState::kLost);
  EXPECT_EQ(run.stateOf(8, 1), TrackState::kLost);
  EXPECT_EQ(run.stateOf(9, 1), TrackState::kEnded);
  const auto ended_samples = std::find_if(run.frames[9].samples.begin(), run.frames[9].samples.end(),
                                          [](const SampleBoxes& s) { return s.target_id == 1; });
  ASSERT_NE(ended_samples, run.frames[9].samples.end());
  EXPECT_TRUE(ended_samples->has_ended);
  EXPECT_EQ(run.idsTracking(13), (std::set<int>{2}));
}

TEST(Tracker, MergesTracksThatOverlapForMoreThanTFrames) {
  TrackerParams params;
  params.new_target_max_iou = 1.0;  // let two detections of one object both start
  params.detection_nms_iou = 1.0;
  params.merge_frames = 3;
  Tracker tracker(params);
  OverlapScorer scorer;
  scorer.visible = {{100, 40, 40, 80}};
  const auto flow = uniformFlow(0, 0);
  std::vector<int> tracked_count;
  for (int f = 0; f < 8; ++f) {
    // Two detections of one object in frame 0 only.
    std::vector<Box> proposals;
    if (f == 0) proposals = {{100, 40, 40, 80}, {104, 40, 40, 80}};
    FrameInput in{f, 640, 240, proposals, f > 0 ? &flow : nullptr, {}, {}};
    const FrameOutput out = tracker.update(in, scorer);
    tracked_count.push_back(static_cast<int>(std::count_if(
        out.tracks.begin(), out.tracks.end(), [](const auto& t) { return t.state == TrackState::kTracked; })));
  }
  // Overlapping in frames 0, 1, 2 (= T frames) is tolerated; the 4th frame merges.
  EXPECT_EQ(tracked_count[0], 2);
  EXPECT_EQ(tracked_count[2], 2);
  EXPECT_EQ(tracked_count[3], 1);
  EXPECT_EQ(tracked_count[7], 1);
}

// Every window scores 0.9 under every model, and the detector decodes
// `decoded_as` wherever it is asked: only the likelihood's scale term tells
// the particles' sizes apart.
class DecodingScorer : public OverlapScorer {
 public:
  Box decoded_as;
  std::vector<CategoryScore> scoreCategory(const std::vector<Box>& boxes, const std::vector<int>&) const override {
    return std::vector<CategoryScore>(boxes.size(), {0.9, 0});
  }
  std::vector<TargetScores> scoreTargets(const std::vector<ScoringRequest>& requests) const override {
    std::vector<TargetScores> out;
    for (const auto& r : requests) {
      out.push_back({std::vector<double>(r.boxes.size(), 0.9), std::vector<double>(r.boxes.size(), 0.9)});
    }
    return out;
  }
  std::vector<Box> decodedBoxes(const std::vector<Box>& boxes, int) const override {
    return std::vector<Box>(boxes.size(), decoded_as);
  }
};

TEST(Tracker, TheHeadBoxTermPullsTheParticlesTowardsTheDecodedSize) {
  auto heightAfter20Frames = [](double floor) {
    TrackerParams params;
    params.head_box_floor = floor;
    params.particle_filter.initial_relative_sigma = 0.1;
    params.particle_filter.min_relative_sigma = 0.1;
    Tracker tracker(params);
    DecodingScorer scorer;
    scorer.decoded_as = {100, 30, 40, 100};
    const auto still = uniformFlow(0, 0);
    double height = 0;
    for (int f = 0; f < 20; ++f) {
      // A 40x60 detection centred on the decoded box starts the target.
      const std::vector<Box> proposals = f == 0 ? std::vector<Box>{{100, 50, 40, 60}} : std::vector<Box>{};
      const FrameOutput out = tracker.update({f, 640, 240, proposals, f > 0 ? &still : nullptr, {}, {}}, scorer);
      EXPECT_EQ(out.tracks.size(), 1u) << "frame " << f;
      if (!out.tracks.empty()) height = out.tracks[0].box.h;
    }
    return height;
  };
  const double with_term = heightAfter20Frames(0.05), without = heightAfter20Frames(1.0);
  EXPECT_GT(with_term, without + 10) << "with the term " << with_term << ", without " << without;
  EXPECT_LT(with_term, 105);
}

TEST(HeadBoxAgreement, IsTheOverlapWithTheDecodedBoxAboveTheFloor) {
  const Box box{0, 0, 10, 20};
  EXPECT_DOUBLE_EQ(headBoxAgreement(box, {0, 0, 10, 40}, 0.1), 0.5);
  EXPECT_DOUBLE_EQ(headBoxAgreement(box, {100, 0, 10, 20}, 0.1), 0.1);
  EXPECT_DOUBLE_EQ(headBoxAgreement(box, Box{}, 0.1), 1.0);  // nothing decoded
}

TEST(Tracker, MinesPositivesAndNegativesForTrackedTargets) {
  const ScriptRun run =
      runScript(TrackerParams{}, {{20, 40, 40, 80}, {300, 60, 50, 100}}, 3, [](int, int) { return false; });
  const auto& samples = run.frames[2].samples;
  ASSERT_EQ(samples.size(), 2u);
  for (const auto& s : samples) {
    ASSERT_EQ(s.positives.size(), 1u);
    EXPECT_GE(s.negatives.size(), 8u);
    for (const Box& n : s.negatives) EXPECT_LT(iou(n, s.positives[0]), 0.3);
  }
  EXPECT_TRUE(run.frames[0].samples[0].is_new);
  EXPECT_FALSE(run.frames[1].samples[0].is_new);
}

// The samples of target 1 in frame 2 of a one-object script.
SampleBoxes samplesOfTheFirstTarget(const TrackerParams& params) {
  const ScriptRun run = runScript(params, {{200, 60, 40, 80}}, 3, [](int, int) { return false; });
  for (const SampleBoxes& s : run.frames[2].samples) {
    if (s.target_id == 1) return s;
  }
  ADD_FAILURE() << "target 1 has no samples";
  return {};
}

TEST(Tracker, NearNegativesStayInTheirWindow) {
  TrackerParams params;
  params.negatives_far = 0;
  params.near_negative_log_scale_range = 0;  // the target's size
  params.near_negative_max_dx = 1.0;
  params.near_negative_max_dy = 0;  // beside it, never above or below
  const SampleBoxes s = samplesOfTheFirstTarget(params);
  ASSERT_EQ(s.positives.size(), 1u);
  const Box& target = s.positives[0];
  ASSERT_EQ(s.negatives.size(), 8u);
  for (const Box& n : s.negatives) {
    EXPECT_NEAR(n.w, target.w, 1e-9);
    EXPECT_NEAR(n.h, target.h, 1e-9);
    EXPECT_NEAR(n.cy(), target.cy(), 1e-9);
    EXPECT_LE(std::abs(n.cx() - target.cx()), target.w);
    EXPECT_LT(iou(n, target), params.negative_max_iou);
  }
  params.near_negative_attempts = 1;
  params.near_negative_max_dx = 0;  // every draw is the target itself, and rejected
  EXPECT_TRUE(samplesOfTheFirstTarget(params).negatives.empty());
}

// Category probabilities that grow from left to right away from the visible
// objects: the tracker's hard negatives are then the rightmost clutter.
class RightwardScorer : public OverlapScorer {
 public:
  std::vector<CategoryScore> scoreCategory(const std::vector<Box>& boxes,
                                           const std::vector<int>& components) const override {
    std::vector<CategoryScore> out = OverlapScorer::scoreCategory(boxes, components);
    for (std::size_t i = 0; i < boxes.size(); ++i) {
      if (out[i].probability < 0.01) out[i].probability = boxes[i].cx() / 10000;
    }
    return out;
  }
};

TEST(Tracker, HardNegativesAreTheCategoryModelsBestWindowsAwayFromTargets) {
  TrackerParams params;
  params.negatives_near = 0;
  params.negatives_far = 3;
  params.hard_negative_fraction = 1.0;
  Tracker tracker(params);
  RightwardScorer scorer;
  scorer.visible = {{100, 60, 40, 80}};
  std::vector<Box> proposals = scorer.visible;
  for (int k = 0; k < 10; ++k) proposals.push_back({200.0 + 30 * k, 100, 30, 60});
  const FrameOutput out = tracker.update({0, 640, 240, proposals, nullptr, {}, {}}, scorer);
  ASSERT_EQ(out.samples.size(), 1u);
  EXPECT_EQ(out.samples[0].negatives, (std::vector<Box>{proposals[10], proposals[9], proposals[8]}));
}

TEST(BoxAgreement, IsTheBestProbabilityTimesOverlapAboveTheFloor) {
  const std::vector<Box> proposals = {{0, 0, 10, 10}, {5, 0, 10, 10}, {100, 100, 10, 10}};
  const std::vector<double> p = {0.5, 0.9, 1.0};
  // IoU with the first 1, with the second 1/3: max(0.5 * 1, 0.9 / 3) = 0.5.
  EXPECT_DOUBLE_EQ(boxAgreement({0, 0, 10, 10}, proposals, p, 0.05), 0.5);
  // IoU with the second 1, with the first 1/3: 0.9.
  EXPECT_DOUBLE_EQ(boxAgreement({5, 0, 10, 10}, proposals, p, 0.05), 0.9);
  // Far from every proposal: the floor.
  EXPECT_DOUBLE_EQ(boxAgreement({300, 0, 10, 10}, proposals, p, 0.05), 0.05);
  // A floor of 1 is the paper's likelihood: the term is 1 everywhere.
  EXPECT_DOUBLE_EQ(boxAgreement({0, 0, 10, 10}, proposals, p, 1.0), 1.0);
}

// Objects move 6 px a frame while the flow says they stand still: the
// particles lag behind, a matched detection puts the box back on the object.
TEST(Tracker, DetectionSupportTakesTheDetectorsBox) {
  auto lastBox = [](double support_iou) {
    TrackerParams params;
    params.support_iou = support_iou;
    Tracker tracker(params);
    OverlapScorer scorer;
    const auto still = uniformFlow(0, 0);
    Box object{20, 40, 40, 80};
    Box tracked;
    for (int f = 0; f < 8; ++f) {
      object.x = 20 + 6 * f;
      scorer.visible = {object};
      FrameInput in{f, 640, 240, proposalsFor(scorer.visible, f), f > 0 ? &still : nullptr, {}, {}};
      const FrameOutput out = tracker.update(in, scorer);
      EXPECT_EQ(out.tracks.size(), 1u) << "frame " << f;
      if (!out.tracks.empty()) tracked = out.tracks[0].box;
    }
    return iou(tracked, object);
  };
  EXPECT_GT(lastBox(0.3), 0.999);
  EXPECT_LT(lastBox(0.0), 0.99);
}

// One frame of support with the object 8 px right of the target's estimate:
// the box moves by support_box_weight of the way.
TEST(Tracker, SupportBoxWeightBlendsTheDetectionWithTheEstimate) {
  auto supportedX = [](double weight) {
    TrackerParams params;
    params.support_iou = 0.3;
    params.support_box_weight = weight;
    params.particle_filter.initial_relative_sigma = 0;  // every particle on the box
    params.particle_filter.min_relative_sigma = 0;
    Tracker tracker(params);
    OverlapScorer scorer;
    const auto still = uniformFlow(0, 0);
    scorer.visible = {{100, 40, 40, 80}};
    tracker.update({0, 640, 240, scorer.visible, nullptr, {}, {}}, scorer);
    scorer.visible = {{108, 40, 40, 80}};
    // The particles all sit on the old box (no noise, no flow): so does
    // their estimate.
    const FrameOutput out = tracker.update({1, 640, 240, scorer.visible, &still, {}, {}}, scorer);
    return out.tracks.at(0).box.x;
  };
  EXPECT_NEAR(supportedX(1.0), 108, 1e-9);
  EXPECT_NEAR(supportedX(0.5), 104, 1e-9);
  EXPECT_NEAR(supportedX(0.0), 100, 1e-9);
}

// An instance model that rejects everything: without detection support the
// target is lost at its first verification; a frame's matched detection keeps
// it tracked.
class RejectingTargetScorer : public OverlapScorer {
 public:
  std::vector<TargetScores> scoreTargets(const std::vector<ScoringRequest>& requests) const override {
    std::vector<TargetScores> out = OverlapScorer::scoreTargets(requests);
    for (auto& s : out) std::fill(s.target.begin(), s.target.end(), 0.01);
    return out;
  }
};

TEST(Tracker, ASupportedTargetIsNotLostInThatFrame) {
  auto stateInFrame3 = [](double support_iou) {
    TrackerParams params;
    params.support_iou = support_iou;
    Tracker tracker(params);
    RejectingTargetScorer scorer;
    const auto flow = uniformFlow(4, 0);
    Box object{20, 40, 40, 80};
    TrackState state = TrackState::kEnded;
    for (int f = 0; f < 4; ++f) {
      if (f > 0) object.x += 4;
      scorer.visible = {object};
      const FrameOutput out =
          tracker.update({f, 640, 240, proposalsFor(scorer.visible, f), f ? &flow : nullptr, {}, {}}, scorer);
      state = out.tracks.at(0).state;
    }
    return state;
  };
  EXPECT_EQ(stateInFrame3(0.0), TrackState::kLost);
  EXPECT_EQ(stateInFrame3(0.3), TrackState::kTracked);
}

// Two targets lost side by side; in the frames they reappear the detector
// finds only one of them, near both: that detection re-finds one of the two
// (the scorer's own models cannot tell them apart), never both, and starts
// no new target.
TEST(Tracker, ADetectionReFindsOneLostTargetAndStartsNoNewOne) {
  TrackerParams params;
  params.support_iou = 0.3;
  params.merge_frames = 100;
  Tracker tracker(params);
  OverlapScorer scorer;
  const auto still = uniformFlow(0, 0);
  const Box a{100, 40, 40, 80}, b{130, 40, 40, 80};
  for (int f = 0; f < 6; ++f) {
    // Both visible in frames 0-2, neither in 3, one detection between them in 4-5.
    if (f < 3) scorer.visible = {a, b};
    if (f == 3) scorer.visible = {};
    if (f >= 4) scorer.visible = {{115, 40, 40, 80}};
    const FrameOutput out = tracker.update({f, 640, 240, scorer.visible, f ? &still : nullptr, {}, {}}, scorer);
    std::set<int> tracked;
    for (const auto& t : out.tracks) {
      if (t.state == TrackState::kTracked) tracked.insert(t.id);
    }
    if (f < 3) {
      EXPECT_EQ(tracked, (std::set<int>{1, 2})) << "frame " << f;
    } else if (f == 3) {
      EXPECT_TRUE(tracked.empty()) << "frame " << f;
    } else {
      ASSERT_EQ(tracked.size(), 1u) << "frame " << f;
      EXPECT_LE(*tracked.begin(), 2) << "frame " << f;
    }
  }
}

// A proposal counts as a detection only when the generic detector's own
// score reaches generic_detection_threshold too: below it, it starts no
// target, whatever the category model says.
TEST(Tracker, AProposalTheGenericDetectorRejectsStartsNoTarget) {
  auto targetsStarted = [](double generic_threshold, double generic_score) {
    TrackerParams params;
    params.support_iou = 0.3;
    params.generic_detection_threshold = generic_threshold;
    Tracker tracker(params);
    OverlapScorer scorer;
    scorer.visible = {{100, 40, 40, 80}};
    const std::vector<Box> proposals = proposalsFor(scorer.visible, 0);
    const FrameOutput out = tracker.update(
        {0, 640, 240, proposals, nullptr, {}, std::vector<double>(proposals.size(), generic_score)}, scorer);
    return out.tracks.size();
  };
  EXPECT_EQ(targetsStarted(0.0, 0.5), 1u);
  EXPECT_EQ(targetsStarted(0.6, 0.5), 0u);
  EXPECT_EQ(targetsStarted(0.6, 0.7), 1u);
}

// The detector finds the object up to frame `last_detected` and never again;
// its own and the category model go on accepting it where it is.
class DetectorSilentAfter : public OverlapScorer {
 public:
  int frame = 0;
  int last_detected = 1;
  std::vector<CategoryScore> scoreCategory(const std::vector<Box>& boxes,
                                           const std::vector<int>& components) const override {
    std::vector<CategoryScore> out = OverlapScorer::scoreCategory(boxes, components);
    if (frame > last_detected) {
      for (auto& s : out) s.probability = 0;
    }
    return out;
  }
};

// The first frame the target is not tracked (-1: tracked throughout 10
// frames), with the detector silent after `last_detected`, and the tracker
// restarted from its checkpoint after frame `restart_after` (-1: never).
int firstUntrackedFrame(const TrackerParams& params, int last_detected, int restart_after, double start_x = 20) {
  auto tracker = std::make_unique<Tracker>(params);
  DetectorSilentAfter scorer;
  scorer.last_detected = last_detected;
  const auto flow = uniformFlow(4, 0);
  Box object{start_x, 40, 40, 80};
  for (int f = 0; f < 10; ++f) {
    if (f > 0) object.x += 4;
    scorer.frame = f;
    scorer.visible = {object};
    const FrameOutput out =
        tracker->update({f, 640, 240, proposalsFor(scorer.visible, f), f ? &flow : nullptr, {}, {}}, scorer);
    if (out.tracks.at(0).state != TrackState::kTracked) return f;
    if (f == restart_after) {
      CheckpointWriter saved;
      tracker->saveState(saved);
      tracker = std::make_unique<Tracker>(params);
      CheckpointReader reader(saved.payload(), "tracker state");
      tracker->restoreState(reader);
    }
  }
  return -1;
}

TrackerParams supportedWith(int max_unsupported_frames, int min_supported_frames) {
  TrackerParams params;
  params.support_iou = 0.3;
  params.max_unsupported_frames = max_unsupported_frames;
  params.min_supported_frames = min_supported_frames;
  return params;
}

// With max_unsupported_frames N, a target no detection supports is lost in
// the (N+1)-th such frame in a row, also after a restart from its checkpoint;
// negative: it goes on with its own model.
TEST(Tracker, ATargetNoDetectionSupportsForMoreThanNFramesIsLost) {
  EXPECT_EQ(firstUntrackedFrame(supportedWith(3, 0), 1, -1), 5);  // unsupported in frames 2, 3, 4; lost in 5
  EXPECT_EQ(firstUntrackedFrame(supportedWith(3, 0), 1, 3), 5);
  EXPECT_EQ(firstUntrackedFrame(supportedWith(0, 0), 1, -1), 2);
  EXPECT_EQ(firstUntrackedFrame(supportedWith(-1, 0), 1, -1), -1);
}

// With min_supported_frames N, a target supported in fewer than N frames
// since it started (it starts in frame 0, is supported from frame 1) is lost
// in its first frame without a detection; supported in N frames, it goes on
// with its own model, also after a restart from its checkpoint.
TEST(Tracker, ATargetSupportedInFewerThanNFramesIsLostWithoutADetection) {
  EXPECT_EQ(firstUntrackedFrame(supportedWith(-1, 3), 1, -1), 2);
  EXPECT_EQ(firstUntrackedFrame(supportedWith(-1, 3), 2, -1), 3);
  EXPECT_EQ(firstUntrackedFrame(supportedWith(-1, 3), 3, -1), -1);
  EXPECT_EQ(firstUntrackedFrame(supportedWith(-1, 2), 2, -1), -1);
  EXPECT_EQ(firstUntrackedFrame(supportedWith(-1, 2), 2, 2), -1);
  EXPECT_EQ(firstUntrackedFrame(supportedWith(-1, 0), 1, -1), -1);
}

// With lost_leaving_image, a target no detection supports is lost in the
// first frame its box reaches outside the image (the object's right edge is
// at 638, 642, 646 in frames 1, 2, 3 of the 640-pixel-wide frame); a
// supported one is not, and without the rule it goes on with its own model.
TEST(Tracker, AnUnsupportedTargetLeavingTheImageIsLost) {
  TrackerParams leaving = supportedWith(-1, 0);
  leaving.lost_leaving_image = true;
  EXPECT_EQ(firstUntrackedFrame(leaving, 1, -1, 594), 2);
  EXPECT_EQ(firstUntrackedFrame(leaving, 3, -1, 594), 4);
  EXPECT_EQ(firstUntrackedFrame(leaving, 1, -1, 20), -1);
  EXPECT_EQ(firstUntrackedFrame(supportedWith(-1, 0), 1, -1, 594), -1);
}

TEST(TrackerParams, ReadsEveryKeyOfItsSection) {
  const auto p = TrackerParams::fromConfig(ConfigSection::loadString(R"(odamot:
  reacquire_min_scale: 0.25
  reacquire_max_scale: 4
  negative_min_inside: 0.75
  near_negative_log_scale_range: 0.5
  near_negative_max_dx: 2
  near_negative_max_dy: 0.5
  near_negative_attempts: 20
  lost_category_threshold: 0.4
  box_agreement_floor: 0.1
  support_threshold: 0.35
  support_iou: 0.45
  support_box_weight: 0.6
  generic_detection_threshold: 0.55
  max_unsupported_frames: 4
  min_supported_frames: 2
  lost_leaving_image: true
  head_box_floor: 0.2
  particle_filter:
    num_particles: 50
)")
                                               .section("odamot"));
  EXPECT_EQ(p.reacquire_min_scale, 0.25);
  EXPECT_EQ(p.reacquire_max_scale, 4);
  EXPECT_EQ(p.negative_min_inside, 0.75);
  EXPECT_EQ(p.near_negative_log_scale_range, 0.5);
  EXPECT_EQ(p.near_negative_max_dx, 2);
  EXPECT_EQ(p.near_negative_max_dy, 0.5);
  EXPECT_EQ(p.near_negative_attempts, 20);
  EXPECT_EQ(p.lost_category_threshold, 0.4);
  EXPECT_EQ(p.box_agreement_floor, 0.1);
  EXPECT_EQ(p.support_threshold, 0.35);
  EXPECT_EQ(p.support_iou, 0.45);
  EXPECT_EQ(p.support_box_weight, 0.6);
  EXPECT_EQ(p.generic_detection_threshold, 0.55);
  EXPECT_EQ(p.max_unsupported_frames, 4);
  EXPECT_EQ(p.min_supported_frames, 2);
  EXPECT_TRUE(p.lost_leaving_image);
  EXPECT_EQ(p.head_box_floor, 0.2);
  EXPECT_EQ(p.particle_filter.num_particles, 50);
  EXPECT_THROW(
      TrackerParams::fromConfig(ConfigSection::loadString("odamot:\n  reacquire_max_scale: 0.5\n").section("odamot")),
      ConfigError);
}

TEST(Tracker, SameInputSameOutput) {
  auto once = [] {
    return runScript(TrackerParams{}, {{20, 40, 40, 80}, {300, 60, 50, 100}}, 10,
                     [](int f, int i) { return i == 1 && f == 4; });
  };
  const ScriptRun a = once(), b = once();
  for (int f = 0; f < 10; ++f) {
    EXPECT_EQ(a.frames[f].tracks, b.frames[f].tracks);
    ASSERT_EQ(a.frames[f].samples.size(), b.frames[f].samples.size());
    for (std::size_t k = 0; k < a.frames[f].samples.size(); ++k) {
      EXPECT_EQ(a.frames[f].samples[k].negatives, b.frames[f].samples[k].negatives);
    }
  }
}

}  // namespace
}  // namespace odamot::tracking
