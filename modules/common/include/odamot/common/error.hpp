#pragma once

#include <stdexcept>
#include <string>

namespace odamot {

// Bad input data (a file, a message, a label): the message names where.
class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& what) : std::runtime_error(what) {}
  // "<file>:<line>: <what>", or "<file>: <what>" when line <= 0.
  InputError(const std::string& file, int line, const std::string& what);
};

// A configuration file that does not match its params struct.
class ConfigError : public std::runtime_error {
 public:
  explicit ConfigError(const std::string& what) : std::runtime_error(what) {}
};

}  // namespace odamot
