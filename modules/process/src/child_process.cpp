#include "odamot/process/child_process.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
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

struct Pipe {
  int read = -1, write = -1;
  Pipe() {
    // Close-on-exec: no other child inherits it; dup2() in the child clears
    // the flag on the copy it keeps.
    int fds[2];
    if (::pipe2(fds, O_CLOEXEC) != 0) throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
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

  std::optional<Pipe> out, err;
  if (options.capture_output) {
    out.emplace();
    err.emplace();
  }
  // The child writes exec's errno here; end of file means exec succeeded.
  Pipe exec_error;
  const pid_t parent = ::getpid();
  pid_ = ::fork();
  if (pid_ < 0) throw std::runtime_error("cannot start " + argv_[0] + ": fork: " + std::strerror(errno));
  if (pid_ == 0) {
    // The child, until exec: async-signal-safe calls only (the parent may
    // have other threads, whose locks fork copied in whatever state).
    if (options.parent_death_signal != 0) {
      ::prctl(PR_SET_PDEATHSIG, options.parent_death_signal);
      // The parent died before prctl: nobody would send the signal.
      if (::getppid() != parent) ::_exit(127);
    }
    if (own_group_) {
      ::setpgid(0, 0);
      struct sigaction action {};
      action.sa_handler = SIG_DFL;
      ::sigemptyset(&action.sa_mask);
      for (int signal_number : {SIGINT, SIGTERM}) ::sigaction(signal_number, &action, nullptr);
    }
    if (options.capture_output) {
      ::dup2(out->write, STDOUT_FILENO);
      ::dup2(err->write, STDERR_FILENO);
    }
    errno = 0;
    const int niceness = ::getpriority(PRIO_PROCESS, 0);
    if (options.nice == 0 || (errno == 0 && ::setpriority(PRIO_PROCESS, 0, niceness + options.nice) == 0)) {
      ::execve(args[0], args.data(), envp.data());
    }
    const int error = errno;
    [[maybe_unused]] const ssize_t written = ::write(exec_error.write, &error, sizeof error);
    ::_exit(127);
  }
  exec_error.closeWrite();
  int error = 0;
  ssize_t got;
  do {
    got = ::read(exec_error.read, &error, sizeof error);
  } while (got < 0 && errno == EINTR);
  if (got == static_cast<ssize_t>(sizeof error)) {
    int status = 0;
    ::waitpid(pid_, &status, 0);
    throw std::runtime_error("cannot start " + argv_[0] +
                             (options.nice != 0 ? " at nice " + std::to_string(options.nice) : std::string()) + ": " +
                             std::strerror(error));
  }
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
