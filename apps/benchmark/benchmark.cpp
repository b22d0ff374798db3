#include "benchmark.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "odamot/common/error.hpp"
#include "odamot/common/json_text.hpp"
#include "odamot/io/kitti_labels.hpp"

namespace odamot::tools {
namespace {

namespace fs = std::filesystem;

std::vector<fs::path> sortedSubfolders(const fs::path& dir) {
  std::vector<fs::path> out;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.is_directory()) out.push_back(entry.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

bool isMotSequenceFolder(const fs::path& dir) {
  return fs::exists(dir / "seqinfo.ini") || fs::is_directory(dir / "img1");
}

BenchmarkSequence kittiSequence(const fs::path& image_dir) {
  const io::KittiSequencePaths paths = io::kittiSequencePaths(image_dir.string());
  if (!fs::exists(paths.label_file)) {
    throw InputError(image_dir.string(), 0, "a KITTI sequence without ground truth: expected " + paths.label_file);
  }
  return {paths.name, paths.image_dir, io::SourceKind::kKitti, paths.label_file};
}

BenchmarkSequence motSequence(const fs::path& dir) {
  const fs::path gt = dir / "gt" / "gt.txt";
  if (!fs::exists(gt)) {
    throw InputError(dir.string(), 0, "a MOTChallenge sequence without ground truth: expected " + gt.string());
  }
  const fs::path folder = dir.lexically_normal();
  return {(folder.has_filename() ? folder : folder.parent_path()).filename().string(), dir.string(),
          io::SourceKind::kMot, gt.string()};
}

// `text` with `indent` after every newline but a final one.
std::string indented(const std::string& text, const std::string& indent) {
  std::string out;
  for (std::size_t i = 0; i < text.size(); ++i) {
    out += text[i];
    if (text[i] == '\n' && i + 1 < text.size()) out += indent;
  }
  while (!out.empty() && out.back() == '\n') out.pop_back();
  return out;
}

std::string percent(double v) {
  if (!std::isfinite(v)) return "n/a";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", 100 * v);
  return buf;
}

std::string count(double v) {
  if (!std::isfinite(v)) return "n/a";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.0f", v);
  return buf;
}

}  // namespace

std::vector<BenchmarkSequence> findSequences(const std::string& path) {
  const fs::path p = fs::path(path);
  std::error_code ec;
  if (!fs::exists(p, ec)) throw InputError(path, 0, "no such folder");
  if (!fs::is_directory(p, ec)) {
    throw InputError(path, 0, "not a folder: expected a KITTI image_02/SSSS or MOTChallenge sequence folder");
  }
  if (fs::is_directory(p / "image_02")) {
    std::vector<BenchmarkSequence> out;
    for (const fs::path& dir : sortedSubfolders(p / "image_02")) {
      const io::KittiSequencePaths paths = io::kittiSequencePaths(dir.string());
      if (!fs::exists(paths.label_file)) continue;
      if (io::detectSourceKind(dir.string()) == io::SourceKind::kKitti) out.push_back(kittiSequence(dir));
    }
    if (out.empty()) {
      throw InputError(path, 0, "a KITTI split folder with no image_02/SSSS holding images and a label_02/SSSS.txt");
    }
    return out;
  }
  if (isMotSequenceFolder(p)) return {motSequence(p)};
  std::vector<BenchmarkSequence> out;
  for (const fs::path& dir : sortedSubfolders(p)) {
    if (isMotSequenceFolder(dir)) out.push_back(motSequence(dir));
  }
  if (!out.empty()) return out;
  const io::SourceKind kind = io::detectSourceKind(path);
  if (kind == io::SourceKind::kKitti) return {kittiSequence(p)};
  throw InputError(path, 0,
                   "not a sequence with ground truth: expected a KITTI image_02/SSSS folder (with "
                   "label_02/SSSS.txt), a KITTI split folder, a MOTChallenge sequence folder (img1/, gt/gt.txt) "
                   "or a folder of MOTChallenge sequences");
}

std::vector<BenchmarkSequence> findSharedSequences(const std::string& shared) {
  std::vector<BenchmarkSequence> out;
  for (const char* sub : {"data/kitti_tracking/training", "data/mot15"}) {
    const fs::path dir = fs::path(shared) / sub;
    if (!fs::is_directory(dir)) continue;
    const auto found = findSequences(dir.string());
    out.insert(out.end(), found.begin(), found.end());
  }
  if (out.empty()) {
    throw InputError(shared, 0,
                     "no real sequence found (data/kitti_tracking/training, data/mot15); name some with --sequences");
  }
  return out;
}

std::string benchmarkJson(const BenchmarkRun& run) {
  std::ostringstream out;
  out << "{\n  \"date\": " << jsonString(run.date) << ",\n  \"load_average\": " << jsonString(run.load_average)
      << ",\n  \"max_frames\": " << run.max_frames << ",\n  \"overrides\": [";
  for (std::size_t i = 0; i < run.overrides.size(); ++i) out << (i ? ", " : "") << jsonString(run.overrides[i]);
  out << "],\n  \"records\": [";
  for (std::size_t i = 0; i < run.records.size(); ++i) {
    const BenchmarkRecord& r = run.records[i];
    out << (i ? ",\n" : "\n") << "    {\n"
        << "      \"profile\": " << jsonString(r.profile) << ",\n"
        << "      \"config\": " << jsonString(r.config) << ",\n"
        << "      \"sequence\": " << jsonString(r.sequence.name) << ",\n"
        << "      \"source\": " << jsonString(r.sequence.source) << ",\n"
        << "      \"ground_truth\": " << jsonString(r.sequence.ground_truth) << ",\n"
        << "      \"rules\": " << jsonString(eval::conventionName(r.scores.options.convention)) << ",\n"
        << "      \"mode\": " << jsonString(r.mode) << ",\n"
        << "      \"results\": " << jsonString(r.results) << ",\n"
        << "      \"frames\": " << r.frames << ",\n"
        << "      \"seconds\": " << jsonNumber(r.seconds) << ",\n"
        << "      \"frames_per_second\": " << jsonNumber(r.framesPerSecond()) << ",\n"
        << "      \"evaluation\": " << indented(eval::toJson(r.scores), "      ") << "\n    }";
  }
  out << (run.records.empty() ? "]\n}\n" : "\n  ]\n}\n");
  return out.str();
}

std::string benchmarkTable(const std::vector<BenchmarkRecord>& records) {
  const std::vector<std::string> header = {"Profile", "Sequence", "Rules",  "Mode", "MOTA %", "MOTP %",  "IDF1 %",
                                           "HOTA %",  "Rec %",    "Prec %", "IDS",  "FRG",    "frames/s"};
  std::vector<std::vector<std::string>> rows = {header};
  for (const BenchmarkRecord& r : records) {
    const eval::SummaryRow s = eval::summaryRow(r.mode, r.scores.combined);
    char fps[32];
    std::snprintf(fps, sizeof fps, "%.2f", r.framesPerSecond());
    rows.push_back({r.profile, r.sequence.name, eval::conventionName(r.scores.options.convention), r.mode,
                    percent(s.values.at("mota")), percent(s.values.at("motp")), percent(s.values.at("idf1")),
                    percent(s.values.at("hota")), percent(s.values.at("recall")), percent(s.values.at("precision")),
                    count(s.values.at("ids")), count(s.values.at("frag")), fps});
  }
  std::vector<std::size_t> width(header.size(), 0);
  for (const auto& row : rows) {
    for (std::size_t i = 0; i < row.size(); ++i) width[i] = std::max(width[i], row[i].size());
  }
  constexpr std::size_t kTextColumns = 4;  // profile, sequence, rules, mode: left-aligned
  std::ostringstream out;
  for (std::size_t r = 0; r < rows.size(); ++r) {
    for (std::size_t i = 0; i < rows[r].size(); ++i) {
      const std::string fill(width[i] - rows[r][i].size(), ' ');
      out << "| " << (i < kTextColumns ? rows[r][i] + fill : fill + rows[r][i]) << ' ';
    }
    out << "|\n";
    if (r == 0) {
      for (std::size_t i = 0; i < width.size(); ++i) {
        out << "|" << (i < kTextColumns ? std::string(width[i] + 2, '-') : std::string(width[i] + 1, '-') + ":");
      }
      out << "|\n";
    }
  }
  return out.str();
}

}  // namespace odamot::tools
