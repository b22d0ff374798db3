#include "odamot/eval/kitti.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include "odamot/common/error.hpp"
#include "odamot/io/kitti_labels.hpp"
#include "record_lines.hpp"

namespace odamot::eval {
namespace {

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

// The io reader gives one row per non-blank line; this pairs them with line numbers.
std::vector<std::pair<io::KittiObject, int>> readRowsWithLines(const std::string& path) {
  std::vector<io::KittiObject> rows = io::readKittiFile(path);
  const std::vector<int> lines = detail::nonBlankLineNumbers(path);
  if (lines.size() != rows.size()) throw InputError(path, 0, "file changed while it was read");
  std::vector<std::pair<io::KittiObject, int>> out;
  out.reserve(rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) out.emplace_back(std::move(rows[i]), lines[i]);
  return out;
}

// A result row as the devkit reads it. Unlike io::readKittiFile it accepts
// x2 < x1 or y2 < y1, as the devkit does (it scores such a box as empty):
// published tracker output has boxes clipped past the image border
// (CIWT 0006.txt:643). Only the fields the evaluation uses are kept.
struct ResultRow {
  int frame = 0, id = 0, truncation = 0, occlusion = 0;
  std::string type;
  double x1 = 0, y1 = 0, x2 = 0, y2 = 0;
};

const char* const kResultFields[] = {"frame", "id", "type", "truncated", "occluded", "alpha", "x1", "y1", "x2",
                                     "y2",    "h",  "w",    "l",         "X",        "Y",     "Z",  "ry", "score"};

std::vector<std::pair<ResultRow, int>> readResultRows(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "cannot open file");
  std::vector<std::pair<ResultRow, int>> rows;
  std::string line;
  std::vector<std::string> f;
  for (int n = 1; std::getline(in, line); ++n) {
    std::istringstream fields(line);
    f.clear();
    for (std::string field; fields >> field;) f.push_back(field);
    if (f.empty()) continue;
    if (f.size() != 17 && f.size() != 18) {
      throw InputError(path, n,
                       "expected 17 or 18 fields (frame id type truncated occluded alpha x1 y1 x2 y2 h w l "
                       "X Y Z ry [score]), got " +
                           std::to_string(f.size()));
    }
    double v[18] = {};
    for (std::size_t i = 0; i < f.size(); ++i) {
      if (i == 2) continue;
      const std::string& t = f[i];
      const char* begin = t.c_str() + (t[0] == '+' ? 1 : 0);
      const auto [end, ec] = std::from_chars(begin, t.c_str() + t.size(), v[i]);
      if (ec != std::errc() || end != t.c_str() + t.size() || !std::isfinite(v[i])) {
        throw InputError(path, n,
                         std::string("field '") + kResultFields[i] + "': expected a finite number, got '" + t + "'");
      }
    }
    for (int i : {0, 1, 4}) {
      if (v[i] != std::floor(v[i])) {
        throw InputError(path, n,
                         std::string("field '") + kResultFields[i] + "': expected an integer, got '" +
                             f[static_cast<std::size_t>(i)] + "'");
      }
    }
    if (v[0] < 0) throw InputError(path, n, "field 'frame': expected >= 0, got '" + f[0] + "'");
    ResultRow r;
    r.frame = static_cast<int>(v[0]);
    r.id = static_cast<int>(v[1]);
    r.type = f[2];
    r.truncation = static_cast<int>(v[3]);  // Python's int(): towards zero
    r.occlusion = static_cast<int>(v[4]);
    r.x1 = v[6];
    r.y1 = v[7];
    r.x2 = v[8];
    r.y2 = v[9];
    rows.emplace_back(std::move(r), n);
  }
  return rows;
}

}  // namespace

KittiClass kittiClassFromName(const std::string& name) {
  const std::string n = lower(name);
  if (n == "car") return KittiClass::Car;
  if (n == "pedestrian") return KittiClass::Pedestrian;
  throw std::invalid_argument("unknown KITTI class '" + name + "': expected car or pedestrian");
}

std::string kittiClassName(KittiClass cls) { return cls == KittiClass::Car ? "car" : "pedestrian"; }

std::string kittiNeighbourType(KittiClass cls) { return cls == KittiClass::Car ? "van" : "person_sitting"; }

bool devkitKeepsType(const std::string& type, KittiClass cls) {
  const std::string t = lower(type);
  for (const std::string& kept : {kittiClassName(cls), kittiNeighbourType(cls), std::string("dontcare")}) {
    if (t.find(kept) != std::string::npos) return true;
  }
  return false;
}

SequenceBoxes loadKittiFile(const std::string& path, const SequenceRange& range, KittiClass cls, FileRole role) {
  SequenceBoxes sequence(range, path);
  if (role == FileRole::GroundTruth) {
    for (auto& [row, line] : readRowsWithLines(path)) {
      TrackBox box;
      box.type = lower(row.type);
      if (row.id == -1 && box.type != "dontcare") continue;
      box.id = row.id;
      box.box = row.box;
      box.truncation = static_cast<int>(row.truncated);  // Python's int(): towards zero
      box.occlusion = row.occluded;
      box.record = line;
      sequence.add(row.frame, std::move(box));
    }
    return sequence;
  }
  for (auto& [row, line] : readResultRows(path)) {
    TrackBox box;
    box.type = lower(row.type);
    if (row.id == -1 && box.type != "dontcare") continue;
    if (!devkitKeepsType(box.type, cls)) continue;
    box.id = row.id;
    box.box = Box::fromCorners(row.x1, row.y1, row.x2, row.y2);
    box.truncation = row.truncation;
    box.occlusion = row.occlusion;
    box.record = line;
    if (row.x2 < row.x1 || row.y2 < row.y1) {
      sequence.warnings.push_back(path + ":" + std::to_string(line) +
                                  ": inverted box (x2 < x1 or y2 < y1), scored as an empty box as the devkit does");
    }
    sequence.add(row.frame, std::move(box));
  }
  sequence.requireUniqueIds();
  return sequence;
}

SequenceRange kittiRangeFromLabels(const std::string& path, const std::string& name) {
  const std::vector<io::KittiObject> rows = io::readKittiFile(path);
  if (rows.empty()) throw InputError(path, 0, "empty label file: pass a seqmap to give its frame count");
  int last = 0;
  for (const auto& r : rows) last = std::max(last, r.frame);
  return {name, 0, last + 1};
}

std::vector<SequenceRange> readSeqmap(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, 0, "cannot open seqmap");
  std::vector<SequenceRange> ranges;
  std::set<std::string> names;
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    std::istringstream fields(line);
    std::string name, placeholder, first, end, extra;
    fields >> name >> placeholder >> first >> end;
    if (!fields || (fields >> extra)) {
      throw InputError(path, n, "expected 4 fields 'name empty first end', got '" + line + "'");
    }
    SequenceRange r{name, 0, 0};
    try {
      std::size_t used_first = 0, used_end = 0;
      r.first_frame = std::stoi(first, &used_first);
      r.end_frame = std::stoi(end, &used_end);
      if (used_first != first.size() || used_end != end.size()) throw std::invalid_argument("trailing text");
    } catch (const std::exception&) {
      throw InputError(path, n, "first and end frames must be integers, got '" + first + "' and '" + end + "'");
    }
    if (r.first_frame < 0 || r.end_frame <= r.first_frame) {
      throw InputError(path, n, "expected 0 <= first < end, got " + first + " and " + end);
    }
    if (!names.insert(name).second) throw InputError(path, n, "sequence " + name + " is listed twice");
    ranges.push_back(r);
  }
  if (ranges.empty()) throw InputError(path, 0, "seqmap lists no sequence");
  return ranges;
}

}  // namespace odamot::eval
