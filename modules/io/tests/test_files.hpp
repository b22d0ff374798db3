#pragma once

// Small files written by the io tests, in a fresh folder per test.

#include <string>

#include "odamot/common/error.hpp"
#include "odamot_test/files.hpp"

namespace odamot::io::testing {

using odamot::testing::freshDir;
using odamot::testing::readText;
using odamot::testing::writeText;

// The message of the InputError that `read` throws for `content` saved as
// `file_name` in a fresh folder, or "" when it reads the file without error.
template <class Reader>
std::string inputErrorOf(const Reader& read, const std::string& file_name, const std::string& content) {
  const auto path = writeText(freshDir() / file_name, content);
  try {
    read(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace odamot::io::testing
