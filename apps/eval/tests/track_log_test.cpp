#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <lcm/lcm-cpp.hpp>

#include "odamot/common/error.hpp"
#include "odamot/eval.hpp"
#include "odamot/io/kitti_labels.hpp"
#include "odamot/track_list_t.hpp"
#include "track_log.hpp"

namespace odamot::eval_app {
namespace {

namespace fs = std::filesystem;

fs::path freshDir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const fs::path dir = fs::path(::testing::TempDir()) / "odamot_eval_app" / info->name();
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

odamot::track_t track(int id, float x, float y, float w, float h, int8_t state = odamot::track_t::STATE_TRACKED) {
  odamot::track_t t;
  t.id = id;
  t.box[0] = x;
  t.box[1] = y;
  t.box[2] = w;
  t.box[3] = h;
  t.score = 0.9f;
  t.state = state;
  return t;
}

odamot::track_list_t trackList(const std::string& sequence, int frame, std::vector<odamot::track_t> tracks) {
  odamot::track_list_t msg;
  msg.header.utime = frame * 100000;
  msg.header.sequence = sequence;
  msg.header.frame = frame;
  msg.num_tracks = static_cast<int32_t>(tracks.size());
  msg.tracks = std::move(tracks);
  return msg;
}

// Writes the messages in order, with timestamps that deliberately run backwards
// (records must be keyed by header, not by log time).
void writeLog(const fs::path& path, const std::vector<std::pair<std::string, odamot::track_list_t>>& events) {
  lcm::LogFile log(path.string(), "w");
  ASSERT_TRUE(log.good());
  int64_t n = 0;
  for (const auto& [channel, msg] : events) {
    std::vector<uint8_t> buf(static_cast<std::size_t>(msg.getEncodedSize()));
    msg.encode(buf.data(), 0, static_cast<int>(buf.size()));
    lcm::LogEvent ev;
    ev.eventnum = n;
    ev.timestamp = 1'000'000'000 - 1000 * n++;
    ev.channel = channel;
    ev.datalen = static_cast<int32_t>(buf.size());
    ev.data = buf.data();
    ASSERT_EQ(log.writeEvent(&ev), 0);
  }
}

const eval::SequenceRange kRange{"0007", 0, 4};

TEST(TrackLog, KeysByHeaderAndKeepsOnlyTrackedBoxes) {
  const fs::path log = freshDir() / "run.lcm";
  writeLog(log, {{"TRACKS",
                  trackList("0007", 2, {track(1, 10, 20, 30, 40), track(2, 0, 0, 5, 5, odamot::track_t::STATE_LOST)})},
                 {"OTHER", trackList("0007", 0, {track(9, 1, 1, 1, 1)})},
                 {"TRACKS", trackList("0007", 0, {track(1, 11, 21, 30, 40)})},
                 {"TRACKS", trackList("9999", 0, {track(3, 1, 1, 2, 2)})}});
  const TrackLog read = readTrackLog(log.string(), "TRACKS", {kRange}, "car");
  ASSERT_EQ(read.sequences.size(), 1u);
  EXPECT_EQ(read.other_sequences, std::vector<std::string>{"9999"});
  const eval::SequenceBoxes& s = read.sequences.at("0007");
  ASSERT_EQ(s.frames.size(), 4u);
  ASSERT_EQ(s.frames[0].size(), 1u);
  EXPECT_EQ(s.frames[0][0].box, (Box{11, 21, 30, 40}));
  ASSERT_EQ(s.frames[2].size(), 1u);  // the LOST track is not an output box
  EXPECT_EQ(s.frames[2][0].id, 1);
  EXPECT_EQ(s.frames[2][0].type, "car");
  EXPECT_TRUE(s.frames[1].empty());
}

TEST(TrackLog, ScoresLikeTheSameBoxesInAResultFile) {
  const fs::path dir = freshDir();
  std::vector<io::KittiObject> gt_rows, result_rows;
  std::vector<std::pair<std::string, odamot::track_list_t>> events;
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
    std::vector<odamot::track_t> tracks = {track(f < 2 ? 5 : 6, 102.0f + 4 * f, 101, 100, 80)};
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
    events.emplace_back("TRACKS", trackList("0007", f, tracks));
  }
  io::writeKittiLabels((dir / "gt.txt").string(), gt_rows);
  io::writeKittiResults((dir / "res.txt").string(), result_rows);
  writeLog(dir / "run.lcm", events);

  const eval::EvaluationOptions options;
  const auto gt =
      eval::loadKittiFile((dir / "gt.txt").string(), kRange, eval::KittiClass::Car, eval::FileRole::GroundTruth);
  const auto from_file = eval::evaluateSequence(
      gt, eval::loadKittiFile((dir / "res.txt").string(), kRange, eval::KittiClass::Car, eval::FileRole::Results),
      options);
  const auto log = readTrackLog((dir / "run.lcm").string(), "TRACKS", {kRange}, "car");
  const auto from_log = eval::evaluateSequence(gt, log.sequences.at("0007"), options);
  EXPECT_EQ(from_file.clear.tp, 4);
  EXPECT_EQ(from_file.clear.fp, 1);
  EXPECT_EQ(from_file.clear.id_switches, 1);
  eval::MethodScores a{"m", options, {from_file}, from_file}, b{"m", options, {from_log}, from_log};
  EXPECT_EQ(eval::toJson(a), eval::toJson(b));
}

void expectInputError(const fs::path& log, const std::string& needle) {
  try {
    readTrackLog(log.string(), "TRACKS", {kRange}, "car");
    FAIL() << "expected an InputError containing '" << needle << "'";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(log.string()), std::string::npos) << e.what();
  }
}

TEST(TrackLog, LogWithoutTheChannelIsAnError) {
  const fs::path log = freshDir() / "run.lcm";
  writeLog(log, {{"DETECTIONS", trackList("0007", 0, {})}});
  expectInputError(log, "no event on channel 'TRACKS'; channels in the log: DETECTIONS");
}

TEST(TrackLog, SecondListForAFrameIsAnError) {
  const fs::path log = freshDir() / "run.lcm";
  writeLog(log, {{"TRACKS", trackList("0007", 1, {})}, {"TRACKS", trackList("0007", 1, {})}});
  expectInputError(log, "a second track list for sequence 0007 frame 1 (first in event 0)");
}

TEST(TrackLog, FrameBeyondTheSequenceIsAnError) {
  const fs::path log = freshDir() / "run.lcm";
  writeLog(log, {{"TRACKS", trackList("0007", 4, {track(1, 0, 0, 10, 10)})}});
  expectInputError(log, "frame 4 is beyond the end of sequence 0007");
}

TEST(TrackLog, DuplicateTrackIdInAFrameIsAnError) {
  const fs::path log = freshDir() / "run.lcm";
  writeLog(log, {{"TRACKS", trackList("0007", 0, {track(1, 0, 0, 10, 10), track(1, 50, 0, 10, 10)})}});
  expectInputError(log, "id 1 appears twice in frame 0");
}

TEST(TrackLog, NonFiniteBoxIsAnError) {
  const fs::path log = freshDir() / "run.lcm";
  writeLog(log, {{"TRACKS", trackList("0007", 0, {track(1, std::nanf(""), 0, 10, 10)})}});
  expectInputError(log, "non-finite");
}

TEST(TrackLog, FileThatIsNotALogIsAnError) {
  const fs::path file = freshDir() / "labels.txt";
  { std::ofstream(file) << "0 1 Car 0 0 -10 1 2 3 4 -1 -1 -1 -1 -1 -1 -1\n"; }
  expectInputError(file, "no event in the log (empty, or not an lcm-logger log)");
}

TEST(TrackLog, MissingLogIsAnError) { expectInputError(freshDir() / "absent.lcm", "cannot open the LCM log"); }

}  // namespace
}  // namespace odamot::eval_app
