#include "odamot/transport/shutdown.hpp"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <mutex>
#include <system_error>

namespace odamot::transport {
namespace {

std::atomic<int> g_read_fd{-1};
std::atomic<int> g_write_fd{-1};
std::atomic<bool> g_requested{false};
std::atomic<int> g_signal{0};

void wake() {
  const int fd = g_write_fd.load();
  if (fd >= 0) {
    const char byte = 1;
    // The pipe is non-blocking: once it holds a byte it stays readable, so a
    // failed write (pipe full) loses nothing.
    [[maybe_unused]] const ssize_t n = ::write(fd, &byte, 1);
  }
}

extern "C" void onShutdownSignal(int signal_number) {
  const int saved_errno = errno;
  g_signal.store(signal_number);
  g_requested.store(true);
  wake();
  errno = saved_errno;
}

void setNonBlockingCloexec(int fd) {
  if (::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) | O_NONBLOCK) != 0 || ::fcntl(fd, F_SETFD, FD_CLOEXEC) != 0) {
    throw std::system_error(errno, std::generic_category(), "shutdown pipe: fcntl");
  }
}

}  // namespace

void installShutdownHandlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    int fds[2];
    if (::pipe(fds) != 0) {
      throw std::system_error(errno, std::generic_category(), "shutdown pipe");
    }
    setNonBlockingCloexec(fds[0]);
    setNonBlockingCloexec(fds[1]);
    g_read_fd.store(fds[0]);
    g_write_fd.store(fds[1]);
    struct sigaction action {};
    action.sa_handler = onShutdownSignal;
    sigemptyset(&action.sa_mask);
    // SA_RESTART: the signal must not make LCM's own calls fail with EINTR.
    action.sa_flags = SA_RESTART;
    for (int signal_number : {SIGINT, SIGTERM}) {
      if (::sigaction(signal_number, &action, nullptr) != 0) {
        throw std::system_error(errno, std::generic_category(), "sigaction");
      }
    }
    if (g_requested.load()) {
      wake();
    }
  });
}

int shutdownFd() { return g_read_fd.load(); }

bool shutdownRequested() { return g_requested.load(); }

int shutdownSignal() { return g_signal.load(); }

void requestShutdown() {
  g_requested.store(true);
  wake();
}

}  // namespace odamot::transport
