#include "odamot/io/kitti_labels.hpp"

#include <cmath>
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

const char* const kColumnNames[] = {"frame", "id", "type", "truncated", "occluded", "alpha", "x1", "y1", "x2",
                                    "y2",    "h",  "w",    "l",         "X",        "Y",     "Z",  "ry", "score"};

KittiObject parseRow(const std::vector<std::string_view>& f, const LineRef& where) {
  if (f.size() != 17 && f.size() != 18) {
    throw InputError(where.file, where.line,
                     "expected 17 fields (frame id type truncated occluded alpha x1 y1 x2 y2 h w l X Y Z ry) "
                     "or 18 (with score), got " +
                         std::to_string(f.size()));
  }
  KittiObject o;
  auto number = [&](int i) { return parseNumber(f[i], where, kColumnNames[i]); };
  o.frame = parseInteger(f[0], where, "frame");
  if (o.frame < 0) throw InputError(where.file, where.line, "field 'frame': expected >= 0, got " + std::string(f[0]));
  o.id = parseInteger(f[1], where, "id");
  o.type = std::string(f[2]);
  o.truncated = number(3);
  o.occluded = parseInteger(f[4], where, "occluded");
  o.alpha = number(5);
  const double x1 = number(6), y1 = number(7), x2 = number(8), y2 = number(9);
  if (x2 < x1) {
    throw InputError(where.file, where.line,
                     "field 'x2': " + std::string(f[8]) + " is left of x1 " + std::string(f[6]));
  }
  if (y2 < y1) {
    throw InputError(where.file, where.line, "field 'y2': " + std::string(f[9]) + " is above y1 " + std::string(f[7]));
  }
  o.box = Box::fromCorners(x1, y1, x2, y2);
  o.box3d = {number(10), number(11), number(12), number(13), number(14), number(15), number(16)};
  if (f.size() == 18) o.score = number(17);
  return o;
}

void checkWritable(const KittiObject& row, std::size_t index, bool with_score) {
  const std::string what = "KITTI row " + std::to_string(index) + " (frame " + std::to_string(row.frame) + ", id " +
                           std::to_string(row.id) + "): ";
  if (row.frame < 0) throw std::invalid_argument(what + "negative frame");
  if (row.type.empty() || row.type.find_first_of(" \t\r\n") != std::string::npos) {
    throw std::invalid_argument(what + "type '" + row.type + "' must be one word");
  }
  const double values[] = {row.truncated, row.alpha,        row.box.x,           row.box.y,        row.box.w,
                           row.box.h,     row.box3d.height, row.box3d.width,     row.box3d.length, row.box3d.x,
                           row.box3d.y,   row.box3d.z,      row.box3d.rotation_y};
  for (double v : values) {
    if (!std::isfinite(v)) throw std::invalid_argument(what + "non-finite value");
  }
  if (row.box.w < 0 || row.box.h < 0) throw std::invalid_argument(what + "negative box size");
  if (with_score && (!row.score || !std::isfinite(*row.score))) {
    throw std::invalid_argument(what + "a result row needs a finite score");
  }
}

void writeRows(const std::string& path, const std::vector<KittiObject>& rows, bool with_score) {
  std::set<std::pair<int, int>> seen;
  std::string text;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    checkWritable(rows[i], i, with_score);
    if (with_score && !seen.insert({rows[i].frame, rows[i].id}).second) {
      throw std::invalid_argument("KITTI row " + std::to_string(i) + ": (frame " + std::to_string(rows[i].frame) +
                                  ", id " + std::to_string(rows[i].id) +
                                  ") appears twice; the devkit rejects such result files");
    }
    text += formatKittiRow(rows[i], with_score);
    text += '\n';
  }
  detail::writeTextFile(path, text);
}

}  // namespace

bool KittiObject::operator==(const KittiObject& o) const {
  const auto& a = box3d;
  const auto& b = o.box3d;
  return frame == o.frame && id == o.id && type == o.type && truncated == o.truncated && occluded == o.occluded &&
         alpha == o.alpha && box == o.box && a.height == b.height && a.width == b.width && a.length == b.length &&
         a.x == b.x && a.y == b.y && a.z == b.z && a.rotation_y == b.rotation_y && score == o.score;
}

std::vector<KittiObject> readKittiFile(const std::string& path) {
  const auto lines = detail::readLines(path);
  std::vector<KittiObject> rows;
  rows.reserve(lines.size());
  for (std::size_t i = 0; i < lines.size(); ++i) {
    if (detail::isBlank(lines[i])) continue;
    rows.push_back(parseRow(detail::splitBlanks(lines[i]), LineRef{path, static_cast<int>(i) + 1}));
  }
  return rows;
}

std::string formatKittiRow(const KittiObject& row, bool with_score) {
  auto fixed = [](double v) { return detail::formatFixed(v, 6); };
  std::string s = std::to_string(row.frame) + ' ' + std::to_string(row.id) + ' ' + row.type + ' ' +
                  fixed(row.truncated) + ' ' + std::to_string(row.occluded) + ' ' + fixed(row.alpha);
  for (double v : {row.box.x, row.box.y, row.box.x2(), row.box.y2(), row.box3d.height, row.box3d.width,
                   row.box3d.length, row.box3d.x, row.box3d.y, row.box3d.z, row.box3d.rotation_y}) {
    s += ' ' + fixed(v);
  }
  if (with_score) s += ' ' + fixed(row.score.value_or(0.0));
  return s;
}

void writeKittiLabels(const std::string& path, const std::vector<KittiObject>& rows) { writeRows(path, rows, false); }

void writeKittiResults(const std::string& path, const std::vector<KittiObject>& rows) { writeRows(path, rows, true); }

}  // namespace odamot::io
