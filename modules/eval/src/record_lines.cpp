#include "record_lines.hpp"

#include <fstream>

#include "odamot/common/error.hpp"

namespace odamot::eval::detail {

std::vector<int> nonBlankLineNumbers(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "cannot open file");
  std::vector<int> numbers;
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(" \t") != std::string::npos) numbers.push_back(n);
  }
  return numbers;
}

}  // namespace odamot::eval::detail
