#pragma once

// odamot-benchmark's pieces that do not run the pipeline: finding the
// sequences to run on, and writing the records (benchmark.json) and the table
// (benchmark.md). Kept in a library so that they are tested on their own.

#include <string>
#include <vector>

#include "odamot/eval/report.hpp"
#include "odamot/io/sequence_source.hpp"

namespace odamot::tools {

// A sequence with ground truth that the benchmark can run and score.
struct BenchmarkSequence {
  std::string name;          // the source's name ("0017", "TUD-Campus")
  std::string source;        // what odamot-run --source takes
  io::SourceKind kind;       // kKitti or kMot
  std::string ground_truth;  // label_02/SSSS.txt or gt/gt.txt
};

// The sequences a path names:
//   - a KITTI image_02/SSSS folder, or a MOTChallenge sequence folder: that sequence;
//   - a KITTI split folder (holding image_02/ and label_02/): every image_02/SSSS
//     that has numbered images and a label_02/SSSS.txt;
//   - a folder of MOTChallenge sequence folders (e.g. MOT17/train): each of them.
// Every sequence named must have its ground truth (label_02/SSSS.txt,
// gt/gt.txt). Throws InputError naming the path and what was expected.
std::vector<BenchmarkSequence> findSequences(const std::string& path);

// The default sequences: every sequence findSequences finds in
// <shared>/data/kitti_tracking/training and <shared>/data/mot15 (those that
// exist). Throws InputError when there is none.
std::vector<BenchmarkSequence> findSharedSequences(const std::string& shared);

// One run: a profile's mode on a sequence, and what the evaluator made of it.
struct BenchmarkRecord {
  std::string profile;  // the config file's stem
  std::string config;   // the config file
  BenchmarkSequence sequence;
  std::string mode;
  std::string results;  // the result file
  int frames = 0;       // frames run
  double seconds = 0;   // wall-clock time of the pipeline (not of the scoring)
  eval::MethodScores scores;

  double framesPerSecond() const { return seconds > 0 ? frames / seconds : 0; }
};

struct BenchmarkRun {
  std::string date;          // UTC, ISO 8601
  std::string load_average;  // /proc/loadavg's first three fields at the start
  int max_frames = -1;
  std::vector<std::string> overrides;
  std::vector<BenchmarkRecord> records;
};

// benchmark.json: the run's settings and one record per profile, sequence and
// mode, each holding the evaluator's JSON for its result file
// (eval::toJson, the same as `odamot eval --json` gives) under "evaluation".
std::string benchmarkJson(const BenchmarkRun& run);

// The Markdown table: one row per record with MOTA, MOTP, IDF1, HOTA, recall,
// precision (percent, 2 decimals, as odamot-eval prints them), IDS, FRG and
// frames/s.
std::string benchmarkTable(const std::vector<BenchmarkRecord>& records);

}  // namespace odamot::tools
