#include "odamot/eval/dataset.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <stdexcept>

#include "odamot/common/error.hpp"
#include "odamot/eval/mot.hpp"
#include "odamot/io/mot_format.hpp"

namespace odamot::eval {
namespace fs = std::filesystem;

namespace {

std::string firstNonBlankLine(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, 0, "cannot open ground truth");
  std::string line;
  while (std::getline(in, line)) {
    if (line.find_first_not_of(" \t\r") != std::string::npos) return line;
  }
  return {};
}

// A MOTChallenge sequence name: the folder holding gt/, else the file's folder.
std::string motSequenceName(const fs::path& gt_file) {
  const fs::path folder = fs::absolute(gt_file).parent_path();
  return folder.filename() == "gt" ? folder.parent_path().filename().string() : folder.filename().string();
}

fs::path motSeqinfo(const fs::path& gt_file) {
  const fs::path folder = fs::absolute(gt_file).parent_path();
  return (folder.filename() == "gt" ? folder.parent_path() : folder) / "seqinfo.ini";
}

// The name a MOTChallenge sequence gives itself: seqinfo.ini's, else its folder's.
std::string motOwnName(const std::string& gt_file, const std::string& sequence) {
  const fs::path seqinfo = motSeqinfo(gt_file);
  return fs::exists(seqinfo) ? io::readMotSequenceInfo(seqinfo.string()).name : sequence;
}

void chooseConvention(GroundTruthSet& set, std::optional<Convention> forced) {
  if (forced) {
    if ((set.format == FileFormat::Kitti) != (*forced == Convention::Kitti)) {
      throw std::invalid_argument("convention " + conventionName(*forced) + " does not apply to " +
                                  (set.format == FileFormat::Kitti ? "KITTI" : "MOTChallenge") + " ground truth");
    }
    set.convention = *forced;
    set.convention_from = "given";
    return;
  }
  if (set.format == FileFormat::Kitti) {
    set.convention = Convention::Kitti;
    set.convention_from = "KITTI ground truth";
    return;
  }
  const GroundTruthSequence* first = nullptr;
  for (const GroundTruthSequence& seq : set.sequences) {
    const Convention c = detectMotConvention(seq.file, motOwnName(seq.file, seq.range.name));
    if (first && c != set.convention) {
      throw InputError(seq.file, 0,
                       "sequence " + seq.range.name + " follows " + conventionName(c) + " rules, but " +
                           first->range.name + " follows " + conventionName(set.convention) +
                           ": score them separately, or pass --convention");
    }
    if (!first) first = &seq;
    set.convention = c;
  }
  set.convention_from = "the ground truth's columns and sequence names";
}

}  // namespace

FileFormat detectFormat(const std::string& gt_path) {
  if (fs::is_directory(gt_path)) {
    for (const auto& entry : fs::directory_iterator(gt_path)) {
      if (entry.is_directory() && fs::exists(entry.path() / "gt" / "gt.txt")) return FileFormat::Mot;
    }
    return FileFormat::Kitti;
  }
  return firstNonBlankLine(gt_path).find(',') != std::string::npos ? FileFormat::Mot : FileFormat::Kitti;
}

GroundTruthSet findGroundTruth(const std::string& gt_path, FileFormat format, const std::string& seqmap,
                               const std::vector<std::string>& only, std::optional<Convention> forced) {
  if (!fs::exists(gt_path)) throw InputError(gt_path, 0, "ground truth not found");
  GroundTruthSet set;
  set.format = format;
  std::map<std::string, std::string> files;  // name -> file
  const bool folder = fs::is_directory(gt_path);
  if (!folder) {
    files[format == FileFormat::Kitti ? fs::path(gt_path).stem().string() : motSequenceName(gt_path)] = gt_path;
  } else if (format == FileFormat::Kitti) {
    for (const auto& e : fs::directory_iterator(gt_path)) {
      if (e.is_regular_file() && e.path().extension() == ".txt") files[e.path().stem().string()] = e.path().string();
    }
  } else {
    for (const auto& e : fs::directory_iterator(gt_path)) {
      if (e.is_directory() && fs::exists(e.path() / "gt" / "gt.txt")) {
        files[e.path().filename().string()] = (e.path() / "gt" / "gt.txt").string();
      }
    }
  }
  if (files.empty()) throw InputError(gt_path, 0, "no ground truth sequence found");

  std::vector<SequenceRange> ranges;
  if (!seqmap.empty()) {
    ranges = readSeqmap(seqmap);
    for (const auto& r : ranges) {
      if (!files.count(r.name))
        throw InputError(seqmap, 0, "sequence " + r.name + " has no ground truth in " + gt_path);
    }
    set.frame_counts_from = "seqmap " + seqmap;
  } else {
    for (const auto& [name, file] : files) {
      ranges.push_back(format == FileFormat::Kitti ? kittiRangeFromLabels(file, name)
                                                   : motRange(file, motSeqinfo(file).string(), name));
    }
    set.frame_counts_from = format == FileFormat::Kitti ? "the last labelled frame of each label file"
                                                        : "seqinfo.ini, else the last ground truth frame";
  }
  for (const std::string& name : only) {
    const bool known = std::any_of(ranges.begin(), ranges.end(), [&](const auto& r) { return r.name == name; });
    if (!known) throw InputError(gt_path, 0, "sequence " + name + " is not in the ground truth");
  }
  std::sort(ranges.begin(), ranges.end(), [](const auto& a, const auto& b) { return a.name < b.name; });
  for (const auto& r : ranges) {
    if (only.empty() || std::find(only.begin(), only.end(), r.name) != only.end()) {
      set.sequences.push_back({r, files.at(r.name)});
    }
  }
  chooseConvention(set, forced);
  return set;
}

std::string resultFileFor(const std::string& results, const std::string& sequence, std::size_t num_sequences) {
  if (!fs::exists(results)) throw InputError(results, 0, "results not found");
  if (!fs::is_directory(results)) {
    if (num_sequences != 1) {
      throw InputError(results, 0,
                       "is one file, but the ground truth has " + std::to_string(num_sequences) +
                           " sequences: pass a folder of <sequence>.txt");
    }
    return results;
  }
  const fs::path file = fs::path(results) / (sequence + ".txt");
  if (!fs::exists(file)) throw InputError(file.string(), 0, "no result file for sequence " + sequence);
  return file.string();
}

SequenceBoxes loadGroundTruth(const GroundTruthSet& set, const GroundTruthSequence& seq, KittiClass cls) {
  return set.format == FileFormat::Kitti ? loadKittiFile(seq.file, seq.range, cls, FileRole::GroundTruth)
                                         : loadMotFile(seq.file, seq.range, FileRole::GroundTruth, set.convention);
}

SequenceBoxes loadResults(const GroundTruthSet& set, const GroundTruthSequence& seq, const std::string& file,
                          KittiClass cls) {
  return set.format == FileFormat::Kitti ? loadKittiFile(file, seq.range, cls, FileRole::Results)
                                         : loadMotFile(file, seq.range, FileRole::Results, set.convention);
}

}  // namespace odamot::eval
