#pragma once

#include <filesystem>

namespace odamot::tools {

// The checkout whose config/, scripts/ and .venv/ a tool uses: $ODAMOT_ROOT,
// else the checkout whose build/bin holds this executable, else the source
// folder it was built from.
std::filesystem::path repositoryRoot();

}  // namespace odamot::tools
