#include "odamot/common/config.hpp"

#include <cmath>
#include <filesystem>
#include <sstream>

#include <yaml-cpp/yaml.h>

namespace odamot {
namespace {

std::string joinPath(const std::string& a, const std::string& b) { return a.empty() ? b : a + "." + b; }

int lineOf(const YAML::Node& n) { return n.Mark().line >= 0 ? n.Mark().line + 1 : 0; }

std::string describe(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Map:
      return "a mapping";
    case YAML::NodeType::Sequence:
      return "a list";
    case YAML::NodeType::Null:
      return "nothing (null)";
    case YAML::NodeType::Scalar:
      return "'" + n.Scalar() + "'";
    default:
      return "an undefined value";
  }
}

// Sets root[a][b][c] = value for "a.b.c=value", creating mappings on the way.
void applyOverride(YAML::Node& root, const std::string& override_text) {
  const auto eq = override_text.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw ConfigError("override '" + override_text + "': expected dotted.key=value");
  }
  std::vector<std::string> keys;
  std::string key = override_text.substr(0, eq);
  for (std::size_t start = 0;;) {
    const auto dot = key.find('.', start);
    keys.push_back(key.substr(start, dot - start));
    if (keys.back().empty()) throw ConfigError("override '" + override_text + "': empty key in '" + key + "'");
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  YAML::Node value;
  try {
    value = YAML::Load(override_text.substr(eq + 1));
  } catch (const YAML::Exception& e) {
    throw ConfigError("override '" + override_text + "': invalid YAML value: " + e.msg);
  }
  // Walk with fresh handles: yaml-cpp's operator= on a node handle would
  // replace the node it refers to instead of re-pointing the handle.
  std::vector<YAML::Node> path{root};
  for (std::size_t i = 0; i + 1 < keys.size(); ++i) {
    YAML::Node next = path.back()[keys[i]];
    if (!next.IsDefined() || next.IsNull()) {
      path.back()[keys[i]] = YAML::Node(YAML::NodeType::Map);
      next = path.back()[keys[i]];
    }
    if (!next.IsMap()) {
      throw ConfigError("override '" + override_text + "': '" + keys[i] + "' is not a section");
    }
    path.push_back(next);
  }
  path.back()[keys.back()] = value;
}

}  // namespace

ConfigSection::ConfigSection(std::shared_ptr<const std::string> file, std::string path,
                             std::unique_ptr<YAML::Node> node)
    : file_(std::move(file)),
      path_(std::move(path)),
      node_(std::move(node)),
      used_(std::make_shared<std::set<std::string>>()) {}

ConfigSection::ConfigSection(const ConfigSection& o)
    : file_(o.file_), path_(o.path_), node_(std::make_unique<YAML::Node>(*o.node_)), used_(o.used_) {}

ConfigSection& ConfigSection::operator=(const ConfigSection& o) {
  if (this != &o) {
    file_ = o.file_;
    path_ = o.path_;
    node_ = std::make_unique<YAML::Node>(*o.node_);
    used_ = o.used_;
  }
  return *this;
}

ConfigSection::~ConfigSection() = default;

ConfigSection ConfigSection::loadFile(const std::string& path) { return loadFile(path, {}); }

ConfigSection ConfigSection::loadFile(const std::string& path, const std::vector<std::string>& overrides) {
  if (!std::filesystem::exists(path)) throw ConfigError(path + ": config file not found");
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw ConfigError(path + ":" + std::to_string(e.mark.line + 1) + ": invalid YAML: " + e.msg);
  }
  if (root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  if (!root.IsMap()) throw ConfigError(path + ": the top level must be a mapping of sections");
  for (const std::string& o : overrides) applyOverride(root, o);
  return ConfigSection(std::make_shared<const std::string>(path), "", std::make_unique<YAML::Node>(root));
}

ConfigSection ConfigSection::loadString(const std::string& yaml, const std::string& origin) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml);
  } catch (const YAML::Exception& e) {
    throw ConfigError(origin + ":" + std::to_string(e.mark.line + 1) + ": invalid YAML: " + e.msg);
  }
  if (root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  if (!root.IsMap()) throw ConfigError(origin + ": the top level must be a mapping");
  return ConfigSection(std::make_shared<const std::string>(origin), "", std::make_unique<YAML::Node>(root));
}

bool ConfigSection::has(const std::string& key) const { return static_cast<bool>((*node_)[key]); }

std::string ConfigSection::where(const std::string& key) const {
  const YAML::Node n = (*node_)[key];
  const int line = n ? lineOf(n) : lineOf(*node_);
  return *file_ + (line > 0 ? ":" + std::to_string(line) : std::string()) + ": key '" + joinPath(path_, key) + "'";
}

const std::string& ConfigSection::file() const { return *file_; }
const std::string& ConfigSection::path() const { return path_; }

std::string ConfigSection::resolvePath(const std::string& relative) const {
  if (relative.empty() || std::filesystem::path(relative).is_absolute()) return relative;
  return (std::filesystem::path(*file_).parent_path() / relative).lexically_normal().string();
}

void ConfigSection::requireKey(const std::string& key) const {
  if (!has(key)) throw ConfigError(where(key) + ": required key is missing");
}

ConfigSection ConfigSection::section(const std::string& key, bool optional) const {
  used_->insert(key);
  const YAML::Node n = (*node_)[key];
  if (!n) {
    if (!optional) throw ConfigError(where(key) + ": required section is missing");
    return ConfigSection(file_, joinPath(path_, key), std::make_unique<YAML::Node>(YAML::NodeType::Map));
  }
  if (n.IsNull()) {
    return ConfigSection(file_, joinPath(path_, key), std::make_unique<YAML::Node>(YAML::NodeType::Map));
  }
  if (!n.IsMap()) throw ConfigError(where(key) + ": expected a mapping, got " + describe(n));
  return ConfigSection(file_, joinPath(path_, key), std::make_unique<YAML::Node>(n));
}

template <class T>
void ConfigSection::readScalar(const std::string& key, T& value, const char* expected) const {
  used_->insert(key);
  const YAML::Node n = (*node_)[key];
  if (!n) return;
  if (!n.IsScalar()) throw ConfigError(where(key) + ": expected " + expected + ", got " + describe(n));
  try {
    value = n.as<T>();
  } catch (const YAML::Exception&) {
    throw ConfigError(where(key) + ": expected " + expected + ", got " + describe(n));
  }
}

template <class T>
void ConfigSection::readList(const std::string& key, std::vector<T>& value, const char* expected) const {
  used_->insert(key);
  const YAML::Node n = (*node_)[key];
  if (!n) return;
  if (!n.IsSequence()) throw ConfigError(where(key) + ": expected a list of " + expected + ", got " + describe(n));
  std::vector<T> out;
  for (std::size_t i = 0; i < n.size(); ++i) {
    try {
      if (!n[i].IsScalar()) throw YAML::Exception(n[i].Mark(), "not a scalar");
      out.push_back(n[i].as<T>());
    } catch (const YAML::Exception&) {
      throw ConfigError(where(key) + ": element " + std::to_string(i) + ": expected " + expected + ", got " +
                        describe(n[i]));
    }
  }
  value = std::move(out);
}

void ConfigSection::read(const std::string& key, bool& value) const { readScalar(key, value, "true or false"); }
void ConfigSection::read(const std::string& key, int& value) const { readScalar(key, value, "an integer"); }
void ConfigSection::read(const std::string& key, std::string& value) const { readScalar(key, value, "a string"); }

void ConfigSection::read(const std::string& key, double& value) const {
  readScalar(key, value, "a number");
  if (has(key) && std::isnan(value)) throw ConfigError(where(key) + ": expected a number, got NaN");
}

void ConfigSection::read(const std::string& key, std::vector<int>& value) const { readList(key, value, "integers"); }
void ConfigSection::read(const std::string& key, std::vector<double>& value) const { readList(key, value, "numbers"); }
void ConfigSection::read(const std::string& key, std::vector<std::string>& value) const {
  readList(key, value, "strings");
}

void ConfigSection::read(const std::string& key, int& value, Range<int> range) const {
  read(key, value);
  if (value < range.min || value > range.max) {
    throw ConfigError(where(key) + ": value " + std::to_string(value) + " is out of range [" +
                      std::to_string(range.min) + ", " + std::to_string(range.max) + "]");
  }
}

void ConfigSection::read(const std::string& key, double& value, Range<double> range) const {
  read(key, value);
  if (!(value >= range.min && value <= range.max)) {
    std::ostringstream msg;
    msg << where(key) << ": value " << value << " is out of range [" << range.min << ", " << range.max << "]";
    throw ConfigError(msg.str());
  }
}

void ConfigSection::read(const std::string& key, std::string& value, const std::vector<std::string>& choices) const {
  read(key, value);
  for (const auto& c : choices) {
    if (c == value) return;
  }
  std::string list;
  for (const auto& c : choices) list += (list.empty() ? "" : ", ") + c;
  throw ConfigError(where(key) + ": '" + value + "' is not one of: " + list);
}

void ConfigSection::finish() const {
  for (const auto& kv : *node_) {
    const int line = lineOf(kv.first);
    const std::string at = *file_ + (line > 0 ? ":" + std::to_string(line) : std::string());
    // YAML allows a sequence or a mapping as a key (`? [a, b] : 1`); no key of ours is one.
    if (!kv.first.IsScalar()) {
      throw ConfigError(at + ": a key in '" + (path_.empty() ? std::string("the top level") : path_) +
                        "' is a YAML sequence or mapping; expected a key name");
    }
    const std::string key = kv.first.as<std::string>();
    if (used_->count(key) == 0) {
      std::string known;
      for (const auto& k : *used_) known += (known.empty() ? "" : ", ") + k;
      throw ConfigError(at + ": unknown key '" + joinPath(path_, key) + "'" +
                        (known.empty() ? "" : " (known keys: " + known + ")"));
    }
  }
}

}  // namespace odamot
