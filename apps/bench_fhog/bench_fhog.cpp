// Timings of the fhog stages on a real 1242x375 KITTI frame, one thread:
//   odamot-bench-fhog [--benchmark_filter=...]
// The frame is read from ODAMOT_SHARED_DIR (or $ODAMOT_SHARED).

#include <cstdlib>
#include <iostream>
#include <string>

#include <benchmark/benchmark.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "odamot/features.hpp"
#include "odamot_test/benchmark_fhog.hpp"
#include "odamot_test/benchmark_support.hpp"

namespace {

using odamot::Box;
using namespace odamot::features;

const cv::Mat& kittiFrame() { return odamot::benchmarking::kittiCarFrame("odamot-bench-fhog"); }

using odamot::benchmarking::fhogParams;

void BM_FhogMap(benchmark::State& state) {
  const FhogExtractor extractor(fhogParams(static_cast<int>(state.range(0)), state.range(1) != 0));
  size_t levels = 0, bytes = 0;
  for (auto _ : state) {
    FeatureMap map = extractor.computeMap(kittiFrame());
    levels = map.levels.size();
    benchmark::DoNotOptimize(map);
  }
  bytes = encodedLevelsBytes(quantize(extractor.computeMap(kittiFrame())));
  state.counters["levels"] = static_cast<double>(levels);
  state.counters["message_MB"] = static_cast<double>(bytes) / 1e6;
}
BENCHMARK(BM_FhogMap)
    ->ArgNames({"per_octave", "upsampled"})
    ->Args({10, 1})
    ->Args({10, 0})
    ->Args({5, 1})
    ->Args({5, 0})
    ->Args({3, 0})
    ->Unit(benchmark::kMillisecond);

void BM_Quantize(benchmark::State& state) {
  const FeatureMap map = FhogExtractor(fhogParams(10, true)).computeMap(kittiFrame());
  for (auto _ : state) benchmark::DoNotOptimize(quantize(map));
}
BENCHMARK(BM_Quantize)->Unit(benchmark::kMillisecond);

std::vector<Box> randomBoxes(int count) {
  std::vector<Box> boxes;
  cv::RNG rng(5);
  for (int i = 0; i < count; ++i) {
    const double h = rng.uniform(25.0, 300.0);
    boxes.push_back({rng.uniform(0.0, 1100.0), rng.uniform(0.0, 300.0), h * rng.uniform(0.5, 3.0), h});
  }
  return boxes;
}

void BM_Pool4000(benchmark::State& state) {
  const FhogExtractor extractor(fhogParams(10, true));
  const FeatureMap map = extractor.computeMap(kittiFrame());
  const std::vector<Box> boxes = randomBoxes(4000);
  const TemplateGeometry geometry{static_cast<int>(state.range(0)), static_cast<int>(state.range(1))};
  for (auto _ : state) benchmark::DoNotOptimize(extractor.pool(map, boxes, geometry));
}
BENCHMARK(BM_Pool4000)->ArgNames({"rows", "cols"})->Args({4, 11})->Args({15, 5})->Unit(benchmark::kMillisecond);

// One filter of the car model's size (4x11) over every level of the pyramid,
// or `filters` of them in one product per level.
void BM_ScoreDensePyramid(benchmark::State& state) {
  const FeatureMap map =
      FhogExtractor(fhogParams(static_cast<int>(state.range(0)), state.range(1) != 0)).computeMap(kittiFrame());
  std::vector<GridFilter> filters(static_cast<size_t>(state.range(2)));
  cv::RNG rng(1);
  for (GridFilter& f : filters) {
    f.geometry = {4, 11};
    f.weights.resize(4 * 11 * kFhogChannels);
    for (float& w : f.weights) w = static_cast<float>(rng.uniform(-0.1, 0.1));
  }
  for (auto _ : state) {
    for (const FeatureLevel& level : map.levels) benchmark::DoNotOptimize(scoreDense(level, filters, 2, 5));
  }
}
BENCHMARK(BM_ScoreDensePyramid)
    ->ArgNames({"per_octave", "upsampled", "filters"})
    ->Args({10, 1, 6})
    ->Args({5, 0, 1})
    ->Args({5, 0, 2})
    ->Args({3, 0, 1})
    ->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) { return odamot::benchmarking::runBenchmarks(argc, argv); }
