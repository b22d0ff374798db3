// The demo as a user sees it: config/pedestrian-coco.yaml on opencv-doc's
// vtest.avi (a fixed camera over a walkway, 10 frames/s), the real process
// set in lockstep. A track whose box centre stays within 10 px for 30
// consecutive frames (3 s) is a person standing or a track stuck on the
// background (windows, the tripod, the lamp post, the parked vans); their
// number is bounded (docs/results.md, "The vtest demo").
#include <gtest/gtest.h>

#include <string>

#include "odamot/nodes/stationary_tracks.hpp"
#include "odamot/nodes/track_log.hpp"
#include "odamot_test/pipeline_runs.hpp"

namespace odamot::testing {
namespace {

constexpr int kFrames = 795;  // the whole video
constexpr int kStillFrames = 30;
constexpr double kStillRadiusPx = 10;
// Two tracks stood still when the bound was set (2026-12-18), both people
// standing on the walkway (ids 67 and 81, frames 404-448 and 548-584; the
// stills of docs/results.md, "The vtest demo"); none on the background.
// Since the detections lead the association (docs/architecture.md §3b), a
// third person is followed while standing: the man in the dark jacket who
// walks up the path and stands talking by the sign post (id 3, frames
// 34-101, looked at on frames 20, 50, 80 and 101); the two above are ids 42
// and 53. Still none on the background.
constexpr std::size_t kMaxStationaryTracks = 3;

TEST(Demo, VtestInLockstepLeavesNoTrackStandingOnTheBackground) {
  const std::string video = "/usr/share/doc/opencv-doc/examples/data/vtest.avi";
  if (!fs::exists(video)) GTEST_SKIP() << video << " not found (Debian package opencv-doc)";
  const std::string profile = std::string(ODAMOT_SOURCE_DIR) + "/config/pedestrian-coco.yaml";
  const LaunchRun run =
      launch("lockstep", "demo", {{"config", profile}, {"source", video}, {"max_frames", std::to_string(kFrames)}}, {},
             std::chrono::seconds(1700));
  ASSERT_EQ(run.exit_code, 0) << run.summary();
  const nodes::RecordedTracks recorded = nodes::readRecordedTracks(run.log(), run.prefix + "TRACKS");
  ASSERT_EQ(static_cast<int>(recorded.frames.size()), kFrames);
  std::size_t boxes = 0;
  for (const auto& f : recorded.frames) boxes += f.tracks.size();
  ASSERT_GT(boxes, 0u) << "nobody was tracked: the bound below would be vacuous";
  const auto still = nodes::stationaryTracks(recorded.frames, kStillFrames, kStillRadiusPx);
  std::string which;
  for (const auto& s : still) {
    which += " id " + std::to_string(s.id) + " (frames " + std::to_string(s.first_frame) + "-" +
             std::to_string(s.first_frame + s.frames - 1) + ")";
  }
  RecordProperty("stationary_tracks", which);
  EXPECT_LE(still.size(), kMaxStationaryTracks) << "tracks standing still for 3 s or more:" << which;
}

}  // namespace
}  // namespace odamot::testing
