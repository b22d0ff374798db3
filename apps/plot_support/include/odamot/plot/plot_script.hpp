#pragma once

// Runs scripts/plot_results.py, the one place the project draws figures.

#include <filesystem>
#include <string>
#include <vector>

namespace odamot::plot {

// The checkout whose scripts/ and .venv/ the tools use: $ODAMOT_ROOT, else the
// checkout whose build/bin holds this executable, else the source folder it
// was built from.
std::filesystem::path repositoryRoot();

// Runs `<root>/.venv/bin/python <root>/scripts/plot_results.py args...` and
// waits for it. What the script prints (the figures it wrote) goes to our
// stderr, so that stdout stays the tool's. Throws std::runtime_error naming
// the command when .venv or the script is missing (run ./odamot build) or when
// the script fails.
void runPlotScript(const std::vector<std::string>& args);

}  // namespace odamot::plot
