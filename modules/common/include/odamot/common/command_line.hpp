#pragma once

#include <map>
#include <set>
#include <string>
#include <vector>

namespace odamot {

// The options of a command-line tool: `--key value` (a key may repeat) and
// `--flag`, plus positional arguments. Every mistake is a std::invalid_argument
// naming the option: an unknown option, a missing value, a malformed number,
// a missing required option.
class CommandLine {
 public:
  // Parses argv[first..argc). `options` take a value, `flags` do not (names
  // without the leading "--"); "-h" counts as --help when "help" is a flag.
  // With `allow_positional` false, a word that is not an option is an error.
  CommandLine(int argc, const char* const* argv, int first, std::set<std::string> options,
              std::set<std::string> flags = {}, bool allow_positional = false);

  bool has(const std::string& key) const { return values_.count(key) > 0; }
  bool flag(const std::string& name) const { return flags_.count(name) > 0; }
  // The last value of `key`, or `fallback`.
  std::string get(const std::string& key, const std::string& fallback = "") const;
  std::string required(const std::string& key) const;
  // Every value of a repeated option, in order.
  std::vector<std::string> all(const std::string& key) const;
  int integer(const std::string& key, int fallback) const;
  double real(const std::string& key, double fallback) const;
  const std::vector<std::string>& positional() const { return positional_; }

 private:
  std::map<std::string, std::vector<std::string>> values_;
  std::set<std::string> flags_;
  std::vector<std::string> positional_;
};

}  // namespace odamot
