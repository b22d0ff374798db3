#include "odamot/common/command_line.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <iostream>
#include <sstream>

namespace odamot {

namespace {

constexpr std::size_t kHelpWidth = 100;
// Option names longer than this put their help on the next line.
constexpr std::size_t kNameColumn = 24;

// `text` wrapped to kHelpWidth, every line after the first indented by `indent`
// spaces; the first line starts after `used` columns.
std::string wrap(const std::string& text, std::size_t indent, std::size_t used) {
  std::string out;
  std::size_t column = used;
  std::istringstream words(text);
  bool first = true;
  for (std::string word; words >> word;) {
    if (!first && column + 1 + word.size() > kHelpWidth) {
      out += "\n" + std::string(indent, ' ');
      column = indent;
    } else if (!first) {
      out += ' ';
      ++column;
    }
    out += word;
    column += word.size();
    first = false;
  }
  return out;
}

std::string joinChoices(const std::vector<std::string>& allowed) {
  std::string out;
  for (std::size_t i = 0; i < allowed.size(); ++i) {
    out += (i == 0 ? "" : i + 1 == allowed.size() ? " or " : ", ") + allowed[i];
  }
  return out;
}

}  // namespace

CommandLineSpec::CommandLineSpec(std::string tool, std::string synopsis, std::string about)
    : tool_(std::move(tool)), synopsis_(std::move(synopsis)), about_(std::move(about)) {}

CommandLineSpec& CommandLineSpec::add(Option option) {
  if (option.name.empty() || option.name[0] == '-' || index_.count(option.name) || option.name == "help") {
    throw std::logic_error(tool_ + ": option name '" + option.name + "' is empty, starts with '-' or is taken");
  }
  index_[option.name] = options_.size();
  options_.push_back(std::move(option));
  return *this;
}

CommandLineSpec& CommandLineSpec::option(const std::string& name, const std::string& value_name,
                                         const std::string& help, const std::string& fallback,
                                         const std::string& shown_default) {
  return add({name, value_name, help, Kind::kValue, fallback, shown_default, {}});
}

CommandLineSpec& CommandLineSpec::required(const std::string& name, const std::string& value_name,
                                           const std::string& help) {
  return add({name, value_name, help, Kind::kRequired, "", "", {}});
}

CommandLineSpec& CommandLineSpec::repeated(const std::string& name, const std::string& value_name,
                                           const std::string& help) {
  return add({name, value_name, help, Kind::kRepeated, "", "", {}});
}

CommandLineSpec& CommandLineSpec::flag(const std::string& name, const std::string& help) {
  return add({name, "", help, Kind::kFlag, "", "", {}});
}

CommandLineSpec& CommandLineSpec::alias(const std::string& alias, const std::string& name) {
  const auto it = index_.find(name);
  if (it == index_.end() || index_.count(alias) || alias == "help") {
    throw std::logic_error(tool_ + ": alias --" + alias + " of an unknown option --" + name + ", or taken");
  }
  options_[it->second].aliases.push_back(alias);
  index_[alias] = it->second;
  return *this;
}

CommandLineSpec& CommandLineSpec::positionals(const std::string& name, const std::string& help) {
  positional_name_ = name;
  positional_help_ = help;
  return *this;
}

const CommandLineSpec::Option& CommandLineSpec::find(const std::string& name) const {
  static const Option kHelp{"help", "", "print this help and exit", Kind::kFlag, "", "", {}};
  if (name == "help") return kHelp;
  const auto it = index_.find(name);
  if (it == index_.end()) throw std::logic_error(tool_ + " has no option --" + name);
  return options_[it->second];
}

std::string CommandLineSpec::usage() const {
  std::ostringstream out;
  out << "usage: " << synopsis_ << "\n";
  if (!about_.empty()) out << "\n" << wrap(about_, 0, 0) << "\n";
  out << "\n";
  auto entry = [&](const std::string& names, const std::string& help) {
    std::string line = "  " + names;
    if (line.size() + 2 > kNameColumn) {
      line += "\n" + std::string(kNameColumn, ' ');
    } else {
      line += std::string(kNameColumn - line.size(), ' ');
    }
    out << line << wrap(help, kNameColumn, kNameColumn) << "\n";
  };
  if (!positional_name_.empty()) entry(positional_name_, positional_help_);
  for (const Option& o : options_) {
    std::string help = o.help;
    for (const std::string& alias : o.aliases) help += " (also --" + alias + ")";
    switch (o.kind) {
      case Kind::kFlag:
        break;
      case Kind::kRequired:
        help += " (required)";
        break;
      case Kind::kRepeated:
        help += " (repeatable; default: none)";
        break;
      case Kind::kValue:
        help += " (default: " +
                (!o.shown_default.empty() ? o.shown_default
                 : !o.fallback.empty()    ? o.fallback
                                          : "none") +
                ")";
        break;
    }
    entry("--" + o.name + (o.value_name.empty() ? "" : " " + o.value_name), help);
  }
  entry("--help, -h", find("help").help);
  return out.str();
}

CommandLine::CommandLine(const CommandLineSpec& spec, int argc, const char* const* argv, int first) : spec_(spec) {
  for (int i = first; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "-h" || arg == "--help") {
      flags_.insert("help");
      continue;
    }
    if (arg.rfind("--", 0) != 0 || arg == "--") {
      if (!spec_.allowsPositionals()) throw UsageError("unexpected argument '" + arg + "'");
      positional_.push_back(arg);
      continue;
    }
    const std::size_t equals = arg.find('=');
    const std::string key = arg.substr(2, equals == std::string::npos ? std::string::npos : equals - 2);
    if (!spec_.knows(key)) throw UsageError("unknown option '--" + key + "'");
    const CommandLineSpec::Option& option = spec_.find(key);
    if (option.kind == CommandLineSpec::Kind::kFlag) {
      if (equals != std::string::npos) throw UsageError("--" + key + " takes no value");
      flags_.insert(option.name);
    } else if (equals != std::string::npos) {
      values_[option.name].push_back(arg.substr(equals + 1));
    } else {
      if (i + 1 >= argc) throw UsageError("--" + key + " needs a value (" + option.value_name + ")");
      values_[option.name].push_back(argv[++i]);
    }
  }
}

bool CommandLine::has(const std::string& key) const { return values_.count(spec_.find(key).name) > 0; }

bool CommandLine::flag(const std::string& name) const { return flags_.count(spec_.find(name).name) > 0; }

std::string CommandLine::get(const std::string& key) const {
  const CommandLineSpec::Option& option = spec_.find(key);
  const auto it = values_.find(option.name);
  return it == values_.end() ? option.fallback : it->second.back();
}

std::string CommandLine::required(const std::string& key) const {
  if (!has(key)) throw UsageError("--" + key + " is required");
  return get(key);
}

std::vector<std::string> CommandLine::all(const std::string& key) const {
  const auto it = values_.find(spec_.find(key).name);
  return it == values_.end() ? std::vector<std::string>{} : it->second;
}

int CommandLine::integerAtLeast(const std::string& key, int min) const {
  const std::string text = get(key);
  char* end = nullptr;
  errno = 0;
  const long value = std::strtol(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || errno == ERANGE || value < min || value > INT32_MAX) {
    throw UsageError("--" + key + ": expected an integer" + (min == INT32_MIN ? "" : " >= " + std::to_string(min)) +
                     ", got '" + text + "'");
  }
  return static_cast<int>(value);
}

double CommandLine::real(const std::string& key) const {
  const std::string text = get(key);
  char* end = nullptr;
  errno = 0;
  const double value = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || errno == ERANGE) {
    throw UsageError("--" + key + ": expected a number, got '" + text + "'");
  }
  return value;
}

std::string CommandLine::choice(const std::string& key, const std::vector<std::string>& allowed) const {
  const std::string value = get(key);
  if (std::find(allowed.begin(), allowed.end(), value) == allowed.end()) {
    throw UsageError("--" + key + ": expected " + joinChoices(allowed) + ", got '" + value + "'");
  }
  return value;
}

std::string numberText(double value) {
  for (int precision = 1;; ++precision) {
    std::ostringstream out;
    out.precision(precision);
    out << value;
    if (precision >= 17 || std::strtod(out.str().c_str(), nullptr) == value) return out.str();
  }
}

int reportUsageError(const CommandLineSpec& spec, const std::exception& error) {
  std::cerr << spec.tool() << ": " << error.what() << "\n(" << spec.tool() << " --help lists the options)\n";
  return 2;
}

}  // namespace odamot
