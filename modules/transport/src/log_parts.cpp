#include "odamot/transport/log_parts.hpp"

#include <filesystem>

namespace odamot::transport {

std::string logPartPath(const std::string& first, int part) {
  if (part == 0) return first;
  const std::string suffix = ".lcmlog";
  const std::string number = ".part" + std::to_string(part);
  if (first.size() > suffix.size() && first.compare(first.size() - suffix.size(), suffix.size(), suffix) == 0) {
    return first.substr(0, first.size() - suffix.size()) + number + suffix;
  }
  return first + number;
}

std::vector<std::string> logParts(const std::string& first) {
  std::vector<std::string> parts{first};
  std::error_code ec;
  for (int part = 1; std::filesystem::exists(logPartPath(first, part), ec); ++part) {
    parts.push_back(logPartPath(first, part));
  }
  return parts;
}

}  // namespace odamot::transport
