#pragma once

// Small files written by the io tests, in a fresh folder per test.

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <unistd.h>

#include "odamot/common/error.hpp"

namespace odamot::io::testing {

// A new empty folder under the gtest temp dir, named after the running test
// and the process (several build trees may run the same tests at once).
// The folder is removed when the test binary exits.
inline std::filesystem::path testRootDir() {
  return std::filesystem::path(::testing::TempDir()) / ("odamot_io_" + std::to_string(::getpid()));
}

inline std::filesystem::path freshTestDir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const auto dir = testRootDir() / (std::string(info->test_suite_name()) + "." + info->name());
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

inline std::string writeText(const std::filesystem::path& path, const std::string& text) {
  std::filesystem::create_directories(path.parent_path());
  std::ofstream(path, std::ios::binary) << text;
  return path.string();
}

// The message of the InputError that `read` throws for `content` saved as
// `file_name` in a fresh folder, or "" when it reads the file without error.
template <class Reader>
std::string inputErrorOf(const Reader& read, const std::string& file_name, const std::string& content) {
  const auto path = writeText(freshTestDir() / file_name, content);
  try {
    read(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

inline std::string readText(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

}  // namespace odamot::io::testing
