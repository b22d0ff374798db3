#pragma once

#include <filesystem>
#include <iostream>
#include <string>

#include "odamot/eval/dataset.hpp"
#include "odamot/eval/result_files.hpp"
#include "odamot/io/kitti_labels.hpp"
#include "odamot/io/sequence_source.hpp"
#include "odamot/pipeline/params.hpp"

namespace odamot::tools {

// Scores a run's result file against the ground truth found next to its
// source (KITTI label_02/SSSS.txt, MOTChallenge gt/gt.txt) exactly as
//   odamot eval --gt <that file> --results <result_file> --class <category> --name <mode> [--max-frames N]
// does (eval::scoreResultFiles, frame counts from the ground truth), writes
// <out>/<sequence>.json and prints the table and that command. Returns the
// process exit code (0 also when there is no ground truth).
inline int evaluateRun(const std::string& source, io::SourceKind kind, const std::string& result_file,
                       const std::string& sequence, const pipeline::PipelineParams& params, int max_frames,
                       const std::string& out_dir) {
  std::string gt;
  if (kind == io::SourceKind::kKitti) gt = io::kittiSequencePaths(source).label_file;
  if (kind == io::SourceKind::kMot) gt = (std::filesystem::path(source) / "gt" / "gt.txt").string();
  if (gt.empty() || !std::filesystem::exists(gt)) {
    std::cout << "odamot-run: no ground truth next to the source; not evaluated\n";
    return 0;
  }
  const eval::FileFormat format = kind == io::SourceKind::kMot ? eval::FileFormat::Mot : eval::FileFormat::Kitti;
  const eval::GroundTruthSet set = eval::findGroundTruth(gt, format, "", {});
  const eval::ResultFilesScoring how{pipeline::modeName(params.mode),
                                     eval::kittiClassFromName(params.detector.category), max_frames};
  std::vector<std::string> warnings;
  const eval::MethodScores scores = eval::scoreResultFiles(set, result_file, how, warnings);
  for (const auto& w : warnings) std::cerr << "odamot-run: warning: " << w << "\n";
  const std::string json = (std::filesystem::path(out_dir) / (sequence + ".json")).string();
  eval::writeJson(json, scores);
  std::cout << eval::formatTable({eval::summaryRow(scores.method, scores.combined)}, eval::TableStyle::Terminal)
            << "evaluation (" << eval::conventionName(scores.options.convention) << " rules) in " << json
            << ", as: odamot eval --gt " << gt << " --results " << result_file << " --class "
            << params.detector.category << " --name " << how.method
            << (max_frames > 0 ? " --max-frames " + std::to_string(max_frames) : std::string()) << "\n";
  return 0;
}

}  // namespace odamot::tools
