#include "test_files.hpp"

namespace odamot::io::testing {
namespace {

// Removes this process's test folders at exit.
struct RemoveTestRootAtExit {
  ~RemoveTestRootAtExit() {
    std::error_code ec;
    std::filesystem::remove_all(testRootDir(), ec);
  }
} remove_test_root_at_exit;

}  // namespace
}  // namespace odamot::io::testing
