#include <gtest/gtest.h>

#include "odamot/nodes/stationary_tracks.hpp"

namespace odamot::nodes {
namespace {

// Frames 0..n-1 with one box per id at the centre positions `centre(id, frame)`.
template <class Centre>
std::vector<pipeline::TrackFrame> framesWith(int n, const std::vector<int>& ids, Centre centre) {
  std::vector<pipeline::TrackFrame> frames(static_cast<std::size_t>(n));
  for (int f = 0; f < n; ++f) {
    frames[f].header.frame = f;
    for (const int id : ids) {
      const auto [x, y] = centre(id, f);
      frames[f].tracks.push_back({id, Box{x - 10, y - 20, 20, 40}, 0.9, tracking::TrackState::kTracked});
    }
  }
  return frames;
}

TEST(StationaryTracks, AStillBoxCountsAWalkingOneDoesNot) {
  // id 1 stands, id 2 walks 2 px a frame, id 3 jitters by +-4 px.
  const auto frames = framesWith(40, {1, 2, 3}, [](int id, int f) {
    if (id == 1) return std::pair<double, double>{100, 100};
    if (id == 2) return std::pair<double, double>{200 + 2.0 * f, 100};
    return std::pair<double, double>{300 + (f % 2 ? 4.0 : -4.0), 100};
  });
  const std::vector<StationaryStretch> still = stationaryTracks(frames, 30, 10);
  ASSERT_EQ(still.size(), 2u);
  EXPECT_EQ(still[0].id, 1);
  EXPECT_EQ(still[0].frames, 40);
  EXPECT_EQ(still[1].id, 3);
  // Walking 2 px a frame, id 2 stays within 10 px for 6 frames only.
  EXPECT_EQ(stationaryTracks(frames, 6, 10).size(), 3u);
  EXPECT_EQ(stationaryTracks(frames, 7, 10).size(), 2u);
}

TEST(StationaryTracks, AGapOrALostStateBreaksTheStretch) {
  auto frames = framesWith(50, {1}, [](int, int) { return std::pair<double, double>{100, 100}; });
  frames[25].tracks[0].state = tracking::TrackState::kLost;  // frames 0-24 and 26-49: 25 and 24
  EXPECT_TRUE(stationaryTracks(frames, 26, 10).empty());
  const auto still = stationaryTracks(frames, 25, 10);
  ASSERT_EQ(still.size(), 1u);
  EXPECT_EQ(still[0].first_frame, 0);
  EXPECT_EQ(still[0].frames, 25);
  frames.erase(frames.begin() + 10);  // frame 10 missing
  EXPECT_EQ(stationaryTracks(frames, 1, 10)[0].frames, 24);
}

TEST(StationaryTracks, BadArgumentsAreErrors) {
  EXPECT_THROW(stationaryTracks({}, 0, 10), std::invalid_argument);
  EXPECT_THROW(stationaryTracks({}, 30, -1), std::invalid_argument);
  EXPECT_TRUE(stationaryTracks({}, 30, 10).empty());
}

}  // namespace
}  // namespace odamot::nodes
