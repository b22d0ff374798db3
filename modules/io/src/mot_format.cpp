#include "odamot/io/mot_format.hpp"

#include <cmath>
#include <map>
#include <set>
#include <stdexcept>
#include <utility>

#include "odamot/common/error.hpp"
#include "text_fields.hpp"

namespace odamot::io {
namespace {

using detail::LineRef;
using detail::parseInteger;
using detail::parseNumber;

const char* const kColumnNames[] = {"frame", "id", "x", "y", "w", "h", "conf", "col8", "col9", "col10"};

MotObject parseRow(const std::vector<std::string_view>& f, const LineRef& where) {
  if (f.size() < 7 || f.size() > 10) {
    throw InputError(
        where.file, where.line,
        "expected 7 to 10 comma-separated fields (frame,id,x,y,w,h,conf[,x,y,z]), got " + std::to_string(f.size()));
  }
  MotObject o;
  o.frame = parseInteger(f[0], where, "frame");
  if (o.frame < 1) {
    throw InputError(where.file, where.line,
                     "field 'frame': expected >= 1 (frames are 1-based), got " + std::string(f[0]));
  }
  o.id = parseInteger(f[1], where, "id");
  const double x = parseNumber(f[2], where, "x"), y = parseNumber(f[3], where, "y");
  const double w = parseNumber(f[4], where, "w"), h = parseNumber(f[5], where, "h");
  if (w < 0) throw InputError(where.file, where.line, "field 'w': expected >= 0, got " + std::string(f[4]));
  if (h < 0) throw InputError(where.file, where.line, "field 'h': expected >= 0, got " + std::string(f[5]));
  o.box = {x, y, w, h};
  o.confidence = parseNumber(f[6], where, "conf");
  for (std::size_t i = 7; i < f.size(); ++i) o.extra.push_back(parseNumber(f[i], where, kColumnNames[i]));
  return o;
}

std::string trim(const std::string& s) {
  const auto first = s.find_first_not_of(" \t");
  if (first == std::string::npos) return {};
  return s.substr(first, s.find_last_not_of(" \t") - first + 1);
}

}  // namespace

std::vector<MotObject> readMotFile(const std::string& path) {
  const auto lines = detail::readLines(path);
  std::vector<MotObject> rows;
  rows.reserve(lines.size());
  for (std::size_t i = 0; i < lines.size(); ++i) {
    if (detail::isBlank(lines[i])) continue;
    rows.push_back(parseRow(detail::splitCommas(lines[i]), LineRef{path, static_cast<int>(i) + 1}));
  }
  return rows;
}

void writeMotResults(const std::string& path, const std::vector<MotObject>& rows) {
  std::set<std::pair<int, int>> seen;
  std::string text;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const MotObject& r = rows[i];
    const std::string what =
        "MOT row " + std::to_string(i) + " (frame " + std::to_string(r.frame) + ", id " + std::to_string(r.id) + "): ";
    if (r.frame < 1) throw std::invalid_argument(what + "frames are 1-based");
    for (double v : {r.box.x, r.box.y, r.box.w, r.box.h, r.confidence}) {
      if (!std::isfinite(v)) throw std::invalid_argument(what + "non-finite value");
    }
    if (!seen.insert({r.frame, r.id}).second) throw std::invalid_argument(what + "appears twice");
    auto fixed3 = [](double v) { return detail::formatFixed(v, 3); };
    text += std::to_string(r.frame) + ',' + std::to_string(r.id) + ',' + fixed3(r.box.x) + ',' + fixed3(r.box.y) + ',' +
            fixed3(r.box.w) + ',' + fixed3(r.box.h) + ',' + detail::formatFixed(r.confidence, 6) + ",-1,-1,-1\n";
  }
  detail::writeTextFile(path, text);
}

MotSequenceInfo readMotSequenceInfo(const std::string& path) {
  const auto lines = detail::readLines(path);
  std::map<std::string, std::pair<std::string, int>> values;  // key -> (value, line)
  bool in_sequence = false;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const int line_no = static_cast<int>(i) + 1;
    const std::string line = trim(lines[i]);
    if (line.empty() || line[0] == ';' || line[0] == '#') continue;
    if (line.front() == '[') {
      if (line.back() != ']') throw InputError(path, line_no, "malformed section header '" + line + "'");
      in_sequence = line == "[Sequence]";
      continue;
    }
    const auto eq = line.find('=');
    if (eq == std::string::npos) throw InputError(path, line_no, "expected key=value, got '" + line + "'");
    if (in_sequence) values[trim(line.substr(0, eq))] = {trim(line.substr(eq + 1)), line_no};
  }
  MotSequenceInfo info;
  auto required = [&](const std::string& key) -> const std::pair<std::string, int>& {
    const auto it = values.find(key);
    if (it == values.end()) throw InputError(path, 0, "[Sequence] key '" + key + "' is missing");
    return it->second;
  };
  auto positiveInt = [&](const std::string& key) {
    const auto& [text, line_no] = required(key);
    const int v = parseInteger(text, LineRef{path, line_no}, key);
    if (v <= 0) throw InputError(path, line_no, "field '" + key + "': expected > 0, got " + text);
    return v;
  };
  info.name = required("name").first;
  {
    const auto& [text, line_no] = required("frameRate");
    info.frame_rate = parseNumber(text, LineRef{path, line_no}, "frameRate");
    if (!(info.frame_rate > 0)) throw InputError(path, line_no, "field 'frameRate': expected > 0, got " + text);
  }
  info.length = positiveInt("seqLength");
  info.width = positiveInt("imWidth");
  info.height = positiveInt("imHeight");
  if (values.count("imDir")) info.image_dir = values["imDir"].first;
  if (values.count("imExt")) info.image_ext = values["imExt"].first;
  return info;
}

}  // namespace odamot::io
