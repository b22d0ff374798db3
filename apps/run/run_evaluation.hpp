#pragma once

#include <filesystem>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "odamot/eval/dataset.hpp"
#include "odamot/eval/result_files.hpp"
#include "odamot/io/kitti_labels.hpp"
#include "odamot/io/sequence_source.hpp"
#include "odamot/pipeline/params.hpp"

namespace odamot::tools {

// The ground truth file next to a source: KITTI label_02/SSSS.txt for an
// image_02/SSSS folder, MOTChallenge gt/gt.txt for a sequence folder; empty
// for other sources or when the file does not exist.
inline std::string groundTruthNextTo(const std::string& source, io::SourceKind kind) {
  std::string gt;
  if (kind == io::SourceKind::kKitti) gt = io::kittiSequencePaths(source).label_file;
  if (kind == io::SourceKind::kMot) gt = (std::filesystem::path(source) / "gt" / "gt.txt").string();
  return !gt.empty() && std::filesystem::exists(gt) ? gt : std::string();
}

// One run's result file scored against its ground truth.
struct ScoredRun {
  std::string ground_truth;
  eval::ResultFilesScoring how;
  eval::MethodScores scores;
  std::vector<std::string> warnings;  // the readers' warnings (input accepted as the reference tool accepts it)
};

// Scores `result_file` against the ground truth next to `source` exactly as
//   odamot eval --gt <that file> --results <result_file> --class <category> --name <mode> [--max-frames N]
// does (eval::scoreResultFiles, frame counts from the ground truth; KITTI
// devkit rules for KITTI, the MOTChallenge convention of the ground truth's
// columns for MOT). Nothing when there is no ground truth.
inline std::optional<ScoredRun> scoreRun(const std::string& source, io::SourceKind kind, const std::string& result_file,
                                         const pipeline::PipelineParams& params, int max_frames) {
  ScoredRun run;
  run.ground_truth = groundTruthNextTo(source, kind);
  if (run.ground_truth.empty()) return std::nullopt;
  const eval::FileFormat format = kind == io::SourceKind::kMot ? eval::FileFormat::Mot : eval::FileFormat::Kitti;
  const eval::GroundTruthSet set = eval::findGroundTruth(run.ground_truth, format, "", {});
  run.how = {pipeline::modeName(params.mode), eval::kittiClassFromName(params.detector.category), max_frames};
  run.scores = eval::scoreResultFiles(set, result_file, run.how, run.warnings);
  return run;
}

// scoreRun, then writes <out>/<sequence>.json and prints the table and the
// equivalent odamot-eval command. Returns the process exit code (0 also when
// there is no ground truth).
inline int evaluateRun(const std::string& source, io::SourceKind kind, const std::string& result_file,
                       const std::string& sequence, const pipeline::PipelineParams& params, int max_frames,
                       const std::string& out_dir) {
  const std::optional<ScoredRun> run = scoreRun(source, kind, result_file, params, max_frames);
  if (!run) {
    std::cout << "odamot-run: no ground truth next to the source; not evaluated\n";
    return 0;
  }
  for (const auto& w : run->warnings) std::cerr << "odamot-run: warning: " << w << "\n";
  const std::string json = (std::filesystem::path(out_dir) / (sequence + ".json")).string();
  eval::writeJson(json, run->scores);
  std::cout << eval::formatTable({eval::summaryRow(run->scores.method, run->scores.combined)},
                                 eval::TableStyle::Terminal)
            << "evaluation (" << eval::conventionName(run->scores.options.convention) << " rules) in " << json
            << ", as: odamot eval --gt " << run->ground_truth << " --results " << result_file << " --class "
            << params.detector.category << " --name " << run->how.method
            << (max_frames > 0 ? " --max-frames " + std::to_string(max_frames) : std::string()) << "\n";
  return 0;
}

}  // namespace odamot::tools
