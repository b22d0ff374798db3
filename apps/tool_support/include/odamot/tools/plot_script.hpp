#pragma once

// Runs scripts/plot_results.py, the one place the project draws figures.

#include <string>
#include <vector>

namespace odamot::tools {

// Runs `<root>/.venv/bin/python <root>/scripts/plot_results.py args...`
// (root: repositoryRoot()) and waits for it. What the script prints (the
// figures it wrote) goes to our stderr, so that stdout stays the tool's.
// Throws std::runtime_error naming the command when .venv or the script is
// missing (run ./odamot build) or when the script fails.
void runPlotScript(const std::vector<std::string>& args);

}  // namespace odamot::tools
