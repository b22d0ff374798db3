#include "odamot/process/child_process.hpp"

#include <signal.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <optional>
#include <stdexcept>
#include <thread>
#include <utility>

extern char** environ;

namespace odamot::process {
namespace {

// posix_spawn's attributes and file actions, released however spawning ends.
struct SpawnSetup {
  posix_spawn_file_actions_t actions;
  posix_spawnattr_t attributes;
  SpawnSetup() {
    posix_spawn_file_actions_init(&actions);
    posix_spawnattr_init(&attributes);
  }
  ~SpawnSetup() {
    posix_spawn_file_actions_destroy(&actions);
    posix_spawnattr_destroy(&attributes);
  }
};

struct Pipe {
  int read = -1, write = -1;
  Pipe() {
    int fds[2];
    if (::pipe(fds) != 0) throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
    read = fds[0];
    write = fds[1];
  }
  void closeWrite() {
    if (write >= 0) ::close(write);
    write = -1;
  }
  ~Pipe() {
    closeWrite();
    if (read >= 0) ::close(read);
  }
  int releaseRead() { return std::exchange(read, -1); }
};

std::vector<char*> pointers(std::vector<std::string>& strings) {
  std::vector<char*> out;
  for (std::string& s : strings) out.push_back(s.data());
  out.push_back(nullptr);
  return out;
}

}  // namespace

bool ExitStatus::succeeded() const { return WIFEXITED(wait_status_) && WEXITSTATUS(wait_status_) == 0; }

int ExitStatus::code() const {
  if (WIFEXITED(wait_status_)) return WEXITSTATUS(wait_status_);
  if (WIFSIGNALED(wait_status_)) return 128 + WTERMSIG(wait_status_);
  return -1;
}

std::string ExitStatus::describe() const {
  if (WIFEXITED(wait_status_)) return "exited with code " + std::to_string(WEXITSTATUS(wait_status_));
  if (WIFSIGNALED(wait_status_)) {
    const int sig = WTERMSIG(wait_status_);
    return "was killed by signal " + std::to_string(sig) + " (" + strsignal(sig) + ")";
  }
  return "stopped";
}

ChildProcess::ChildProcess(std::vector<std::string> argv, SpawnOptions options)
    : argv_(std::move(argv)), own_group_(options.own_process_group) {
  if (argv_.empty()) throw std::invalid_argument("ChildProcess: empty command");
  std::vector<std::string> arguments = argv_;
  std::vector<char*> args = pointers(arguments);
  std::vector<std::string> environment;
  for (char** e = environ; *e != nullptr; ++e) environment.emplace_back(*e);
  environment.insert(environment.end(), options.env.begin(), options.env.end());
  std::vector<char*> envp = pointers(environment);

  SpawnSetup setup;
  std::optional<Pipe> out, err;
  if (options.capture_output) {
    out.emplace();
    err.emplace();
    posix_spawn_file_actions_adddup2(&setup.actions, out->write, STDOUT_FILENO);
    posix_spawn_file_actions_adddup2(&setup.actions, err->write, STDERR_FILENO);
    posix_spawn_file_actions_addclose(&setup.actions, out->read);
    posix_spawn_file_actions_addclose(&setup.actions, err->read);
  }
  if (own_group_) {
    posix_spawnattr_setpgroup(&setup.attributes, 0);
    sigset_t defaults;
    sigemptyset(&defaults);
    sigaddset(&defaults, SIGINT);
    sigaddset(&defaults, SIGTERM);
    posix_spawnattr_setsigdefault(&setup.attributes, &defaults);
    posix_spawnattr_setflags(&setup.attributes, POSIX_SPAWN_SETPGROUP | POSIX_SPAWN_SETSIGDEF);
  }
  const int rc = posix_spawn(&pid_, args[0], &setup.actions, &setup.attributes, args.data(), envp.data());
  if (rc != 0) throw std::runtime_error("cannot start " + argv_[0] + ": " + std::strerror(rc));
  if (options.capture_output) {
    out->closeWrite();
    err->closeWrite();
    out_ = std::make_unique<OutputPipe>(out->releaseRead());
    err_ = std::make_unique<OutputPipe>(err->releaseRead());
  }
}

ChildProcess::~ChildProcess() {
  if (running()) {
    signal(SIGKILL);
    int status = 0;
    ::waitpid(pid_, &status, 0);
  }
}

std::string ChildProcess::commandLine() const {
  std::string line;
  for (const std::string& a : argv_) line += (line.empty() ? "" : " ") + a;
  return line;
}

const std::optional<ExitStatus>& ChildProcess::poll() {
  int status = 0;
  rusage used{};
  if (running() && ::wait4(pid_, &status, WNOHANG, &used) == pid_) {
    status_.emplace(status);
    auto seconds = [](const timeval& t) { return t.tv_sec + t.tv_usec / 1e6; };
    usage_ = ResourceUsage{seconds(used.ru_utime), seconds(used.ru_stime), used.ru_maxrss};  // ru_maxrss: kB
  }
  return status_;
}

std::optional<long> ChildProcess::residentKb() const {
  if (!running()) return std::nullopt;
  // statm: total and resident size, in pages.
  std::ifstream statm("/proc/" + std::to_string(pid_) + "/statm");
  long total = 0, resident = 0;
  if (!(statm >> total >> resident)) return std::nullopt;
  // An exited child not yet reaped (a zombie) reads 0 pages: it has no memory
  // left, and a 0 would read as a drop to nothing in memory.tsv.
  if (resident == 0) return std::nullopt;
  return resident * (::sysconf(_SC_PAGESIZE) / 1024);
}

void ChildProcess::signal(int signal_number) const {
  if (running()) ::kill(own_group_ ? -pid_ : pid_, signal_number);
}

std::optional<int> ChildProcess::waitExit(std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!poll() && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  if (!status_) return std::nullopt;
  return status_->code();
}

}  // namespace odamot::process
