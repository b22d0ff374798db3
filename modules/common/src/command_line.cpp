#include "odamot/common/command_line.hpp"

#include <cerrno>
#include <cstdlib>
#include <stdexcept>

namespace odamot {

CommandLine::CommandLine(int argc, const char* const* argv, int first, std::set<std::string> options,
                         std::set<std::string> flags, bool allow_positional) {
  for (int i = first; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "-h" && flags.count("help")) {
      flags_.insert("help");
      continue;
    }
    if (arg.rfind("--", 0) != 0) {
      if (!allow_positional) throw std::invalid_argument("unexpected argument '" + arg + "'");
      positional_.push_back(arg);
      continue;
    }
    const std::string key = arg.substr(2);
    if (flags.count(key)) {
      flags_.insert(key);
    } else if (options.count(key)) {
      if (i + 1 >= argc) throw std::invalid_argument(arg + " needs a value");
      values_[key].push_back(argv[++i]);
    } else {
      throw std::invalid_argument("unknown option '" + arg + "'");
    }
  }
}

std::string CommandLine::get(const std::string& key, const std::string& fallback) const {
  const auto it = values_.find(key);
  return it == values_.end() ? fallback : it->second.back();
}

std::string CommandLine::required(const std::string& key) const {
  const auto it = values_.find(key);
  if (it == values_.end()) throw std::invalid_argument("--" + key + " is required");
  return it->second.back();
}

std::vector<std::string> CommandLine::all(const std::string& key) const {
  const auto it = values_.find(key);
  return it == values_.end() ? std::vector<std::string>{} : it->second;
}

int CommandLine::integer(const std::string& key, int fallback) const {
  if (!has(key)) return fallback;
  const std::string text = get(key);
  char* end = nullptr;
  errno = 0;
  const long value = std::strtol(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || errno == ERANGE || value < INT32_MIN || value > INT32_MAX) {
    throw std::invalid_argument("--" + key + ": expected an integer, got '" + text + "'");
  }
  return static_cast<int>(value);
}

double CommandLine::real(const std::string& key, double fallback) const {
  if (!has(key)) return fallback;
  const std::string text = get(key);
  char* end = nullptr;
  errno = 0;
  const double value = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || errno == ERANGE) {
    throw std::invalid_argument("--" + key + ": expected a number, got '" + text + "'");
  }
  return value;
}

}  // namespace odamot
