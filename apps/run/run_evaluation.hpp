#pragma once

#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>

#include "odamot/common/error.hpp"
#include "odamot/eval/dataset.hpp"
#include "odamot/eval/mot.hpp"
#include "odamot/eval/report.hpp"
#include "odamot/io/kitti_labels.hpp"
#include "odamot/io/mot_format.hpp"
#include "odamot/io/sequence_source.hpp"
#include "odamot/pipeline/params.hpp"

namespace odamot::tools {

// Scores a run's result file against the ground truth found next to its
// source (KITTI label_02/SSSS.txt, MOTChallenge gt/gt.txt), over the frames
// that were run; writes <out>/<sequence>.json and prints the table. Returns
// the process exit code (0 also when there is no ground truth).
inline int evaluateRun(const std::string& source, io::SourceKind kind, const std::string& result_file,
                       const std::string& sequence, const pipeline::PipelineParams& params, int frames,
                       const std::string& out_dir) {
  std::string gt;
  if (kind == io::SourceKind::kKitti) gt = io::kittiSequencePaths(source).label_file;
  if (kind == io::SourceKind::kMot) gt = (std::filesystem::path(source) / "gt" / "gt.txt").string();
  if (gt.empty() || !std::filesystem::exists(gt)) {
    std::cout << "odamot-run: no ground truth next to the source; not evaluated\n";
    return 0;
  }
  eval::GroundTruthSet set;
  set.format = kind == io::SourceKind::kMot ? eval::FileFormat::Mot : eval::FileFormat::Kitti;
  // MOTChallenge file frames are 1-based; the evaluator's frames are 0-based for both formats.
  const int first_file_frame = kind == io::SourceKind::kMot ? 1 : 0;
  // The ground truth of the frames that were run (a --max-frames run stops early).
  const std::string clipped = (std::filesystem::path(out_dir) / (sequence + ".gt.txt")).string();
  if (kind == io::SourceKind::kMot) {
    // The rows as written, so that MOT16+ class and visibility columns stay.
    const std::vector<io::MotObject> rows = io::readMotFile(gt);
    std::ifstream in(gt);
    std::ofstream kept(clipped, std::ios::binary | std::ios::trunc);
    std::size_t row = 0;
    for (std::string line; std::getline(in, line);) {
      if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
      if (row < rows.size() && rows[row].frame < first_file_frame + frames) kept << line << '\n';
      ++row;
    }
    if (!kept) throw InputError(clipped, 0, "cannot write the clipped ground truth");
    const std::filesystem::path seqinfo = std::filesystem::path(source) / "seqinfo.ini";
    set.convention = eval::detectMotConvention(
        gt, std::filesystem::exists(seqinfo) ? io::readMotSequenceInfo(seqinfo.string()).name : sequence);
  } else {
    std::vector<io::KittiObject> rows;
    for (const auto& r : io::readKittiFile(gt)) {
      if (r.frame < first_file_frame + frames) rows.push_back(r);
    }
    io::writeKittiLabels(clipped, rows);
    set.convention = eval::Convention::Kitti;
  }
  gt = clipped;
  eval::GroundTruthSequence run;
  run.range = {sequence, 0, frames};
  run.file = gt;
  set.sequences.push_back(run);
  set.frame_counts_from = "the frames run";
  const eval::KittiClass cls = eval::kittiClassFromName(params.detector.category);
  eval::MethodScores scores;
  scores.method = pipeline::modeName(params.mode);
  scores.options.convention = set.convention;
  scores.options.kitti_class = cls;
  const eval::SequenceBoxes truth = eval::loadGroundTruth(set, set.sequences[0], cls);
  const eval::SequenceBoxes results = eval::loadResults(set, set.sequences[0], result_file, cls);
  scores.sequences.push_back(eval::evaluateSequence(truth, results, scores.options));
  scores.combined = eval::combineScores(scores.sequences, "combined");
  const std::string json = (std::filesystem::path(out_dir) / (sequence + ".json")).string();
  eval::writeJson(json, scores);
  std::cout << eval::formatTable({eval::summaryRow(scores.method, scores.combined)}, eval::TableStyle::Terminal)
            << "evaluation (" << eval::conventionName(scores.options.convention) << " rules) in " << json << "\n";
  return 0;
}

}  // namespace odamot::tools
