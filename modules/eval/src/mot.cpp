#include "odamot/eval/mot.hpp"

#include <algorithm>
#include <filesystem>

#include "odamot/common/error.hpp"
#include "odamot/io/mot_format.hpp"
#include "record_lines.hpp"

namespace odamot::eval {

SequenceBoxes loadMotFile(const std::string& path, const SequenceRange& range, FileRole role) {
  const std::vector<io::MotObject> rows = io::readMotFile(path);
  const std::vector<int> lines = detail::nonBlankLineNumbers(path);
  if (lines.size() != rows.size()) throw InputError(path, 0, "file changed while it was read");
  SequenceBoxes sequence(range, path);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const io::MotObject& row = rows[i];
    if (role == FileRole::GroundTruth && row.confidence == 0) continue;
    TrackBox box;
    box.id = row.id;
    box.box = row.box;
    box.record = lines[i];
    sequence.add(row.frame - 1, std::move(box));
  }
  if (role == FileRole::Results) sequence.requireUniqueIds();
  return sequence;
}

SequenceRange motRange(const std::string& gt_path, const std::string& seqinfo_path, const std::string& name) {
  if (std::filesystem::exists(seqinfo_path)) return {name, 0, io::readMotSequenceInfo(seqinfo_path).length};
  const std::vector<io::MotObject> rows = io::readMotFile(gt_path);
  if (rows.empty()) throw InputError(gt_path, 0, "empty ground truth and no seqinfo.ini to give the frame count");
  int last = 1;
  for (const auto& r : rows) last = std::max(last, r.frame);
  return {name, 0, last};
}

}  // namespace odamot::eval
