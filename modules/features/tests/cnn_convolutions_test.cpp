// The own convolution kernels (features/src/cnn_convolutions.hpp) against a
// plain loop over the same sums, on small Darknet networks of one layer with
// odd sizes: every edge of the vector blocks, the tiles and the two depthwise
// paths (a plane read in place, a padded copy), on every instruction set this
// CPU has. The kernels promise each output's sum in one fixed order of
// exactly rounded fused multiply-adds, so the floats must be equal, not close.

#include "cnn_convolutions.hpp"

#include <cmath>
#include <cstring>
#include <fstream>
#include <iostream>
#include <iterator>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core/utility.hpp>
#include <opencv2/dnn.hpp>

namespace odamot::features {
namespace {

struct Layer {
  int channels = 1;  // input channels
  int rows = 1;
  int cols = 1;
  int filters = 1;
  int size = 1;  // square kernel
  int stride = 1;
  bool depthwise = false;
  bool leaky = false;
};

std::string cfgOf(const Layer& l) {
  return "[net]\nwidth=" + std::to_string(l.cols) + "\nheight=" + std::to_string(l.rows) +
         "\nchannels=" + std::to_string(l.channels) + "\n\n[convolutional]\nfilters=" + std::to_string(l.filters) +
         "\nsize=" + std::to_string(l.size) + "\nstride=" + std::to_string(l.stride) +
         "\npad=" + (l.size > 1 ? "1" : "0") + "\ngroups=" + std::to_string(l.depthwise ? l.filters : 1) +
         "\nactivation=" + (l.leaky ? "leaky" : "linear") + "\n";
}

// Darknet's weights file: a version header, then the layer's biases and
// weights (no batch normalisation).
std::vector<uchar> weightsOf(const std::vector<float>& bias, const std::vector<float>& weights) {
  const int32_t version[3] = {0, 2, 0};
  const int64_t seen = 0;
  std::vector<uchar> bytes(sizeof version + sizeof seen + (bias.size() + weights.size()) * sizeof(float));
  uchar* at = bytes.data();
  for (const auto& [from, count] : {std::pair<const void*, size_t>{version, sizeof version},
                                    {&seen, sizeof seen},
                                    {bias.data(), bias.size() * sizeof(float)},
                                    {weights.data(), weights.size() * sizeof(float)}}) {
    if (count == 0) continue;  // an empty vector's data() may be null
    std::memcpy(at, from, count);
    at += count;
  }
  return bytes;
}

std::vector<float> randomValues(size_t count, std::mt19937& rng) {
  std::uniform_real_distribution<float> value(-1.0f, 1.0f);
  std::vector<float> v(count);
  for (float& x : v) x = value(rng);
  return v;
}

// The sum as the kernels promise it: bias, then channel by channel and, in
// each, tap by tap in row-major order over the zero-padded plane (a
// depthwise filter: its one channel), each product added by std::fma; then
// the leaky ReLU's 0.1 slope.
std::vector<float> reference(const Layer& l, const std::vector<float>& input, const std::vector<float>& bias,
                             const std::vector<float>& weights, int out_rows, int out_cols) {
  const int pad = l.size / 2;
  const size_t plane = static_cast<size_t>(l.rows) * l.cols;
  std::vector<float> out(static_cast<size_t>(l.filters) * out_rows * out_cols);
  auto at = [&](int channel, int y, int x) {
    return y < 0 || y >= l.rows || x < 0 || x >= l.cols ? 0.0f
                                                        : input[channel * plane + static_cast<size_t>(y) * l.cols + x];
  };
  for (int k = 0; k < l.filters; ++k) {
    for (int y = 0; y < out_rows; ++y) {
      for (int x = 0; x < out_cols; ++x) {
        float acc = bias[k];
        for (int c = l.depthwise ? k : 0; c < (l.depthwise ? k + 1 : l.channels); ++c) {
          const size_t filter = l.depthwise ? k : static_cast<size_t>(k) * l.channels + c;
          for (int ky = 0; ky < l.size; ++ky) {
            for (int kx = 0; kx < l.size; ++kx) {
              acc = std::fma(at(c, y * l.stride + ky - pad, x * l.stride + kx - pad),
                             weights[(filter * l.size + ky) * l.size + kx], acc);
            }
          }
        }
        if (l.leaky && !(acc > 0)) acc *= 0.1f;
        out[(static_cast<size_t>(k) * out_rows + y) * out_cols + x] = acc;
      }
    }
  }
  return out;
}

const char* nameOf(detail::KernelIsa isa) {
  switch (isa) {
    case detail::KernelIsa::kAvx512:
      return "AVX-512";
    case detail::KernelIsa::kAvx2:
      return "AVX2";
    case detail::KernelIsa::kBaseline:
      return "baseline";
    case detail::KernelIsa::kBest:
      break;
  }
  return "best";
}

// The own layer's output for a random input, on the kernels of `isa` with
// `threads` OpenCV threads, compared value for value with the reference.
void expectTheReferenceSums(const Layer& l, detail::KernelIsa isa, int threads) {
  std::mt19937 rng(static_cast<unsigned>(l.rows * 7919 + l.cols * 31 + l.filters));
  const int per_filter = (l.depthwise ? 1 : l.channels) * l.size * l.size;
  const std::vector<float> bias = randomValues(static_cast<size_t>(l.filters), rng);
  const std::vector<float> weights = randomValues(static_cast<size_t>(l.filters) * per_filter, rng);
  const std::vector<float> input = randomValues(static_cast<size_t>(l.channels) * l.rows * l.cols, rng);
  const std::string cfg = cfgOf(l);
  cv::dnn::Net net =
      detail::readDarknetWithOwnConvolutions(std::vector<uchar>(cfg.begin(), cfg.end()), weightsOf(bias, weights), isa);
  net.setPreferableBackend(cv::dnn::DNN_BACKEND_OPENCV);
  const int sizes[] = {1, l.channels, l.rows, l.cols};
  net.setInput(cv::Mat(4, sizes, CV_32F, const_cast<float*>(input.data())));
  const int before = cv::getNumThreads();
  cv::setNumThreads(threads);
  const cv::Mat out = net.forward();
  cv::setNumThreads(before);
  const int pad = l.size / 2;
  const int out_rows = (l.rows + 2 * pad - l.size) / l.stride + 1,
            out_cols = (l.cols + 2 * pad - l.size) / l.stride + 1;
  ASSERT_EQ(out.dims, 4);
  ASSERT_EQ(out.size[1], l.filters);
  ASSERT_EQ(out.size[2], out_rows);
  ASSERT_EQ(out.size[3], out_cols);
  const std::vector<float> expected = reference(l, input, bias, weights, out_rows, out_cols);
  const float* got = out.ptr<float>();
  size_t differing = 0, first = 0;
  for (size_t i = 0; i < expected.size(); ++i) {
    if (got[i] != expected[i] && differing++ == 0) first = i;
  }
  EXPECT_EQ(differing, 0u) << cfg << nameOf(isa) << ", " << threads << " threads: first at " << first << ", "
                           << got[first] << " against " << expected[first];
}

// Every instruction set, and 1 and 2 threads.
void expectTheReferenceSumsEverywhere(const Layer& l) {
  for (const detail::KernelIsa isa :
       {detail::KernelIsa::kAvx512, detail::KernelIsa::kAvx2, detail::KernelIsa::kBaseline}) {
    if (!detail::kernelIsaAvailable(isa)) {
      std::cout << "CnnConvolutions: this CPU has no " << nameOf(isa) << ": not compared\n";
      continue;
    }
    for (const int threads : {1, 2}) expectTheReferenceSums(l, isa, threads);
  }
}

TEST(CnnConvolutions, DepthwiseReadInPlaceGivesTheReferenceSums) {
  // Planes of 16384 values and more are read in place.
  for (const Layer& l : {Layer{7, 131, 127, 7, 3, 1, true, true}, Layer{3, 113, 150, 3, 5, 1, true, false},
                         Layer{2, 1024, 17, 2, 3, 1, true, true}, Layer{2, 9, 2000, 2, 5, 1, true, true}}) {
    expectTheReferenceSumsEverywhere(l);
  }
}

TEST(CnnConvolutions, DepthwiseOverACopyGivesTheReferenceSums) {
  for (const Layer& l : {Layer{5, 11, 37, 5, 3, 1, true, true}, Layer{3, 3, 9, 3, 5, 1, true, false},
                         Layer{4, 23, 41, 4, 3, 2, true, true}, Layer{3, 131, 127, 3, 3, 2, true, true},
                         Layer{2, 12, 39, 2, 5, 1, true, true}, Layer{1, 1, 1, 1, 3, 1, true, true}}) {
    expectTheReferenceSumsEverywhere(l);
  }
}

TEST(CnnConvolutions, DenseGivesTheReferenceSums) {
  // Yolo-Fastest's first layer at odd sizes; output blocks of 8 and single
  // outputs; tiles of 32 pixels and what is left.
  for (const Layer& l : {Layer{3, 37, 83, 8, 3, 2, false, true}, Layer{3, 11, 64, 11, 3, 2, false, false},
                         Layer{2, 9, 45, 9, 3, 1, false, true}, Layer{4, 13, 17, 3, 5, 1, false, true},
                         Layer{3, 5, 7, 8, 5, 2, false, true}, Layer{1, 1, 1, 1, 3, 1, false, true}}) {
    expectTheReferenceSumsEverywhere(l);
  }
}

TEST(CnnConvolutions, PointwiseGivesTheReferenceSums) {
  // Output blocks of 8 and 4 and what is left; tiles of 64 pixels and what
  // is left.
  for (const Layer& l : {Layer{13, 11, 37, 11, 1, 1, false, true}, Layer{8, 131, 127, 4, 1, 1, false, false},
                         Layer{24, 12, 39, 136, 1, 1, false, true}, Layer{3, 1, 5, 19, 1, 1, false, true},
                         Layer{1, 64, 2, 8, 1, 1, false, false}}) {
    expectTheReferenceSumsEverywhere(l);
  }
}

// A residual block as Yolo-Fastest's: a 1x1 convolution (the block's input),
// then 1x1 to `expanded` channels, depthwise k x k, 1x1 back, and the
// shortcut adding the block's input.
struct ResidualBlock {
  int channels = 1;
  int rows = 1;
  int cols = 1;
  int expanded = 1;
  int size = 3;
  bool shortcut = true;
};

cv::Mat runResidualBlock(const ResidualBlock& b, bool fused, detail::KernelIsa isa, int threads, int& blocks_fused) {
  std::string cfg = "[net]\nwidth=" + std::to_string(b.cols) + "\nheight=" + std::to_string(b.rows) +
                    "\nchannels=" + std::to_string(b.channels) + "\n";
  auto conv = [&](int filters, int size, int groups, const char* activation) {
    cfg += "\n[convolutional]\nfilters=" + std::to_string(filters) + "\nsize=" + std::to_string(size) +
           "\nstride=1\npad=" + (size > 1 ? "1" : "0") + "\ngroups=" + std::to_string(groups) +
           "\nactivation=" + activation + "\n";
  };
  conv(b.channels, 1, 1, "linear");
  conv(b.expanded, 1, 1, "leaky");
  conv(b.expanded, b.size, b.expanded, "leaky");
  conv(b.channels, 1, 1, "linear");
  if (b.shortcut) cfg += "\n[shortcut]\nfrom=-4\nactivation=linear\n";
  std::mt19937 rng(static_cast<unsigned>(b.rows * 131 + b.cols));
  std::vector<float> values;
  for (const auto& [filters, per_filter] : {std::pair{b.channels, b.channels},
                                            {b.expanded, b.channels},
                                            {b.expanded, b.size * b.size},
                                            {b.channels, b.expanded}}) {
    const std::vector<float> layer = randomValues(static_cast<size_t>(filters) * (1 + per_filter), rng);
    values.insert(values.end(), layer.begin(), layer.end());
  }
  cv::dnn::Net net =
      detail::readDarknetWithOwnConvolutions(std::vector<uchar>(cfg.begin(), cfg.end()), weightsOf({}, values), isa);
  net.setPreferableBackend(cv::dnn::DNN_BACKEND_OPENCV);
  const std::vector<std::string> output{net.getLayerNames().back()};
  blocks_fused = fused ? detail::fuseBlocks(net, output) : 0;
  std::vector<float> input = randomValues(static_cast<size_t>(b.channels) * b.rows * b.cols, rng);
  const int sizes[] = {1, b.channels, b.rows, b.cols};
  net.setInput(cv::Mat(4, sizes, CV_32F, input.data()));
  const int before = cv::getNumThreads();
  cv::setNumThreads(threads);
  cv::Mat out = net.forward(output[0]).clone();
  cv::setNumThreads(before);
  return out;
}

TEST(CnnConvolutions, AResidualBlockRunAsOneGivesTheLayerByLayerFloats) {
  // Planes of 16384 values and more run as one block; smaller ones layer by
  // layer even when fused.
  for (const ResidualBlock& b : {ResidualBlock{5, 127, 131, 13, 3}, ResidualBlock{3, 113, 150, 8, 5},
                                 ResidualBlock{4, 1030, 17, 9, 3}, ResidualBlock{2, 11, 37, 7, 3}}) {
    for (const detail::KernelIsa isa :
         {detail::KernelIsa::kAvx512, detail::KernelIsa::kAvx2, detail::KernelIsa::kBaseline}) {
      if (!detail::kernelIsaAvailable(isa)) continue;
      int fused = 0;
      const cv::Mat layer_by_layer = runResidualBlock(b, false, isa, 1, fused);
      for (const int threads : {1, 2}) {
        const cv::Mat block = runResidualBlock(b, true, isa, threads, fused);
        EXPECT_EQ(fused, 1);
        ASSERT_EQ(block.total(), layer_by_layer.total());
        EXPECT_EQ(std::memcmp(block.ptr(), layer_by_layer.ptr(), block.total() * sizeof(float)), 0)
            << b.rows << "x" << b.cols << ", " << nameOf(isa) << ", " << threads << " threads";
      }
    }
  }
}

TEST(CnnConvolutions, ABlockWhoseInputNothingReadsLaterIsNotFused) {
  ResidualBlock b{3, 130, 130, 6, 3};
  b.shortcut = false;
  int fused = -1;
  runResidualBlock(b, true, detail::KernelIsa::kBest, 1, fused);
  EXPECT_EQ(fused, 0);
}

TEST(CnnConvolutions, YoloFastestFusesItsResidualBlocks) {
  const std::string dir = std::string(ODAMOT_SOURCE_DIR) + "/config/models/yolo-fastest-1.1/";
  std::ifstream cfg_file(dir + "yolo-fastest-1.1.cfg", std::ios::binary),
      weights_file(dir + "yolo-fastest-1.1.weights", std::ios::binary);
  const std::vector<uchar> cfg((std::istreambuf_iterator<char>(cfg_file)), std::istreambuf_iterator<char>());
  const std::vector<uchar> weights((std::istreambuf_iterator<char>(weights_file)), std::istreambuf_iterator<char>());
  cv::dnn::Net net = detail::readDarknetWithOwnConvolutions(cfg, weights);
  // 18 residual blocks with a stride-1 depthwise layer; the heads' inputs
  // (bn_128, bn_119) end blocks whose input nothing else reads.
  EXPECT_EQ(detail::fuseBlocks(net, {"bn_128", "bn_119"}), 18);
}

// The whole Yolo-Fastest network on a small random input: the heads' input
// maps are the same floats on every instruction set.
TEST(CnnConvolutions, YoloFastestGivesTheSameMapOnEveryInstructionSet) {
  const std::string dir = std::string(ODAMOT_SOURCE_DIR) + "/config/models/yolo-fastest-1.1/";
  auto bytes = [](const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::vector<uchar>((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  };
  const std::vector<uchar> cfg = bytes(dir + "yolo-fastest-1.1.cfg"), weights = bytes(dir + "yolo-fastest-1.1.weights");
  ASSERT_FALSE(cfg.empty());
  ASSERT_FALSE(weights.empty());
  std::mt19937 rng(5);
  std::vector<float> input = randomValues(3 * 96 * 160, rng);
  for (float& x : input) x = 0.5f + 0.5f * x;
  const int sizes[] = {1, 3, 96, 160};
  std::vector<std::vector<float>> maps;
  for (const detail::KernelIsa isa :
       {detail::KernelIsa::kBaseline, detail::KernelIsa::kAvx2, detail::KernelIsa::kAvx512}) {
    if (!detail::kernelIsaAvailable(isa)) continue;
    cv::dnn::Net net = detail::readDarknetWithOwnConvolutions(cfg, weights, isa);
    net.setPreferableBackend(cv::dnn::DNN_BACKEND_OPENCV);
    net.setInput(cv::Mat(4, sizes, CV_32F, input.data()));
    std::vector<cv::Mat> out;
    net.forward(out, std::vector<std::string>{"bn_128", "bn_119"});
    maps.emplace_back();
    for (const cv::Mat& level : out)
      maps.back().insert(maps.back().end(), level.ptr<float>(), level.ptr<float>() + level.total());
    EXPECT_EQ(maps.back().size(), maps.front().size());
    EXPECT_EQ(std::memcmp(maps.back().data(), maps.front().data(), maps.front().size() * sizeof(float)), 0)
        << nameOf(isa) << " against the baseline";
  }
  EXPECT_GE(maps.size(), 1u);
  RecordProperty("instruction_sets_compared", std::to_string(maps.size()));
}

TEST(CnnConvolutions, TheBestKernelsAreOnesThisCpuHas) {
  EXPECT_TRUE(detail::kernelIsaAvailable(detail::KernelIsa::kBest));
  EXPECT_TRUE(detail::kernelIsaAvailable(detail::KernelIsa::kBaseline));
  RecordProperty("avx512", detail::kernelIsaAvailable(detail::KernelIsa::kAvx512) ? "yes" : "no");
  RecordProperty("avx2", detail::kernelIsaAvailable(detail::KernelIsa::kAvx2) ? "yes" : "no");
}

}  // namespace
}  // namespace odamot::features
