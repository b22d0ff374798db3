// odamot-launch (./odamot launch <profile>): starts the process set of
// config/launch/<profile>.yaml, records its outputs, watches it, stops it.
#include <unistd.h>

#include <chrono>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <map>
#include <sstream>
#include <string>

#include "launch_config.hpp"
#include "launcher.hpp"
#include "odamot/common/command_line.hpp"
#include "odamot/common/error.hpp"
#include "odamot/tools/repository.hpp"

namespace {

namespace fs = std::filesystem;
using odamot::ConfigError;
using odamot::launch::LaunchConfig;
using odamot::launch::Launcher;
using odamot::launch::LaunchResult;

const odamot::CommandLineSpec& commandLineSpec() {
  static const odamot::CommandLineSpec spec = [] {
    odamot::CommandLineSpec s(
        "odamot-launch", "odamot-launch <profile | file.yaml> [options]",
        "Starts the processes of config/launch/<profile>.yaml in order (each once its heartbeat is on STATUS), "
        "records the output channels with lcm-logger into <logs>/<run-id>/outputs.lcmlog, writes each process's "
        "output to <logs>/<run-id>/<name>.log, prints a live status line, and stops everything when the required "
        "processes are done (exit 0), when one of them dies (exit 1, naming it), or on Ctrl-C (SIGINT to every "
        "process, SIGKILL after the grace period).");
    s.positionals("PROFILE", "a profile of config/launch/, or a launch YAML file")
        .repeated("set", "NAME=VALUE", "set a variable of the profile (e.g. --set source=seq/0017)")
        .option("run-id", "ID", "the run's folder name", "", "<profile>-<date>-<time>")
        .option("logs", "DIR", "where run folders go", "", "<repo>/logs")
        .option("url", "URL", "LCM URL of every process", "", "the profile's url")
        .option("prefix", "P", "channel prefix of every process")
        .option("log-channels", "L", "channels lcm-logger records, comma-separated", "",
                "the profile's logger.channels: TRACKS,STATUS,MODEL_SNAPSHOTS; TRACKS,MODELS,STATUS for every frame's "
                "models")
        .option("dedicated-channels", "LIST",
                "channels on a bus of their own, comma-separated (\"\": everything on the run's bus); a recorded "
                "channel stays on the run's bus",
                "", "the profile's dedicated_channels")
        .flag("no-status", "no live status line");
    return s;
  }();
  return spec;
}

fs::path selfDir(const char* argv0) {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::absolute(argv0).parent_path() : self.parent_path();
}

std::string defaultRunId(const std::string& profile) {
  const std::time_t now = std::time(nullptr);
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y%m%d-%H%M%S", std::localtime(&now));
  return profile + "-" + stamp;
}

// What the command line asks for.
struct LaunchOptions {
  std::string profile, run_id, logs, url, prefix;
  odamot::launch::LaunchOverrides lists;
  std::map<std::string, std::string> overrides;
  bool live = true;
};

// Throws UsageError for a command line that does not parse.
LaunchOptions parseOptions(const odamot::CommandLine& cl) {
  LaunchOptions o;
  if (cl.positional().size() != 1) {
    throw odamot::UsageError(cl.positional().empty() ? "a launch profile is required"
                                                     : "one profile only, got '" + cl.positional()[0] + "' and '" +
                                                           cl.positional()[1] + "'");
  }
  o.profile = cl.positional()[0];
  o.live = !cl.flag("no-status");
  for (const std::string& v : cl.all("set")) {
    const auto eq = v.find('=');
    if (eq == std::string::npos || eq == 0) throw odamot::UsageError("--set: expected NAME=VALUE, got '" + v + "'");
    o.overrides[v.substr(0, eq)] = v.substr(eq + 1);
  }
  o.run_id = cl.get("run-id");
  o.logs = cl.get("logs");
  o.url = cl.get("url");
  o.prefix = cl.get("prefix");
  const auto list = [](const std::string& comma_separated) {
    std::vector<std::string> items;
    std::stringstream in(comma_separated);
    for (std::string item; std::getline(in, item, ',');) {
      if (!item.empty()) items.push_back(item);
    }
    return items;
  };
  if (!cl.get("log-channels").empty()) o.lists.logger_channels = list(cl.get("log-channels"));
  if (cl.has("dedicated-channels")) o.lists.dedicated_channels = list(cl.get("dedicated-channels"));
  return o;
}

// A file, else config/launch/<profile>.yaml; a ConfigError listing the known profiles if neither exists.
fs::path profileFile(const fs::path& root, const std::string& profile) {
  const fs::path file = fs::exists(profile) ? fs::path(profile) : root / "config" / "launch" / (profile + ".yaml");
  if (!fs::exists(file)) {
    std::string known;
    for (const auto& entry : fs::directory_iterator(root / "config" / "launch")) {
      if (entry.path().extension() == ".yaml") known += (known.empty() ? "" : ", ") + entry.path().stem().string();
    }
    throw ConfigError("no launch profile '" + profile + "' (" + file.string() + "); profiles: " + known);
  }
  return file;
}

// The profile with its variables expanded; --log-channels and --dedicated-channels replace its lists.
LaunchConfig loadConfig(const fs::path& file, const LaunchOptions& o, const fs::path& root, const fs::path& bin,
                        const fs::path& run_dir) {
  const std::map<std::string, std::string> builtins{{"root", root.string()},
                                                    {"bin", bin.string()},
                                                    {"run_dir", run_dir.string()},
                                                    {"url", o.url},
                                                    {"prefix", o.prefix}};
  return LaunchConfig::load(file.string(), o.overrides, builtins, o.lists);
}

// lcm-logger from the PyPI package in .venv: its binary itself, not the
// .venv/bin/lcm-logger script that runs it as a child of Python (which a
// signal to the logger's pid, or the end of the launcher, would not reach);
// else the script; else lcm-logger on PATH.
std::string loggerExecutable(const fs::path& root) {
  std::error_code ec;
  for (const auto& lib : fs::directory_iterator(root / ".venv" / "lib", ec)) {
    const fs::path binary = lib.path() / "site-packages" / "bin" / "lcm-logger";
    if (::access(binary.c_str(), X_OK) == 0) return binary.string();
  }
  const fs::path script = root / ".venv" / "bin" / "lcm-logger";
  return fs::exists(script) ? script.string() : "lcm-logger";
}

int launch(const LaunchOptions& o, const char* argv0) {
  const fs::path bin = selfDir(argv0);
  const fs::path root = odamot::tools::repositoryRoot();
  const fs::path file = profileFile(root, o.profile);
  const std::string name = file.stem().string();
  const fs::path run_dir = fs::absolute(fs::path(o.logs.empty() ? (root / "logs").string() : o.logs) /
                                        (o.run_id.empty() ? defaultRunId(name) : o.run_id));
  fs::create_directories(run_dir);
  const LaunchConfig config = loadConfig(file, o, root, bin, run_dir);
  for (const std::string& channel : config.kept_for_recording) {
    std::cerr << "odamot-launch: " << channel
              << " is recorded, so it stays on the run's bus (lcm-logger listens there)\n";
  }
  const std::string logger = loggerExecutable(root);
  std::cerr << "odamot-launch: " << name << " on " << config.url
            << (config.channel_prefix.empty() ? "" : " prefix " + config.channel_prefix) << "; run folder "
            << run_dir.string() << "\n";
  Launcher launcher(config, run_dir.string(), bin.string(), logger, o.live);
  const LaunchResult result = launcher.run();
  if (result.exit_code != 0) {
    std::cerr << "odamot-launch: " << result.message << "\n";
  }
  std::cerr << "odamot-launch: " << (result.exit_code == 0 ? "done" : "stopped") << "; logs in " << run_dir.string()
            << (config.logger.enabled ? " (outputs.lcmlog, " : " (") << "<process>.log, summary.txt)\n";
  return result.exit_code;
}

}  // namespace

int main(int argc, char** argv) {
  return odamot::runTool(commandLineSpec(), argc, argv, parseOptions, [&](const LaunchOptions& options) {
    try {
      return launch(options, argv[0]);
    } catch (const ConfigError& e) {
      // A profile that does not match its params is a bad input, as a bad option is.
      std::cerr << "odamot-launch: " << e.what() << "\n";
      return 2;
    }
  });
}
