#include <algorithm>
#include <map>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "launch_config.hpp"
#include "odamot_test/files.hpp"

namespace odamot::launch {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

const std::map<std::string, std::string> kBuiltins{
    {"root", "/repo"}, {"bin", "/repo/build/bin"}, {"run_dir", "/repo/logs/r1"}, {"url", ""}, {"prefix", ""}};

std::string writeFile(const std::string& name, const std::string& body) {
  return odamot::testing::writeText(odamot::testing::tempFile(name), body);
}

TEST(LaunchConfig, ShippedProfilesLoadWithTheirVariablesExpanded) {
  for (const char* name : {"lockstep", "realtime"}) {
    const std::string path = std::string(ODAMOT_SOURCE_DIR) + "/config/launch/" + name + ".yaml";
    const LaunchConfig c = LaunchConfig::load(path, {{"source", "/data/0017"}}, kBuiltins);
    ASSERT_EQ(c.processes.size(), 5u) << name;
    EXPECT_EQ(c.processes.front().name, "features");
    EXPECT_EQ(c.processes.back().name, "player");
    const std::vector<std::string>& features = c.processes.front().command;
    EXPECT_EQ(features[2], "/repo/config/fast.yaml") << name;
    // No URL anywhere: the default one, handed to every process.
    EXPECT_THAT(features, ::testing::Contains(c.url));
    EXPECT_THAT(c.url, HasSubstr("udpm://"));
    EXPECT_THAT(c.processes.back().command, ::testing::Contains("/data/0017"));
    for (const ProcessSpec& p : c.processes) {
      for (const std::string& arg : p.command) EXPECT_EQ(arg.find("${"), std::string::npos) << p.name << ": " << arg;
      EXPECT_EQ(p.role, ProcessRole::kNode) << p.name << " reports a heartbeat";
    }
  }
}

TEST(LaunchConfig, TheTwoHostProfilesTogetherRunTheWholeSetOnATtl1Url) {
  std::vector<std::string> names;
  for (const char* name : {"host-tracking", "host-camera"}) {
    const std::string path = std::string(ODAMOT_SOURCE_DIR) + "/config/launch/" + name + ".yaml";
    const LaunchConfig c = LaunchConfig::load(path, {}, kBuiltins);
    EXPECT_THAT(c.url, HasSubstr("ttl=1")) << name;
    for (const ProcessSpec& p : c.processes) {
      names.push_back(p.name);
      EXPECT_THAT(p.command, ::testing::Contains(c.url)) << name << ": " << p.name;
      for (const std::string& arg : p.command) EXPECT_EQ(arg.find("${"), std::string::npos) << p.name << ": " << arg;
    }
  }
  EXPECT_THAT(names, ::testing::UnorderedElementsAre("features", "flow", "tracker", "learner", "player"));
}

TEST(LaunchConfig, RestartPolicyIsReadAndCheckedPerProcess) {
  const std::string path = std::string(ODAMOT_SOURCE_DIR) + "/config/launch/lockstep.yaml";
  const LaunchConfig shipped = LaunchConfig::load(path, {}, kBuiltins);
  std::map<std::string, std::string> policy;
  for (const ProcessSpec& p : shipped.processes) {
    policy[p.name] = p.restart;
    // The stages with state across frames resume from their checkpoints.
    if (p.name == "tracker" || p.name == "learner") {
      EXPECT_THAT(p.command, ::testing::Contains("--state-dir")) << p.name;
    }
  }
  for (const char* stage : {"features", "flow", "tracker", "learner"}) EXPECT_EQ(policy[stage], "on-failure") << stage;
  // lcm-logger is restarted into a new log part.
  EXPECT_EQ(shipped.logger.restart, "on-failure");
  EXPECT_EQ(shipped.logger.max_restarts, 3);
  const std::string bad_logger = writeFile(
      "bad_logger.yaml", "logger:\n  restart: sometimes\nstart_order: [a]\nprocesses:\n  a:\n    command: [x]\n");
  EXPECT_THAT([&] { LaunchConfig::load(bad_logger, {}, kBuiltins); },
              ::testing::ThrowsMessage<ConfigError>(HasSubstr("logger.restart")));
  const std::string own = writeFile("restart.yaml",
                                    "start_order: [a]\nprocesses:\n  a:\n    command: [x]\n"
                                    "    restart: on-failure\n    max_restarts: 5\n    restart_backoff_s: 2\n");
  const ProcessSpec a = LaunchConfig::load(own, {}, kBuiltins).processes.front();
  EXPECT_EQ(a.restart, "on-failure");
  EXPECT_EQ(a.max_restarts, 5);
  EXPECT_EQ(a.restart_backoff_s, 2.0);
  EXPECT_EQ(LaunchConfig::load(writeFile("plain.yaml", "start_order: [a]\nprocesses:\n  a:\n    command: [x]\n"), {},
                               kBuiltins)
                .processes.front()
                .restart,
            "never");
  const std::string bad =
      writeFile("bad_restart.yaml", "start_order: [a]\nprocesses:\n  a:\n    command: [x]\n    restart: always\n");
  EXPECT_THAT([&] { LaunchConfig::load(bad, {}, kBuiltins); },
              ::testing::ThrowsMessage<ConfigError>(HasSubstr("processes.a.restart")));
}

TEST(LaunchConfig, CommandLineUrlAndPrefixWin) {
  auto builtins = kBuiltins;
  builtins["url"] = "udpm://239.255.76.67:9999?ttl=0";
  builtins["prefix"] = "x_";
  const LaunchConfig c =
      LaunchConfig::load(std::string(ODAMOT_SOURCE_DIR) + "/config/launch/lockstep.yaml", {}, builtins);
  EXPECT_EQ(c.url, "udpm://239.255.76.67:9999?ttl=0");
  EXPECT_EQ(c.channel_prefix, "x_");
  EXPECT_THAT(c.processes[0].command, ::testing::Contains("x_"));
}

// The argument after `option` in a command, "" if it has none.
std::string argumentOf(const std::vector<std::string>& command, const std::string& option) {
  const auto it = std::find(command.begin(), command.end(), option);
  return it == command.end() || it + 1 == command.end() ? "" : *(it + 1);
}

TEST(LaunchConfig, EveryProcessGetsTheDedicatedChannelsButARecordedOneStaysOnTheRunsBus) {
  const std::string path = std::string(ODAMOT_SOURCE_DIR) + "/config/launch/realtime.yaml";
  const LaunchConfig shipped = LaunchConfig::load(path, {}, kBuiltins);
  EXPECT_THAT(shipped.dedicated_channels, ::testing::ElementsAre("IMAGE", "FEATURES", "FLOW"));
  for (const ProcessSpec& p : shipped.processes) {
    EXPECT_EQ(argumentOf(p.command, "--dedicated-channels"), "IMAGE,FEATURES,FLOW") << p.name;
  }
  LaunchOverrides recording_images;
  recording_images.logger_channels = std::vector<std::string>{"IMAGE", "TRACKS", "STATUS"};
  const LaunchConfig recorded = LaunchConfig::load(path, {}, kBuiltins, recording_images);
  EXPECT_THAT(recorded.dedicated_channels, ::testing::ElementsAre("FEATURES", "FLOW"));
  EXPECT_THAT(recorded.kept_for_recording, ::testing::ElementsAre("IMAGE"));
  EXPECT_EQ(argumentOf(recorded.processes.back().command, "--dedicated-channels"), "FEATURES,FLOW");
  LaunchOverrides one_bus;
  one_bus.dedicated_channels = std::vector<std::string>{};
  EXPECT_EQ(argumentOf(LaunchConfig::load(path, {}, kBuiltins, one_bus).processes[0].command, "--dedicated-channels"),
            "");
  LaunchOverrides status_alone;
  status_alone.dedicated_channels = std::vector<std::string>{"STATUS"};
  EXPECT_THAT([&] { LaunchConfig::load(path, {}, kBuiltins, status_alone); },
              ThrowsMessage<ConfigError>(HasSubstr("'STATUS' cannot have a bus of its own")));
  EXPECT_THAT(
      [&] {
        LaunchConfig::load(path, {{"dedicated_channels", ""}}, kBuiltins);
      },
      ThrowsMessage<ConfigError>(HasSubstr("use --dedicated-channels")));
}

TEST(LaunchConfig, ANiceValueMayComeFromAVariableAndIsChecked) {
  const std::string path = std::string(ODAMOT_SOURCE_DIR) + "/config/launch/realtime.yaml";
  EXPECT_EQ(LaunchConfig::load(path, {{"features_nice", "4"}}, kBuiltins).processes.front().nice, 4);
  EXPECT_EQ(LaunchConfig::load(path, {{"features_nice", "4"}}, kBuiltins).processes[1].nice, 0);
  for (const char* bad : {"high", "4x", "20"}) {
    EXPECT_THAT(
        [&] {
          LaunchConfig::load(path, {{"features_nice", bad}}, kBuiltins);
        },
        ThrowsMessage<ConfigError>(HasSubstr("processes.features.nice': expected an integer in -20..19")))
        << bad;
  }
}

TEST(LaunchConfig, UnknownVariablesAndKeysAreErrorsNamingThem) {
  const std::string bad_var =
      writeFile("bad_var.yaml", "start_order: [a]\nprocesses:\n  a:\n    command: [x, '${nope}']\n");
  EXPECT_THAT([&] { LaunchConfig::load(bad_var, {}, kBuiltins); },
              ThrowsMessage<ConfigError>(HasSubstr("unknown variable '${nope}'")));
  const std::string ok = writeFile("ok.yaml",
                                   "variables:\n  names: [v]\n  v: '${root}/x'\n"
                                   "start_order: [a]\nprocesses:\n  a:\n    command: [x, '${v}']\n");
  EXPECT_EQ(LaunchConfig::load(ok, {}, kBuiltins).processes[0].command[1], "/repo/x");
  EXPECT_EQ(LaunchConfig::load(ok, {}, kBuiltins).processes[0].role, ProcessRole::kTool);  // no heartbeat
  EXPECT_EQ(LaunchConfig::load(ok, {{"v", "y"}}, kBuiltins).processes[0].command[1], "y");
  EXPECT_THAT(
      [&] {
        LaunchConfig::load(ok, {{"w", "y"}}, kBuiltins);
      },
      ThrowsMessage<ConfigError>(HasSubstr("'w' is not a variable")));
  const std::string typo =
      writeFile("typo.yaml", "start_order: [a]\nprocesses:\n  a:\n    command: [x]\n    requird: false\n");
  EXPECT_THAT([&] { LaunchConfig::load(typo, {}, kBuiltins); },
              ThrowsMessage<ConfigError>(HasSubstr("processes.a.requird")));
  const std::string missing = writeFile("missing.yaml", "start_order: [a, b]\nprocesses:\n  a:\n    command: [x]\n");
  EXPECT_THAT([&] { LaunchConfig::load(missing, {}, kBuiltins); }, ThrowsMessage<ConfigError>(HasSubstr("b")));
  const std::string env =
      writeFile("env.yaml", "start_order: [a]\nprocesses:\n  a:\n    command: [x]\n    env: [NOEQUALS]\n");
  EXPECT_THAT([&] { LaunchConfig::load(env, {}, kBuiltins); }, ThrowsMessage<ConfigError>(HasSubstr("NAME=value")));
}

}  // namespace
}  // namespace odamot::launch
