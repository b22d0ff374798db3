#pragma once

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "launch_config.hpp"
#include "odamot/module_status_t.hpp"
#include "odamot/transport/node.hpp"

namespace odamot::launch {

// What became of a run.
struct LaunchResult {
  int exit_code = 0;
  std::string message;
};

// Starts a LaunchConfig's processes in order (each once its heartbeat is on
// STATUS), records the output channels with lcm-logger, copies every
// process's stdout and stderr, line by line and prefixed, to
// <run dir>/<name>.log, prints a live status line, and stops everything with
// SIGINT, then SIGKILL after the grace period:
// - when every required process has exited with 0 (the run is complete);
// - when a required process dies (exits non-zero or is killed): exit code 1,
//   naming it;
// - on SIGINT or SIGTERM to the launcher: exit code 130.
// On the way out it writes <run dir>/summary.txt: every module's last status.
class Launcher {
 public:
  Launcher(LaunchConfig config, std::string run_dir, std::string bin_dir, std::string logger_exe, bool live_status);
  ~Launcher();
  LaunchResult run();

 private:
  struct Child;
  struct ModuleView {
    module_status_t last;
    int64_t seen_us = 0;
    // frames_processed a while ago, for frames/s.
    int64_t rate_frames = 0;
    int64_t rate_us = 0;
    double fps = 0;
  };

  Child& spawn(const std::string& name, const std::vector<std::string>& command, const std::vector<std::string>& env,
               bool required, const std::string& heartbeat);
  // Reads output, STATUS and exits for up to `timeout_ms`. Returns the message
  // of a failure (a required process died), if any.
  std::optional<std::string> pump(int timeout_ms);
  bool started(const Child& child) const;
  bool complete() const;
  void stopAll();
  void stopChildren(const std::vector<Child*>& children);
  void printStatus(bool force);
  void writeSummary(const LaunchResult& result) const;
  std::string resolveExecutable(const std::string& name) const;

  LaunchConfig config_;
  std::string run_dir_;
  std::string bin_dir_;
  std::string logger_exe_;
  bool live_status_;
  std::unique_ptr<transport::Node> node_;
  std::vector<std::unique_ptr<Child>> children_;
  std::map<std::string, ModuleView> modules_;
  int64_t last_status_us_ = 0;
  int64_t start_us_ = 0;
};

}  // namespace odamot::launch
