#pragma once

#include <fstream>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "launch_config.hpp"
#include "managed_process.hpp"
#include "odamot/process/child_process.hpp"
#include "odamot/transport/node.hpp"
#include "status_board.hpp"

namespace odamot::launch {

// What became of a run.
struct LaunchResult {
  int exit_code = 0;
  std::string message;
};

// Starts a LaunchConfig's processes in order (each once it is up: a node
// once its heartbeat is on STATUS), records the output channels with
// lcm-logger, copies every process's stdout and stderr, line by line and
// prefixed, to <run dir>/<name>.log, prints a live status line, and stops
// everything with SIGINT, then SIGKILL after the grace period:
// - when every required process has exited with 0 (the run is complete);
// - when a required process dies (exits non-zero or is killed): exit code 1,
//   naming it;
// - on SIGINT or SIGTERM to the launcher: exit code 130.
// On the way out it writes <run dir>/summary.txt: every module's last status,
// and every process's CPU time and peak memory. While the run goes, it
// samples each process's resident memory once a second into
// <run dir>/memory.tsv (elapsed_s, process, rss_kb, frames_processed), so
// that growth over a sequence shows.
//
// Each process is a ManagedProcess, a small state machine; what happens when
// one ends is decided in one place, onExit().
class Launcher {
 public:
  Launcher(LaunchConfig config, std::string run_dir, std::string bin_dir, std::string logger_exe, bool live_status);
  ~Launcher();
  LaunchResult run();

 private:
  // The lcm-logger process of config_.logger (role kRecorder), recording
  // into part `part` (0 at the start, N after the Nth restart).
  ProcessSpec recorderSpec(int part = 0) const;
  // Starts `spec` and waits until it is up (isUp), has ended, or
  // start_timeout_s has passed (an error naming it).
  void startAndWait(const ProcessSpec& spec);
  bool isUp(const ManagedProcess& process) const;
  // Its module's last STATUS said FINISHED: dead after that, it is done, not
  // failed (never restarted).
  bool reportedFinished(const ManagedProcess& process) const;
  // Reads output, STATUS and exits for up to `timeout_ms`. Returns the
  // failure of the run (a required process died), if any.
  std::optional<std::string> pump(int timeout_ms);
  // Decides what an exit means: the failure of the run, a restart (the
  // process's restart policy; never after the node's FINISHED status), or
  // nothing.
  std::optional<std::string> onExit(ManagedProcess& process, const process::ExitStatus& status);
  // Starts the processes whose restart is due.
  void restartDue();
  bool complete() const;
  void stopAll();
  void stop(const std::vector<ManagedProcess*>& processes);
  void printStatus(bool force);
  // "odamot-launch: <line>" on stderr.
  void say(const std::string& line) const;
  // One line per live process into memory.tsv, once a second.
  void sampleMemory();
  std::vector<const ManagedProcess*> processes() const;
  std::string resolveExecutable(const std::string& name) const;
  // <run dir>/`file`.
  std::string path(const std::string& file) const;
  // What the recorder writes: <run dir>/outputs.lcmlog, and after its Nth
  // restart <run dir>/outputs.part<N>.lcmlog.
  std::string recording(int part = 0) const;
  // For summary.txt after a restart of the recorder: its parts, and the
  // TRACKS frames the launcher saw that no part holds.
  std::vector<std::string> recordingNotes() const;

  LaunchConfig config_;
  std::string run_dir_;
  std::string bin_dir_;
  std::string logger_exe_;
  bool live_status_;
  std::unique_ptr<transport::Node> node_;
  std::unique_ptr<StatusBoard> board_;
  // In start order.
  std::vector<std::unique_ptr<ManagedProcess>> processes_;
  // Processes waiting for their restart, and when it is due (monotonic us).
  std::vector<std::pair<ManagedProcess*, int64_t>> restarts_;
  // The frames of every TRACKS message the launcher saw.
  std::set<int> tracks_seen_;
  bool stopping_ = false;
  int64_t last_status_us_ = 0;
  int64_t start_us_ = 0;
  std::ofstream memory_log_;
  int64_t last_memory_us_ = 0;
};

}  // namespace odamot::launch
