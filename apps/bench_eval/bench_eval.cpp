// Time to score one tracker's output on all 21 KITTI training sequences
// (class car, devkit CLEAR MOT + HOTA + IDF1), with and without reading the files:
//   odamot-bench-eval [--benchmark_filter=...]
// Data from ODAMOT_SHARED_DIR (or $ODAMOT_SHARED); the seqmap from the repository.

#include <cstdlib>
#include <iostream>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "odamot/eval.hpp"
#include "odamot_test/benchmark_support.hpp"

namespace {

using namespace odamot::eval;

std::string sharedDir() { return odamot::benchmarking::sharedDir().string(); }

const GroundTruthSet& kittiGroundTruth() {
  static const GroundTruthSet set = findGroundTruth(sharedDir() + "/data/kitti_tracking/training/label_02",
                                                    FileFormat::Kitti, ODAMOT_KITTI_SEQMAP, {});
  return set;
}

std::string resultsDir(const std::string& tracker) { return sharedDir() + "/data/kitti_tracker_outputs/" + tracker; }

std::vector<std::pair<SequenceBoxes, SequenceBoxes>> load(const std::string& tracker) {
  const GroundTruthSet& set = kittiGroundTruth();
  std::vector<std::pair<SequenceBoxes, SequenceBoxes>> data;
  for (const auto& seq : set.sequences) {
    const std::string file = resultFileFor(resultsDir(tracker), seq.range.name, set.sequences.size());
    data.emplace_back(loadGroundTruth(set, seq, KittiClass::Car), loadResults(set, seq, file, KittiClass::Car));
  }
  return data;
}

SequenceScores score(const std::vector<std::pair<SequenceBoxes, SequenceBoxes>>& data) {
  std::vector<SequenceScores> per_sequence;
  for (const auto& [gt, results] : data) per_sequence.push_back(evaluateSequence(gt, results, {}));
  return combineScores(per_sequence, "combined");
}

// Reading the 42 files and scoring: what `odamot-eval` does.
void BM_LoadAndScoreKitti(benchmark::State& state, const std::string& tracker) {
  for (auto _ : state) {
    const SequenceScores s = score(load(tracker));
    benchmark::DoNotOptimize(s.hota.tp[0]);
  }
}

// Scoring alone, from loaded boxes.
void BM_ScoreKitti(benchmark::State& state, const std::string& tracker) {
  const auto data = load(tracker);
  for (auto _ : state) {
    const SequenceScores s = score(data);
    benchmark::DoNotOptimize(s.hota.tp[0]);
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (!odamot::benchmarking::initializeBenchmarks(argc, argv)) return 2;
  try {
    kittiGroundTruth();
  } catch (const std::exception& e) {
    std::cerr << "odamot-bench-eval: needs the KITTI labels in " << sharedDir() << ": " << e.what() << "\n";
    return 2;
  }
  for (const std::string tracker : {"CIWT", "YOLO-SORT", "YOLOX-OC-SORT"}) {
    benchmark::RegisterBenchmark(("LoadAndScoreKitti/" + tracker).c_str(), BM_LoadAndScoreKitti, tracker)
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("ScoreKitti/" + tracker).c_str(), BM_ScoreKitti, tracker)
        ->Unit(benchmark::kMillisecond);
  }
  return odamot::benchmarking::runRegisteredBenchmarks();
}
