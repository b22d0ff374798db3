#include "launch_config.hpp"

#include <algorithm>

#include "odamot/transport/transport_params.hpp"

namespace odamot::launch {

std::string expandVariables(const std::string& text, const std::map<std::string, std::string>& variables,
                            const std::string& where) {
  std::string out;
  std::size_t pos = 0;
  while (true) {
    const std::size_t start = text.find("${", pos);
    if (start == std::string::npos) break;
    const std::size_t end = text.find('}', start);
    if (end == std::string::npos) throw ConfigError(where + ": unterminated '${' in '" + text + "'");
    const std::string name = text.substr(start + 2, end - start - 2);
    const auto it = variables.find(name);
    if (it == variables.end()) {
      std::string known;
      for (const auto& [k, v] : variables) known += (known.empty() ? "" : ", ") + k;
      throw ConfigError(where + ": unknown variable '${" + name + "}' (known: " + known + ")");
    }
    out += text.substr(pos, start - pos) + it->second;
    pos = end + 1;
  }
  return out + text.substr(pos);
}

LaunchConfig LaunchConfig::load(const std::string& path, const std::map<std::string, std::string>& overrides,
                                const std::map<std::string, std::string>& builtins,
                                const LaunchOverrides& command_line) {
  const ConfigSection root = ConfigSection::loadFile(path);
  LaunchConfig c;
  root.read("url", c.url);
  root.read("channel_prefix", c.channel_prefix);
  root.read("start_timeout_s", c.start_timeout_s, Range<double>{0.1, 3600.0});
  root.read("grace_period_s", c.grace_period_s, Range<double>{0.0, 600.0});

  std::map<std::string, std::string> variables = builtins;
  // --url / --prefix of the command line win over the file.
  if (const auto it = builtins.find("url"); it != builtins.end() && !it->second.empty()) c.url = it->second;
  if (const auto it = builtins.find("prefix"); it != builtins.end() && !it->second.empty())
    c.channel_prefix = it->second;
  transport::TransportParams transport;
  transport.url = c.url;
  c.url = transport.resolvedUrl();
  variables["url"] = c.url;
  variables["prefix"] = c.channel_prefix;

  const ConfigSection logger = root.section("logger", true);
  logger.read("enabled", c.logger.enabled);
  logger.read("channels", c.logger.channels);
  logger.read("restart", c.logger.restart, {"never", "on-failure"});
  logger.read("max_restarts", c.logger.max_restarts, Range<int>{0, 1000});
  logger.read("restart_backoff_s", c.logger.restart_backoff_s, Range<double>{0.0, 600.0});
  logger.finish();
  if (command_line.logger_channels) c.logger.channels = *command_line.logger_channels;

  root.read("dedicated_channels", c.dedicated_channels);
  if (command_line.dedicated_channels) c.dedicated_channels = *command_line.dedicated_channels;
  const auto joined = [](const std::vector<std::string>& channels) {
    std::string list;
    for (const std::string& channel : channels) list += (list.empty() ? "" : ",") + channel;
    return list;
  };
  // Checks the names as the processes will.
  transport::TransportParams::checkDedicable(c.dedicated_channels, root.where("dedicated_channels"));
  const auto recorded = [&](const std::string& channel) {
    return c.logger.enabled &&
           std::find(c.logger.channels.begin(), c.logger.channels.end(), channel) != c.logger.channels.end();
  };
  std::copy_if(c.dedicated_channels.begin(), c.dedicated_channels.end(), std::back_inserter(c.kept_for_recording),
               recorded);
  c.dedicated_channels.erase(std::remove_if(c.dedicated_channels.begin(), c.dedicated_channels.end(), recorded),
                             c.dedicated_channels.end());
  variables["dedicated_channels"] = joined(c.dedicated_channels);

  std::vector<std::string> names;
  const ConfigSection vars = root.section("variables", true);
  vars.read("names", names);
  for (const std::string& name : names) {
    std::string value;
    vars.readRequired(name, value);
    variables[name] = value;
  }
  vars.finish();
  for (const auto& [name, value] : overrides) {
    if (name == "dedicated_channels") {
      throw ConfigError("--set dedicated_channels=...: use --dedicated-channels (the profile's `dedicated_channels`)");
    }
    if (variables.count(name) == 0 || builtins.count(name) != 0) {
      throw ConfigError("--set " + name + "=...: '" + name + "' is not a variable of " + path +
                        " (its variables.names)");
    }
    variables[name] = value;
  }
  // Variables may refer to the built-ins and to each other, once.
  for (const std::string& name : names) {
    variables[name] = expandVariables(variables[name], variables, vars.where(name));
  }

  std::vector<std::string> order;
  root.readRequired("start_order", order);
  const ConfigSection processes = root.section("processes");
  for (const std::string& name : order) {
    const ConfigSection s = processes.section(name);
    ProcessSpec p;
    p.name = name;
    s.readRequired("command", p.command);
    s.read("env", p.env);
    s.read("heartbeat", p.heartbeat);
    s.read("required", p.required);
    s.read("restart", p.restart, {"never", "on-failure"});
    s.read("max_restarts", p.max_restarts, Range<int>{0, 1000});
    s.read("restart_backoff_s", p.restart_backoff_s, Range<double>{0.0, 600.0});
    std::string nice = "0";
    s.read("nice", nice);
    nice = expandVariables(nice, variables, s.where("nice"));
    try {
      std::size_t used = 0;
      p.nice = std::stoi(nice, &used);
      if (used != nice.size() || p.nice < -20 || p.nice > 19) throw std::invalid_argument(nice);
    } catch (const std::logic_error&) {
      throw ConfigError(s.where("nice") + ": expected an integer in -20..19, got '" + nice + "'");
    }
    s.finish();
    p.role = p.heartbeat.empty() ? ProcessRole::kTool : ProcessRole::kNode;
    if (p.command.empty()) throw ConfigError(s.where("command") + ": empty command");
    for (std::string& arg : p.command) arg = expandVariables(arg, variables, s.where("command"));
    for (std::string& e : p.env) {
      e = expandVariables(e, variables, s.where("env"));
      if (e.find('=') == std::string::npos)
        throw ConfigError(s.where("env") + ": expected NAME=value, got '" + e + "'");
    }
    c.processes.push_back(std::move(p));
  }
  processes.finish();
  root.finish();
  return c;
}

}  // namespace odamot::launch
