#pragma once

#include <memory>
#include <set>
#include <string>
#include <vector>

#include "odamot/common/error.hpp"

namespace YAML {
class Node;
}

namespace odamot {

// An inclusive range check for a config value.
template <class T>
struct Range {
  T min;
  T max;
};

// A YAML mapping read strictly into a params struct. Each params struct keeps
// its defaults in its member initialisers (the single source of truth) and
// reads only the keys present:
//
//   FooParams p;
//   section.read("particles", p.particles, Range<int>{1, 100000});
//   section.finish();   // any key not read is an error
//
// Every error names the file, the line and the dotted key path.
class ConfigSection {
 public:
  // The root mapping of a YAML file. Throws ConfigError for a missing or
  // unparsable file, or a root that is not a mapping.
  static ConfigSection loadFile(const std::string& path);
  // The same, with command-line overrides "dotted.key=value" applied first
  // (value parsed as YAML: 3, 0.5, true, [1, 2], text). Overridden keys are
  // checked like the file's own; a malformed override is a ConfigError.
  static ConfigSection loadFile(const std::string& path, const std::vector<std::string>& overrides);
  // The root mapping of a YAML string; `origin` stands for the file name in errors.
  static ConfigSection loadString(const std::string& yaml, const std::string& origin = "<string>");

  ConfigSection(const ConfigSection&);
  ConfigSection& operator=(const ConfigSection&);
  ~ConfigSection();

  bool has(const std::string& key) const;
  // A nested mapping; required unless `optional` (then an absent key gives an
  // empty section, so its params keep their defaults).
  ConfigSection section(const std::string& key, bool optional = false) const;

  // Optional scalar or list: `value` keeps its default when the key is absent.
  void read(const std::string& key, bool& value) const;
  void read(const std::string& key, int& value) const;
  void read(const std::string& key, double& value) const;
  void read(const std::string& key, std::string& value) const;
  void read(const std::string& key, std::vector<int>& value) const;
  void read(const std::string& key, std::vector<double>& value) const;
  void read(const std::string& key, std::vector<std::string>& value) const;
  void read(const std::string& key, int& value, Range<int> range) const;
  void read(const std::string& key, double& value, Range<double> range) const;
  // One of `choices`.
  void read(const std::string& key, std::string& value, const std::vector<std::string>& choices) const;
  // Like read(), but absence is an error.
  template <class T, class... Extra>
  void readRequired(const std::string& key, T& value, const Extra&... extra) const {
    requireKey(key);
    read(key, value, extra...);
  }

  // Throws ConfigError if the mapping holds a key that nothing has read.
  void finish() const;

  // "file:line: key 'a.b'" for messages about a key of this section.
  std::string where(const std::string& key) const;
  const std::string& file() const;
  // The dotted path of this section ("" for the root).
  const std::string& path() const;
  // A path relative to the config file's folder, resolved; absolute paths and
  // empty strings are returned unchanged.
  std::string resolvePath(const std::string& relative) const;

 private:
  struct State;
  ConfigSection(std::shared_ptr<const std::string> file, std::string path, std::unique_ptr<YAML::Node> node);
  void requireKey(const std::string& key) const;
  template <class T>
  void readScalar(const std::string& key, T& value, const char* expected) const;
  template <class T>
  void readList(const std::string& key, std::vector<T>& value, const char* expected) const;

  std::shared_ptr<const std::string> file_;
  std::string path_;
  std::unique_ptr<YAML::Node> node_;
  std::shared_ptr<std::set<std::string>> used_;
};

}  // namespace odamot
