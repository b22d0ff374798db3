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

namespace {

using namespace odamot::proposals;

std::string sharedDir() {
  const char* env = std::getenv("ODAMOT_SHARED");
  return env ? env : ODAMOT_SHARED_DIR;
}

const cv::Mat& kittiFrame() {
  static const cv::Mat image = [] {
    const std::string path = sharedDir() + "/data/kitti_car_frames/0001/000010.png";
    cv::Mat frame = cv::imread(path);
    if (frame.empty()) {
      std::cerr << "odamot-bench-proposals: cannot read " << path << "\n";
      std::exit(2);
    }
    return frame;
  }();
  return image;
}

// The root filters of a DPM and its fhog pyramid of the frame.
struct DenseSetup {
  std::vector<odamot::features::GridFilter> filters;
  odamot::features::FeatureMap map;
};

const DenseSetup& denseSetup(bool car, bool upsampled) {
  auto load = [](const std::string& path, const std::string& category, bool with_upsampled) {
    const auto imported = odamot::detector::importDpmModel(path, category);
    DenseSetup s;
    for (const auto& c : imported.model.components) {
      odamot::features::GridFilter f;
      f.geometry = c.geometry;
      f.weights.assign(c.weights.data(), c.weights.data() + c.weights.size());
      f.bias = static_cast<float>(c.bias);
      s.filters.push_back(std::move(f));
    }
    odamot::features::FhogParams p;
    p.levels_per_octave = imported.interval;
    p.upsampled_octave = with_upsampled;
    s.map = odamot::features::FhogExtractor(p).computeMap(kittiFrame());
    return s;
  };
  const std::string car_model = sharedDir() + "/models/dpm-voc2007/car.xml";
  const std::string person_model = "/usr/share/doc/opencv-doc/examples/dpm/data/inriaperson.xml";
  static const DenseSetup setups[2][2] = {
      {load(person_model, "pedestrian", false), load(person_model, "pedestrian", true)},
      {load(car_model, "car", false), load(car_model, "car", true)}};
  return setups[car][upsampled];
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

// cv::ximgproc::EdgeBoxes alone, on the precomputed gradient edge map.
void BM_EdgeBoxesSearch(benchmark::State& state) {
  const EdgeBoxesParams params = edgeBoxesParams(static_cast<int>(state.range(0)));
  const EdgeMap edges = computeGradientEdges(kittiFrame(), params.edges);
  auto search = cv::ximgproc::createEdgeBoxes(static_cast<float>(params.alpha), static_cast<float>(params.beta),
                                              static_cast<float>(params.eta), static_cast<float>(params.min_score),
                                              params.count);
  std::vector<cv::Rect> boxes;
  std::vector<float> scores;
  for (auto _ : state) {
    search->getBoundingBoxes(edges.magnitude, edges.orientation, boxes, scores);
    benchmark::DoNotOptimize(boxes.data());
  }
  state.counters["boxes"] = static_cast<double>(boxes.size());
}
BENCHMARK(BM_EdgeBoxesSearch)->ArgName("count")->Arg(1000)->Arg(4000)->Unit(benchmark::kMillisecond)->Iterations(3);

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
BENCHMARK(BM_EdgeBoxes)->ArgNames({"count", "scale_pct"})->Args({4000, 100})->Args({4000, 50})
    ->Unit(benchmark::kMillisecond)->Iterations(3);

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
// odamot-bench-fhog) with the model's levels per octave (INRIA person 5, VOC
// car 10), with or without the upsampled octave: scoring every root filter at
// every placement of every level, NMS to top_k, sampling 25% more.
void BM_DenseWindows(benchmark::State& state) {
  const DenseSetup& setup = denseSetup(state.range(0) != 0, state.range(2) != 0);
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
BENCHMARK(BM_DenseWindows)->ArgNames({"car", "top_k", "upsampled"})
    ->Args({0, 500, 1})->Args({0, 500, 0})->Args({0, 1000, 0})->Args({0, 4000, 0})
    ->Args({1, 500, 1})->Args({1, 500, 0})->Args({1, 1000, 0})->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
  cv::setNumThreads(1);
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
