#include "managed_process.hpp"

#include <signal.h>

#include <stdexcept>
#include <utility>

namespace odamot::launch {

ManagedProcess::ManagedProcess(ProcessSpec spec, std::string log_path)
    : spec_(std::move(spec)), log_path_(std::move(log_path)), log_(log_path_) {
  if (!log_) throw std::runtime_error("cannot write " + log_path_);
}

void ManagedProcess::start(std::vector<std::string> argv) {
  if (alive()) throw std::runtime_error("'" + name() + "' is already running");
  argv_ = argv;
  process::SpawnOptions options;
  options.env = spec_.env;
  if (restarts_ > 0) options.env.push_back("ODAMOT_RESTART=" + std::to_string(restarts_));
  options.capture_output = true;
  // Its own process group: a Ctrl-C reaches the launcher only, which stops
  // the processes in order; signals to the group reach a process's children.
  options.own_process_group = true;
  options.nice = spec_.nice;
  try {
    child_ = std::make_unique<process::ChildProcess>(std::move(argv), options);
  } catch (const std::exception& e) {
    throw std::runtime_error("process '" + name() + "': " + e.what());
  }
  exit_status_.reset();
  usage_.reset();
  state_ = ProcessState::kStarting;
  logLine("launch", child_->commandLine());
}

void ManagedProcess::restart(std::vector<std::string> argv) {
  if (state_ != ProcessState::kExited) throw std::runtime_error("'" + name() + "' has not exited: no restart");
  ++restarts_;
  start(argv.empty() ? argv_ : std::move(argv));
}

void ManagedProcess::markUp() {
  if (state_ == ProcessState::kStarting) state_ = ProcessState::kRunning;
}

void ManagedProcess::interrupt() {
  if (state_ != ProcessState::kStarting && state_ != ProcessState::kRunning) return;
  child_->signal(SIGINT);
  state_ = ProcessState::kStopping;
}

void ManagedProcess::kill() {
  if (alive()) child_->signal(SIGKILL);
}

void ManagedProcess::addPollFds(std::vector<pollfd>& fds) const {
  if (!child_) return;
  for (const process::OutputPipe* pipe : {child_->output(), child_->errors()}) {
    if (pipe->open()) fds.push_back({pipe->fd(), POLLIN, 0});
  }
}

void ManagedProcess::copyOutput() {
  if (!child_) return;
  child_->output()->drain([this](const std::string& line) { logLine("out", line); });
  child_->errors()->drain([this](const std::string& line) { logLine("err", line); });
}

std::optional<process::ExitStatus> ManagedProcess::reapIfExited() {
  if (!alive() || !child_->poll()) return std::nullopt;
  copyOutput();
  exit_status_ = child_->status();
  usage_ = child_->usage();
  state_ = ProcessState::kExited;
  logLine("launch", "process '" + name() + "' " + exit_status_->describe());
  return exit_status_;
}

void ManagedProcess::logLine(const char* stream, const std::string& line) {
  log_ << name() << ' ' << stream << "| " << line << '\n';
  log_.flush();
}

}  // namespace odamot::launch
