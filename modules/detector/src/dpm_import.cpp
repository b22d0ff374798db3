#include "odamot/detector/dpm_import.hpp"

#include <cmath>
#include <cstdint>
#include <filesystem>

#include <opencv2/core.hpp>

#include "odamot/common/error.hpp"
#include "odamot/features/fhog.hpp"

namespace odamot::detector {
namespace {

// More values than any root filter has (INRIA's are 15 x 5 x 32); a file
// announcing more is refused before anything is allocated for it.
constexpr int64_t kMaxFilterValues = 1 << 20;

class DpmReader {
 public:
  explicit DpmReader(std::string path) : path_(std::move(path)) {
    if (!std::filesystem::is_regular_file(path_)) throw InputError(path_, 0, "DPM model file not found");
    try {
      storage_.open(path_, cv::FileStorage::READ | cv::FileStorage::FORMAT_XML);
    } catch (const cv::Exception& e) {
      throw InputError(path_, 0, "not a readable cv::FileStorage XML file: " + e.msg);
    }
    if (!storage_.isOpened()) throw InputError(path_, 0, "cannot open as a cv::FileStorage XML file");
  }

  cv::FileNode node(const std::string& name) const {
    const cv::FileNode n = storage_[name];
    if (n.empty()) throw error(name, "missing");
    return n;
  }

  int integer(const std::string& name) const {
    const cv::FileNode n = node(name);
    if (!n.isInt()) throw error(name, "expected an integer");
    return static_cast<int>(n);
  }

  std::vector<double> reals(const std::string& name) const {
    const cv::FileNode n = node(name);
    // cv::FileStorage reads a one-element list as a scalar.
    if (n.isReal() || n.isInt()) return checked({static_cast<double>(n)}, name);
    if (!n.isSeq()) throw error(name, "expected a list of numbers");
    std::vector<double> values;
    for (size_t i = 0; i < n.size(); ++i) {
      const cv::FileNode v = n[static_cast<int>(i)];
      if (!v.isReal() && !v.isInt()) throw error(name + "[" + std::to_string(i) + "]", "expected a number");
      values.push_back(static_cast<double>(v));
    }
    return checked(values, name);
  }

  std::vector<double> checked(std::vector<double> values, const std::string& name) const {
    for (size_t i = 0; i < values.size(); ++i) {
      if (!std::isfinite(values[i])) throw error(name + "[" + std::to_string(i) + "]", "not finite");
    }
    return values;
  }

  cv::Mat matrix(const std::string& sequence, size_t index) const {
    const std::string name = sequence + "[" + std::to_string(index) + "]";
    const cv::FileNode n = node(sequence)[static_cast<int>(index)];
    // Checked before OpenCV reads it: cv::FileStorage allocates rows x cols x
    // channels as the file says, whatever the data holds.
    if (!n.isMap() || !n["rows"].isInt() || !n["cols"].isInt() || !n["dt"].isString() || !n["data"].isSeq()) {
      throw error(name, "expected an opencv-matrix (rows, cols, dt, data)");
    }
    const int64_t rows = static_cast<int>(n["rows"]), cols = static_cast<int>(n["cols"]);
    const std::string type = static_cast<std::string>(n["dt"]);
    if (type != "d" && type != "f")
      throw error(name, "element type '" + type + "', expected d or f (one real channel)");
    if (rows <= 0 || cols <= 0 || rows * cols > kMaxFilterValues) {
      throw error(name, std::to_string(rows) + " x " + std::to_string(cols) + " values, expected 1 to " +
                            std::to_string(kMaxFilterValues));
    }
    if (static_cast<int64_t>(n["data"].size()) != rows * cols) {
      throw error(name,
                  std::to_string(n["data"].size()) + " values in data, rows x cols is " + std::to_string(rows * cols));
    }
    cv::Mat m;
    try {
      n >> m;
    } catch (const cv::Exception& e) {
      throw error(name, "not an opencv-matrix: " + e.msg);
    }
    if (m.empty() || m.channels() != 1 || (m.depth() != CV_64F && m.depth() != CV_32F)) {
      throw error(name, "expected a non-empty real opencv-matrix");
    }
    m.convertTo(m, CV_64F);
    if (!cv::checkRange(m)) throw error(name, "holds a value that is not finite");
    return m;
  }

  InputError error(const std::string& node_name, const std::string& what) const {
    return InputError(path_, 0, "node '" + node_name + "': " + what);
  }

 private:
  std::string path_;
  cv::FileStorage storage_;
};

}  // namespace

DpmImport importDpmModel(const std::string& path, const std::string& category) {
  const DpmReader reader(path);
  if (const int sbin = reader.integer("SBin"); sbin != 8) {
    throw reader.error("SBin", "cell size " + std::to_string(sbin) + " px, fhog models need 8");
  }
  if (const int features = reader.integer("NumFeatures"); features != features::kFhogChannels) {
    throw reader.error("NumFeatures", std::to_string(features) + " features per cell, fhog has " +
                                          std::to_string(features::kFhogChannels));
  }
  const int components = reader.integer("NumComponents");
  if (components < 1) throw reader.error("NumComponents", "expected at least 1");
  const std::vector<double> bias = reader.reals("Bias");
  if (static_cast<int>(bias.size()) != components) {
    throw reader.error("Bias", std::to_string(bias.size()) + " values for " + std::to_string(components) +
                                   " components (NumComponents)");
  }
  const cv::FileNode roots = reader.node("RootFilters");
  if (!roots.isSeq() || static_cast<int>(roots.size()) != components) {
    throw reader.error("RootFilters", "expected a list of " + std::to_string(components) +
                                          " matrices (NumComponents), got " + std::to_string(roots.size()));
  }
  DpmImport out;
  out.interval = reader.integer("Interval");
  out.model.category = category;
  out.model.feature_kind = "fhog";
  out.model.source = "cv::dpm XML " + path;
  for (int c = 0; c < components; ++c) {
    const cv::Mat filter = reader.matrix("RootFilters", static_cast<size_t>(c));
    if (filter.cols % features::kFhogChannels != 0) {
      throw reader.error("RootFilters[" + std::to_string(c) + "]",
                         std::to_string(filter.cols) + " columns, expected cells x 32");
    }
    LinearModel model;
    model.feature_kind = "fhog";
    model.geometry = {filter.rows, filter.cols / features::kFhogChannels};
    // cv::dpm stores a filter as rows x (cols * 32), channels interleaved:
    // exactly the layout of FhogExtractor::pool().
    model.weights.resize(static_cast<Eigen::Index>(filter.total()));
    for (int r = 0; r < filter.rows; ++r) {
      const double* row = filter.ptr<double>(r);
      for (int k = 0; k < filter.cols; ++k) model.weights(static_cast<Eigen::Index>(r) * filter.cols + k) = row[k];
    }
    model.bias = bias[static_cast<size_t>(c)];
    out.model.components.push_back(std::move(model));
  }
  if (!reader.node("NumParts").empty()) {
    for (const double parts : reader.reals("NumParts")) {
      if (!(parts >= 0 && parts <= 1e6))
        throw reader.error("NumParts", "expected part counts, got " + std::to_string(parts));
      out.parts_ignored.push_back(static_cast<int>(parts));
    }
  }
  return out;
}

}  // namespace odamot::detector
