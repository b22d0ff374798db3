#pragma once

#include <poll.h>

#include <fstream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "launch_config.hpp"
#include "odamot/process/child_process.hpp"

namespace odamot::launch {

// Where a launched process is in its life. The launcher moves it along:
//   kNotStarted -> kStarting   start(): spawned
//   kStarting   -> kRunning    markUp(): heartbeat seen (or log file created, or at once for a tool)
//   kStarting/kRunning -> kStopping   interrupt(): SIGINT sent, waiting for the exit
//   any         -> kExited     reapIfExited() saw it end (on its own, or stopped)
// A process in kExited may be start()ed again: a new instance, same log.
enum class ProcessState { kNotStarted, kStarting, kRunning, kStopping, kExited };

// One process of a launch: its spec, the running instance, and its log, to
// which every line of its stdout and stderr is copied, prefixed
// "<name> out| " or "<name> err| " ("<name> launch| " for the command line
// and the exit).
class ManagedProcess {
 public:
  // Creates (truncates) `log_path`; throws std::runtime_error if it cannot.
  ManagedProcess(ProcessSpec spec, std::string log_path);

  const ProcessSpec& spec() const { return spec_; }
  const std::string& name() const { return spec_.name; }
  ProcessRole role() const { return spec_.role; }
  const std::string& logPath() const { return log_path_; }
  ProcessState state() const { return state_; }
  // Between start() and its exit being seen.
  bool alive() const {
    return state_ == ProcessState::kStarting || state_ == ProcessState::kRunning || state_ == ProcessState::kStopping;
  }
  // How the last instance ended (kExited).
  const std::optional<process::ExitStatus>& exitStatus() const { return exit_status_; }
  // The last instance's CPU time and peak memory, once it has ended.
  const std::optional<process::ResourceUsage>& usage() const { return usage_; }
  // Its resident set size now, while alive.
  std::optional<long> residentKb() const { return alive() ? child_->residentKb() : std::nullopt; }

  // Spawns `argv` (the spec's command, argv[0] resolved to a path) in a
  // process group of its own, with the spec's environment. Throws
  // std::runtime_error if it cannot start or is alive already.
  void start(std::vector<std::string> argv);
  // Starts the exited process again (as start(), with ODAMOT_RESTART=<n> added
  // to its environment, n = 1, 2, ...) and counts it; with `argv`, that
  // command instead of the last one (the recorder's next log part).
  void restart(std::vector<std::string> argv = {});
  // Restarts so far.
  int restarts() const { return restarts_; }
  void markUp();
  // SIGINT to its process group.
  void interrupt();
  // SIGKILL to its process group.
  void kill();

  // Its open output pipes, for poll().
  void addPollFds(std::vector<pollfd>& fds) const;
  // Copies what its stdout and stderr hold to its log.
  void copyOutput();
  // Once it has ended: its exit status (once; the state is then kExited), with
  // the rest of its output copied and the exit written to its log.
  std::optional<process::ExitStatus> reapIfExited();

 private:
  void logLine(const char* stream, const std::string& line);

  ProcessSpec spec_;
  std::string log_path_;
  std::ofstream log_;
  std::unique_ptr<process::ChildProcess> child_;
  std::vector<std::string> argv_;
  int restarts_ = 0;
  ProcessState state_ = ProcessState::kNotStarted;
  std::optional<process::ExitStatus> exit_status_;
  std::optional<process::ResourceUsage> usage_;
};

}  // namespace odamot::launch
