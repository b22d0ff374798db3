// Faults with the real processes over real udpm: bad messages are counted and
// survived; a required process that dies stops the whole set.
// (The player's re-send after a lost message is tested at the player level,
// tests/transport_player, against a node that withholds an ACK.)
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <thread>

#include "odamot/features_t.hpp"
#include "odamot/image_t.hpp"
#include "odamot/transport.hpp"
#include "odamot_test/messages.hpp"
#include "odamot_test/pipeline_runs.hpp"

namespace odamot::testing {
namespace {

using process::ChildProcess;

using std::chrono::milliseconds;
using std::chrono::seconds;
using ::testing::HasSubstr;

// The bus of this test, from this process: statuses of the nodes.
class Bus {
 public:
  explicit Bus(const std::string& prefix) : node_("faults-test", params(prefix)) {
    node_.subscribe<module_status_t>(transport::channels::kStatus,
                                     [this](const module_status_t& s) { statuses_[s.module].push_back(s); });
  }
  static transport::TransportParams params(const std::string& prefix) {
    transport::TransportParams p;
    p.url = uniqueTestUrl();
    p.channel_prefix = prefix;
    p.handle_signals = false;
    return p;
  }
  // Spins until `done` or the timeout; returns done().
  bool spinUntil(const std::function<bool()>& done, milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (!done() && std::chrono::steady_clock::now() < deadline) node_.spinOnce(20);
    return done();
  }
  const std::vector<module_status_t>& statuses(const std::string& module) { return statuses_[module]; }
  transport::Node& node() { return node_; }

 private:
  transport::Node node_;
  std::map<std::string, std::vector<module_status_t>> statuses_;
};

features_t validFeatures(const std::string& sequence, int frame) {
  return proposalFeatures(frameHeader(sequence, frame), 480, 160);
}

TEST(Faults, ANodeFedGarbageKeepsRunningAndCountsEveryBadMessage) {
  const std::string prefix = uniqueChannelPrefix() + "garbage_";
  Bus bus(prefix);
  process::SpawnOptions capture;
  capture.capture_output = true;
  ChildProcess tracker({binPath("odamot-tracker"), "--config", syntheticInputs().profile, "--lcm-url", uniqueTestUrl(),
                        "--prefix", prefix},
                       capture);
  ASSERT_TRUE(bus.spinUntil([&] { return !bus.statuses("tracker").empty(); }, seconds(30))) << "no heartbeat";

  auto publish = [&](std::string_view channel, const std::vector<uint8_t>& bytes) {
    bus.node().publishRaw(channel, bytes.data(), bytes.size());
  };
  namespace channels = transport::channels;
  // The first valid message fixes the node's sequence.
  publish(channels::kFeatures, transport::encodeMessage(validFeatures("seqA", 0)));
  std::vector<uint8_t> garbage(300);
  for (std::size_t i = 0; i < garbage.size(); ++i) garbage[i] = static_cast<uint8_t>(i * 37 + 11);
  publish(channels::kFeatures, garbage);
  publish(channels::kFlow, {1, 2, 3});
  // Another type's fingerprint.
  publish(channels::kModels, transport::encodeMessage(rawImage(frameHeader("seqA", 0), 1, 1, 0)));
  std::vector<uint8_t> truncated = transport::encodeMessage(validFeatures("seqA", 1));
  truncated.resize(truncated.size() - 9);
  publish(channels::kFeatures, truncated);
  features_t nan = validFeatures("seqA", 2);
  nan.boxes[0][1] = std::numeric_limits<float>::quiet_NaN();
  publish(channels::kFeatures, transport::encodeMessage(nan));
  publish(channels::kFeatures, transport::encodeMessage(validFeatures("seqB", 3)));
  constexpr int kBad = 6;

  ASSERT_TRUE(bus.spinUntil(
      [&] { return !bus.statuses("tracker").empty() && bus.statuses("tracker").back().errors >= kBad; }, seconds(20)));
  std::set<std::string> errors;
  for (const module_status_t& s : bus.statuses("tracker")) errors.insert(s.last_error);
  const std::string all = [&] {
    std::string text;
    for (const std::string& e : errors) text += e + "\n";
    return text;
  }();
  EXPECT_THAT(all, HasSubstr("is not features_t's"));
  EXPECT_THAT(all, HasSubstr("too short"));
  EXPECT_THAT(all, HasSubstr("is not model_set_t's"));
  EXPECT_THAT(all, HasSubstr("truncated or corrupt"));
  EXPECT_THAT(all, HasSubstr("expected a finite number"));
  EXPECT_THAT(all, HasSubstr("of sequence 'seqB', but this node serves sequence 'seqA'"));
  // Still alive, still beating, and it stops cleanly.
  EXPECT_FALSE(tracker.waitExit(milliseconds(0)).has_value());
  const std::size_t beats = bus.statuses("tracker").size();
  EXPECT_TRUE(bus.spinUntil([&] { return bus.statuses("tracker").size() > beats; }, seconds(5)));
  EXPECT_EQ(bus.statuses("tracker").back().state, int8_t{module_status_t::STATE_RUNNING});
  EXPECT_EQ(bus.statuses("tracker").back().errors, kBad);
  tracker.signal(SIGINT);
  EXPECT_EQ(tracker.waitExit(seconds(10)), 0);
  // STATUS holds the last error only; the log (stderr) holds every one.
  std::vector<std::string> logged;
  const auto deadline = std::chrono::steady_clock::now() + seconds(10);
  while (tracker.errors()->open() && std::chrono::steady_clock::now() < deadline) {
    tracker.errors()->drain([&](const std::string& line) {
      if (line.find("tracker: error: ") != std::string::npos) logged.push_back(line);
    });
  }
  EXPECT_EQ(logged.size(), static_cast<size_t>(kBad)) << all;
}

// odamot-launch's command line: `profile` at real rate on the synthetic
// sequence at a fifth of its speed (5 s of input, time to act mid-run).
std::vector<std::string> realRateAtAFifth(const std::string& profile, const std::string& run_name,
                                          const std::string& prefix) {
  const SyntheticInputs& in = syntheticInputs();
  return std::vector<std::string>({binPath("odamot-launch"), profile, "--logs", scratchDir().string(), "--run-id",
                                   run_name, "--url", uniqueTestUrl(), "--prefix", prefix, "--no-status", "--set",
                                   "config=" + in.profile, "--set", "source=" + in.sequence_dir, "--set", "speed=0.2"});
}

// Spins until `module` reports a processed frame (at most 60 s).
bool processedAFrame(Bus& bus, const std::string& module) {
  return bus.spinUntil(
      [&] { return !bus.statuses(module).empty() && bus.statuses(module).back().frames_processed >= 1; }, seconds(60));
}

// The shipped real-rate profile with every `restart: on-failure` made `restart: never`.
std::string realtimeProfileWithoutRestarts() {
  std::string text = readFile(fs::path(ODAMOT_SOURCE_DIR) / "config/launch/realtime.yaml");
  int replaced = 0;
  for (std::size_t at; (at = text.find("restart: on-failure")) != std::string::npos; ++replaced) {
    text.replace(at, std::string("restart: on-failure").size(), "restart: never");
  }
  EXPECT_GE(replaced, 4) << "config/launch/realtime.yaml no longer restarts the four stages";
  const fs::path file = scratchDir() / "realtime_never_restart.yaml";
  std::ofstream(file) << text;
  return file.string();
}

TEST(Faults, KillingARequiredNodeMidRunStopsTheSetAndNamesIt) {
  const std::string run_name = "kill";
  const std::string prefix = uniqueChannelPrefix() + run_name + "_";
  Bus bus(prefix);
  // A profile whose processes are not restarted (restart: never).
  ChildProcess launcher(realRateAtAFifth(realtimeProfileWithoutRestarts(), run_name, prefix));
  ASSERT_TRUE(processedAFrame(bus, "tracker"));
  const std::optional<pid_t> tracker = findProcess("odamot-tracker", prefix);
  ASSERT_TRUE(tracker) << "odamot-tracker of this run not found in /proc";
  ::kill(*tracker, SIGKILL);

  const std::optional<int> code = launcher.waitExit(seconds(30));
  ASSERT_TRUE(code.has_value()) << "odamot-launch did not stop the set";
  EXPECT_EQ(*code, 1);
  const std::string summary = readFile(scratchDir() / run_name / "summary.txt");
  EXPECT_THAT(summary, HasSubstr("FAILED: required process 'tracker' was killed by signal 9"));
  EXPECT_THAT(summary, ::testing::Not(HasSubstr("still running")));
  for (const char* exe : {"odamot-features", "odamot-flow", "odamot-learner", "odamot-player"}) {
    EXPECT_FALSE(findProcess(exe, prefix)) << exe << " outlived the launcher";
  }
}

TEST(Faults, AtRealRateAKilledFeaturesNodeIsRestartedTheLostFramesCountedAndTheRunGoesOn) {
  const std::string run_name = "restart";
  const std::string prefix = uniqueChannelPrefix() + run_name + "_";
  Bus bus(prefix);
  // 2 frames a second: the restart (0.5 s backoff, then the start-up) costs frames.
  ChildProcess launcher(realRateAtAFifth("realtime", run_name, prefix));
  ASSERT_TRUE(processedAFrame(bus, "features"));
  const std::optional<pid_t> features = findProcess("odamot-features", prefix);
  ASSERT_TRUE(features) << "odamot-features of this run not found in /proc";
  ::kill(*features, SIGKILL);

  // The bus keeps listening meanwhile, so that the tracker's last status is its final one.
  std::optional<int> code;
  bus.spinUntil([&] { return (code = launcher.waitExit(milliseconds(0))).has_value(); }, seconds(90));
  ASSERT_TRUE(code.has_value()) << "odamot-launch did not end";
  const std::string summary = readFile(scratchDir() / run_name / "summary.txt");
  EXPECT_EQ(*code, 0) << summary;
  EXPECT_THAT(summary, HasSubstr("process features: exited with code 0 (restarted 1 times)"));
  // Every frame is accounted for by the tracker: tracked, or dropped (the
  // ones lost while features was down).
  ASSERT_FALSE(bus.statuses("tracker").empty());
  const module_status_t& tracker = bus.statuses("tracker").back();
  EXPECT_EQ(tracker.frames_processed + tracker.frames_dropped, 10) << summary;
  EXPECT_GE(tracker.frames_dropped, 1) << "no frame was lost while features was down: " << summary;
}

// Gone, or a zombie nobody reaps (in a container, pid 1 may not).
bool ended(pid_t pid) {
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string pid_field, command, state;
  return !(stat >> pid_field >> command >> state) || state == "Z";
}

TEST(Faults, ALauncherKilledWithSigkillTakesEveryProcessItStartedWithIt) {
  const std::string run_name = "orphans";
  const std::string prefix = uniqueChannelPrefix() + run_name + "_";
  Bus bus(prefix);
  ChildProcess launcher(realRateAtAFifth("realtime", run_name, prefix));
  ASSERT_TRUE(processedAFrame(bus, "tracker"));
  std::map<std::string, pid_t> started;
  for (const char* exe :
       {"odamot-features", "odamot-flow", "odamot-tracker", "odamot-learner", "odamot-player", "lcm-logger"}) {
    const std::optional<pid_t> pid = findProcess(exe, prefix);
    ASSERT_TRUE(pid) << exe << " of this run not found in /proc";
    started[exe] = *pid;
  }
  // No SIGINT, no clean-up of its own: what a kill -9 or the OOM killer does.
  launcher.signal(SIGKILL);
  ASSERT_EQ(launcher.waitExit(seconds(10)), 128 + SIGKILL);
  const auto deadline = std::chrono::steady_clock::now() + seconds(10);
  for (const auto& [exe, pid] : started) {
    while (!ended(pid) && std::chrono::steady_clock::now() < deadline) std::this_thread::sleep_for(milliseconds(20));
    EXPECT_TRUE(ended(pid)) << exe << " (pid " << pid << ") outlived its killed launcher";
  }
}

TEST(Faults, AProcessThatIgnoresSigintIsKilledAfterTheGracePeriod) {
  // Real processes without a heartbeat: one ignores SIGINT, a required one fails.
  const fs::path file = scratchDir() / "stubborn.yaml";
  std::ofstream(file) << "grace_period_s: 1\nlogger:\n  enabled: false\n"
                      << "start_order: [stubborn, failing]\nprocesses:\n"
                      << "  stubborn:\n    command: [bash, -c, \"trap '' INT; sleep 60\"]\n    required: false\n"
                      << "  failing:\n    command: [bash, -c, 'sleep 0.5; echo giving up >&2; exit 3']\n";
  const auto start = std::chrono::steady_clock::now();
  const LaunchRun run = launch(file.string(), "stubborn", {}, {}, seconds(30));
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_LT(std::chrono::steady_clock::now() - start, seconds(20));
  const std::string summary = run.summary();
  EXPECT_THAT(summary, HasSubstr("FAILED: required process 'failing' exited with code 3"));
  EXPECT_THAT(summary, HasSubstr("process stubborn: was killed by signal 9"));
  EXPECT_THAT(readFile(run.run_dir / "failing.log"), HasSubstr("failing err| giving up"));
}

// A process that says FINISHED on STATUS and then dies has done its work:
// started again, it would wait for frames nobody sends. One that dies
// unfinished is restarted. Both are real processes on the run's bus (Python
// with the generated message types): "finisher" finishes, then dies;
// "crasher" dies unfinished, and finishes once restarted.
TEST(Faults, ANodeKilledAfterItsFinishedStatusIsNotRestarted) {
  const fs::path script = scratchDir() / "finish_then_die.py";
  std::ofstream(script) << "import os, signal, sys, time\n"
                        << "import lcm\n"
                        << "from odamot import module_status_t\n"
                        << "url, prefix, module, when = sys.argv[1:5]\n"
                        << "finishes = when == 'always' or 'ODAMOT_RESTART' in os.environ\n"
                        << "bus = lcm.LCM(url)\n"
                        << "for state in [1] * 10 + [2 if finishes else 1] * 5:\n"
                        << "    s = module_status_t()\n"
                        << "    s.header.sequence = 'synthetic'\n"
                        << "    s.module = module\n"
                        << "    s.state = state\n"
                        << "    bus.publish(prefix + 'STATUS', s.encode())\n"
                        << "    time.sleep(0.05)\n"
                        << "os.kill(os.getpid(), signal.SIGKILL)\n";
  auto process = [&](const std::string& name, const std::string& finishes) {
    return "  " + name + ":\n    command: [" + venvTool("python") + ", " + script.string() +
           ", \"${url}\", \"${prefix}\", " + name + ", " + finishes + "]\n    heartbeat: " + name +
           "\n    restart: on-failure\n    max_restarts: 1\n    restart_backoff_s: 0.1\n";
  };
  const fs::path profile = scratchDir() / "finish_then_die.yaml";
  std::ofstream(profile) << "logger:\n  enabled: false\nstart_order: [finisher, crasher]\nprocesses:\n"
                         << process("finisher", "always") << process("crasher", "when_restarted");
  const LaunchRun run = launch(profile.string(), "finish_then_die", {}, {}, seconds(60));
  const std::string summary = run.summary();
  ASSERT_TRUE(run.exit_code.has_value()) << "odamot-launch did not end: " << summary;
  EXPECT_EQ(*run.exit_code, 0) << summary;
  EXPECT_THAT(summary, HasSubstr("process finisher: was killed by signal 9 (Killed)\n"));
  EXPECT_THAT(summary, HasSubstr("process crasher: was killed by signal 9 (Killed) (restarted 1 times)\n"));
}

}  // namespace
}  // namespace odamot::testing
