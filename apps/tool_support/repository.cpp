#include "odamot/tools/repository.hpp"

#include <cstdlib>

namespace odamot::tools {

namespace fs = std::filesystem;

fs::path repositoryRoot() {
  if (const char* root = std::getenv("ODAMOT_ROOT")) return root;
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path checkout = self.parent_path().parent_path().parent_path();  // <root>/build/bin/odamot-x
    if (fs::exists(checkout / "scripts" / "plot_results.py") && fs::exists(checkout / "config")) return checkout;
  }
  return ODAMOT_SOURCE_DIR;
}

}  // namespace odamot::tools
