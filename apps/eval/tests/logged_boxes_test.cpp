#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "logged_boxes.hpp"

#include "odamot/common/error.hpp"
#include "odamot/eval.hpp"
#include "odamot/io/kitti_labels.hpp"
#include "odamot/track_list_t.hpp"
#include "odamot_test/files.hpp"
#include "odamot_test/lcm_log.hpp"
#include "odamot_test/messages.hpp"

namespace odamot::eval_app {
namespace {

namespace fs = std::filesystem;
using odamot::testing::freshDir;
using odamot::testing::logEntry;
using odamot::testing::track;
using odamot::testing::trackList;
using odamot::testing::writeLcmLog;

const eval::SequenceRange kRange{"0007", 0, 4};

// The reader's own rules (strict decoding, re-sends, corrupt logs) are tested
// with it, apps/node_support/tests/track_log_test.cpp; these are the boxes.
TEST(LoggedBoxes, KeysByHeaderAndKeepsOnlyTrackedBoxes) {
  const fs::path log = freshDir() / "run.lcm";
  writeLcmLog(
      log.string(),
      {logEntry("TRACKS", trackList("0007", 2, {track(1, 10, 20, 30, 40), track(2, 0, 0, 5, 5, track_t::STATE_LOST)})),
       logEntry("OTHER", trackList("0007", 0, {track(9, 1, 1, 1, 1)})),
       logEntry("TRACKS", trackList("0007", 0, {track(1, 11, 21, 30, 40)})),
       logEntry("TRACKS", trackList("9999", 0, {track(3, 1, 1, 2, 2)}))});
  const LoggedBoxes read = readLoggedBoxes(log.string(), "TRACKS", {kRange}, "car");
  ASSERT_EQ(read.sequences.size(), 1u);
  EXPECT_EQ(read.other_sequences, std::vector<std::string>{"9999"});
  const eval::SequenceBoxes& s = read.sequences.at("0007");
  ASSERT_EQ(s.frames.size(), 4u);
  ASSERT_EQ(s.frames[0].size(), 1u);
  EXPECT_EQ(s.frames[0][0].box, (Box{11, 21, 30, 40}));
  EXPECT_EQ(s.frames[0][0].record, 2);  // its event
  ASSERT_EQ(s.frames[2].size(), 1u);    // the LOST track is not an output box
  EXPECT_EQ(s.frames[2][0].id, 1);
  EXPECT_EQ(s.frames[2][0].type, "car");
  EXPECT_TRUE(s.frames[1].empty());
}

TEST(LoggedBoxes, ScoresLikeTheSameBoxesInAResultFile) {
  const fs::path dir = freshDir();
  std::vector<io::KittiObject> gt_rows, result_rows;
  std::vector<odamot::testing::LogEntry> events;
  for (int f = 0; f < 4; ++f) {
    io::KittiObject g;
    g.frame = f;
    g.id = 0;
    g.type = "Car";
    g.truncated = 0;
    g.occluded = 0;
    g.box = Box::fromCorners(100 + 4 * f, 100, 200 + 4 * f, 180);
    gt_rows.push_back(g);
    // The tracker follows the car, switching id at frame 2, and adds a false positive at frame 3.
    std::vector<track_t> tracks = {track(f < 2 ? 5 : 6, 102.0f + 4 * f, 101, 100, 80)};
    if (f == 3) tracks.push_back(track(7, 400, 100, 60, 60));
    for (const auto& t : tracks) {
      io::KittiObject r = g;
      r.id = t.id;
      r.truncated = -1;
      r.occluded = -1;
      r.box = {t.box[0], t.box[1], t.box[2], t.box[3]};
      r.score = 1.0;
      result_rows.push_back(r);
    }
    events.push_back(logEntry("TRACKS", trackList("0007", f, tracks)));
    // Lockstep re-sends of a frame are skipped: the log scores as the file does.
    if (f == 1) events.push_back(events.back());
  }
  io::writeKittiLabels((dir / "gt.txt").string(), gt_rows);
  io::writeKittiResults((dir / "res.txt").string(), result_rows);
  writeLcmLog((dir / "run.lcm").string(), events);

  const eval::EvaluationOptions options;
  const auto gt =
      eval::loadKittiFile((dir / "gt.txt").string(), kRange, eval::KittiClass::Car, eval::FileRole::GroundTruth);
  const auto from_file = eval::evaluateSequence(
      gt, eval::loadKittiFile((dir / "res.txt").string(), kRange, eval::KittiClass::Car, eval::FileRole::Results),
      options);
  const auto log = readLoggedBoxes((dir / "run.lcm").string(), "TRACKS", {kRange}, "car");
  const auto from_log = eval::evaluateSequence(gt, log.sequences.at("0007"), options);
  EXPECT_EQ(from_file.clear.tp, 4);
  EXPECT_EQ(from_file.clear.fp, 1);
  EXPECT_EQ(from_file.clear.id_switches, 1);
  eval::MethodScores a{"m", options, {from_file}, from_file}, b{"m", options, {from_log}, from_log};
  EXPECT_EQ(eval::toJson(a), eval::toJson(b));
}

TEST(LoggedBoxes, FrameBeyondTheSequenceIsAnErrorNamingTheEvent) {
  const fs::path log = freshDir() / "run.lcm";
  writeLcmLog(log.string(), {logEntry("TRACKS", trackList("0007", 0, {})),
                             logEntry("TRACKS", trackList("0007", 4, {track(1, 0, 0, 10, 10)}))});
  try {
    readLoggedBoxes(log.string(), "TRACKS", {kRange}, "car");
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), log.string() +
                                         ": event 1 on TRACKS: frame 4 is beyond the end of sequence 0007 (4 frames, "
                                         "0 .. 3)");
  }
}

TEST(LoggedBoxes, ReaderErrorsReachTheEvaluator) {
  const fs::path log = freshDir() / "run.lcm";
  writeLcmLog(log.string(), {logEntry("TRACKS", trackList("0007", 0, {track(1, 0, 0, 10, 10)})),
                             logEntry("TRACKS", trackList("0007", 0, {track(1, 5, 0, 10, 10)}))});
  EXPECT_THROW(readLoggedBoxes(log.string(), "TRACKS", {kRange}, "car"), InputError);
}

}  // namespace
}  // namespace odamot::eval_app
