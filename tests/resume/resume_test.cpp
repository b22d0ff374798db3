// Restart and resume in lockstep: odamot-launch restarts a SIGKILLed node
// (restart: on-failure); the restarted node asks for what it lacks (CONTROL
// RESEND) and the run completes with the uninterrupted run's result file,
// byte for byte. Each node is killed at 3 frames drawn from a seeded RNG.
#include <signal.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <thread>

#include "odamot/common/random.hpp"
#include "odamot/module_status_t.hpp"
#include "odamot/nodes/track_log.hpp"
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

struct KilledRun {
  LaunchRun run;
  std::vector<int> killed_at;  // the frame the node had finished when it was killed
};

// A lockstep run of `frames` frames in which `node` is SIGKILLed once it has
// finished each frame of `kill_after` (its STATUS says so).
KilledRun lockstepKilling(const std::string& name, const std::string& profile, const std::string& source, int frames,
                          const std::string& node, const std::vector<int>& kill_after) {
  KilledRun out;
  out.run.run_dir = scratchDir() / name;
  out.run.prefix = uniqueChannelPrefix() + name + "_";
  transport::TransportParams params;
  params.url = uniqueTestUrl();
  params.channel_prefix = out.run.prefix;
  params.handle_signals = false;
  transport::Node bus("resume-test", params);
  int last_frame = -1;
  bus.subscribe<module_status_t>(transport::channels::kStatus, [&](const module_status_t& s) {
    if (s.module == node) last_frame = std::max(last_frame, s.header.frame);
  });
  process::ChildProcess launcher({binPath("odamot-launch"), "lockstep", "--logs", scratchDir().string(), "--run-id",
                                  name, "--url", uniqueTestUrl(), "--prefix", out.run.prefix, "--no-status", "--set",
                                  "config=" + profile, "--set", "source=" + source, "--set",
                                  "max_frames=" + std::to_string(frames)});
  const std::string exe = "odamot-" + node;
  for (const int frame : kill_after) {
    const auto deadline = std::chrono::steady_clock::now() + seconds(120);
    while (last_frame < frame && std::chrono::steady_clock::now() < deadline && launcher.running()) {
      bus.spinOnce(5);
      launcher.poll();
    }
    const std::optional<pid_t> pid = findProcess(exe, out.run.prefix);
    if (!pid || last_frame < frame) break;
    ::kill(*pid, SIGKILL);
    out.killed_at.push_back(last_frame);
    // Until the launcher has started the next one (a new pid).
    const auto restarted = std::chrono::steady_clock::now() + seconds(30);
    while (std::chrono::steady_clock::now() < restarted) {
      const std::optional<pid_t> now = findProcess(exe, out.run.prefix);
      if (now && *now != *pid) break;
      bus.spinOnce(20);
    }
  }
  out.run.exit_code = launcher.waitExit(seconds(300));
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

// `profile` with a STATUS heartbeat every 20 ms, so that the test sees each
// frame a node finishes (a lockstep frame takes far longer) and kills it after
// that frame, not after a later one or after its FINISHED status.
std::string withFastHeartbeat(const std::string& profile) {
  const std::string path = profile + ".fast_heartbeat.yaml";
  std::ofstream(path) << readFile(profile) << "transport:\n  heartbeat_period_s: 0.02\n";
  return path;
}

void expectResumedRunsEqualTheUninterruptedOne(const std::string& tag, const std::string& base_profile,
                                               const std::string& source, int frames, const std::string& category) {
  const std::string profile = withFastHeartbeat(base_profile);
  const LaunchRun reference =
      launch("lockstep", tag + "_ref",
             {{"config", profile}, {"source", source}, {"max_frames", std::to_string(frames)}}, {}, seconds(300));
  ASSERT_EQ(reference.exit_code, 0) << reference.summary();
  const std::string expected = resultsOf(reference, category);
  ASSERT_FALSE(expected.empty()) << "the uninterrupted run tracked nothing: the comparison would be vacuous";
  uint64_t seed = 1;
  for (const std::string node : {"features", "flow"}) {
    const std::vector<int> at = killFrames(seed++, frames);
    const KilledRun killed = lockstepKilling(tag + "_" + node, profile, source, frames, node, at);
    ASSERT_EQ(killed.killed_at.size(), 3u) << node << " was not killed 3 times; " << killed.run.summary();
    ASSERT_EQ(killed.run.exit_code, 0) << node << ": " << killed.run.summary();
    EXPECT_THAT(killed.run.summary(),
                ::testing::HasSubstr("process " + node + ": exited with code 0 (restarted 3 times)"));
    std::string frames_text;
    for (const int f : killed.killed_at) frames_text += std::to_string(f) + " ";
    ::testing::Test::RecordProperty(node + "_killed_after_frames", frames_text);
    EXPECT_EQ(resultsOf(killed.run, category), expected) << node << " killed after frames " << frames_text;
  }
}

TEST(Resume, SyntheticLockstepKilledNodesResumeWithTheUninterruptedResult) {
  const SyntheticInputs& in = syntheticInputs();
  expectResumedRunsEqualTheUninterruptedOne("synth", in.profile, in.sequence_dir, 10, "car");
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
  expectResumedRunsEqualTheUninterruptedOne("kitti", kittiFiringProfile(), source, 32, "pedestrian");
}

}  // namespace
}  // namespace odamot::testing
