#pragma once

#include <signal.h>
#include <sys/types.h>

#include <chrono>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "odamot/process/output_pipe.hpp"

namespace odamot::process {

// How a child process ended: a waitpid() status.
class ExitStatus {
 public:
  explicit ExitStatus(int wait_status) : wait_status_(wait_status) {}
  // Exited with code 0.
  bool succeeded() const;
  // The exit code, or 128 + the signal that killed it (as a shell reports it).
  int code() const;
  // "exited with code 3", "was killed by signal 9 (Killed)".
  std::string describe() const;

 private:
  int wait_status_;
};

// What a child used over its life (getrusage of the reaped child, its own
// waited-for children included).
struct ResourceUsage {
  double user_s = 0;
  double system_s = 0;
  // Its largest resident set size.
  long peak_rss_kb = 0;
};

struct SpawnOptions {
  // "NAME=value" entries added to this process's environment.
  std::vector<std::string> env;
  // Read the child's stdout and stderr through pipes (ChildProcess::output)
  // instead of letting it write to ours.
  bool capture_output = false;
  // Start the child in a process group of its own, with SIGINT and SIGTERM at
  // their default action: a Ctrl-C on our terminal does not reach it, and
  // signal() reaches its own children too.
  bool own_process_group = false;
  // The signal the child gets when the thread that started it ends (Linux's
  // PR_SET_PDEATHSIG), even by SIGKILL; 0: none. A child never outlives its
  // manager by default: a killed odamot-launch (or test) leaves no node
  // running with nobody to stop it. The child's own children are not covered.
  int parent_death_signal = SIGKILL;
  // Added to the child's nice value before exec (0: unchanged). A child that
  // may not take it (below 0 without CAP_SYS_NICE) is not started.
  int nice = 0;
};

// A running child process (fork and exec). It is never waited for behind the
// caller's back: poll() or waitExit() notice its end. Destroying a child that
// still runs kills it (SIGKILL, to its group if it has one) and reaps it.
class ChildProcess {
 public:
  // argv[0] is the executable's path (no PATH search). Throws
  // std::runtime_error naming it if it cannot be started.
  explicit ChildProcess(std::vector<std::string> argv, SpawnOptions options = {});
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;
  ~ChildProcess();

  pid_t pid() const { return pid_; }
  const std::vector<std::string>& argv() const { return argv_; }
  // The command line, arguments separated by spaces.
  std::string commandLine() const;

  // Reaps the child without blocking if it has ended; its exit status then.
  const std::optional<ExitStatus>& poll();
  // The exit status once poll() or waitExit() has seen the end.
  const std::optional<ExitStatus>& status() const { return status_; }
  // Its CPU time and peak memory, from the same moment on.
  const std::optional<ResourceUsage>& usage() const { return usage_; }
  // Its resident set size now (/proc/<pid>/statm); nothing once reaped or if
  // /proc cannot tell.
  std::optional<long> residentKb() const;
  bool running() const { return !status_.has_value(); }

  // Sends `signal_number` to the child (to its group with own_process_group);
  // nothing once it has been reaped, so that a reused pid is never hit.
  void signal(int signal_number) const;

  // Waits up to `timeout` for the end; the exit code (ExitStatus::code), or
  // nothing if it still runs.
  std::optional<int> waitExit(std::chrono::milliseconds timeout);

  // The captured stdout and stderr (capture_output), else null.
  OutputPipe* output() { return out_.get(); }
  OutputPipe* errors() { return err_.get(); }

 private:
  std::vector<std::string> argv_;
  bool own_group_;
  pid_t pid_ = -1;
  std::optional<ExitStatus> status_;
  std::optional<ResourceUsage> usage_;
  std::unique_ptr<OutputPipe> out_, err_;
};

}  // namespace odamot::process
