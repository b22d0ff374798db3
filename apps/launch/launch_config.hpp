#pragma once

// A launch profile (config/launch/<profile>.yaml): which processes make up a
// run, with which arguments and environment, in which order, and which of
// them the run needs.

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "odamot/common/config.hpp"
#include "odamot/transport/channels.hpp"

namespace odamot::launch {

// What a launched process is to the run; it decides when the process counts
// as up, whether the run waits for it to finish, and when it is stopped.
enum class ProcessRole {
  // A process that reports a heartbeat on STATUS (ProcessSpec::heartbeat): up
  // once its module reports RUNNING.
  kNode,
  // A process without a heartbeat: up once spawned.
  kTool,
  // The launcher's own lcm-logger: up once it has created its log file; the
  // run does not wait for it to finish; stopped after everything else, so
  // that it records the final statuses.
  kRecorder,
};

struct ProcessSpec {
  std::string name;
  // Executable and arguments, with ${variables} expanded. A bare executable
  // name is looked up next to odamot-launch (build/bin), then on PATH.
  std::vector<std::string> command;
  // Extra environment, "NAME=value" each.
  std::vector<std::string> env;
  // The module name this process reports on STATUS; it counts as started
  // when that heartbeat is seen. Empty: started once spawned.
  std::string heartbeat;
  // A required process that exits non-zero (or is killed) fails the run; the
  // run is complete when every required process has exited with 0.
  bool required = true;
  // kNode with a heartbeat, kTool without (load() sets it).
  ProcessRole role = ProcessRole::kTool;
  // When the process dies (exits non-zero or is killed): never (stay dead; a
  // required process then fails the run) or on-failure (start it again, with
  // ODAMOT_RESTART=<n> in its environment, so that a node resumes from its
  // checkpoint and asks for what it lacks: docs/operations.md, "Restart and resume").
  std::string restart = "never";
  // Restarts at most; one more death fails the run (if required).
  int max_restarts = 3;
  // Seconds before the first restart, doubled for each further one.
  double restart_backoff_s = 0.5;
  // Added to the process's nice value (-20..19; a ${variable} may give it):
  // when the cores are full, a process of higher nice yields them to the
  // others. Raising it needs no privilege, lowering it does (CAP_SYS_NICE).
  int nice = 0;
};

struct LoggerSpec {
  // Record the output channels with lcm-logger into <run dir>/outputs.lcmlog.
  bool enabled = true;
  // Channels recorded (before the prefix): the tracks, the statuses and the
  // low-rate model snapshots, not MODELS (every frame, nearly all the bytes).
  std::vector<std::string> channels{std::string(transport::channels::kTracks),
                                    std::string(transport::channels::kStatus),
                                    std::string(transport::channels::kModelSnapshots)};
  // never, or on-failure: a killed lcm-logger is started again into the next
  // part of the recording, outputs.part<N>.lcmlog (transport::logParts), and
  // summary.txt names the TRACKS frames no part holds.
  std::string restart = "never";
  int max_restarts = 3;
  double restart_backoff_s = 0.5;
};

// What the command line replaces in a profile, where it says so.
struct LaunchOverrides {
  // --log-channels: logger.channels.
  std::optional<std::vector<std::string>> logger_channels;
  // --dedicated-channels: dedicated_channels.
  std::optional<std::vector<std::string>> dedicated_channels;
};

struct LaunchConfig {
  // LCM URL of every process; empty: $LCM_DEFAULT_URL, else the ODAMOT default.
  // After load(): the resolved URL.
  std::string url;
  // Channel prefix of every process.
  std::string channel_prefix;
  // Seconds a process may take to show its heartbeat.
  double start_timeout_s = 60.0;
  // Seconds between SIGINT and SIGKILL when stopping.
  double grace_period_s = 5.0;
  LoggerSpec logger;
  // Channels on a bus of their own (transport::TransportParams::
  // dedicated_channels), comma-separated in the variable
  // ${dedicated_channels} that the profiles pass to every process. After
  // load(): without the recorded ones (lcm-logger listens on the run's bus).
  std::vector<std::string> dedicated_channels;
  // Channels the profile dedicates that stay on the run's bus to be recorded.
  std::vector<std::string> kept_for_recording;
  // In start order.
  std::vector<ProcessSpec> processes;

  // Reads `path`. ${name} in commands and env is replaced by the file's
  // `variables` (as `overrides` set them) and the `builtins` (run_dir, root,
  // bin). `url`, `prefix` and `dedicated_channels` are variables too: the
  // resolved URL and prefix, where non-empty builtins "url" and "prefix" (the
  // command line) win over the file's, and the dedicated channels. An
  // unknown variable is a ConfigError naming the key.
  static LaunchConfig load(const std::string& path, const std::map<std::string, std::string>& overrides,
                           const std::map<std::string, std::string>& builtins,
                           const LaunchOverrides& command_line = {});
};

// Replaces every ${name}; throws ConfigError(where + ...) for an unknown one.
std::string expandVariables(const std::string& text, const std::map<std::string, std::string>& variables,
                            const std::string& where);

}  // namespace odamot::launch
