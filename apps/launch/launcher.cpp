#include "launcher.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "odamot/transport/shutdown.hpp"

extern char** environ;

namespace odamot::launch {
namespace {

namespace fs = std::filesystem;
using transport::monotonicMicros;

std::string describeExit(int status) {
  if (WIFEXITED(status)) return "exited with code " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status)) {
    const int sig = WTERMSIG(status);
    return "was killed by signal " + std::to_string(sig) + " (" + strsignal(sig) + ")";
  }
  return "stopped";
}

std::string channelRegex(const std::string& prefix, const std::vector<std::string>& channels) {
  std::string alternatives;
  for (const std::string& c : channels) alternatives += (alternatives.empty() ? "" : "|") + c;
  return prefix + "(" + alternatives + ")";
}

}  // namespace

struct Launcher::Child {
  std::string name;
  bool required = true;
  std::string heartbeat;
  pid_t pid = -1;
  std::optional<int> status;  // waitpid status once exited
  int out_fd = -1;
  int err_fd = -1;
  std::string out_partial, err_partial;
  std::ofstream log;

  void writeLines(std::string& partial, const char* data, std::size_t size, const char* stream) {
    partial.append(data, size);
    std::size_t pos;
    while ((pos = partial.find('\n')) != std::string::npos) {
      log << name << ' ' << stream << "| " << partial.substr(0, pos) << '\n';
      partial.erase(0, pos + 1);
    }
    log.flush();
  }
  // Reads what is available on `fd`; closes it at end of file.
  void drain(int& fd, std::string& partial, const char* stream) {
    char buffer[4096];
    while (fd >= 0) {
      const ssize_t n = ::read(fd, buffer, sizeof buffer);
      if (n > 0) {
        writeLines(partial, buffer, static_cast<std::size_t>(n), stream);
      } else if (n == 0 || (errno != EAGAIN && errno != EINTR)) {
        if (!partial.empty()) writeLines(partial, "\n", 1, stream);
        ::close(fd);
        fd = -1;
      } else {
        break;
      }
    }
  }
  bool running() const { return !status.has_value(); }
};

Launcher::Launcher(LaunchConfig config, std::string run_dir, std::string bin_dir, std::string logger_exe,
                   bool live_status)
    : config_(std::move(config)),
      run_dir_(std::move(run_dir)),
      bin_dir_(std::move(bin_dir)),
      logger_exe_(std::move(logger_exe)),
      live_status_(live_status) {
  transport::TransportParams params;
  params.url = config_.url;
  params.channel_prefix = config_.channel_prefix;
  node_ = std::make_unique<transport::Node>("launcher", params);
  node_->subscribe<module_status_t>(transport::channels::kStatus, [this](const module_status_t& s) {
    ModuleView& view = modules_[s.module];
    const int64_t now = monotonicMicros();
    // frames/s since the module's first status.
    if (view.rate_us == 0) {
      view.rate_us = now;
      view.rate_frames = s.frames_processed;
    } else if (now > view.rate_us) {
      view.fps = (s.frames_processed - view.rate_frames) * 1e6 / static_cast<double>(now - view.rate_us);
    }
    view.last = s;
    view.seen_us = now;
  });
}

Launcher::~Launcher() {
  for (const auto& c : children_) {
    if (c->running()) {
      ::kill(-c->pid, SIGKILL);
      int status = 0;
      ::waitpid(c->pid, &status, 0);
    }
    if (c->out_fd >= 0) ::close(c->out_fd);
    if (c->err_fd >= 0) ::close(c->err_fd);
  }
}

std::string Launcher::resolveExecutable(const std::string& name) const {
  if (name.find('/') != std::string::npos) return name;
  const fs::path local = fs::path(bin_dir_) / name;
  if (fs::exists(local)) return local.string();
  if (const char* path = std::getenv("PATH")) {
    std::stringstream dirs(path);
    for (std::string dir; std::getline(dirs, dir, ':');) {
      const fs::path candidate = fs::path(dir) / name;
      if (!dir.empty() && ::access(candidate.c_str(), X_OK) == 0) return candidate.string();
    }
  }
  throw std::runtime_error("cannot find executable '" + name + "' in " + bin_dir_ + " or on PATH");
}

Launcher::Child& Launcher::spawn(const std::string& name, const std::vector<std::string>& command,
                                 const std::vector<std::string>& env, bool required, const std::string& heartbeat) {
  auto child = std::make_unique<Child>();
  child->name = name;
  child->required = required;
  child->heartbeat = heartbeat;
  const fs::path log_path = fs::path(run_dir_) / (name + ".log");
  child->log.open(log_path);
  if (!child->log) throw std::runtime_error("cannot write " + log_path.string());

  std::vector<std::string> argv = command;
  argv[0] = resolveExecutable(command[0]);
  std::vector<char*> args;
  for (std::string& a : argv) args.push_back(a.data());
  args.push_back(nullptr);
  // The launcher's environment plus the process's own settings.
  std::vector<std::string> environment;
  for (char** e = environ; *e != nullptr; ++e) environment.emplace_back(*e);
  environment.insert(environment.end(), env.begin(), env.end());
  std::vector<char*> envp;
  for (std::string& e : environment) envp.push_back(e.data());
  envp.push_back(nullptr);

  int out[2], err[2];
  if (::pipe(out) != 0 || ::pipe(err) != 0) throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, out[1], STDOUT_FILENO);
  posix_spawn_file_actions_adddup2(&actions, err[1], STDERR_FILENO);
  posix_spawn_file_actions_addclose(&actions, out[0]);
  posix_spawn_file_actions_addclose(&actions, err[0]);
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  // Its own process group: a Ctrl-C reaches the launcher only, which stops
  // the processes in order; signals to the group reach a process's children.
  posix_spawnattr_setpgroup(&attr, 0);
  sigset_t defaults;
  sigemptyset(&defaults);
  sigaddset(&defaults, SIGINT);
  sigaddset(&defaults, SIGTERM);
  posix_spawnattr_setsigdefault(&attr, &defaults);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETPGROUP | POSIX_SPAWN_SETSIGDEF);
  const int rc = posix_spawn(&child->pid, args[0], &actions, &attr, args.data(), envp.data());
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attr);
  ::close(out[1]);
  ::close(err[1]);
  if (rc != 0) {
    ::close(out[0]);
    ::close(err[0]);
    throw std::runtime_error("cannot start '" + name + "' (" + argv[0] + "): " + std::strerror(rc));
  }
  child->out_fd = out[0];
  child->err_fd = err[0];
  ::fcntl(child->out_fd, F_SETFL, O_NONBLOCK);
  ::fcntl(child->err_fd, F_SETFL, O_NONBLOCK);
  std::string line;
  for (const std::string& a : argv) line += (line.empty() ? "" : " ") + a;
  child->log << name << " launch| " << line << '\n';
  children_.push_back(std::move(child));
  return *children_.back();
}

std::optional<std::string> Launcher::pump(int timeout_ms) {
  std::vector<pollfd> fds;
  fds.push_back({node_->lcm().getFileno(), POLLIN, 0});
  fds.push_back({transport::shutdownFd(), POLLIN, 0});
  for (const auto& c : children_) {
    if (c->out_fd >= 0) fds.push_back({c->out_fd, POLLIN, 0});
    if (c->err_fd >= 0) fds.push_back({c->err_fd, POLLIN, 0});
  }
  ::poll(fds.data(), fds.size(), timeout_ms);
  for (const auto& c : children_) {
    c->drain(c->out_fd, c->out_partial, "out");
    c->drain(c->err_fd, c->err_partial, "err");
  }
  node_->spinOnce(0);
  std::optional<std::string> failure;
  for (const auto& c : children_) {
    if (!c->running()) continue;
    int status = 0;
    if (::waitpid(c->pid, &status, WNOHANG) != c->pid) continue;
    c->status = status;
    c->drain(c->out_fd, c->out_partial, "out");
    c->drain(c->err_fd, c->err_partial, "err");
    const std::string what = "process '" + c->name + "' " + describeExit(status);
    c->log << c->name << " launch| " << what << '\n';
    const bool ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
    if (c->required && !ok && !failure) {
      failure = "required " + what + "; see " + (fs::path(run_dir_) / (c->name + ".log")).string();
    } else if (!ok) {
      std::fprintf(stderr, "%sodamot-launch: %s\n", live_status_ && ::isatty(STDERR_FILENO) ? "\n" : "", what.c_str());
    }
  }
  printStatus(false);
  return failure;
}

bool Launcher::started(const Child& child) const {
  if (child.heartbeat.empty()) return true;
  const auto it = modules_.find(child.heartbeat);
  return it != modules_.end() && it->second.last.state >= module_status_t::STATE_RUNNING;
}

bool Launcher::complete() const {
  bool any = false;
  for (const auto& c : children_) {
    if (!c->required || c->name == "lcm-logger") continue;
    any = true;
    if (c->running() || !WIFEXITED(*c->status) || WEXITSTATUS(*c->status) != 0) return false;
  }
  return any;
}

void Launcher::stopChildren(const std::vector<Child*>& children) {
  for (Child* c : children) {
    if (c->running()) ::kill(-c->pid, SIGINT);
  }
  const int64_t deadline = monotonicMicros() + static_cast<int64_t>(config_.grace_period_s * 1e6);
  auto anyRunning = [&] {
    for (Child* c : children) {
      if (c->running()) return true;
    }
    return false;
  };
  while (anyRunning() && monotonicMicros() < deadline) pump(50);
  for (Child* c : children) {
    if (c->running()) {
      std::fprintf(stderr, "odamot-launch: '%s' still running %.1f s after SIGINT: SIGKILL\n", c->name.c_str(),
                   config_.grace_period_s);
      ::kill(-c->pid, SIGKILL);
    }
  }
  while (anyRunning()) pump(20);
}

void Launcher::stopAll() {
  // The pipeline first, the logger last, so that it records the final statuses.
  std::vector<Child*> processes, logger;
  for (const auto& c : children_) (c->name == "lcm-logger" ? logger : processes).push_back(c.get());
  stopChildren(processes);
  // What the last statuses need to reach the logger.
  const int64_t settle = monotonicMicros() + 300000;
  while (monotonicMicros() < settle) pump(50);
  stopChildren(logger);
}

void Launcher::printStatus(bool force) {
  const int64_t now = monotonicMicros();
  const bool tty = live_status_ && ::isatty(STDERR_FILENO);
  if (!force && now - last_status_us_ < (tty ? 500000 : 5000000)) return;
  last_status_us_ = now;
  if (!live_status_ && !force) return;
  std::string line = "[" + std::to_string((now - start_us_) / 1000000) + " s]";
  for (const auto& c : children_) {
    if (c->heartbeat.empty()) continue;
    const auto it = modules_.find(c->heartbeat);
    char text[160];
    if (it == modules_.end()) {
      std::snprintf(text, sizeof text, " %s -", c->name.c_str());
    } else {
      const module_status_t& s = it->second.last;
      std::snprintf(text, sizeof text, " %s f%d %.1f/s lag %.0fms drop %lld err %lld%s", c->name.c_str(),
                    s.header.frame, it->second.fps, s.input_lag_ms, static_cast<long long>(s.frames_dropped),
                    static_cast<long long>(s.errors), c->running() ? "" : " (exited)");
    }
    line += text;
  }
  std::fprintf(stderr, tty ? "\r%s\033[K" : "%s\n", line.c_str());
}

void Launcher::writeSummary(const LaunchResult& result) const {
  std::ofstream out(fs::path(run_dir_) / "summary.txt");
  out << "result: " << (result.exit_code == 0 ? "ok" : "FAILED: " + result.message) << "\n";
  out << "module frames_processed frames_dropped errors last_frame processing_ms input_lag_ms last_error\n";
  for (const auto& [name, view] : modules_) {
    const module_status_t& s = view.last;
    out << name << ' ' << s.frames_processed << ' ' << s.frames_dropped << ' ' << s.errors << ' ' << s.header.frame
        << ' ' << s.processing_ms << ' ' << s.input_lag_ms << " \"" << s.last_error << "\"\n";
  }
  for (const auto& c : children_) {
    out << "process " << c->name << ": " << (c->status ? describeExit(*c->status) : "still running") << "\n";
  }
}

LaunchResult Launcher::run() {
  start_us_ = monotonicMicros();
  LaunchResult result;
  auto fail = [&](const std::string& message, int code) {
    result.exit_code = code;
    result.message = message;
  };
  try {
    if (config_.logger.enabled) {
      const std::string log_file = (fs::path(run_dir_) / "outputs.lcmlog").string();
      spawn("lcm-logger",
            {logger_exe_, "-l", config_.url, "-c", channelRegex(config_.channel_prefix, config_.logger.channels), "-f",
             log_file},
            {}, true, "");
      // The logger has no heartbeat: it is up once it has created its file.
      const int64_t deadline = start_us_ + static_cast<int64_t>(config_.start_timeout_s * 1e6);
      while (!fs::exists(log_file) && monotonicMicros() < deadline && !transport::shutdownRequested()) {
        if (auto failure = pump(20)) throw std::runtime_error(*failure);
      }
      if (!fs::exists(log_file)) throw std::runtime_error("lcm-logger did not create " + log_file);
    }
    for (const ProcessSpec& p : config_.processes) {
      Child& child = spawn(p.name, p.command, p.env, p.required, p.heartbeat);
      const int64_t deadline = monotonicMicros() + static_cast<int64_t>(config_.start_timeout_s * 1e6);
      while (!started(child) && !transport::shutdownRequested()) {
        if (auto failure = pump(20)) throw std::runtime_error(*failure);
        if (!child.running()) break;
        if (monotonicMicros() > deadline) {
          throw std::runtime_error("'" + p.name + "' showed no heartbeat on " + node_->channel("STATUS") + " within " +
                                   std::to_string(config_.start_timeout_s) + " s");
        }
      }
    }
    while (!transport::shutdownRequested() && !complete()) {
      if (auto failure = pump(100)) throw std::runtime_error(*failure);
    }
    if (transport::shutdownRequested()) fail("stopped by signal " + std::to_string(transport::shutdownSignal()), 130);
  } catch (const std::exception& e) {
    fail(e.what(), 1);
  }
  stopAll();
  printStatus(true);
  writeSummary(result);
  return result;
}

}  // namespace odamot::launch
