// The own convolution kernels (features/src/cnn_convolutions.hpp) against a
// plain loop over the same sums, on small Darknet networks of one layer with
// odd sizes: every edge of the vector blocks, the tiles and the two depthwise
// paths (a plane read in place, a padded copy). The kernels promise each
// output's sum in one fixed order, so the floats must be equal, not close.

#include "cnn_convolutions.hpp"

#include <cmath>
#include <cstring>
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

// The sum as the kernels promise it: bias, then channel by channel (1x1) or
// tap by tap in row-major order over the zero-padded plane (depthwise), one
// rounding each; then the leaky ReLU's 0.1 slope.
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
        if (l.depthwise) {
          for (int ky = 0; ky < l.size; ++ky) {
            for (int kx = 0; kx < l.size; ++kx) {
              const float product = at(k, y * l.stride + ky - pad, x * l.stride + kx - pad) *
                                    weights[(static_cast<size_t>(k) * l.size + ky) * l.size + kx];
              acc += product;
            }
          }
        } else {
          for (int c = 0; c < l.channels; ++c) {
            const float product = at(c, y, x) * weights[static_cast<size_t>(k) * l.channels + c];
            acc += product;
          }
        }
        if (l.leaky && !(acc > 0)) acc *= 0.1f;
        out[(static_cast<size_t>(k) * out_rows + y) * out_cols + x] = acc;
      }
    }
  }
  return out;
}

// The own layer's output for a random input, with `threads` OpenCV threads,
// compared value for value with the reference.
void expectTheReferenceSums(const Layer& l, int threads) {
  std::mt19937 rng(static_cast<unsigned>(l.rows * 7919 + l.cols * 31 + l.filters));
  const int per_filter = (l.depthwise ? 1 : l.channels) * l.size * l.size;
  const std::vector<float> bias = randomValues(static_cast<size_t>(l.filters), rng);
  const std::vector<float> weights = randomValues(static_cast<size_t>(l.filters) * per_filter, rng);
  const std::vector<float> input = randomValues(static_cast<size_t>(l.channels) * l.rows * l.cols, rng);
  const std::string cfg = cfgOf(l);
  cv::dnn::Net net =
      detail::readDarknetWithOwnConvolutions(std::vector<uchar>(cfg.begin(), cfg.end()), weightsOf(bias, weights));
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
  EXPECT_EQ(differing, 0u) << cfg << threads << " threads: first at " << first << ", " << got[first] << " against "
                           << expected[first];
}

TEST(CnnConvolutions, DepthwiseReadInPlaceGivesTheReferenceSums) {
  // Planes of 16384 values and more are read in place.
  for (const Layer& l : {Layer{7, 131, 127, 7, 3, 1, true, true}, Layer{3, 113, 150, 3, 5, 1, true, false},
                         Layer{2, 1024, 17, 2, 3, 1, true, true}, Layer{2, 9, 2000, 2, 5, 1, true, true}}) {
    for (const int threads : {1, 2}) expectTheReferenceSums(l, threads);
  }
}

TEST(CnnConvolutions, DepthwiseOverACopyGivesTheReferenceSums) {
  for (const Layer& l : {Layer{5, 11, 37, 5, 3, 1, true, true}, Layer{3, 3, 9, 3, 5, 1, true, false},
                         Layer{4, 23, 41, 4, 3, 2, true, true}, Layer{3, 131, 127, 3, 3, 2, true, true},
                         Layer{2, 12, 39, 2, 5, 1, true, true}, Layer{1, 1, 1, 1, 3, 1, true, true}}) {
    for (const int threads : {1, 2}) expectTheReferenceSums(l, threads);
  }
}

TEST(CnnConvolutions, PointwiseGivesTheReferenceSums) {
  // Output blocks of 8 and 4 and what is left; tiles of 64 pixels and what
  // is left.
  for (const Layer& l : {Layer{13, 11, 37, 11, 1, 1, false, true}, Layer{8, 131, 127, 4, 1, 1, false, false},
                         Layer{24, 12, 39, 136, 1, 1, false, true}, Layer{3, 1, 5, 19, 1, 1, false, true},
                         Layer{1, 64, 2, 8, 1, 1, false, false}}) {
    for (const int threads : {1, 2}) expectTheReferenceSums(l, threads);
  }
}

}  // namespace
}  // namespace odamot::features
