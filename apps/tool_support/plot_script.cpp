#include "odamot/tools/plot_script.hpp"

#include <chrono>
#include <filesystem>
#include <iostream>
#include <stdexcept>

#include "odamot/process/child_process.hpp"
#include "odamot/tools/repository.hpp"

namespace odamot::tools {

namespace fs = std::filesystem;

void runPlotScript(const std::vector<std::string>& args) {
  const fs::path root = repositoryRoot();
  const fs::path python = root / ".venv" / "bin" / "python";
  const fs::path script = root / "scripts" / "plot_results.py";
  for (const fs::path& needed : {python, script}) {
    if (!fs::exists(needed)) {
      throw std::runtime_error("cannot plot: " + needed.string() + " is missing (./odamot build installs it)");
    }
  }
  std::vector<std::string> argv = {python.string(), script.string()};
  argv.insert(argv.end(), args.begin(), args.end());
  process::SpawnOptions options;
  options.capture_output = true;
  process::ChildProcess child(argv, options);
  auto copy = [](const std::string& line) { std::cerr << line << '\n'; };
  while (child.running()) {
    child.output()->drain(copy);
    child.errors()->drain(copy);
    child.waitExit(std::chrono::milliseconds(20));
  }
  while (child.output()->open()) child.output()->drain(copy);
  while (child.errors()->open()) child.errors()->drain(copy);
  if (!child.status()->succeeded()) {
    throw std::runtime_error("plotting failed: " + child.commandLine() + " " + child.status()->describe());
  }
}

}  // namespace odamot::tools
