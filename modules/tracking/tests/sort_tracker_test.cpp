#include <algorithm>

#include <gtest/gtest.h>

#include "odamot/tracking/sort_tracker.hpp"

namespace odamot::tracking {
namespace {

TEST(SortTracker, KeepsIdsOfTwoMovingBoxes) {
  SortTracker tracker(SortParams{});
  std::vector<int> ids_a, ids_b;
  for (int f = 0; f < 20; ++f) {
    const std::vector<Detection> dets{{Box{10.0 + 4 * f, 50, 30, 60}, 0.9}, {Box{300.0 - 3 * f, 40, 40, 80}, 0.8}};
    for (const auto& t : tracker.update(dets)) {
      if (iou(t.box, dets[0].box) > 0.5) ids_a.push_back(t.id);
      if (iou(t.box, dets[1].box) > 0.5) ids_b.push_back(t.id);
    }
  }
  ASSERT_EQ(ids_a.size(), 20u);
  ASSERT_EQ(ids_b.size(), 20u);
  EXPECT_TRUE(std::all_of(ids_a.begin(), ids_a.end(), [&](int id) { return id == ids_a[0]; }));
  EXPECT_TRUE(std::all_of(ids_b.begin(), ids_b.end(), [&](int id) { return id == ids_b[0]; }));
  EXPECT_NE(ids_a[0], ids_b[0]);
}

TEST(SortTracker, BridgesShortGapsAndNeverReusesIds) {
  SortParams p;
  p.min_hits = 1;
  p.max_age = 2;
  SortTracker tracker(p);
  auto det = [](int f) { return std::vector<Detection>{{Box{10.0 + 5 * f, 50, 30, 60}, 0.9}}; };
  int first_id = -1;
  for (int f = 0; f < 5; ++f) first_id = tracker.update(det(f)).at(0).id;
  EXPECT_TRUE(tracker.update({}).empty());               // missed frame
  EXPECT_EQ(tracker.update(det(6)).at(0).id, first_id);  // the velocity carried it over the gap
  for (int f = 0; f < 4; ++f) tracker.update({});        // aged out
  EXPECT_GT(tracker.update(det(11)).at(0).id, first_id);
}

TEST(SortTracker, ConfirmsAfterMinHits) {
  SortParams p;
  p.min_hits = 3;
  SortTracker tracker(p);
  for (int f = 0; f < 3; ++f) tracker.update({{Box{0, 0, 20, 20}, 0.9}});
  // A newcomer after the start needs min_hits matches.
  const std::vector<Detection> two{{Box{0, 0, 20, 20}, 0.9}, {Box{200, 0, 20, 20}, 0.9}};
  EXPECT_EQ(tracker.update(two).size(), 1u);
  EXPECT_EQ(tracker.update(two).size(), 1u);
  EXPECT_EQ(tracker.update(two).size(), 2u);
}

TEST(SortTracker, RestoredAfterAnyFrameGoesOnExactlyAsTheUninterruptedOne) {
  SortParams p;
  p.max_age = 2;
  auto detections = [](int f) {
    std::vector<Detection> d{{Box{10.0 + 4 * f, 50, 30, 60}, 0.9}};
    if (f % 4 != 1) d.push_back({Box{300.0 - 3 * f, 40, 40, 80}, 0.8});  // missed now and then
    if (f >= 6) d.push_back({Box{150, 20.0 + f, 25, 50}, 0.7});          // a newcomer
    return d;
  };
  auto run = [&](int restart_after) {
    SortTracker tracker(p);
    std::vector<std::vector<TrackedObject>> out;
    for (int f = 0; f < 14; ++f) {
      out.push_back(tracker.update(detections(f)));
      if (f == restart_after) {
        CheckpointWriter saved;
        tracker.saveState(saved);
        SortTracker restored(p);
        CheckpointReader in(saved.payload(), "sort state");
        restored.restoreState(in);
        in.finish();
        tracker = restored;
      }
    }
    return out;
  };
  const auto uninterrupted = run(-1);
  for (int after = 0; after < 13; ++after) EXPECT_EQ(run(after), uninterrupted) << "restored after frame " << after;
}

}  // namespace
}  // namespace odamot::tracking
