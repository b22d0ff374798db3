#pragma once

#include <cstdint>
#include <exception>
#include <iostream>
#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace odamot {

// A mistake on a tool's command line (unknown option, missing or malformed
// value, missing required option). main() prints it and exits with code 2.
class UsageError : public std::invalid_argument {
 public:
  explicit UsageError(const std::string& what) : std::invalid_argument(what) {}
};

// The options one odamot-* tool accepts: each with its help text and its
// default, so that --help lists them all and the parser knows them. --help
// (also -h) is always one of them.
class CommandLineSpec {
 public:
  enum class Kind { kFlag, kValue, kRequired, kRepeated };
  struct Option {
    std::string name;        // without the leading "--"
    std::string value_name;  // e.g. "FILE"; empty for a flag
    std::string help;
    Kind kind = Kind::kFlag;
    std::string fallback;       // the value when the option is absent
    std::string shown_default;  // how --help tells the default when `fallback` alone does not
    std::vector<std::string> aliases;
  };

  // `synopsis` is the usage line(s) after "usage: ", e.g. "odamot-x --in FILE
  // [options]"; `about` is a paragraph on what the tool does.
  CommandLineSpec(std::string tool, std::string synopsis, std::string about = "");

  // An option with a value; `fallback` is its value when absent. --help shows
  // `shown_default` when given, else `fallback`, else "none".
  CommandLineSpec& option(const std::string& name, const std::string& value_name, const std::string& help,
                          const std::string& fallback = "", const std::string& shown_default = "");
  CommandLineSpec& required(const std::string& name, const std::string& value_name, const std::string& help);
  // An option that may be given several times; CommandLine::all() has every value.
  CommandLineSpec& repeated(const std::string& name, const std::string& value_name, const std::string& help);
  CommandLineSpec& flag(const std::string& name, const std::string& help);
  // `--alias` is another spelling of the option `name` (declared before).
  CommandLineSpec& alias(const std::string& alias, const std::string& name);
  // Words that are not options are accepted, as `name` in the help.
  CommandLineSpec& positionals(const std::string& name, const std::string& help);

  const std::string& tool() const { return tool_; }
  // The option called `name` (or an alias of it); std::logic_error when the spec has none.
  const Option& find(const std::string& name) const;
  bool knows(const std::string& name) const { return name == "help" || index_.count(name) > 0; }
  bool allowsPositionals() const { return !positional_name_.empty(); }
  // The --help text: usage, about, then every option with its default.
  std::string usage() const;

 private:
  CommandLineSpec& add(Option option);

  std::string tool_, synopsis_, about_;
  std::vector<Option> options_;
  std::map<std::string, std::size_t> index_;
  std::string positional_name_, positional_help_;
};

// A parsed command line: `--key value` or `--key=value`, `--flag`, and
// positional words where the spec allows them. Every mistake is a UsageError
// naming the option. Values of options that were not given are the spec's
// fallbacks; asking for an option the spec does not have is a logic_error.
class CommandLine {
 public:
  // Parses argv[first..argc).
  CommandLine(const CommandLineSpec& spec, int argc, const char* const* argv, int first = 1);

  bool help() const { return flag("help"); }
  bool has(const std::string& key) const;
  bool flag(const std::string& name) const;
  // The last value given, or the fallback.
  std::string get(const std::string& key) const;
  // The value given; a UsageError when it is absent.
  std::string required(const std::string& key) const;
  // Every value of a repeated option, in order.
  std::vector<std::string> all(const std::string& key) const;
  // The value as an integer (at least `min`) or a number, else a UsageError
  // "--key: expected ..., got '...'".
  int integer(const std::string& key) const { return integerAtLeast(key, INT32_MIN); }
  int integerAtLeast(const std::string& key, int min) const;
  double real(const std::string& key) const;
  // The value, one of `allowed`, else a UsageError listing them.
  std::string choice(const std::string& key, const std::vector<std::string>& allowed) const;
  const std::vector<std::string>& positional() const { return positional_; }
  const CommandLineSpec& spec() const { return spec_; }

 private:
  CommandLineSpec spec_;
  std::map<std::string, std::vector<std::string>> values_;
  std::set<std::string> flags_;
  std::vector<std::string> positional_;
};

// A number as a fallback for CommandLineSpec::option: the shortest text that
// reads back as `value` ("0.5", "1e-05", "12").
std::string numberText(double value);

// What main() does with a UsageError: prints "<tool>: <what>" and a pointer to
// --help on stderr, and returns the exit code 2.
int reportUsageError(const CommandLineSpec& spec, const std::exception& error);

// The main() of a tool in two halves: `read_options(cl)` turns the command
// line parsed by `spec` into the tool's options (--help prints the usage and
// returns 0 before it is called; a UsageError returns 2, reportUsageError),
// then `run(options)` returns the exit code; an exception from it is printed
// as "<tool>: <what>" and returns 1.
template <class ReadOptions, class Run>
int runTool(const CommandLineSpec& spec, int argc, char** argv, ReadOptions read_options, Run run) {
  decltype(read_options(std::declval<const CommandLine&>())) options;
  try {
    const CommandLine cl(spec, argc, argv);
    if (cl.help()) {
      std::cout << spec.usage();
      return 0;
    }
    options = read_options(cl);
  } catch (const UsageError& e) {
    return reportUsageError(spec, e);
  }
  try {
    return run(options);
  } catch (const std::exception& e) {
    std::cerr << spec.tool() << ": " << e.what() << "\n";
    return 1;
  }
}

}  // namespace odamot
