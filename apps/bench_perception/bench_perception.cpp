// Per-stage timings of the perception pipeline (issue 4) on real 1242x375
// KITTI frames, with one OpenCV thread:
//   odamot-bench-perception [--benchmark_filter=...]
// Frames come from ODAMOT_SHARED_DIR (or $ODAMOT_SHARED); without them the
// benchmark says so and exits 0. The minifv model is fitted at start-up on
// UIUC training images (the source domain), as odamot-minifv-train does.
// Stages of modules/proposals and modules/detector are compiled in when those
// modules are built (ODAMOT_BENCH_PROPOSALS, ODAMOT_BENCH_DETECTOR).

#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>
#include <opencv2/core.hpp>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "odamot/common/random.hpp"
#include "odamot/features/dense_scoring.hpp"
#include "odamot/features/fhog.hpp"
#include "odamot/features/minifv.hpp"
#include "odamot/features/quantization.hpp"
#include "odamot/flow.hpp"
#include "odamot_test/benchmark_fhog.hpp"
#include "odamot_test/benchmark_support.hpp"
#ifdef ODAMOT_BENCH_PROPOSALS
#include "odamot/proposals/bing.hpp"
#include "odamot/proposals/dense_windows.hpp"
#include "odamot/proposals/edge_boxes.hpp"
#include "odamot/proposals/gradient_edges.hpp"
#endif
#ifdef ODAMOT_BENCH_DETECTOR
#include "odamot/detector/dpm_import.hpp"
#include "odamot/detector/scoring.hpp"
#endif

namespace {

namespace fs = std::filesystem;
using odamot::Box;
using namespace odamot::features;
using namespace odamot::flow;

const cv::Size kFrameSize(1242, 375);
constexpr int kBoxes = 4000;
constexpr int kModels = 21;

using odamot::benchmarking::sharedDir;

cv::Mat readImage(const fs::path& path) {
  return odamot::benchmarking::readImageOrExit(path, "odamot-bench-perception");
}

// A KITTI car frame, already 1242x375.
const cv::Mat& frame() { return odamot::benchmarking::kittiCarFrame("odamot-bench-perception"); }

// Two consecutive KITTI frames (sequence 0017, 1224x370 JPEG), resized to
// 1242x375 so that flow runs at the benchmark size on real consecutive motion.
const std::pair<cv::Mat, cv::Mat>& framePair() {
  static const std::pair<cv::Mat, cv::Mat> pair = [] {
    const fs::path dir = sharedDir() / "data/kitti_tracking/training/image_02/0017";
    cv::Mat a, b;
    cv::resize(readImage(dir / "000000.jpg"), a, kFrameSize, 0, 0, cv::INTER_LINEAR);
    cv::resize(readImage(dir / "000001.jpg"), b, kFrameSize, 0, 0, cv::INTER_LINEAR);
    return std::make_pair(a, b);
  }();
  return pair;
}

// Proposal-like boxes: heights 25..300 px, aspect ratios 0.5..3, in the frame.
const std::vector<Box>& boxes() {
  static const std::vector<Box> all = [] {
    odamot::Rng rng(5);
    std::vector<Box> b;
    for (int i = 0; i < kBoxes; ++i) {
      const double h = 25 + rng.uniform() * 275, w = h * (0.5 + rng.uniform() * 2.5);
      b.push_back({rng.uniform() * (kFrameSize.width - w / 2), rng.uniform() * (kFrameSize.height - h / 2), w, h});
    }
    return b;
  }();
  return all;
}

// The minifv model from the first 300 UIUC training images (sorted names).
const MiniFvModel& miniFvModel() {
  static const MiniFvModel model = [] {
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(sharedDir() / "data/uiuc_cars/TrainImages")) files.push_back(e.path());
    std::sort(files.begin(), files.end());
    files.resize(std::min<size_t>(files.size(), 300));
    DescriptorRows all(0, DenseDescriptorParams::kGradientDimension);
    for (const auto& f : files) {
      const DescriptorRows d = computeDenseDescriptors(readImage(f), 4, {}).values;
      all.conservativeResize(all.rows() + d.rows(), Eigen::NoChange);
      all.bottomRows(d.rows()) = d;
    }
    return MiniFvModel::fit(all, {}, 64);
  }();
  return model;
}

using odamot::benchmarking::fhogParams;

// --- features ---------------------------------------------------------------

void BM_FhogMap(benchmark::State& state) {
  const FhogExtractor extractor(fhogParams(static_cast<int>(state.range(0)), state.range(1) != 0));
  for (auto _ : state) benchmark::DoNotOptimize(extractor.computeMap(frame()));
  state.counters["message_MB"] = static_cast<double>(encodedLevelsBytes(quantize(extractor.computeMap(frame())))) / 1e6;
}
BENCHMARK(BM_FhogMap)
    ->ArgNames({"per_octave", "upsampled"})
    ->Args({10, 1})
    ->Args({5, 0})
    ->Unit(benchmark::kMillisecond);

void BM_MiniFvMap(benchmark::State& state) {
  const MiniFvExtractor extractor(miniFvModel(), static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(extractor.computeMap(frame()));
  state.counters["message_MB"] = static_cast<double>(encodedLevelsBytes(quantize(extractor.computeMap(frame())))) / 1e6;
}
BENCHMARK(BM_MiniFvMap)->ArgName("step")->Arg(4)->Arg(8)->Unit(benchmark::kMillisecond);

// The integral image of the map's statistics (once per frame and consumer)...
void BM_MiniFvIntegrate(benchmark::State& state) {
  const MiniFvExtractor extractor(miniFvModel(), static_cast<int>(state.range(0)));
  const FeatureMap map = extractor.computeMap(frame());
  for (auto _ : state) benchmark::DoNotOptimize(extractor.integrate(map));
}
BENCHMARK(BM_MiniFvIntegrate)->ArgName("step")->Arg(4)->Arg(8)->Unit(benchmark::kMillisecond);

// ...and 4000 descriptors of 2176 values from it.
void BM_MiniFvPool4000(benchmark::State& state) {
  const MiniFvExtractor extractor(miniFvModel(), static_cast<int>(state.range(0)));
  const MiniFvIntegral integral = extractor.integrate(extractor.computeMap(frame()));
  for (auto _ : state) benchmark::DoNotOptimize(extractor.pool(integral, boxes()));
}
BENCHMARK(BM_MiniFvPool4000)->ArgName("step")->Arg(4)->Arg(8)->Unit(benchmark::kMillisecond);

// Pooling on the template grid of a car root filter (4 x 11 cells of 32).
void BM_FhogPool4000(benchmark::State& state) {
  const FhogExtractor extractor(fhogParams(10, true));
  const FeatureMap map = extractor.computeMap(frame());
  for (auto _ : state) benchmark::DoNotOptimize(extractor.pool(map, boxes(), TemplateGeometry{4, 11}));
}
BENCHMARK(BM_FhogPool4000)->Unit(benchmark::kMillisecond);

// --- flow -------------------------------------------------------------------

void flowBenchmark(benchmark::State& state, const FlowParams& params) {
  const OpticalFlow flow(params);
  for (auto _ : state) benchmark::DoNotOptimize(flow.compute(framePair().first, framePair().second));
}

void BM_Dis(benchmark::State& state) {
  FlowParams p;
  p.method = "dis";
  p.dis_preset = std::vector<std::string>{"ultrafast", "fast", "medium"}.at(static_cast<size_t>(state.range(0)));
  state.SetLabel(p.dis_preset);
  flowBenchmark(state, p);
}
BENCHMARK(BM_Dis)->ArgName("preset")->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

void BM_DeepFlow(benchmark::State& state) {
  FlowParams p;
  p.method = "deepflow";
  p.resize_factor = static_cast<double>(state.range(0)) / 100;
  flowBenchmark(state, p);
}
BENCHMARK(BM_DeepFlow)->ArgName("resize_percent")->Arg(100)->Arg(50)->Iterations(3)->Unit(benchmark::kMillisecond);

void BM_FlowQuantize(benchmark::State& state) {
  FlowParams p;
  p.method = "dis";
  const FlowField field = OpticalFlow(p).compute(framePair().first, framePair().second);
  for (auto _ : state) benchmark::DoNotOptimize(quantize(field, p.message_step, static_cast<float>(p.message_scale)));
}
BENCHMARK(BM_FlowQuantize)->Unit(benchmark::kMillisecond);

// --- proposals and detector ------------------------------------------------

#ifdef ODAMOT_BENCH_DETECTOR
// The root filters of the PASCAL VOC 2007 car DPM (the paper's source domain).
const odamot::detector::CategoryModel& carModel() {
  static const odamot::detector::CategoryModel model =
      odamot::detector::importDpmModel((sharedDir() / "models/dpm-voc2007/car.xml").string(), "car").model;
  return model;
}

// kModels linear models over one descriptor (the category plus 20 targets).
void scoreBenchmark(benchmark::State& state, const FeatureExtractor& extractor, const TemplateGeometry& geometry) {
  const FeatureMap map = extractor.computeMap(frame());
  const DescriptorMatrix descriptors = extractor.pool(map, boxes(), geometry);
  const int dimension = extractor.dimension(geometry);
  odamot::detector::ModelStack stack(extractor.kind(), geometry, dimension);
  odamot::Rng rng(9);
  for (int m = 0; m < kModels; ++m) {
    odamot::detector::LinearModel model;
    model.feature_kind = extractor.kind();
    model.geometry = geometry;
    model.weights.resize(dimension);
    for (int i = 0; i < dimension; ++i) model.weights[i] = rng.normal() * 0.01;
    model.bias = rng.normal();
    stack.add(model);
  }
  for (auto _ : state) benchmark::DoNotOptimize(stack.score(descriptors));
  state.counters["dimension"] = dimension;
}

void BM_Score4000x21MiniFv(benchmark::State& state) { scoreBenchmark(state, MiniFvExtractor(miniFvModel(), 4), {}); }
BENCHMARK(BM_Score4000x21MiniFv)->Unit(benchmark::kMillisecond);

void BM_Score4000x21Fhog(benchmark::State& state) {
  scoreBenchmark(state, FhogExtractor(fhogParams(10, true)), carModel().components.at(0).geometry);
}
BENCHMARK(BM_Score4000x21Fhog)->Unit(benchmark::kMillisecond);
#endif

#ifdef ODAMOT_BENCH_PROPOSALS
void BM_GradientEdges(benchmark::State& state) {
  const odamot::proposals::GradientEdgeParams params;
  for (auto _ : state) benchmark::DoNotOptimize(odamot::proposals::computeGradientEdges(frame(), params));
}
BENCHMARK(BM_GradientEdges)->Unit(benchmark::kMillisecond);

void BM_EdgeBoxes(benchmark::State& state) {
  odamot::proposals::EdgeBoxesParams params;
  params.count = static_cast<int>(state.range(0));
  const odamot::proposals::EdgeBoxesProposals generator(params);
  size_t count = 0;
  for (auto _ : state) count = generator.propose({frame(), nullptr, 0}).size();
  state.counters["boxes"] = static_cast<double>(count);
}
BENCHMARK(BM_EdgeBoxes)->ArgName("count")->Arg(4000)->Iterations(3)->Unit(benchmark::kMillisecond);

void BM_Bing(benchmark::State& state) {
  const odamot::proposals::BingProposals generator(odamot::proposals::BingParams{});
  size_t count = 0;
  for (auto _ : state) count = generator.propose({frame(), nullptr, 0}).size();
  state.counters["boxes"] = static_cast<double>(count);
}
BENCHMARK(BM_Bing)->Iterations(3)->Unit(benchmark::kMillisecond);
#endif

#if defined(ODAMOT_BENCH_PROPOSALS) && defined(ODAMOT_BENCH_DETECTOR)
std::vector<GridFilter> carFilters() { return odamot::detector::gridFilters(carModel()); }

// Dense windows: the 6 car root filters correlated over the fhog pyramid, NMS, sampling.
void BM_DenseWindows(benchmark::State& state) {
  const FhogExtractor extractor(fhogParams(static_cast<int>(state.range(0)), state.range(1) != 0));
  const FeatureMap map = extractor.computeMap(frame());
  const odamot::proposals::DenseWindowProposals generator({}, carFilters());
  size_t count = 0;
  for (auto _ : state) count = generator.propose({frame(), &map, 0}).size();
  state.counters["boxes"] = static_cast<double>(count);
}
BENCHMARK(BM_DenseWindows)
    ->ArgNames({"per_octave", "upsampled"})
    ->Args({10, 1})
    ->Args({5, 0})
    ->Unit(benchmark::kMillisecond);

// The fast profile's whole per-frame perception: fhog map, dense windows, DIS (fast).
void BM_FastProfileFrame(benchmark::State& state) {
  const FhogExtractor extractor(fhogParams(static_cast<int>(state.range(0)), state.range(1) != 0));
  const odamot::proposals::DenseWindowProposals generator({}, carFilters());
  FlowParams flow_params;
  flow_params.method = "dis";
  flow_params.dis_preset = "fast";
  const OpticalFlow flow(flow_params);
  for (auto _ : state) {
    const FeatureMap map = extractor.computeMap(framePair().second);
    benchmark::DoNotOptimize(generator.propose({framePair().second, &map, 1}));
    benchmark::DoNotOptimize(flow.compute(framePair().first, framePair().second));
  }
}
BENCHMARK(BM_FastProfileFrame)
    ->ArgNames({"per_octave", "upsampled"})
    ->Args({10, 1})
    ->Args({5, 0})
    ->Unit(benchmark::kMillisecond);
#endif

}  // namespace

int main(int argc, char** argv) {
  if (!odamot::benchmarking::initializeBenchmarks(argc, argv)) return 2;
  for (const char* needed : {"data/kitti_car_frames/0001/000010.png", "data/kitti_tracking/training/image_02/0017",
                             "data/uiuc_cars/TrainImages"}) {
    if (!fs::exists(sharedDir() / needed)) {
      std::cout << "odamot-bench-perception: skipped, shared data not found: " << (sharedDir() / needed) << "\n";
      return 0;
    }
  }
  return odamot::benchmarking::runRegisteredBenchmarks();
}
