#pragma once

#include <filesystem>
#include <string>

#include <gtest/gtest.h>

namespace odamot::testing {

// The read-only ../shared folder (paper, KITTI, models). A user's clone does
// not have it; tests that need it skip with ODAMOT_REQUIRE_SHARED.
inline std::filesystem::path sharedDir() { return ODAMOT_SHARED_DIR; }

inline bool sharedPathExists(const std::string& relative) { return std::filesystem::exists(sharedDir() / relative); }

}  // namespace odamot::testing

// Skips the current test, with a message naming the missing path.
#define ODAMOT_REQUIRE_SHARED(relative)                                                          \
  do {                                                                                           \
    if (!::odamot::testing::sharedPathExists(relative)) {                                        \
      GTEST_SKIP() << "shared data not found: " << (::odamot::testing::sharedDir() / (relative)) \
                   << " (tests that need ../shared skip without it)";                            \
    }                                                                                            \
  } while (0)
