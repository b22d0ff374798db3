// The ConvNet profile's features stage (config/pedestrian-coco.yaml), per frame:
//   odamot-bench-cnn [--benchmark_filter=...]
// BM_CnnMap is the network alone (features::CnnExtractor::computeMap: the
// forward pass up to the heads' input maps), with the profile's convolutions
// and with OpenCV's (argument convolutions 1); BM_CnnFeatureStage the whole
// stage as the features process runs it (map, head proposals, int16
// quantisation and the decoded map, pipeline::FeatureStage::process). Frame
// 0 of KITTI 0017 (1224x370, input 1248x384) and frame 1 of TUD-Campus
// (640x480, unchanged), from ODAMOT_SHARED_DIR (or $ODAMOT_SHARED); without
// them the benchmark says so and exits 0. BM_CnnStageParts times the parts of
// the stage after the network on one thread, from the map of the frame:
// part 0 the head proposals (decoding and NMS), part 1 the int16
// quantisation and the decoded map. Argument `threads` is
// cv::setNumThreads. CPU time is the process's (every OpenCV thread), wall
// time is per frame. Counters: the encoded FEATURES and MODELS sizes.

#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

#include <benchmark/benchmark.h>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>

#include "odamot/features/cnn.hpp"
#include "odamot/features/quantization.hpp"
#include "odamot/nodes/conversions.hpp"
#include "odamot/pipeline/params.hpp"
#include "odamot/pipeline/stages.hpp"
#include "odamot/proposals/head_proposals.hpp"
#include "odamot_test/benchmark_support.hpp"

namespace {

namespace fs = std::filesystem;
using namespace odamot;

using benchmarking::sharedDir;

const fs::path kKittiFrame = "data/kitti_tracking/training/image_02/0017/000000.jpg";
const fs::path kMotFrame = "data/mot15/TUD-Campus/img1/000001.jpg";

// Arg 0: 0 = KITTI 0017 frame, 1 = TUD-Campus frame.
const cv::Mat& frame(int which) {
  static const cv::Mat kitti = cv::imread((sharedDir() / kKittiFrame).string());
  static const cv::Mat mot = cv::imread((sharedDir() / kMotFrame).string());
  return which == 0 ? kitti : mot;
}

const pipeline::PipelineParams& profile() {
  static const pipeline::PipelineParams params =
      pipeline::PipelineParams::load(std::string(ODAMOT_SOURCE_DIR) + "/config/pedestrian-coco.yaml");
  return params;
}

const std::shared_ptr<const features::FeatureExtractor>& extractor() {
  static const auto e = pipeline::createExtractor(profile().features);
  return e;
}

// The profile's network with OpenCV's own convolution layers
// (features.cnn.convolutions: opencv), to compare side by side.
const std::shared_ptr<const features::FeatureExtractor>& openCvExtractor() {
  static const auto e = [] {
    pipeline::FeatureStageParams p = profile().features;
    p.cnn.convolutions = "opencv";
    return pipeline::createExtractor(p);
  }();
  return e;
}

void BM_CnnMap(benchmark::State& state) {
  const cv::Mat& image = frame(static_cast<int>(state.range(0)));
  const auto& network = state.range(2) == 0 ? extractor() : openCvExtractor();
  cv::setNumThreads(static_cast<int>(state.range(1)));
  for (auto _ : state) benchmark::DoNotOptimize(network->computeMap(image));
  cv::setNumThreads(1);
}

void BM_CnnFeatureStage(benchmark::State& state) {
  const cv::Mat& image = frame(static_cast<int>(state.range(0)));
  const pipeline::FeatureStage stage(profile(), extractor());
  cv::setNumThreads(static_cast<int>(state.range(1)));
  pipeline::FeatureFrame out;
  for (auto _ : state) {
    out = stage.process({0, "bench", 0}, image);
    benchmark::DoNotOptimize(out);
  }
  cv::setNumThreads(1);
  state.counters["proposals"] = static_cast<double>(out.proposals.size());
  state.counters["FEATURES_bytes"] = static_cast<double>(nodes::toMessage(out).getEncodedSize());
  const pipeline::ModelFrame models = pipeline::initialModels(profile(), *extractor(), "bench");
  state.counters["MODELS_bytes"] = static_cast<double>(nodes::toMessage(models).getEncodedSize());
}

void BM_CnnStageParts(benchmark::State& state) {
  const cv::Mat& image = frame(static_cast<int>(state.range(0)));
  cv::setNumThreads(1);
  const features::FeatureMap map = extractor()->computeMap(image);
  const auto& cnn = dynamic_cast<const features::CnnExtractor&>(*extractor()).pooler().model();
  const proposals::HeadProposals heads(profile().features.proposals.yolo_heads, cnn.heads,
                                       cnn.classIndex(profile().detector.heads.coco_class));
  for (auto _ : state) {
    if (state.range(1) == 0) {
      benchmark::DoNotOptimize(heads.propose({image, &map, 0}));
    } else {
      benchmark::DoNotOptimize(features::dequantize(features::quantize(map)));
    }
  }
}

void sizesAndThreads(benchmark::internal::Benchmark* b) {
  b->ArgNames({"frame", "threads"});
  for (const int f : {0, 1}) {
    for (const int t : {1, 2}) b->Args({f, t});
  }
  b->MeasureProcessCPUTime()->UseRealTime()->MinTime(3.0)->Unit(benchmark::kMillisecond);
}

// Arg convolutions: 0 = the profile's (own), 1 = OpenCV's layers.
void sizesThreadsAndConvolutions(benchmark::internal::Benchmark* b) {
  b->ArgNames({"frame", "threads", "convolutions"});
  for (const int f : {0, 1}) {
    for (const int t : {1, 2}) {
      for (const int c : {0, 1}) b->Args({f, t, c});
    }
  }
  b->MeasureProcessCPUTime()->UseRealTime()->MinTime(3.0)->Unit(benchmark::kMillisecond);
}

BENCHMARK(BM_CnnMap)->Apply(sizesThreadsAndConvolutions);
BENCHMARK(BM_CnnFeatureStage)->Apply(sizesAndThreads);
BENCHMARK(BM_CnnStageParts)
    ->ArgNames({"frame", "part"})
    ->ArgsProduct({{0, 1}, {0, 1}})
    ->MeasureProcessCPUTime()
    ->UseRealTime()
    ->MinTime(1.0)
    ->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
  if (!benchmarking::initializeBenchmarks(argc, argv)) return 2;
  if (!fs::exists(sharedDir() / kKittiFrame) || !fs::exists(sharedDir() / kMotFrame)) {
    std::cout << "odamot-bench-cnn: skipped, no " << (sharedDir() / kKittiFrame) << " or " << (sharedDir() / kMotFrame)
              << " (set ODAMOT_SHARED)\n";
    return 0;
  }
  return benchmarking::runRegisteredBenchmarks();
}
