#pragma once

// What the benchmarks (apps/bench_*) share: where ../shared is, its real
// frames, and a main() on one OpenCV thread.

#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <string>

#include <benchmark/benchmark.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

namespace odamot::benchmarking {

// $ODAMOT_SHARED, else the build's ../shared (ODAMOT_SHARED_DIR).
inline std::filesystem::path sharedDir() {
  const char* env = std::getenv("ODAMOT_SHARED");
  return env ? std::filesystem::path(env) : std::filesystem::path(ODAMOT_SHARED_DIR);
}

// An image as 8-bit BGR; a benchmark without its data cannot run, so it
// exits (status 2) naming the file.
inline cv::Mat readImageOrExit(const std::filesystem::path& path, const char* tool) {
  cv::Mat image = cv::imread(path.string(), cv::IMREAD_COLOR);
  if (image.empty()) {
    std::cerr << tool << ": cannot read " << path.string() << "\n";
    std::exit(2);
  }
  return image;
}

// The real frame the per-stage timings use: KITTI car frame 0001/000010,
// 1242 x 375, read once.
inline const cv::Mat& kittiCarFrame(const char* tool) {
  static const cv::Mat image = readImageOrExit(sharedDir() / "data/kitti_car_frames/0001/000010.png", tool);
  return image;
}

// Reads Google Benchmark's flags (--help prints them and exits 0, before any
// data is read); false for an argument it does not know, which it names.
inline bool initializeBenchmarks(int& argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  return !benchmark::ReportUnrecognizedArguments(argc, argv);
}

// Runs the registered benchmarks with one OpenCV thread (single-core cost,
// whatever else the machine runs).
inline int runRegisteredBenchmarks() {
  cv::setNumThreads(1);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

// A benchmark main(): 2 for an argument it does not know, as every odamot-*
// tool exits on a bad option.
inline int runBenchmarks(int argc, char** argv) {
  if (!initializeBenchmarks(argc, argv)) return 2;
  return runRegisteredBenchmarks();
}

}  // namespace odamot::benchmarking
