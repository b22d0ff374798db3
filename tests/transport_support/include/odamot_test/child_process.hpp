#pragma once

#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace odamot::testing {

// A real child process for multi-process tests; killed and reaped on destruction.
class ChildProcess {
 public:
  explicit ChildProcess(std::vector<std::string> argv) : argv_(std::move(argv)) {
    std::vector<char*> args;
    for (std::string& a : argv_) {
      args.push_back(a.data());
    }
    args.push_back(nullptr);
    if (posix_spawn(&pid_, args[0], nullptr, nullptr, args.data(), environ) != 0) {
      throw std::runtime_error("cannot start " + argv_[0]);
    }
  }
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;
  ~ChildProcess() {
    if (!exit_code_) {
      ::kill(pid_, SIGKILL);
      int status = 0;
      ::waitpid(pid_, &status, 0);
    }
  }

  pid_t pid() const { return pid_; }
  void signal(int signal_number) const { ::kill(pid_, signal_number); }

  // The exit code (128 + signal if killed by one), or nothing if the process
  // is still running after `timeout`.
  std::optional<int> waitExit(std::chrono::milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (!exit_code_) {
      int status = 0;
      const pid_t r = ::waitpid(pid_, &status, WNOHANG);
      if (r == pid_) {
        exit_code_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      } else if (std::chrono::steady_clock::now() >= deadline) {
        break;
      } else {
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
      }
    }
    return exit_code_;
  }

 private:
  std::vector<std::string> argv_;
  pid_t pid_ = -1;
  std::optional<int> exit_code_;
};

// A multicast port and channel prefix of this test process alone, so that
// parallel test runs (other tests, other build trees) never cross-talk.
inline int uniqueTestPort() { return 20000 + static_cast<int>(::getpid() % 30000); }
inline std::string uniqueChannelPrefix() { return "t" + std::to_string(::getpid()) + "_"; }
inline std::string uniqueTestUrl() {
  return "udpm://239.255.76.67:" + std::to_string(uniqueTestPort()) + "?ttl=0&recv_buf_size=8388608";
}

}  // namespace odamot::testing
