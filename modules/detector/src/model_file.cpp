#include "odamot/detector/model_file.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>

#include <yaml-cpp/yaml.h>

#include "odamot/common/error.hpp"

namespace odamot::detector {
namespace {

constexpr const char* kFormat = "odamot-linear-model-1";

class StrictReader {
 public:
  explicit StrictReader(std::string path) : path_(std::move(path)) {}

  int line(const YAML::Node& n) const { return n.Mark().line >= 0 ? n.Mark().line + 1 : 0; }

  InputError error(const YAML::Node& n, const std::string& key, const std::string& what) const {
    return InputError(path_, line(n), "key '" + key + "': " + what);
  }

  // The keys of `map`, all of which must be in `allowed`.
  void onlyKeys(const YAML::Node& map, const std::string& where, const std::set<std::string>& allowed) const {
    for (const auto& entry : map) {
      if (!entry.first.IsScalar()) {
        throw error(entry.first, where.empty() ? "(top level)" : where,
                    "a key is a YAML sequence or mapping; expected a key name");
      }
      const std::string key = entry.first.as<std::string>();
      if (!allowed.count(key)) throw error(entry.first, where.empty() ? key : where + "." + key, "unknown key");
    }
  }

  YAML::Node required(const YAML::Node& map, const std::string& key, const std::string& name) const {
    const YAML::Node n = map[key];
    if (!n) throw InputError(path_, line(map), "missing key '" + name + "'");
    return n;
  }

  std::string text(const YAML::Node& n, const std::string& name) const {
    if (!n.IsScalar()) throw error(n, name, "expected a string");
    return n.Scalar();
  }

  template <class T>
  T number(const YAML::Node& n, const std::string& name, const char* expected) const {
    T value{};
    if (!n.IsScalar() || !YAML::convert<T>::decode(n, value)) {
      throw error(n, name, std::string("expected ") + expected + ", got '" + (n.IsScalar() ? n.Scalar() : "") + "'");
    }
    if constexpr (std::is_floating_point_v<T>) {
      if (!std::isfinite(value)) throw error(n, name, "not a finite number");
    }
    return value;
  }

  std::vector<double> numbers(const YAML::Node& n, const std::string& name) const {
    if (!n.IsSequence()) throw error(n, name, "expected a list of numbers");
    std::vector<double> values;
    values.reserve(n.size());
    for (size_t i = 0; i < n.size(); ++i)
      values.push_back(number<double>(n[i], name + "[" + std::to_string(i) + "]", "a number"));
    return values;
  }

  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

}  // namespace

void saveModelFile(const std::string& path, const CategoryModel& model) {
  YAML::Emitter out;
  out.SetDoublePrecision(17);
  out << YAML::BeginMap;
  out << YAML::Key << "format" << YAML::Value << kFormat;
  out << YAML::Key << "category" << YAML::Value << model.category;
  out << YAML::Key << "feature_kind" << YAML::Value << model.feature_kind;
  out << YAML::Key << "feature_params_hash" << YAML::Value << model.feature_params_hash;
  out << YAML::Key << "source" << YAML::Value << YAML::DoubleQuoted << model.source;
  out << YAML::Key << "components" << YAML::Value << YAML::BeginSeq;
  for (const LinearModel& c : model.components) {
    out << YAML::BeginMap;
    out << YAML::Key << "rows" << YAML::Value << c.geometry.rows;
    out << YAML::Key << "cols" << YAML::Value << c.geometry.cols;
    if (c.geometry.level >= 0) out << YAML::Key << "level" << YAML::Value << c.geometry.level;
    out << YAML::Key << "bias" << YAML::Value << c.bias;
    if (c.calibration) {
      out << YAML::Key << "calibration" << YAML::Value << YAML::Flow << YAML::BeginSeq << c.calibration->a
          << c.calibration->b << YAML::EndSeq;
    }
    out << YAML::Key << "weights" << YAML::Value << YAML::Flow << YAML::BeginSeq;
    for (Eigen::Index i = 0; i < c.weights.size(); ++i) out << c.weights(i);
    out << YAML::EndSeq;
    out << YAML::EndMap;
  }
  out << YAML::EndSeq << YAML::EndMap;
  if (!out.good()) throw InputError(path, 0, "cannot format the model: " + out.GetLastError());
  if (const auto parent = std::filesystem::path(path).parent_path(); !parent.empty()) {
    std::filesystem::create_directories(parent);
  }
  std::ofstream file(path);
  file << "# odamot linear detector (see modules/detector/include/odamot/detector/model_file.hpp)\n"
       << out.c_str() << "\n";
  if (!file) throw InputError(path, 0, "cannot write the model file");
}

CategoryModel loadModelFile(const std::string& path) {
  if (!std::filesystem::is_regular_file(path)) throw InputError(path, 0, "model file not found");
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw InputError(path, e.mark.line + 1, "invalid YAML: " + e.msg);
  }
  const StrictReader r(path);
  if (!root.IsMap()) throw InputError(path, 0, "expected a mapping at the top level");
  r.onlyKeys(root, "", {"format", "category", "feature_kind", "feature_params_hash", "source", "components"});
  if (const std::string format = r.text(r.required(root, "format", "format"), "format"); format != kFormat) {
    throw r.error(root["format"], "format", "'" + format + "' is not " + kFormat);
  }
  CategoryModel model;
  model.category = r.text(r.required(root, "category", "category"), "category");
  model.feature_kind = r.text(r.required(root, "feature_kind", "feature_kind"), "feature_kind");
  model.feature_params_hash = r.number<uint64_t>(r.required(root, "feature_params_hash", "feature_params_hash"),
                                                 "feature_params_hash", "an unsigned integer");
  if (root["source"]) model.source = r.text(root["source"], "source");
  const YAML::Node components = r.required(root, "components", "components");
  if (!components.IsSequence() || components.size() == 0) {
    throw r.error(components, "components", "expected a non-empty list of components");
  }
  for (size_t c = 0; c < components.size(); ++c) {
    const YAML::Node n = components[c];
    const std::string where = "components[" + std::to_string(c) + "]";
    if (!n.IsMap()) throw r.error(n, where, "expected a mapping");
    r.onlyKeys(n, where, {"rows", "cols", "level", "bias", "calibration", "weights"});
    LinearModel m;
    m.feature_kind = model.feature_kind;
    m.geometry.rows = r.number<int>(r.required(n, "rows", where + ".rows"), where + ".rows", "an integer");
    m.geometry.cols = r.number<int>(r.required(n, "cols", where + ".cols"), where + ".cols", "an integer");
    if (m.geometry.rows < 0 || m.geometry.cols < 0 || (m.geometry.rows == 0) != (m.geometry.cols == 0)) {
      throw r.error(n["rows"], where + ".rows", "rows and cols must both be positive, or both 0");
    }
    if (n["level"]) {
      m.geometry.level = r.number<int>(n["level"], where + ".level", "an integer");
      if (m.geometry.level < 0) throw r.error(n["level"], where + ".level", "must be >= 0");
    }
    m.bias = r.number<double>(r.required(n, "bias", where + ".bias"), where + ".bias", "a number");
    if (n["calibration"]) {
      const std::vector<double> ab = r.numbers(n["calibration"], where + ".calibration");
      if (ab.size() != 2) throw r.error(n["calibration"], where + ".calibration", "expected [a, b]");
      m.calibration = Calibration{ab[0], ab[1]};
    }
    const std::vector<double> w = r.numbers(r.required(n, "weights", where + ".weights"), where + ".weights");
    if (w.empty()) throw r.error(n["weights"], where + ".weights", "empty");
    m.weights = Eigen::Map<const Eigen::VectorXd>(w.data(), static_cast<Eigen::Index>(w.size()));
    model.components.push_back(std::move(m));
  }
  return model;
}

}  // namespace odamot::detector
