// The main() of every module's test binary: like gtest_main, but each test
// process gets a temporary folder of its own (TEST_TMPDIR, which
// ::testing::TempDir() returns). ctest runs the tests of one binary as
// separate processes in parallel, so fixed file names under a shared /tmp
// would race.
#include <cstdlib>
#include <filesystem>
#include <string>
#include <system_error>

#include <gtest/gtest.h>

int main(int argc, char** argv) {
  const char* base = std::getenv("TMPDIR");
  std::string pattern = std::string(base && *base ? base : "/tmp") + "/odamot-test-XXXXXX";
  const char* dir = mkdtemp(pattern.data());
  if (dir == nullptr) {
    std::perror("odamot test main: mkdtemp");
    return 1;
  }
  setenv("TEST_TMPDIR", dir, 1);
  ::testing::InitGoogleTest(&argc, argv);
  const int result = RUN_ALL_TESTS();
  std::error_code ignored;
  std::filesystem::remove_all(dir, ignored);
  return result;
}
