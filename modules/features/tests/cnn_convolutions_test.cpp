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
