#pragma once

#include <functional>
#include <string>

namespace odamot::process {

// The read end of a child's stdout or stderr, read without blocking as data
// arrives and cut into lines.
class OutputPipe {
 public:
  // Takes ownership of `fd` and makes it non-blocking.
  explicit OutputPipe(int fd);
  OutputPipe(const OutputPipe&) = delete;
  OutputPipe& operator=(const OutputPipe&) = delete;
  ~OutputPipe();

  // -1 once the pipe has reached end of file (the writer closed it).
  int fd() const { return fd_; }
  bool open() const { return fd_ >= 0; }

  // Reads what is available and calls `on_line` for every complete line
  // (without its '\n'). At end of file an unterminated last line is passed
  // on too, and the pipe closes.
  void drain(const std::function<void(const std::string&)>& on_line);

 private:
  void close();

  int fd_;
  std::string partial_;
};

}  // namespace odamot::process
