// Timings of the proposal stages on a real 1242x375 KITTI frame, one thread:
//   odamot-bench-proposals [--benchmark_filter=...]
// The frame and the VOC car model are read from ODAMOT_SHARED_DIR (or
// $ODAMOT_SHARED); INRIA person from Debian's opencv-doc.

#include <cstdlib>
#include <iostream>
#include <string>

#include <benchmark/benchmark.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/ximgproc.hpp>

#include "odamot/detector/dpm_import.hpp"
#include "odamot/features/fhog.hpp"
#include "odamot/proposals.hpp"
#include "odamot_test/benchmark_support.hpp"

namespace {

using namespace odamot::proposals;

using odamot::benchmarking::sharedDir;

const cv::Mat& kittiFrame() { return odamot::benchmarking::kittiCarFrame("odamot-bench-proposals"); }

// The root filters of a DPM and the fhog pyramid of the frame.
struct DenseSetup {
  std::vector<odamot::features::GridFilter> filters;
  odamot::features::FeatureMap map;
};

// per_octave 0: the model's own interval (INRIA person 5, VOC car 10).
DenseSetup denseSetup(bool car, bool upsampled, int per_octave) {
  const std::string path = car ? (sharedDir() / "models/dpm-voc2007/car.xml").string()
                               : "/usr/share/doc/opencv-doc/examples/dpm/data/inriaperson.xml";
  const auto imported = odamot::detector::importDpmModel(path, car ? "car" : "pedestrian");
  DenseSetup s;
  s.filters = odamot::detector::gridFilters(imported.model);
  odamot::features::FhogParams p;
  p.levels_per_octave = per_octave > 0 ? per_octave : imported.interval;
  p.upsampled_octave = upsampled;
  s.map = odamot::features::FhogExtractor(p).computeMap(kittiFrame());
  return s;
}

EdgeBoxesParams edgeBoxesParams(int count) {
  EdgeBoxesParams p;
  p.count = count;
  return p;
}

void BM_GradientEdges(benchmark::State& state) {
  const GradientEdgeParams params;
  size_t on = 0;
  for (auto _ : state) {
    const EdgeMap edges = computeGradientEdges(kittiFrame(), params);
    on = static_cast<size_t>(cv::countNonZero(edges.magnitude));
    benchmark::DoNotOptimize(on);
  }
  state.counters["edge_pixels"] = static_cast<double>(on);
}
BENCHMARK(BM_GradientEdges)->Unit(benchmark::kMillisecond);

// Edge maps of increasing sparsity: 0 thin (NMS) edges of a lightly smoothed
// gradient, every pixel above 0.1 kept (close to Canny-thinned Sobel); 1 the
// same with hysteresis and chains of >= 15 pixels; 2 the defaults (smoother
// gradient, sigma 2, hysteresis, chains of >= 15 pixels).
GradientEdgeParams edgePreset(int preset) {
  GradientEdgeParams p;
  if (preset < 2) {
    p.blur_sigma = 1.0;
    p.low_threshold = 0.1;
  }
  if (preset == 0) {
    p.high_threshold = 0.1;
    p.min_pixels = 1;
  }
  return p;
}

// cv::ximgproc::EdgeBoxes alone, on a precomputed gradient edge map.
void BM_EdgeBoxesSearch(benchmark::State& state) {
  const EdgeBoxesParams params = edgeBoxesParams(static_cast<int>(state.range(0)));
  const EdgeMap edges = computeGradientEdges(kittiFrame(), edgePreset(static_cast<int>(state.range(1))));
  auto search =
      cv::ximgproc::createEdgeBoxes(static_cast<float>(params.alpha), static_cast<float>(params.beta),
                                    static_cast<float>(params.eta), static_cast<float>(params.min_score), params.count);
  std::vector<cv::Rect> boxes;
  std::vector<float> scores;
  for (auto _ : state) {
    search->getBoundingBoxes(edges.magnitude, edges.orientation, boxes, scores);
    benchmark::DoNotOptimize(boxes.data());
  }
  state.counters["boxes"] = static_cast<double>(boxes.size());
  state.counters["edge_pixels"] = cv::countNonZero(edges.magnitude);
}
BENCHMARK(BM_EdgeBoxesSearch)
    ->ArgNames({"count", "edges"})
    ->Args({1000, 2})
    ->Args({4000, 0})
    ->Args({4000, 1})
    ->Args({4000, 2})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);

// The whole Edge Boxes generator (edges + search), at full and half resolution.
void BM_EdgeBoxes(benchmark::State& state) {
  EdgeBoxesParams params = edgeBoxesParams(static_cast<int>(state.range(0)));
  params.image_scale = static_cast<double>(state.range(1)) / 100;
  const EdgeBoxesProposals generator(params);
  size_t n = 0;
  for (auto _ : state) {
    n = generator.propose({kittiFrame()}).size();
    benchmark::DoNotOptimize(n);
  }
  state.counters["boxes"] = static_cast<double>(n);
}
BENCHMARK(BM_EdgeBoxes)
    ->ArgNames({"count", "scale_pct"})
    ->Args({4000, 100})
    ->Args({4000, 50})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);

void BM_Bing(benchmark::State& state) {
  const BingProposals generator{BingParams{}};
  size_t n = 0;
  for (auto _ : state) {
    n = generator.propose({kittiFrame()}).size();
    benchmark::DoNotOptimize(n);
  }
  state.counters["boxes"] = static_cast<double>(n);
}
BENCHMARK(BM_Bing)->Unit(benchmark::kMillisecond)->Iterations(3);

// Dense windows on a precomputed fhog pyramid (the map is timed by
// odamot-bench-fhog), with or without the upsampled octave and with the
// model's levels per octave or fewer: scoring every root filter at every
// placement of every level, NMS to top_k, sampling 25% more.
void BM_DenseWindows(benchmark::State& state) {
  const DenseSetup setup = denseSetup(state.range(0) != 0, state.range(2) != 0, static_cast<int>(state.range(3)));
  DenseWindowParams params;
  params.top_k = static_cast<int>(state.range(1));
  const DenseWindowProposals generator(params, setup.filters);
  size_t n = 0;
  for (auto _ : state) {
    n = generator.propose({cv::Mat(), &setup.map, 0}).size();
    benchmark::DoNotOptimize(n);
  }
  state.counters["boxes"] = static_cast<double>(n);
  state.counters["filters"] = static_cast<double>(setup.filters.size());
  state.counters["levels"] = static_cast<double>(setup.map.levels.size());
}
BENCHMARK(BM_DenseWindows)
    ->ArgNames({"car", "top_k", "upsampled", "per_octave"})
    ->Args({0, 500, 1, 0})
    ->Args({0, 500, 0, 0})
    ->Args({0, 1000, 0, 0})
    ->Args({0, 4000, 0, 0})
    ->Args({0, 500, 0, 3})
    ->Args({1, 500, 1, 0})
    ->Args({1, 500, 0, 0})
    ->Args({1, 1000, 0, 0})
    ->Args({1, 500, 0, 5})
    ->Args({1, 500, 0, 3})
    ->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) { return odamot::benchmarking::runBenchmarks(argc, argv); }
