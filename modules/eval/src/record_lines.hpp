#pragma once

#include <string>
#include <vector>

namespace odamot::eval::detail {

// The 1-based line numbers of the non-blank lines of a text file, in order:
// the io readers return one row per non-blank line without its line number,
// and the evaluator's own checks (frame range, duplicate ids) must name it.
std::vector<int> nonBlankLineNumbers(const std::string& path);

}  // namespace odamot::eval::detail
