#include "odamot/eval/report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "odamot/common/error.hpp"
#include "odamot/common/json_text.hpp"

namespace odamot::eval {
namespace {

enum class Kind { Percent, Count };

struct Column {
  const char* key;
  const char* header;
  Kind kind;
};

const std::vector<Column>& columns() {
  static const std::vector<Column> c = {
      {"mota", "MOTA", Kind::Percent}, {"motp", "MOTP", Kind::Percent},  {"mt", "MT", Kind::Percent},
      {"ml", "ML", Kind::Percent},     {"recall", "Rec", Kind::Percent}, {"precision", "Prec", Kind::Percent},
      {"far", "FAR", Kind::Percent},   {"ids", "IDS", Kind::Count},      {"frag", "FRG", Kind::Count},
      {"hota", "HOTA", Kind::Percent}, {"det_a", "DetA", Kind::Percent}, {"ass_a", "AssA", Kind::Percent},
      {"idf1", "IDF1", Kind::Percent}};
  return c;
}

using Fields = std::vector<std::pair<std::string, double>>;

// Every count of a sequence; integers are exact in a double.
Fields countFields(const SequenceScores& s) {
  const ClearMotCounts& c = s.clear;
  auto d = [](long v) { return static_cast<double>(v); };
  return {{"tp", d(c.tp)},
          {"fp", d(c.fp)},
          {"fn", d(c.fn)},
          {"ids", d(c.id_switches)},
          {"frag", d(c.fragmentations)},
          {"gt", d(c.gt)},
          {"ignored_tp", d(c.ignored_tp)},
          {"ignored_fn", d(c.ignored_fn)},
          {"ignored_results", d(c.ignored_results)},
          {"mostly_tracked", d(c.mostly_tracked)},
          {"partly_tracked", d(c.partly_tracked)},
          {"mostly_lost", d(c.mostly_lost)},
          {"frames", d(c.frames)},
          {"iou_sum", c.iou_sum},
          {"idtp", d(s.identity.idtp)},
          {"idfn", d(s.identity.idfn)},
          {"idfp", d(s.identity.idfp)}};
}

Fields figureFields(const Figures& f) {
  const ClearMotFigures& c = f.clear;
  const HotaFigures& h = f.hota;
  return {{"mota", c.mota},
          {"motp", c.motp},
          {"moda", c.moda},
          {"motal", c.motal},
          {"recall", c.recall},
          {"precision", c.precision},
          {"f1", c.f1},
          {"far", c.far},
          {"mt", c.mt},
          {"pt", c.pt},
          {"ml", c.ml},
          {"hota", h.mean_hota},
          {"det_a", h.mean_det_a},
          {"ass_a", h.mean_ass_a},
          {"det_re", h.mean_det_re},
          {"det_pr", h.mean_det_pr},
          {"ass_re", h.mean_ass_re},
          {"ass_pr", h.mean_ass_pr},
          {"loc_a", h.mean_loc_a},
          {"idf1", f.identity.idf1},
          {"idp", f.identity.idp},
          {"idr", f.identity.idr}};
}

std::string jsonObject(const Fields& fields, const std::string& indent) {
  std::string out = "{";
  for (std::size_t i = 0; i < fields.size(); ++i) {
    out += (i ? ",\n" : "\n") + indent + "  " + jsonString(fields[i].first) + ": " + jsonNumber(fields[i].second);
  }
  return out + "\n" + indent + "}";
}

std::string jsonArray(const HotaCounts::PerAlpha& values) {
  std::string out = "[";
  for (std::size_t i = 0; i < values.size(); ++i) out += (i ? ", " : "") + jsonNumber(values[i]);
  return out + "]";
}

std::string sequenceJson(const SequenceScores& s, const std::string& indent) {
  const Figures f = computeFigures(s);
  const std::string in = indent + "  ";
  std::string out = "{\n" + in + "\"name\": " + jsonString(s.name) + ",\n";
  out += in + "\"counts\": " + jsonObject(countFields(s), in) + ",\n";
  out += in + "\"figures\": " + jsonObject(figureFields(f), in) + ",\n";
  const std::vector<std::pair<std::string, const HotaCounts::PerAlpha*>> per_alpha = {{"alpha", nullptr},
                                                                                      {"hota", &f.hota.hota},
                                                                                      {"det_a", &f.hota.det_a},
                                                                                      {"ass_a", &f.hota.ass_a},
                                                                                      {"loc_a", &f.hota.loc_a}};
  const auto alphas = hotaAlphas();
  out += in + "\"hota_per_alpha\": {";
  for (std::size_t i = 0; i < per_alpha.size(); ++i) {
    out += (i ? ",\n" : "\n") + in + "  " + jsonString(per_alpha[i].first) + ": " +
           jsonArray(per_alpha[i].second ? *per_alpha[i].second : alphas);
  }
  out += "\n" + in + "}";
  if (!s.per_frame.empty()) {
    const std::vector<std::pair<std::string, long FrameCounts::*>> fields = {{"tp", &FrameCounts::tp},
                                                                             {"fp", &FrameCounts::fp},
                                                                             {"fn", &FrameCounts::fn},
                                                                             {"ids", &FrameCounts::id_switches}};
    out += ",\n" + in + "\"per_frame\": {\n" + in + "  \"frame\": [";
    for (std::size_t t = 0; t < s.per_frame.size(); ++t) {
      out += (t ? ", " : "") + std::to_string(s.first_frame + static_cast<int>(t));
    }
    out += "]";
    for (const auto& [key, member] : fields) {
      out += ",\n" + in + "  " + jsonString(key) + ": [";
      for (std::size_t t = 0; t < s.per_frame.size(); ++t)
        out += (t ? ", " : "") + std::to_string(s.per_frame[t].*member);
      out += "]";
    }
    out += "\n" + in + "}";
  }
  return out + "\n" + indent + "}";
}

std::string formatValue(double v, Kind kind) {
  if (!std::isfinite(v)) return "n/a";
  char buf[64];
  if (kind == Kind::Count) {
    std::snprintf(buf, sizeof buf, "%.0f", v);
  } else {
    std::snprintf(buf, sizeof buf, "%.2f", 100 * v);
  }
  return buf;
}

}  // namespace

std::vector<std::string> tableColumnKeys() {
  std::vector<std::string> keys;
  for (const Column& c : columns()) keys.emplace_back(c.key);
  return keys;
}

SummaryRow summaryRow(const std::string& label, const SequenceScores& scores) {
  SummaryRow row{label, {}};
  const Fields counts = countFields(scores), figures = figureFields(computeFigures(scores));
  for (const Column& c : columns()) {
    const Fields& from = c.kind == Kind::Count ? counts : figures;
    const auto it = std::find_if(from.begin(), from.end(), [&](const auto& kv) { return kv.first == c.key; });
    row.values[c.key] = it->second;
  }
  return row;
}

std::string formatTable(const std::vector<SummaryRow>& rows, TableStyle style) {
  std::vector<std::vector<std::string>> cells;
  std::vector<std::string> header = {"Method"};
  for (const Column& c : columns()) header.push_back(std::string(c.header) + (c.kind == Kind::Percent ? " %" : ""));
  cells.push_back(header);
  for (const SummaryRow& r : rows) {
    std::vector<std::string> line = {r.label};
    for (const Column& c : columns()) {
      const auto it = r.values.find(c.key);
      line.push_back(it == r.values.end() ? "n/a" : formatValue(it->second, c.kind));
    }
    cells.push_back(line);
  }
  std::vector<std::size_t> width(header.size(), 0);
  for (const auto& line : cells) {
    for (std::size_t i = 0; i < line.size(); ++i) width[i] = std::max(width[i], line[i].size());
  }
  auto pad = [&](const std::string& s, std::size_t i) {
    const std::string fill(width[i] - s.size(), ' ');
    return i == 0 ? s + fill : fill + s;  // method names left, numbers right
  };
  std::ostringstream out;
  for (std::size_t r = 0; r < cells.size(); ++r) {
    for (std::size_t i = 0; i < cells[r].size(); ++i) {
      if (style == TableStyle::Markdown) {
        out << "| " << pad(cells[r][i], i) << ' ';
      } else {
        out << (i ? "  " : "") << pad(cells[r][i], i);
      }
    }
    out << (style == TableStyle::Markdown ? "|\n" : "\n");
    if (r == 0) {
      for (std::size_t i = 0; i < width.size(); ++i) {
        if (style == TableStyle::Markdown) {
          out << "|" << (i == 0 ? std::string(width[i] + 2, '-') : std::string(width[i] + 1, '-') + ":");
        } else {
          out << (i ? "  " : "") << std::string(width[i], '-');
        }
      }
      out << (style == TableStyle::Markdown ? "|\n" : "\n");
    }
  }
  return out.str();
}

std::string toJson(const MethodScores& scores) {
  std::string out = "{\n";
  out += "  \"method\": " + jsonString(scores.method) + ",\n";
  out += "  \"convention\": " + jsonString(conventionName(scores.options.convention)) + ",\n";
  if (scores.options.convention == Convention::Kitti) {
    out += "  \"class\": " + jsonString(kittiClassName(scores.options.kitti_class)) + ",\n";
  }
  out += "  \"sequences\": [";
  for (std::size_t i = 0; i < scores.sequences.size(); ++i) {
    out += (i ? ",\n    " : "\n    ") + sequenceJson(scores.sequences[i], "    ");
  }
  out += "\n  ],\n";
  out += "  \"combined\": " + sequenceJson(scores.combined, "  ") + "\n}\n";
  return out;
}

void writeJson(const std::string& path, const MethodScores& scores) {
  const std::filesystem::path folder = std::filesystem::path(path).parent_path();
  std::error_code error;
  if (!folder.empty()) std::filesystem::create_directories(folder, error);
  if (error) throw InputError(path, 0, "cannot create the folder " + folder.string() + ": " + error.message());
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << toJson(scores);
  out.close();
  if (!out) throw InputError(path, 0, "cannot write the JSON file");
}

SummaryRow readSummaryRow(const std::string& json_path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(json_path);
  } catch (const YAML::Exception& e) {
    throw InputError(json_path, e.mark.line + 1, std::string("not a readable JSON file: ") + e.msg);
  }
  auto require = [&](const YAML::Node& node, const std::string& key, const std::string& where) {
    if (!node.IsMap() || !node[key]) throw InputError(json_path, 0, "missing key '" + where + key + "'");
    return node[key];
  };
  SummaryRow row;
  try {
    row.label = require(root, "method", "").as<std::string>();
    const YAML::Node combined = require(root, "combined", "");
    for (const Column& c : columns()) {
      const std::string section = c.kind == Kind::Count ? "counts" : "figures";
      const YAML::Node v = require(require(combined, section, "combined."), c.key, "combined." + section + ".");
      row.values[c.key] = v.IsNull() ? std::nan("") : v.as<double>();
    }
  } catch (const YAML::Exception& e) {
    throw InputError(json_path, e.mark.line + 1, std::string("malformed value: ") + e.msg);
  }
  return row;
}

}  // namespace odamot::eval
