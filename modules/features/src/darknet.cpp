#include "odamot/features/darknet.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <set>
#include <sstream>

#include "odamot/common/error.hpp"
#include "odamot/common/sha256.hpp"

namespace odamot::features {
namespace {

std::string trim(const std::string& s) {
  const auto begin = s.find_first_not_of(" \t\r");
  if (begin == std::string::npos) return "";
  const auto end = s.find_last_not_of(" \t\r");
  return s.substr(begin, end - begin + 1);
}

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "cannot open the file");
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw InputError(path, 0, "cannot read the file");
  return bytes;
}

// One [section] of a cfg with its key=value options.
struct CfgSection {
  std::string type;
  int line = 0;
  std::map<std::string, std::string> options;
};

class CfgReader {
 public:
  CfgReader(std::string path, const std::string& text) : path_(std::move(path)) {
    std::istringstream in(text);
    std::string raw;
    int line = 0;
    while (std::getline(in, raw)) {
      ++line;
      const std::string s = trim(raw);
      if (s.empty() || s[0] == '#' || s[0] == ';') continue;
      if (s.front() == '[') {
        if (s.back() != ']') throw InputError(path_, line, "unterminated section header '" + s + "'");
        sections_.push_back({trim(s.substr(1, s.size() - 2)), line, {}});
        continue;
      }
      const auto eq = s.find('=');
      if (eq == std::string::npos) throw InputError(path_, line, "expected key=value or [section], got '" + s + "'");
      if (sections_.empty()) throw InputError(path_, line, "an option before the first [section]");
      sections_.back().options[trim(s.substr(0, eq))] = trim(s.substr(eq + 1));
    }
    if (sections_.empty() || (sections_.front().type != "net" && sections_.front().type != "network")) {
      throw InputError(path_, sections_.empty() ? 0 : sections_.front().line, "a Darknet cfg starts with [net]");
    }
  }

  const std::vector<CfgSection>& sections() const { return sections_; }
  const std::string& path() const { return path_; }

  int integer(const CfgSection& s, const std::string& key, int fallback) const {
    const auto it = s.options.find(key);
    if (it == s.options.end()) return fallback;
    try {
      size_t used = 0;
      const int v = std::stoi(it->second, &used);
      if (used == it->second.size()) return v;
    } catch (const std::exception&) {
    }
    throw InputError(path_, s.line, "[" + s.type + "] " + key + "=" + it->second + " is not an integer");
  }
  double real(const CfgSection& s, const std::string& key, double fallback) const {
    const auto it = s.options.find(key);
    if (it == s.options.end()) return fallback;
    try {
      size_t used = 0;
      const double v = std::stod(it->second, &used);
      if (used == it->second.size()) return v;
    } catch (const std::exception&) {
    }
    throw InputError(path_, s.line, "[" + s.type + "] " + key + "=" + it->second + " is not a number");
  }
  std::string text(const CfgSection& s, const std::string& key, const std::string& fallback) const {
    const auto it = s.options.find(key);
    return it == s.options.end() ? fallback : it->second;
  }
  std::vector<double> list(const CfgSection& s, const std::string& key) const {
    const auto it = s.options.find(key);
    if (it == s.options.end()) throw InputError(path_, s.line, "[" + s.type + "] needs " + key + "=");
    std::vector<double> out;
    std::stringstream items(it->second);
    std::string item;
    while (std::getline(items, item, ',')) {
      item = trim(item);
      try {
        size_t used = 0;
        out.push_back(std::stod(item, &used));
        if (used == item.size()) continue;
      } catch (const std::exception&) {
      }
      throw InputError(path_, s.line,
                       "[" + s.type + "] " + key + "=" + it->second + ": '" + item + "' is not a number");
    }
    return out;
  }
  // Options that change a layer's parameters or shape in ways this reader
  // does not model are refused rather than misread.
  void refuse(const CfgSection& s, const std::vector<std::string>& keys) const {
    for (const std::string& k : keys) {
      if (s.options.count(k)) {
        throw InputError(path_, s.line, "[" + s.type + "] option " + k + "= is not supported by the Darknet reader");
      }
    }
  }

 private:
  std::string path_;
  std::vector<CfgSection> sections_;
};

// What the reader knows of each layer after its own section.
struct Layer {
  const CfgSection* section = nullptr;
  int channels = 0;
  int stride = 1;          // input pixels per output cell
  size_t first_float = 0;  // offset of its parameters in the weights file (floats after the header)
  size_t floats = 0;
  bool batch_normalize = false;
  std::string activation;
  int filters = 0, size = 0, conv_stride = 1, groups = 1;
};

int resolveLayerIndex(const CfgReader& cfg, const CfgSection& s, int here, double value) {
  const int v = static_cast<int>(value);
  const int index = v < 0 ? here + v : v;
  if (index < 0 || index >= here) {
    throw InputError(
        cfg.path(), s.line,
        "[" + s.type + "] refers to layer " + std::to_string(v) + ", outside layers 0.." + std::to_string(here - 1));
  }
  return index;
}

std::vector<Layer> layersOf(const CfgReader& cfg, int input_channels) {
  std::vector<Layer> layers;
  const auto& sections = cfg.sections();
  for (size_t i = 1; i < sections.size(); ++i) {
    const CfgSection& s = sections[i];
    const int here = static_cast<int>(layers.size());
    const int in_channels = here == 0 ? input_channels : layers.back().channels;
    const int in_stride = here == 0 ? 1 : layers.back().stride;
    Layer l;
    l.section = &s;
    l.channels = in_channels;
    l.stride = in_stride;
    if (s.type == "convolutional") {
      cfg.refuse(s, {"stride_x", "stride_y", "antialiasing", "share_index", "binary", "xnor", "deform", "dilation"});
      l.filters = cfg.integer(s, "filters", 1);
      l.size = cfg.integer(s, "size", 1);
      l.conv_stride = cfg.integer(s, "stride", 1);
      l.groups = cfg.integer(s, "groups", 1);
      l.batch_normalize = cfg.integer(s, "batch_normalize", 0) != 0;
      l.activation = cfg.text(s, "activation", "logistic");
      if (l.filters <= 0 || l.size <= 0 || l.conv_stride <= 0 || l.groups <= 0 || in_channels % l.groups != 0) {
        throw InputError(cfg.path(), s.line,
                         "[convolutional] with filters " + std::to_string(l.filters) + ", size " +
                             std::to_string(l.size) + ", stride " + std::to_string(l.conv_stride) + ", groups " +
                             std::to_string(l.groups) + " over " + std::to_string(in_channels) + " channels");
      }
      l.floats = static_cast<size_t>(l.filters) * (l.batch_normalize ? 4 : 1) +
                 static_cast<size_t>(l.filters) * (in_channels / l.groups) * l.size * l.size;
      l.channels = l.filters;
      l.stride = in_stride * l.conv_stride;
    } else if (s.type == "maxpool") {
      cfg.refuse(s, {"maxpool_depth", "stride_x", "stride_y", "antialiasing"});
      l.stride = in_stride * cfg.integer(s, "stride", 1);
    } else if (s.type == "upsample") {
      const int factor = cfg.integer(s, "stride", 2);
      if (factor <= 0 || in_stride % factor != 0) {
        throw InputError(
            cfg.path(), s.line,
            "[upsample] stride " + std::to_string(factor) + " of a stride-" + std::to_string(in_stride) + " map");
      }
      l.stride = in_stride / factor;
    } else if (s.type == "route") {
      cfg.refuse(s, {"groups", "group_id"});
      l.channels = 0;
      bool first = true;
      for (const double v : cfg.list(s, "layers")) {
        const Layer& from = layers[resolveLayerIndex(cfg, s, here, v)];
        if (!first && from.stride != l.stride) {
          throw InputError(cfg.path(), s.line, "[route] joins maps of different strides");
        }
        l.channels += from.channels;
        l.stride = from.stride;
        first = false;
      }
    } else if (s.type == "shortcut") {
      cfg.refuse(s, {"weights_type", "weights_normalization"});
      const Layer& from = layers[resolveLayerIndex(cfg, s, here, cfg.real(s, "from", -1))];
      if (from.channels != in_channels || from.stride != in_stride) {
        throw InputError(cfg.path(), s.line, "[shortcut] adds maps of different shapes");
      }
    } else if (s.type != "dropout" && s.type != "yolo") {
      throw InputError(cfg.path(), s.line, "layer type [" + s.type + "] is not supported by the Darknet reader");
    }
    l.first_float = layers.empty() ? 0 : layers.back().first_float + layers.back().floats;
    layers.push_back(l);
  }
  return layers;
}

// The OpenCV name of a convolutional layer's output (cv::dnn's Darknet
// importer names layers by type and darknet index).
std::string openCvOutputName(const CfgReader& cfg, const Layer& l, int index) {
  if (l.activation == "leaky") return "leaky_" + std::to_string(index);
  if (l.activation != "linear") {
    throw InputError(cfg.path(), l.section->line,
                     "a head's input map has activation '" + l.activation + "'; only linear and leaky are supported");
  }
  return (l.batch_normalize ? "bn_" : "conv_") + std::to_string(index);
}

YoloHead headOf(const CfgReader& cfg, const std::vector<Layer>& layers, int yolo_index,
                const std::vector<float>& data) {
  const CfgSection& s = *layers[yolo_index].section;
  cfg.refuse(s, {"new_coords"});
  if (cfg.real(s, "scale_x_y", 1.0) != 1.0) {
    throw InputError(cfg.path(), s.line, "[yolo] scale_x_y other than 1 is not supported");
  }
  YoloHead h;
  h.cfg_line = s.line;
  h.classes = cfg.integer(s, "classes", 20);
  const std::vector<double> anchors = cfg.list(s, "anchors");
  const int num = cfg.integer(s, "num", static_cast<int>(anchors.size() / 2));
  if (anchors.size() != static_cast<size_t>(2 * num) || h.classes <= 0) {
    throw InputError(cfg.path(), s.line,
                     "[yolo] has " + std::to_string(anchors.size()) + " anchor values for num=" + std::to_string(num) +
                         " and " + std::to_string(h.classes) + " classes");
  }
  for (const double m : cfg.list(s, "mask")) {
    const int a = static_cast<int>(m);
    if (a < 0 || a >= num) throw InputError(cfg.path(), s.line, "[yolo] mask names anchor " + std::to_string(a));
    h.mask.push_back(a);
    h.anchors.push_back({static_cast<float>(anchors[2 * a]), static_cast<float>(anchors[2 * a + 1])});
  }
  if (yolo_index < 2) throw InputError(cfg.path(), s.line, "[yolo] needs a convolution over a map before it");
  const Layer& conv = layers[yolo_index - 1];
  const Layer& input = layers[yolo_index - 2];
  const int outputs = static_cast<int>(h.mask.size()) * h.outputsPerAnchor();
  if (conv.section->type != "convolutional" || conv.size != 1 || conv.conv_stride != 1 || conv.groups != 1 ||
      conv.batch_normalize || conv.activation != "linear" || conv.filters != outputs) {
    throw InputError(cfg.path(), conv.section->line,
                     "the head of the [yolo] at line " + std::to_string(s.line) +
                         " must be a 1x1 convolution with linear activation, no batch_normalize and " +
                         std::to_string(outputs) + " filters (" + std::to_string(h.mask.size()) + " anchors x (5 + " +
                         std::to_string(h.classes) + " classes))");
  }
  if (input.section->type != "convolutional") {
    throw InputError(cfg.path(), input.section->line,
                     "the input of the head at line " + std::to_string(conv.section->line) +
                         " must be a [convolutional] layer, not [" + input.section->type + "]");
  }
  h.conv_layer = yolo_index - 1;
  h.input_layer = openCvOutputName(cfg, input, yolo_index - 2);
  h.channels = input.channels;
  h.stride = conv.stride;
  // Darknet stores a convolution without batch norm as biases, then weights
  // (filters x channels x size x size).
  h.bias = Eigen::Map<const Eigen::VectorXf>(data.data() + conv.first_float, outputs);
  h.weights = Eigen::Map<const Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
      data.data() + conv.first_float + outputs, outputs, h.channels);
  return h;
}

// The parameters after the weights file's header; throws when their count is
// not what the cfg needs.
std::vector<float> weightData(const std::string& path, const std::string& bytes, size_t needed) {
  if (bytes.size() < 12) throw InputError(path, 0, "too short for a Darknet weights header");
  int32_t version[3];
  std::memcpy(version, bytes.data(), sizeof(version));
  // Darknet writes the "seen" counter as 64 bits from format 0.2 on.
  // (In 64 bits: a corrupt header's major version times 10 would overflow.)
  const bool wide_seen = int64_t{version[0]} * 10 + version[1] >= 2 && version[0] < 1000 && version[1] < 1000;
  const size_t header = 12 + (wide_seen ? 8 : 4);
  const size_t expected = header + 4 * needed;
  if (bytes.size() != expected) {
    throw InputError(path, 0,
                     "holds " + std::to_string(bytes.size()) + " bytes, the cfg needs " + std::to_string(expected) +
                         " (a " + std::to_string(header) + "-byte header and " + std::to_string(needed) +
                         " parameters): the file is " +
                         (bytes.size() < expected ? "truncated, or for another cfg" : "for another cfg"));
  }
  std::vector<float> data(needed);
  // A cfg without parameters leaves data() null, which memcpy must not get.
  if (needed > 0) std::memcpy(data.data(), bytes.data() + header, 4 * needed);
  return data;
}

void checkDigest(const std::string& digest_list, const std::string& path) {
  const std::string name = std::filesystem::path(path).filename().string();
  const std::string expected = expectedDigest(digest_list, name);
  const std::string actual = sha256OfFile(path);
  if (actual != expected) {
    throw InputError(path, 0,
                     "SHA-256 is " + actual + ", " + digest_list + " expects " + expected +
                         ": the file is not the one the profile was made for");
  }
}

}  // namespace

std::string expectedDigest(const std::string& digest_list, const std::string& file_name) {
  std::istringstream in(readFile(digest_list));
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    line = trim(line);
    if (line.empty() || line[0] == '#') continue;
    const auto space = line.find_first_of(" \t");
    const std::string digest = line.substr(0, space);
    const bool hex = digest.size() == 64 && std::all_of(digest.begin(), digest.end(), [](char c) {
                       return (c >= '0' && c <= '9') || (c >= 'a' && c <= 'f');
                     });
    if (space == std::string::npos || !hex) {
      throw InputError(digest_list, number, "expected '<64 lower-case hex digits>  <file name>'");
    }
    std::string name = trim(line.substr(space));
    if (!name.empty() && name[0] == '*') name = name.substr(1);
    if (name == file_name) return digest;
  }
  throw InputError(digest_list, 0, "has no SHA-256 for '" + file_name + "'");
}

int DarknetModel::classIndex(const std::string& name) const {
  const auto it = std::find(class_names.begin(), class_names.end(), name);
  if (it != class_names.end()) return static_cast<int>(it - class_names.begin());
  std::string some;
  for (size_t i = 0; i < std::min<size_t>(class_names.size(), 8); ++i) some += (i ? ", " : "") + class_names[i];
  throw InputError(files.names, 0, "has no class '" + name + "' (its classes: " + some + ", ...)");
}

DarknetModel loadDarknetModel(const DarknetFiles& files) {
  DarknetModel model;
  model.files = files;
  if (model.files.digests.empty()) {
    model.files.digests = (std::filesystem::path(files.cfg).parent_path() / "SHA256SUMS").string();
  }
  for (const std::string* path : {&files.cfg, &files.weights, &files.names}) checkDigest(model.files.digests, *path);
  model.cfg_sha256 = sha256OfFile(files.cfg);
  model.weights_sha256 = sha256OfFile(files.weights);
  model.names_sha256 = sha256OfFile(files.names);

  const CfgReader cfg(files.cfg, readFile(files.cfg));
  const int input_channels = cfg.integer(cfg.sections().front(), "channels", 3);
  const std::vector<Layer> layers = layersOf(cfg, input_channels);
  const size_t needed = layers.empty() ? 0 : layers.back().first_float + layers.back().floats;
  const std::vector<float> data = weightData(files.weights, readFile(files.weights), needed);
  for (int i = 0; i < static_cast<int>(layers.size()); ++i) {
    if (layers[i].section->type == "yolo") model.heads.push_back(headOf(cfg, layers, i, data));
  }
  if (model.heads.empty()) throw InputError(files.cfg, 0, "has no [yolo] head");
  std::stable_sort(model.heads.begin(), model.heads.end(),
                   [](const YoloHead& a, const YoloHead& b) { return a.stride < b.stride; });
  for (const YoloHead& h : model.heads) model.max_stride = std::max(model.max_stride, h.stride);

  std::istringstream names(readFile(files.names));
  std::string line;
  while (std::getline(names, line)) {
    line = trim(line);
    if (!line.empty()) model.class_names.push_back(line);
  }
  for (const YoloHead& h : model.heads) {
    if (h.classes != static_cast<int>(model.class_names.size())) {
      throw InputError(files.names, 0,
                       "lists " + std::to_string(model.class_names.size()) + " classes, the head at " + files.cfg +
                           ":" + std::to_string(h.cfg_line) + " has " + std::to_string(h.classes));
    }
  }
  return model;
}

double sigmoid(double x) { return x >= 0 ? 1.0 / (1.0 + std::exp(-x)) : std::exp(x) / (1.0 + std::exp(x)); }

Box decodeYoloBox(const YoloHead& head, const FeatureLevel& level, int anchor, int row, int col, double tx,
                  double ty, double tw, double th) {
  const double cx = (col + sigmoid(tx)) * level.cell_size;
  const double cy = (row + sigmoid(ty)) * level.cell_size;
  const double w = head.anchors[anchor][0] * std::exp(tw) / level.scale;
  const double h = head.anchors[anchor][1] * std::exp(th) / level.scale;
  return {cx - w / 2, cy - h / 2, w, h};
}

}  // namespace odamot::features
