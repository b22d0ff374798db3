#pragma once

#include <filesystem>
#include <iostream>
#include <string>

#include "odamot/eval/dataset.hpp"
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
  // MOTChallenge frame numbers are 1-based.
  const int first = kind == io::SourceKind::kMot ? 1 : 0;
  // The ground truth of the frames that were run (a --max-frames run stops early).
  const std::string clipped = (std::filesystem::path(out_dir) / (sequence + ".gt.txt")).string();
  if (kind == io::SourceKind::kMot) {
    std::vector<io::MotObject> rows;
    for (const auto& r : io::readMotFile(gt)) {
      if (r.frame < first + frames) rows.push_back(r);
    }
    io::writeMotResults(clipped, rows);
  } else {
    std::vector<io::KittiObject> rows;
    for (const auto& r : io::readKittiFile(gt)) {
      if (r.frame < first + frames) rows.push_back(r);
    }
    io::writeKittiLabels(clipped, rows);
  }
  gt = clipped;
  set.sequences.push_back({{sequence, first, first + frames}, gt});
  set.frame_counts_from = "the frames run";
  const eval::KittiClass cls = eval::kittiClassFromName(params.detector.category);
  eval::MethodScores scores;
  scores.method = pipeline::modeName(params.mode);
  scores.options.convention = eval::conventionFor(set.format);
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
