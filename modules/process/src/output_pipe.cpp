#include "odamot/process/output_pipe.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>

namespace odamot::process {

OutputPipe::OutputPipe(int fd) : fd_(fd) {
  if (fd_ >= 0) ::fcntl(fd_, F_SETFL, ::fcntl(fd_, F_GETFL) | O_NONBLOCK);
}

OutputPipe::~OutputPipe() { close(); }

void OutputPipe::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

void OutputPipe::drain(const std::function<void(const std::string&)>& on_line) {
  char buffer[4096];
  while (fd_ >= 0) {
    const ssize_t n = ::read(fd_, buffer, sizeof buffer);
    if (n > 0) {
      partial_.append(buffer, static_cast<std::size_t>(n));
      std::size_t start = 0;
      for (std::size_t end; (end = partial_.find('\n', start)) != std::string::npos; start = end + 1) {
        on_line(partial_.substr(start, end - start));
      }
      partial_.erase(0, start);
    } else if (n < 0 && errno == EINTR) {
      continue;
    } else if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) {
      break;
    } else {  // end of file, or the pipe is broken
      if (!partial_.empty()) on_line(partial_);
      partial_.clear();
      close();
    }
  }
}

}  // namespace odamot::process
