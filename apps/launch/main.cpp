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
#include "odamot/common/error.hpp"

namespace {

namespace fs = std::filesystem;
using odamot::ConfigError;
using odamot::launch::LaunchConfig;
using odamot::launch::Launcher;
using odamot::launch::LaunchResult;

const char* const kUsage = R"(usage: odamot-launch <profile | file.yaml> [options]

Starts the processes of config/launch/<profile>.yaml in order (each once its
heartbeat is on STATUS), records the output channels with lcm-logger into
<logs>/<run-id>/outputs.lcmlog, writes each process's output to
<logs>/<run-id>/<name>.log, prints a live status line, and stops everything
when the required processes are done (exit 0), when one of them dies (exit 1,
naming it), or on Ctrl-C (SIGINT to every process, SIGKILL after the grace period).

  --set NAME=VALUE   set a variable of the profile (e.g. --set source=seq/0017)
  --run-id ID        the run's folder name (default: <profile>-<date>-<time>)
  --logs DIR         where run folders go (default: <repo>/logs)
  --url URL          LCM URL of every process (overrides the profile's url)
  --prefix P         channel prefix of every process
  --log-channels L   channels lcm-logger records, comma-separated (default: the
                     profile's logger.channels: TRACKS,STATUS,MODEL_SNAPSHOTS;
                     TRACKS,MODELS,STATUS for every frame's models)
  --no-status        no live status line
)";

fs::path selfDir(const char* argv0) {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::absolute(argv0).parent_path() : self.parent_path();
}

// $ODAMOT_ROOT, else the checkout this build/bin belongs to, else the one it was built from.
fs::path repoRoot(const fs::path& bin) {
  if (const char* root = std::getenv("ODAMOT_ROOT")) return root;
  const fs::path checkout = bin.parent_path().parent_path();
  if (fs::exists(checkout / "config" / "launch")) return checkout;
  return ODAMOT_SOURCE_DIR;
}

std::string defaultRunId(const std::string& profile) {
  const std::time_t now = std::time(nullptr);
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y%m%d-%H%M%S", std::localtime(&now));
  return profile + "-" + stamp;
}

// What the command line asks for.
struct LaunchOptions {
  std::string profile, run_id, logs, url, prefix, log_channels;
  std::map<std::string, std::string> overrides;
  bool live = true;
  bool help = false;
};

// Throws ConfigError for a command line that does not parse.
LaunchOptions parseOptions(int argc, char** argv) {
  LaunchOptions o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "-h" || a == "--help") {
      o.help = true;
      return o;
    }
    if (a == "--no-status") {
      o.live = false;
      continue;
    }
    if (a.rfind("--", 0) != 0) {
      if (!o.profile.empty()) throw ConfigError("one profile only, got '" + o.profile + "' and '" + a + "'");
      o.profile = a;
      continue;
    }
    if (i + 1 >= argc) throw ConfigError("option " + a + " needs a value");
    const std::string v = argv[++i];
    if (a == "--set") {
      const auto eq = v.find('=');
      if (eq == std::string::npos || eq == 0) throw ConfigError("--set: expected NAME=VALUE, got '" + v + "'");
      o.overrides[v.substr(0, eq)] = v.substr(eq + 1);
    } else if (a == "--run-id") {
      o.run_id = v;
    } else if (a == "--logs") {
      o.logs = v;
    } else if (a == "--url") {
      o.url = v;
    } else if (a == "--prefix") {
      o.prefix = v;
    } else if (a == "--log-channels") {
      o.log_channels = v;
    } else {
      throw ConfigError("unknown option " + a);
    }
  }
  if (o.profile.empty()) throw ConfigError("a launch profile is required");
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

// The profile with its variables expanded; --log-channels replaces its logger's channels.
LaunchConfig loadConfig(const fs::path& file, const LaunchOptions& o, const fs::path& root, const fs::path& bin,
                        const fs::path& run_dir) {
  const std::map<std::string, std::string> builtins{{"root", root.string()},
                                                    {"bin", bin.string()},
                                                    {"run_dir", run_dir.string()},
                                                    {"url", o.url},
                                                    {"prefix", o.prefix}};
  LaunchConfig config = LaunchConfig::load(file.string(), o.overrides, builtins);
  if (!o.log_channels.empty()) {
    config.logger.channels.clear();
    std::stringstream list(o.log_channels);
    for (std::string c; std::getline(list, c, ',');) {
      if (!c.empty()) config.logger.channels.push_back(c);
    }
  }
  return config;
}

int launch(const LaunchOptions& o, const char* argv0) {
  const fs::path bin = selfDir(argv0);
  const fs::path root = repoRoot(bin);
  const fs::path file = profileFile(root, o.profile);
  const std::string name = file.stem().string();
  const fs::path run_dir = fs::absolute(fs::path(o.logs.empty() ? (root / "logs").string() : o.logs) /
                                        (o.run_id.empty() ? defaultRunId(name) : o.run_id));
  fs::create_directories(run_dir);
  const LaunchConfig config = loadConfig(file, o, root, bin, run_dir);
  const fs::path venv_logger = root / ".venv" / "bin" / "lcm-logger";
  const std::string logger = fs::exists(venv_logger) ? venv_logger.string() : "lcm-logger";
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
  LaunchOptions options;
  try {
    options = parseOptions(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "odamot-launch: " << e.what() << "\n\n" << kUsage;
    return 2;
  }
  if (options.help) {
    std::cout << kUsage;
    return 0;
  }
  try {
    return launch(options, argv[0]);
  } catch (const std::exception& e) {
    std::cerr << "odamot-launch: " << e.what() << "\n";
    return dynamic_cast<const ConfigError*>(&e) != nullptr ? 2 : 1;
  }
}
