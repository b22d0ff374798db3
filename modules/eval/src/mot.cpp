#include "odamot/eval/mot.hpp"

#include <algorithm>
#include <filesystem>

#include "odamot/common/error.hpp"
#include "odamot/io/mot_format.hpp"
#include "record_lines.hpp"

namespace odamot::eval {
namespace {

// MOT16+ rows: frame,id,x,y,w,h,consider,class,visibility.
constexpr std::size_t kMot16Extra = 2;

bool startsWith(const std::string& s, const std::string& prefix) { return s.rfind(prefix, 0) == 0; }

}  // namespace

SequenceBoxes loadMotFile(const std::string& path, const SequenceRange& range, FileRole role, Convention convention) {
  if (!isMotChallenge(convention)) {
    throw std::invalid_argument("loadMotFile: " + conventionName(convention) + " is not a MOTChallenge convention");
  }
  const bool classes = convention != Convention::Mot15;
  const std::vector<io::MotObject> rows = io::readMotFile(path);
  const std::vector<int> lines = detail::nonBlankLineNumbers(path);
  if (lines.size() != rows.size()) throw InputError(path, 0, "file changed while it was read");
  SequenceBoxes sequence(range, path);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const io::MotObject& row = rows[i];
    TrackBox box;
    box.id = row.id;
    box.box = row.box;
    box.record = lines[i];
    // TrackEval reads every column as a float and casts the mark and the class with numpy's astype(int).
    if (classes && !row.extra.empty()) box.mot_class = static_cast<int>(row.extra[0]);
    if (role == FileRole::GroundTruth) {
      box.zero_marked = static_cast<int>(row.confidence) == 0;
      if (classes && row.extra.empty()) {
        throw InputError(path, lines[i],
                         "no class column: " + conventionName(convention) +
                             " ground truth rows are frame,id,x,y,w,h,consider,class,visibility");
      }
      if (classes && (box.mot_class < mot_class::kPedestrian || box.mot_class > mot_class::kLargest)) {
        throw InputError(path, lines[i],
                         "field 'class': " + std::to_string(box.mot_class) + " is not a MOTChallenge class (1 to " +
                             std::to_string(mot_class::kLargest) + ")");
      }
    } else if (classes && box.mot_class > mot_class::kPedestrian) {
      throw InputError(path, lines[i],
                       "field 'class': " + std::to_string(box.mot_class) + "; " + conventionName(convention) +
                           " evaluates pedestrians only: result rows carry 1 or -1 in the 8th column");
    }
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

Convention detectMotConvention(const std::string& gt_path, const std::string& sequence_name) {
  const bool mot20 = startsWith(sequence_name, "MOT20");
  const std::vector<io::MotObject> rows = io::readMotFile(gt_path);
  if (rows.empty()) {
    if (mot20) return Convention::Mot20;
    return startsWith(sequence_name, "MOT16") || startsWith(sequence_name, "MOT17") ? Convention::Mot16
                                                                                    : Convention::Mot15;
  }
  const bool with_classes = rows.front().extra.size() == kMot16Extra;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    if ((rows[i].extra.size() == kMot16Extra) != with_classes) {
      const std::vector<int> lines = detail::nonBlankLineNumbers(gt_path);
      throw InputError(gt_path, lines.at(i),
                       "has " + std::to_string(7 + rows[i].extra.size()) + " fields, but line " +
                           std::to_string(lines.front()) + " has " + std::to_string(7 + rows.front().extra.size()) +
                           ": a MOTChallenge ground truth is either MOT15 (10 fields) or MOT16+ (9 fields)");
    }
  }
  if (!with_classes) return Convention::Mot15;
  return mot20 ? Convention::Mot20 : Convention::Mot16;
}

}  // namespace odamot::eval
