// Restart and resume in lockstep: odamot-launch restarts a SIGKILLed node
// (restart: on-failure); the restarted node takes up its checkpoint (tracker,
// learner), asks for what it lacks (CONTROL RESEND) and the run completes with
// the uninterrupted run's result file, byte for byte. Each of the four nodes
// is killed at 3 frames drawn from a seeded RNG. A killed lcm-logger is
// restarted into a new log part, and the parts read as one log miss exactly
// the frames summary.txt names.
#include <signal.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <thread>

#include "odamot/common/random.hpp"
#include "odamot/features_t.hpp"
#include "odamot/flow_t.hpp"
#include "odamot/model_set_t.hpp"
#include "odamot/nodes/track_log.hpp"
#include "odamot/track_list_t.hpp"
#include "odamot/transport/node.hpp"
#include "odamot_test/pipeline_runs.hpp"
#include "odamot_test/shared_data.hpp"

namespace odamot::testing {
namespace {

using std::chrono::milliseconds;
using std::chrono::seconds;

// 3 distinct frames in [1, frames - 2], from the seed.
std::vector<int> killFrames(uint64_t seed, int frames) {
  Rng rng(seed);
  std::set<int> picked;
  while (picked.size() < 3) picked.insert(1 + static_cast<int>(rng.below(static_cast<uint64_t>(frames - 2))));
  return {picked.begin(), picked.end()};
}

// SIGKILL process `exe` once module `watched` has published its output of
// frame `after` (FEATURES, FLOW, TRACKS or MODELS: the output itself, not the
// once-a-second STATUS, which may come frames later, after the node's exit).
// With `hold_player`, the player is stopped (SIGSTOP) once `watched` has
// published one more frame after the kill, and continued once the killed
// process runs again: the restart then comes before the run's end however
// fast the machine is, and at least one frame is published while it is down.
struct Kill {
  int after;
  std::string exe;
  std::string watched;
  bool hold_player = false;
};

struct KilledRun {
  LaunchRun run;
  // Per process, the frames its module had finished when it was killed.
  std::map<std::string, std::vector<int>> killed_at;
};

// A lockstep run of `frames` frames of launch profile `launch_profile` with
// the kills of `schedule`, in order.
KilledRun lockstepKilling(const std::string& name, const std::string& launch_profile, const std::string& profile,
                          const std::string& source, int frames, const std::vector<Kill>& schedule) {
  KilledRun out;
  out.run.run_dir = scratchDir() / name;
  out.run.prefix = uniqueChannelPrefix() + name + "_";
  transport::TransportParams params;
  params.url = uniqueTestUrl();
  params.channel_prefix = out.run.prefix;
  params.handle_signals = false;
  // The run's large channels on their own buses, as the shipped profiles put them; this
  // watcher listens where the nodes publish.
  const std::string dedicated = "IMAGE,FEATURES,FLOW";
  params.dedicated_channels = transport::TransportParams::channelList(dedicated, "dedicated");
  transport::Node bus("resume-test", params);
  std::map<std::string, int> last_frame;
  auto track = [&](const std::string& module, const header_t& header) {
    const auto [it, first] = last_frame.emplace(module, header.frame);
    if (!first) it->second = std::max(it->second, header.frame);
  };
  namespace channels = transport::channels;
  bus.subscribe<features_t>(channels::kFeatures, [&](const features_t& m) { track("features", m.header); });
  bus.subscribe<flow_t>(channels::kFlow, [&](const flow_t& m) { track("flow", m.header); });
  bus.subscribe<track_list_t>(channels::kTracks, [&](const track_list_t& m) { track("tracker", m.header); });
  bus.subscribe<model_set_t>(channels::kModels, [&](const model_set_t& m) { track("learner", m.header); });
  auto finished = [&](const std::string& module) {
    const auto it = last_frame.find(module);
    return it == last_frame.end() ? -1 : it->second;
  };
  process::ChildProcess launcher({binPath("odamot-launch"), launch_profile, "--logs", scratchDir().string(), "--run-id",
                                  name, "--url", uniqueTestUrl(), "--prefix", out.run.prefix, "--dedicated-channels",
                                  dedicated, "--no-status", "--set", "config=" + profile, "--set", "source=" + source,
                                  "--set", "max_frames=" + std::to_string(frames)});
  for (const Kill& kill : schedule) {
    const auto deadline = std::chrono::steady_clock::now() + seconds(120);
    while (finished(kill.watched) < kill.after && std::chrono::steady_clock::now() < deadline && launcher.running()) {
      bus.spinOnce(5);
      launcher.poll();
    }
    const std::optional<pid_t> pid = findProcess(kill.exe, out.run.prefix);
    if (!pid || finished(kill.watched) < kill.after) break;
    ::kill(*pid, SIGKILL);
    const int killed_after = finished(kill.watched);
    out.killed_at[kill.exe].push_back(killed_after);
    std::optional<pid_t> held;
    if (kill.hold_player) {
      const auto published = std::chrono::steady_clock::now() + seconds(30);
      while (finished(kill.watched) <= killed_after && std::chrono::steady_clock::now() < published &&
             launcher.running()) {
        bus.spinOnce(5);
        launcher.poll();
      }
      held = findProcess("odamot-player", out.run.prefix);
      if (held) ::kill(*held, SIGSTOP);
    }
    // Until the launcher has started the next one (a new pid).
    const auto restarted = std::chrono::steady_clock::now() + seconds(30);
    while (std::chrono::steady_clock::now() < restarted) {
      const std::optional<pid_t> now = findProcess(kill.exe, out.run.prefix);
      if (now && *now != *pid) break;
      bus.spinOnce(20);
    }
    if (held) {
      // Time for the new process to subscribe: a frame it still misses is
      // one more that summary.txt names, which the test allows.
      std::this_thread::sleep_for(milliseconds(300));
      ::kill(*held, SIGCONT);
    }
  }
  out.run.exit_code = launcher.waitExit(seconds(600));
  return out;
}

std::string resultsOf(const LaunchRun& run, const std::string& category) {
  const fs::path out = run.run_dir / "results";
  process::ChildProcess tool({binPath("odamot-log-results"), "--log", run.log(), "--prefix", run.prefix, "--out",
                              out.string(), "--class", category});
  EXPECT_EQ(tool.waitExit(seconds(60)), 0);
  const auto recorded = nodes::readRecordedTracks(run.log(), run.prefix + "TRACKS");
  return readFile(out / (recorded.sequence + ".txt"));
}

// The uninterrupted run's result file. Each run of `runs` kills each of its
// nodes after 3 frames drawn from a seeded RNG (several nodes in one run: the
// suite must stay short), and gives that file byte for byte.
std::string expectResumedRunsEqualTheUninterruptedOne(const std::string& tag, const std::string& profile,
                                                      const std::string& source, int frames,
                                                      const std::string& category,
                                                      const std::vector<std::vector<std::string>>& runs) {
  const LaunchRun reference =
      launch("lockstep", tag + "_ref",
             {{"config", profile}, {"source", source}, {"max_frames", std::to_string(frames)}}, {}, seconds(600));
  EXPECT_EQ(reference.exit_code, 0) << reference.summary();
  const std::string expected = resultsOf(reference, category);
  EXPECT_FALSE(expected.empty()) << "the uninterrupted run tracked nothing: the comparison would be vacuous";
  if (expected.empty()) return expected;
  const std::vector<std::string> all = {"features", "flow", "tracker", "learner"};
  for (const std::vector<std::string>& nodes : runs) {
    std::vector<Kill> schedule;
    std::string name = tag;
    for (const std::string& node : nodes) {
      // Each node's own seed, whichever run it is killed in.
      const auto seed = static_cast<uint64_t>(std::find(all.begin(), all.end(), node) - all.begin()) + 1;
      for (const int frame : killFrames(seed, frames)) schedule.push_back({frame, "odamot-" + node, node});
      name += "_" + node;
    }
    // In frame order; at one frame, in the order of the pipeline.
    std::stable_sort(schedule.begin(), schedule.end(), [](const Kill& a, const Kill& b) { return a.after < b.after; });
    const KilledRun killed = lockstepKilling(name, "lockstep", profile, source, frames, schedule);
    EXPECT_EQ(killed.run.exit_code, 0) << killed.run.summary();
    std::string frames_text;
    for (const std::string& node : nodes) {
      const auto it = killed.killed_at.find("odamot-" + node);
      const std::vector<int> at = it == killed.killed_at.end() ? std::vector<int>{} : it->second;
      EXPECT_EQ(at.size(), 3u) << node << " was not killed 3 times; " << killed.run.summary();
      EXPECT_THAT(killed.run.summary(),
                  ::testing::HasSubstr("process " + node + ": exited with code 0 (restarted 3 times)"));
      std::string text;
      for (const int f : at) text += std::to_string(f) + " ";
      ::testing::Test::RecordProperty(node + "_killed_after_frames", text);
      frames_text += node + " after " + text;
      if (node == "tracker" || node == "learner") {
        // It went on from its checkpoint, not from scratch.
        EXPECT_THAT(readFile(killed.run.run_dir / (node + ".log")),
                    ::testing::ContainsRegex("restarted; resuming after frame [0-9]+ \\("))
            << node;
      }
    }
    EXPECT_EQ(resultsOf(killed.run, category), expected) << "killed: " << frames_text;
  }
  return expected;
}

// The frames of summary.txt's "TRACKS frames missing ...: 3, 5-7" line.
std::set<int> missingFramesOf(const std::string& summary) {
  const std::string key = "recording: TRACKS frames missing (published while lcm-logger was down): ";
  const std::size_t at = summary.find(key);
  EXPECT_NE(at, std::string::npos) << summary;
  std::set<int> frames;
  if (at == std::string::npos) return frames;
  std::stringstream list(summary.substr(at + key.size(), summary.find('\n', at) - at - key.size()));
  for (std::string range; std::getline(list, range, ',');) {
    if (range.find("none") != std::string::npos) break;
    const std::size_t dash = range.find('-');
    const int first = std::stoi(range.substr(0, dash));
    const int last = dash == std::string::npos ? first : std::stoi(range.substr(dash + 1));
    for (int f = first; f <= last; ++f) frames.insert(f);
  }
  return frames;
}

// The rows of a KITTI result file whose frame (first column) is in `frames`.
std::string rowsOfFrames(const std::string& results, const std::set<int>& frames) {
  std::stringstream in(results);
  std::string out;
  for (std::string line; std::getline(in, line);) {
    if (frames.count(std::stoi(line.substr(0, line.find(' '))))) out += line + "\n";
  }
  return out;
}

// lcm-logger is killed once, after TRACKS(1): the launcher restarts it into
// outputs.part1.lcmlog (after 0.75 s; the player is held from TRACKS(2) until
// then, so that frames are published meanwhile and the restart comes before
// the run's end on any machine) and names the frames neither part holds;
// odamot-log-results reads the parts as one log, and its result is the
// uninterrupted run's without exactly those frames.
void expectARestartedLoggerMissesOnlyTheFramesItNames(const std::string& tag, const std::string& profile,
                                                      const std::string& source, int frames,
                                                      const std::string& category, const std::string& expected) {
  std::string text = readFile(fs::path(ODAMOT_SOURCE_DIR) / "config/launch/lockstep.yaml");
  const std::string backoff = "  restart_backoff_s: 0.5\n";
  ASSERT_NE(text.find("logger:"), std::string::npos);
  const std::size_t at = text.find(backoff, text.find("logger:"));
  ASSERT_LT(at, text.find("processes:")) << "config/launch/lockstep.yaml's logger has no restart_backoff_s";
  text.replace(at, backoff.size(), "  restart_backoff_s: 0.75\n");
  const fs::path launch_profile = scratchDir() / "lockstep_slow_logger_restart.yaml";
  std::ofstream(launch_profile) << text;

  const KilledRun killed = lockstepKilling(tag + "_logger", launch_profile.string(), profile, source, frames,
                                           {{1, "lcm-logger", "tracker", true}});
  ASSERT_EQ(killed.killed_at.size(), 1u) << killed.run.summary();
  ASSERT_EQ(killed.run.exit_code, 0) << killed.run.summary();
  const std::string summary = killed.run.summary();
  EXPECT_THAT(summary, ::testing::HasSubstr("process lcm-logger: exited with code 0 (restarted 1 times)"));
  EXPECT_THAT(summary, ::testing::HasSubstr("recording: 2 parts: outputs.lcmlog outputs.part1.lcmlog"));
  const std::set<int> missing = missingFramesOf(summary);
  EXPECT_FALSE(missing.empty()) << "no frame was published while lcm-logger was down: " << summary;

  const nodes::TrackLog log = nodes::readTrackLog(killed.run.log(), killed.run.prefix + "TRACKS");
  EXPECT_EQ(log.parts, 2);
  std::set<int> recorded;
  for (const auto& [frame, list] : log.sequences.begin()->second) recorded.insert(frame);
  std::set<int> all;
  for (int f = 0; f < frames; ++f) all.insert(f);
  std::set<int> both = recorded;
  both.insert(missing.begin(), missing.end());
  EXPECT_EQ(both, all) << "every frame is in a part or named missing";
  for (const int f : missing) EXPECT_EQ(recorded.count(f), 0u) << "frame " << f << " is recorded and named missing";
  EXPECT_EQ(resultsOf(killed.run, category), rowsOfFrames(expected, recorded));
}

TEST(Resume, SyntheticLockstepKilledNodesResumeWithTheUninterruptedResult) {
  const SyntheticInputs& in = syntheticInputs();
  const std::string expected = expectResumedRunsEqualTheUninterruptedOne(
      "synth", in.profile, in.sequence_dir, 10, "car", {{"features", "flow", "tracker", "learner"}});
  expectARestartedLoggerMissesOnlyTheFramesItNames("synth", in.profile, in.sequence_dir, 10, "car", expected);
}

// The profile of tests/replay's KITTI test: the INRIA model with the
// calibration fitted on 0017 and threshold 0.3, so 32 frames track something.
std::string kittiFiringProfile() {
  const std::string path = (scratchDir() / "kitti_inria.yaml").string();
  std::ofstream(path) << "runtime:\n  opencv_threads: 1\n"
                      << "detector:\n  model: /usr/share/doc/opencv-doc/examples/dpm/data/inriaperson.xml\n"
                      << "  category: pedestrian\n  calibration: [1.7837, 5.5544, 4.1694, 19.3443]\n"
                      << "features:\n  fhog:\n    levels_per_octave: 5\n    upsampled_octave: false\n"
                      << "  proposals:\n    method: dense_windows\n"
                      << "flow:\n  method: dis\n  dis_preset: fast\n"
                      << "tracker:\n  odamot:\n    detection_threshold: 0.3\n";
  return path;
}

TEST(Resume, KittiLockstepKilledNodesResumeWithTheUninterruptedResult) {
  ODAMOT_REQUIRE_SHARED("data/kitti_tracking/training/image_02/0017");
  const std::string source = (sharedDir() / "data/kitti_tracking/training/image_02/0017").string();
  // One run that kills each of the four nodes 3 times (12 kills).
  expectResumedRunsEqualTheUninterruptedOne("kitti", kittiFiringProfile(), source, 32, "pedestrian",
                                            {{"features", "flow", "tracker", "learner"}});
}

}  // namespace
}  // namespace odamot::testing
