// The one reader of recorded TRACKS: strict decoding and validation of every
// message, the rule for lockstep re-sends, and logs that are not whole.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "odamot/common/error.hpp"
#include "odamot/nodes/track_log.hpp"
#include "odamot_test/files.hpp"
#include "odamot_test/lcm_log.hpp"
#include "odamot_test/messages.hpp"

namespace odamot::nodes {
namespace {

namespace fs = std::filesystem;
using odamot::testing::freshDir;
using odamot::testing::logEntry;
using odamot::testing::LogEntry;
using odamot::testing::track;
using odamot::testing::trackList;
using odamot::testing::writeLcmLog;
using ::testing::HasSubstr;

// The message of the InputError that reading `log` throws ("" if none).
std::string readError(const fs::path& log) {
  try {
    readTrackLog(log.string(), "TRACKS");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

fs::path writtenLog(const std::vector<LogEntry>& entries) {
  const fs::path log = freshDir() / "run.lcm";
  writeLcmLog(log.string(), entries);
  return log;
}

TEST(TrackLog, KeysEveryFrameByItsHeader) {
  // Log order is not frame order, and other channels are interleaved.
  const fs::path log =
      writtenLog({logEntry("TRACKS", trackList("0007", 2, {track(1, 10, 20, 30, 40)})),
                  logEntry("STATUS", trackList("0007", 9, {})), logEntry("TRACKS", trackList("0007", 0, {})),
                  logEntry("TRACKS", trackList("0008", 0, {track(4, 1, 1, 2, 2)}))});
  const TrackLog read = readTrackLog(log.string(), "TRACKS");
  ASSERT_EQ(read.sequences.size(), 2u);
  const auto& frames = read.sequences.at("0007");
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_EQ(frames.begin()->first, 0);
  EXPECT_EQ(frames.begin()->second.event, 2);
  EXPECT_EQ(frames.at(2).event, 0);
  ASSERT_EQ(frames.at(2).message.tracks.size(), 1u);
  EXPECT_EQ(frames.at(2).message.tracks[0].id, 1);
  EXPECT_EQ(read.repeats, 0);
}

TEST(TrackLog, IdenticalResendsOfAFrameAreSkippedAndCounted) {
  const LogEntry frame1 = logEntry("TRACKS", trackList("0007", 1, {track(1, 10, 20, 30, 40)}));
  const fs::path log = writtenLog({logEntry("TRACKS", trackList("0007", 0, {})), frame1, frame1,
                                   logEntry("TRACKS", trackList("0007", 2, {})), frame1});
  const TrackLog read = readTrackLog(log.string(), "TRACKS");
  EXPECT_EQ(read.repeats, 2);
  ASSERT_EQ(read.sequences.at("0007").size(), 3u);
  EXPECT_EQ(read.sequences.at("0007").at(1).event, 1);  // the first copy
}

TEST(TrackLog, ADifferentSecondListForAFrameIsAnErrorNamingBothEvents) {
  const fs::path log = writtenLog({logEntry("TRACKS", trackList("0007", 1, {track(1, 10, 20, 30, 40)})),
                                   logEntry("TRACKS", trackList("0007", 1, {track(1, 11, 20, 30, 40)}))});
  EXPECT_EQ(readError(log), log.string() +
                                ": event 1 on TRACKS: a second, different track list for sequence 0007 frame 1 (the "
                                "first is event 0 of " +
                                log.string() + ")");
}

TEST(TrackLog, ThePartsOfARestartedLoggerAreReadAsOneLog) {
  const fs::path dir = freshDir();
  const std::string first = (dir / "outputs.lcmlog").string();
  const LogEntry frame1 = logEntry("TRACKS", trackList("0007", 1, {track(1, 10, 20, 30, 40)}));
  writeLcmLog(first, {logEntry("TRACKS", trackList("0007", 0, {})), frame1});
  // The restarted logger's part: a re-send of frame 1, then frame 3 (frame 2 was missed).
  writeLcmLog((dir / "outputs.part1.lcmlog").string(), {frame1, logEntry("TRACKS", trackList("0007", 3, {}))});
  // A logger killed again before it recorded anything.
  std::ofstream((dir / "outputs.part2.lcmlog").string());
  // Not a part: part 3 is missing.
  writeLcmLog((dir / "outputs.part4.lcmlog").string(), {logEntry("TRACKS", trackList("0007", 9, {}))});
  const TrackLog read = readTrackLog(first, "TRACKS");
  EXPECT_EQ(read.parts, 3);
  EXPECT_EQ(read.repeats, 1);
  const auto& frames = read.sequences.at("0007");
  ASSERT_EQ(frames.size(), 3u);
  EXPECT_EQ(frames.at(1).part, 0);
  EXPECT_EQ(frames.at(3).part, 1);
  EXPECT_EQ(frames.at(3).file, (dir / "outputs.part1.lcmlog").string());
  EXPECT_EQ(frames.count(9), 0u);

  // A conflicting list in a later part names both files.
  writeLcmLog((dir / "outputs.part1.lcmlog").string(),
              {logEntry("TRACKS", trackList("0007", 1, {track(1, 99, 20, 30, 40)}))});
  EXPECT_THAT(readError(first), ::testing::AllOf(HasSubstr((dir / "outputs.part1.lcmlog").string() + ": event 0"),
                                                 HasSubstr("the first is event 1 of " + first)));
}

TEST(TrackLog, TheSameFrameOfAnotherSequenceIsNoConflict) {
  const fs::path log = writtenLog({logEntry("TRACKS", trackList("0007", 1, {track(1, 10, 20, 30, 40)})),
                                   logEntry("TRACKS", trackList("0008", 1, {track(1, 11, 20, 30, 40)}))});
  EXPECT_EQ(readError(log), "");
}

TEST(TrackLog, InvalidMessagesAreErrorsNamingTheEventAndTheField) {
  const LogEntry good = logEntry("TRACKS", trackList("0007", 0, {}));
  EXPECT_THAT(readError(writtenLog(
                  {good, logEntry("TRACKS", trackList("0007", 1, {track(1, 0, 0, 10, 10), track(1, 50, 0, 10, 10)}))})),
              HasSubstr("run.lcm: event 1 on TRACKS: field tracks[1].id: id 1 appears twice"));
  EXPECT_THAT(readError(writtenLog({logEntry("TRACKS", trackList("0007", 0, {track(1, std::nanf(""), 0, 10, 10)}))})),
              HasSubstr("event 0 on TRACKS: field tracks[0].box[0]: expected a finite number"));
  EXPECT_THAT(readError(writtenLog({logEntry("TRACKS", trackList("0007", 0, {track(1, 0, 0, -1, 10)}))})),
              HasSubstr("event 0 on TRACKS: field tracks[0].box: negative size"));
}

TEST(TrackLog, UndecodablePayloadsAreErrorsNamingTheEvent) {
  LogEntry trailing = logEntry("TRACKS", trackList("0007", 0, {track(1, 0, 0, 10, 10)}));
  trailing.payload.push_back(0);
  EXPECT_THAT(readError(writtenLog({trailing})),
              HasSubstr("event 0 on TRACKS: track_list_t payload has 1 bytes after the message's end"));
  LogEntry cut = logEntry("TRACKS", trackList("0007", 0, {track(1, 0, 0, 10, 10)}));
  cut.payload.resize(cut.payload.size() - 5);
  EXPECT_THAT(readError(writtenLog({cut})), HasSubstr("event 0 on TRACKS: truncated or corrupt"));
  EXPECT_THAT(readError(writtenLog({logEntry("TRACKS", odamot::testing::frameHeader("0007", 0))})),
              HasSubstr("event 0 on TRACKS: fingerprint"));
}

TEST(TrackLog, ATruncatedLogIsAnError) {
  const fs::path log = writtenLog({logEntry("TRACKS", trackList("0007", 0, {})),
                                   logEntry("TRACKS", trackList("0007", 1, {track(1, 0, 0, 10, 10)}))});
  fs::resize_file(log, fs::file_size(log) - 7);
  EXPECT_THAT(readError(log), HasSubstr("bytes after event 0 on TRACKS are not a complete LCM event (a truncated or "
                                        "corrupt log)"));
}

TEST(TrackLog, APartWhoseLoggerWasKilledMayEndInAnEventCutShort) {
  const fs::path dir = freshDir();
  const fs::path first = dir / "outputs.lcmlog";
  writeLcmLog(first.string(), {logEntry("TRACKS", trackList("0007", 0, {})),
                               logEntry("TRACKS", trackList("0007", 1, {track(1, 0, 0, 10, 10)}))});
  fs::resize_file(first, fs::file_size(first) - 7);
  writeLcmLog((dir / "outputs.part1.lcmlog").string(), {logEntry("TRACKS", trackList("0007", 3, {}))});
  const TrackLog read = readTrackLog(first.string(), "TRACKS");
  EXPECT_EQ(read.parts, 2);
  const auto& frames = read.sequences.at("0007");
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_EQ(frames.count(0), 1u);
  EXPECT_EQ(frames.count(1), 0u) << "the event cut short is left out";
  EXPECT_EQ(frames.count(3), 1u);
  // The last part is still read strictly, and so is a killed part's tail that
  // is not the start of an event.
  const fs::path last = dir / "outputs.part1.lcmlog";
  writeLcmLog(last.string(),
              {logEntry("TRACKS", trackList("0007", 3, {})), logEntry("TRACKS", trackList("0007", 4, {}))});
  fs::resize_file(last, fs::file_size(last) - 3);
  EXPECT_THAT(readError(first), HasSubstr("outputs.part1.lcmlog: the "));
  writeLcmLog(last.string(), {logEntry("TRACKS", trackList("0007", 3, {}))});
  writeLcmLog(first.string(),
              {logEntry("TRACKS", trackList("0007", 0, {})), logEntry("TRACKS", trackList("0007", 1, {}))});
  std::ofstream(first, std::ios::binary | std::ios::app) << "garbage";
  // (LCM 1.4 and later drop the event that garbage follows.)
  EXPECT_THAT(readError(first), ::testing::ContainsRegex("outputs.lcmlog: the [0-9]+ bytes after event [01] on TRACKS "
                                                         "are not a complete LCM event"));
}

TEST(TrackLog, BytesBetweenEventsAreAnError) {
  const std::vector<LogEntry> events{logEntry("TRACKS", trackList("0007", 0, {})),
                                     logEntry("TRACKS", trackList("0007", 1, {})),
                                     logEntry("TRACKS", trackList("0007", 2, {}))};
  const fs::path log = writtenLog({events[0], events[1]});
  const std::string two = odamot::testing::readText(log);
  writeLcmLog(log.string(), events);
  const std::string three = odamot::testing::readText(log);
  // Garbage after event 1 must not pass silently: LCM 1.4 and later drop the
  // event it follows, older versions skip to the next sync word.
  odamot::testing::writeText(log, two + "garbage" + three.substr(two.size()));
  EXPECT_THAT(readError(log), ::testing::ContainsRegex("run.lcm: .*bytes after event [01] on TRACKS are not .*LCM "
                                                       "event \\(a (truncated or )?corrupt log\\)"));
}

TEST(TrackLog, LogsWithoutTrackListsAreErrors) {
  EXPECT_EQ(readError(writtenLog({logEntry("DETECTIONS", trackList("0007", 0, {}))})),
            (freshDir() / "run.lcm").string() + ": no event on channel 'TRACKS'; channels in the log: DETECTIONS");
  const fs::path text = odamot::testing::writeText(freshDir() / "labels.txt", "0 1 Car 0 0 -10 1 2 3 4\n");
  EXPECT_THAT(readError(text), HasSubstr("labels.txt: no event in the log (empty, not an lcm-logger log, or corrupt"));
  EXPECT_THAT(readError(freshDir() / "absent.lcm"), HasSubstr("absent.lcm: no such LCM log file"));
}

TEST(RecordedTracks, OneSequenceInFrameOrder) {
  const fs::path log = writtenLog({logEntry("TRACKS", trackList("0007", 1, {track(3, 10, 20, 30, 40)})),
                                   logEntry("TRACKS", trackList("0007", 0, {})),
                                   logEntry("TRACKS", trackList("0007", 1, {track(3, 10, 20, 30, 40)}))});
  const RecordedTracks recorded = readRecordedTracks(log.string(), "TRACKS");
  EXPECT_EQ(recorded.sequence, "0007");
  EXPECT_EQ(recorded.repeats, 1);
  ASSERT_EQ(recorded.frames.size(), 2u);
  EXPECT_EQ(recorded.frames[0].header.frame, 0);
  ASSERT_EQ(recorded.frames[1].tracks.size(), 1u);
  EXPECT_EQ(recorded.frames[1].tracks[0].id, 3);
}

TEST(RecordedTracks, TwoSequencesAreAnError) {
  const fs::path log =
      writtenLog({logEntry("TRACKS", trackList("0007", 0, {})), logEntry("TRACKS", trackList("0008", 0, {}))});
  EXPECT_THAT([&] { readRecordedTracks(log.string(), "TRACKS"); },
              ::testing::ThrowsMessage<InputError>(
                  HasSubstr("track lists of 2 sequences on TRACKS (0007, 0008); one log, one sequence")));
}

}  // namespace
}  // namespace odamot::nodes
