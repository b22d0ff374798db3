#include "cnn_convolutions.hpp"

#include <algorithm>
#include <mutex>
#include <vector>

#include <opencv2/core/utility.hpp>
#include <opencv2/dnn/all_layers.hpp>
#include <opencv2/dnn/layer.hpp>

namespace odamot::features::detail {
namespace {

// A convolution that the kernels below handle: depthwise (one filter per
// channel, any odd square kernel, stride 1 or 2, "same" padding as Darknet
// pads) or 1x1 over all channels at stride 1 without padding.
struct ConvolutionShape {
  int outputs = 0;  // K
  int inputs = 0;   // C
  int kernel = 0;   // square kernel size
  int stride = 1;
  int pad = 0;
  bool depthwise = false;
};

int intParam(const cv::dnn::LayerParams& p, const std::string& key, int fallback) {
  return p.has(key) ? p.get<int>(key) : fallback;
}

bool ownShape(const cv::dnn::LayerParams& p, ConvolutionShape& shape) {
  if (p.blobs.empty() || p.blobs[0].dims != 4 || p.blobs[0].type() != CV_32F) return false;
  for (const char* key : {"kernel_h", "kernel_w", "pad_h", "pad_w", "stride_h", "stride_w", "pad_mode", "adj"}) {
    if (p.has(key)) return false;
  }
  if (intParam(p, "dilation", 1) != 1) return false;
  const cv::Mat& w = p.blobs[0];
  shape.outputs = w.size[0];
  shape.kernel = intParam(p, "kernel_size", 0);
  shape.stride = intParam(p, "stride", 1);
  shape.pad = intParam(p, "pad", 0);
  const int group = intParam(p, "group", 1);
  if (intParam(p, "num_output", 0) != shape.outputs || w.size[2] != shape.kernel || w.size[3] != shape.kernel) {
    return false;
  }
  if (group == shape.outputs && w.size[1] == 1 && shape.kernel % 2 == 1 && shape.pad == shape.kernel / 2 &&
      (shape.stride == 1 || shape.stride == 2)) {
    shape.depthwise = true;
    shape.inputs = shape.outputs;
    return true;
  }
  if (group == 1 && shape.kernel == 1 && shape.stride == 1 && shape.pad == 0) {
    shape.inputs = w.size[1];
    return true;
  }
  return false;
}

// The products of one output value are added in this order, one rounding
// each (no FMA: -ffp-contract=off on this file), whatever the SIMD width: a
// vector lane computes exactly what the scalar loop computes.
inline void applyActivation(float* values, int count, float slope) {
  for (int i = 0; i < count; ++i) {
    const float scaled = values[i] * slope;  // unconditional, so the loop vectorises
    values[i] = values[i] > 0 ? values[i] : scaled;
  }
}

// 16 floats; unaligned loads and stores.
using Vec = float __attribute__((vector_size(64), aligned(4), may_alias));
constexpr int kLanes = 16;
constexpr int kPointwiseBlock = 8;          // output channels at a time
constexpr int kPointwiseTile = 2 * kLanes;  // pixels at a time

// Vec's alignment is a float's, so these are unaligned loads and stores.
#define ODAMOT_VEC_AT(pointer) (*reinterpret_cast<const Vec*>(pointer))
#define ODAMOT_VEC_STORE(pointer, value) (*reinterpret_cast<Vec*>(pointer) = (value))
// The leaky ReLU of every lane (slope 1: none).
#define ODAMOT_VEC_LEAKY(value, slope) ((value) > 0 ? (value) : (value) * (slope))

// Block outputs x Vectors * kLanes pixels, all in registers:
// dst[j][i] = bias[j] + sum over c of w[j * channels + c] * src[c * pixels + i].
template <int Block, int Vectors>
__attribute__((always_inline)) inline void pointwiseKernel(const float* src, size_t pixels, int channels,
                                                           const float* w, const float* bias, float slope, float* dst) {
  Vec acc[Block][Vectors];
  for (int j = 0; j < Block; ++j) {
    for (int v = 0; v < Vectors; ++v) acc[j][v] = Vec{} + bias[j];
  }
  for (int c = 0; c < channels; ++c) {
    const float* a = src + static_cast<size_t>(c) * pixels;
    // The next tiles of this channel: one read stream per channel is more
    // than the hardware prefetcher follows.
    __builtin_prefetch(a + 2 * Vectors * kLanes);
    Vec in[Vectors];
    for (int v = 0; v < Vectors; ++v) in[v] = ODAMOT_VEC_AT(a + v * kLanes);
    for (int j = 0; j < Block; ++j) {
      const float wj = w[static_cast<size_t>(j) * channels + c];
      for (int v = 0; v < Vectors; ++v) acc[j][v] += in[v] * wj;
    }
  }
  for (int j = 0; j < Block; ++j) {
    for (int v = 0; v < Vectors; ++v) {
      ODAMOT_VEC_STORE(dst + static_cast<size_t>(j) * pixels + v * kLanes, ODAMOT_VEC_LEAKY(acc[j][v], slope));
    }
  }
}

// 8 outputs x 32 pixels, and 4 outputs x 64 pixels (layers of 4 filters).
__attribute__((target_clones("avx512f", "avx2", "default"))) void pointwiseBlock(const float* src, size_t pixels,
                                                                                 int channels, const float* w,
                                                                                 const float* bias, float slope,
                                                                                 float* dst) {
  pointwiseKernel<kPointwiseBlock, kPointwiseTile / kLanes>(src, pixels, channels, w, bias, slope, dst);
}

__attribute__((target_clones("avx512f", "avx2", "default"))) void pointwiseHalfBlock(const float* src, size_t pixels,
                                                                                     int channels, const float* w,
                                                                                     const float* bias, float slope,
                                                                                     float* dst) {
  pointwiseKernel<kPointwiseBlock / 2, 2 * kPointwiseTile / kLanes>(src, pixels, channels, w, bias, slope, dst);
}

// The same sums for any block of outputs and pixels (the edges).
__attribute__((target_clones("avx512f", "avx2", "default"))) void pointwiseAny(const float* __restrict src,
                                                                               size_t pixels, int channels,
                                                                               const float* __restrict w,
                                                                               const float* bias, int outputs,
                                                                               int count, float* __restrict dst) {
  for (int j = 0; j < outputs; ++j) {
    float* __restrict out = dst + static_cast<size_t>(j) * pixels;
    std::fill(out, out + count, bias[j]);
    for (int c = 0; c < channels; ++c) {
      const float wj = w[static_cast<size_t>(j) * channels + c];
      const float* a = src + static_cast<size_t>(c) * pixels;
      for (int i = 0; i < count; ++i) out[i] += a[i] * wj;
    }
  }
}

// One output row of a depthwise convolution at stride s over a zero-padded
// plane split into s phases of columns (padded column q * s + phase is
// column q of phase `phase`; at stride 1 the plane itself): tap t = ky * k + kx
// of output x reads padded[offsets[t] + x], phase kx % s at column x + kx / s
// of the row ky below the output row's first.
// acc = bias, then the taps in row-major order; out_cols is a multiple of
// kLanes and the phases are wide enough to read that far. Four vectors at a
// time, so that four chains of additions overlap.
__attribute__((target_clones("avx512f", "avx2", "default"))) void depthwiseRow(const float* padded,
                                                                               const size_t* offsets, int taps,
                                                                               const float* w, float bias, float slope,
                                                                               int out_cols, float* out) {
  int x = 0;
  for (; x + 4 * kLanes <= out_cols; x += 4 * kLanes) {
    Vec a0 = Vec{} + bias, a1 = a0, a2 = a0, a3 = a0;
    for (int t = 0; t < taps; ++t) {
      const float* at = padded + offsets[t] + x;
      const float wk = w[t];
      a0 += ODAMOT_VEC_AT(at) * wk;
      a1 += ODAMOT_VEC_AT(at + kLanes) * wk;
      a2 += ODAMOT_VEC_AT(at + 2 * kLanes) * wk;
      a3 += ODAMOT_VEC_AT(at + 3 * kLanes) * wk;
    }
    ODAMOT_VEC_STORE(out + x, ODAMOT_VEC_LEAKY(a0, slope));
    ODAMOT_VEC_STORE(out + x + kLanes, ODAMOT_VEC_LEAKY(a1, slope));
    ODAMOT_VEC_STORE(out + x + 2 * kLanes, ODAMOT_VEC_LEAKY(a2, slope));
    ODAMOT_VEC_STORE(out + x + 3 * kLanes, ODAMOT_VEC_LEAKY(a3, slope));
  }
  for (; x < out_cols; x += kLanes) {
    Vec acc = Vec{} + bias;
    for (int t = 0; t < taps; ++t) acc += ODAMOT_VEC_AT(padded + offsets[t] + x) * w[t];
    ODAMOT_VEC_STORE(out + x, ODAMOT_VEC_LEAKY(acc, slope));
  }
}

// A row into the two column phases of a stride-2 padded plane: image column
// x is padded column x + p, that is column (x + p) / 2 of phase (x + p) % 2.
__attribute__((target_clones("avx512f", "avx2", "default"))) void deinterleave(const float* __restrict row, int cols,
                                                                               int p, float* __restrict padded,
                                                                               size_t phase_size) {
  for (int phase = 0; phase < 2; ++phase) {
    const int first = (phase - p) & 1;  // the first image column of this phase
    float* __restrict to = padded + static_cast<size_t>(phase) * phase_size + (first + p) / 2;
    const int count = (cols - first + 1) / 2;
    const float* __restrict from = row + first;
    for (int q = 0; q < count; ++q) to[q] = from[2 * q];
  }
}

class OwnConvolution : public cv::dnn::Layer {
 public:
  OwnConvolution(const cv::dnn::LayerParams& params, const ConvolutionShape& shape) : Layer(params), shape_(shape) {
    const cv::Mat& w = params.blobs[0];
    own_weights_.assign(w.ptr<float>(), w.ptr<float>() + w.total());
    own_bias_.assign(static_cast<size_t>(shape_.outputs), 0.0f);
    if (intParam(params, "bias_term", 1) != 0 && params.blobs.size() > 1) {
      const cv::Mat& b = params.blobs[1];
      CV_Assert(b.total() == static_cast<size_t>(shape_.outputs) && b.type() == CV_32F);
      std::copy(b.ptr<float>(), b.ptr<float>() + b.total(), own_bias_.begin());
    }
    unfuse();
  }

  // OpenCV sets the network up again whenever the input size changes:
  // finalize, then the fusions again. So every set-up starts from the
  // layer's own weights, and a batch normalisation is folded in once.
  void finalize(cv::InputArrayOfArrays, cv::OutputArrayOfArrays) override { unfuse(); }

  bool getMemoryShapes(const std::vector<cv::dnn::MatShape>& inputs, const int, std::vector<cv::dnn::MatShape>& outputs,
                       std::vector<cv::dnn::MatShape>&) const override {
    CV_Assert(inputs.size() == 1 && inputs[0].size() == 4 && inputs[0][1] == shape_.inputs);
    const int rows = (inputs[0][2] + 2 * shape_.pad - shape_.kernel) / shape_.stride + 1;
    const int cols = (inputs[0][3] + 2 * shape_.pad - shape_.kernel) / shape_.stride + 1;
    outputs.assign(1, cv::dnn::MatShape{inputs[0][0], shape_.outputs, rows, cols});
    return false;
  }

  // Batch normalisation (or a scale) right after: folded into the weights
  // and bias, w' = w * scale, b' = b * scale + shift, as OpenCV folds it.
  bool tryFuse(cv::Ptr<cv::dnn::Layer>& top) override {
    if (has_activation_) return false;
    cv::Mat scale, shift;
    top->getScaleShift(scale, shift);
    if (scale.empty() && shift.empty()) return false;
    const size_t k = static_cast<size_t>(shape_.outputs);
    if ((!scale.empty() && (scale.total() != k || scale.type() != CV_32F)) ||
        (!shift.empty() && (shift.total() != k || shift.type() != CV_32F))) {
      return false;
    }
    const size_t per_output = weights_.size() / k;
    for (size_t o = 0; o < k; ++o) {
      const float s = scale.empty() ? 1.0f : scale.ptr<float>()[o];
      for (size_t i = 0; i < per_output; ++i) weights_[o * per_output + i] *= s;
      bias_[o] = bias_[o] * s + (shift.empty() ? 0.0f : shift.ptr<float>()[o]);
    }
    return true;
  }

  // Leaky (or plain) ReLU right after.
  bool setActivation(const cv::Ptr<cv::dnn::ActivationLayer>& layer) override {
    if (has_activation_) return false;
    const cv::Ptr<cv::dnn::ReLULayer> relu = layer.dynamicCast<cv::dnn::ReLULayer>();
    if (relu.empty()) return false;
    slope_ = relu->negativeSlope;
    has_activation_ = true;
    return true;
  }

  void forward(cv::InputArrayOfArrays inputs_array, cv::OutputArrayOfArrays outputs_array,
               cv::OutputArrayOfArrays) override {
    std::vector<cv::Mat> inputs, outputs;
    inputs_array.getMatVector(inputs);
    outputs_array.getMatVector(outputs);
    const cv::Mat& in = inputs[0];
    cv::Mat& out = outputs[0];
    CV_Assert(in.isContinuous() && out.isContinuous() && in.type() == CV_32F && out.type() == CV_32F);
    for (int n = 0; n < in.size[0]; ++n) {
      const float* src = in.ptr<float>(n);
      float* dst = out.ptr<float>(n);
      if (shape_.depthwise) {
        depthwise(src, in.size[2], in.size[3], dst, out.size[2], out.size[3]);
      } else {
        pointwise(src, in.size[2] * in.size[3], dst);
      }
    }
  }

 private:
  // One channel at a time over a zero-padded copy of its plane. At stride 2
  // the padded plane is split into its even and odd columns, so that every
  // tap reads consecutive values: output x, tap kx reads column 2x + kx, that
  // is column x + kx / 2 of the half of parity kx % 2.
  void depthwise(const float* src, int rows, int cols, float* dst, int out_rows, int out_cols) const {
    const int k = shape_.kernel, s = shape_.stride, p = shape_.pad;
    const int vector_cols = (out_cols + kLanes - 1) / kLanes * kLanes;
    const int padded_cols = vector_cols + k;  // per phase
    const int padded_rows = out_rows * s + k;
    const size_t phase_size = static_cast<size_t>(padded_rows) * padded_cols;
    std::vector<size_t> offsets(static_cast<size_t>(k) * k);
    for (int ky = 0; ky < k; ++ky) {
      for (int kx = 0; kx < k; ++kx) {
        offsets[static_cast<size_t>(ky) * k + kx] = static_cast<size_t>(kx % s) * phase_size +
                                                    static_cast<size_t>(ky) * padded_cols + static_cast<size_t>(kx / s);
      }
    }
    cv::parallel_for_(cv::Range(0, shape_.outputs), [&](const cv::Range& range) {
      // The zeros of the border are the same for every channel: only the
      // interior is written per channel. The buffers are the thread's, kept
      // from layer to layer (a fresh one of this size would be mapped and
      // faulted in by the kernel every time).
      thread_local std::vector<float> padded, row_out;
      padded.assign(phase_size * s, 0.0f);
      row_out.resize(static_cast<size_t>(vector_cols));
      for (int c = range.start; c < range.end; ++c) {
        const float* plane = src + static_cast<size_t>(c) * rows * cols;
        for (int y = 0; y < rows; ++y) {
          const float* in_row = plane + static_cast<size_t>(y) * cols;
          float* padded_row = padded.data() + static_cast<size_t>(y + p) * padded_cols;
          if (s == 1) {
            std::copy(in_row, in_row + cols, padded_row + p);
          } else {
            deinterleave(in_row, cols, p, padded_row, phase_size);
          }
        }
        const float* w = weights_.data() + static_cast<size_t>(c) * k * k;
        float* out_plane = dst + static_cast<size_t>(c) * out_rows * out_cols;
        for (int oy = 0; oy < out_rows; ++oy) {
          depthwiseRow(padded.data() + static_cast<size_t>(oy) * s * padded_cols, offsets.data(), k * k, w,
                       bias_[static_cast<size_t>(c)], slope(), vector_cols, row_out.data());
          std::copy(row_out.begin(), row_out.begin() + out_cols, out_plane + static_cast<size_t>(oy) * out_cols);
        }
      }
    });
  }

  // out(k, p) = b(k) + sum over c in order of w(k, c) in(c, p), in blocks of
  // kPointwiseBlock outputs x kPointwiseTile pixels held in registers.
  void pointwise(const float* src, int pixels, float* dst) const {
    const int channels = shape_.inputs, outputs = shape_.outputs;
    // Tiles of two kPointwiseTile, each done as two full blocks, or as one
    // half block over the whole tile for the last 4 outputs.
    constexpr int kTile = 2 * kPointwiseTile;
    const int tiles = (pixels + kTile - 1) / kTile;
    const size_t n = static_cast<size_t>(pixels);
    cv::parallel_for_(cv::Range(0, tiles), [&](const cv::Range& range) {
      for (int t = range.start; t < range.end; ++t) {
        const int p0 = t * kTile;
        const int count = std::min(kTile, pixels - p0);
        for (int k0 = 0; k0 < outputs;) {
          const int left = outputs - k0;
          const int block = left >= kPointwiseBlock       ? kPointwiseBlock
                            : left >= kPointwiseBlock / 2 ? kPointwiseBlock / 2
                                                          : left;
          const float* w = weights_.data() + static_cast<size_t>(k0) * channels;
          const float* b = bias_.data() + k0;
          float* out = dst + static_cast<size_t>(k0) * n + p0;
          if (count == kTile && block == kPointwiseBlock) {
            pointwiseBlock(src + p0, n, channels, w, b, slope(), out);
            pointwiseBlock(src + p0 + kPointwiseTile, n, channels, w, b, slope(), out + kPointwiseTile);
          } else if (count == kTile && block == kPointwiseBlock / 2) {
            pointwiseHalfBlock(src + p0, n, channels, w, b, slope(), out);
          } else {
            pointwiseAny(src + p0, n, channels, w, b, block, count, out);
            for (int j = 0; j < block; ++j) applyActivation(out + static_cast<size_t>(j) * n, count, slope());
          }
          k0 += block;
        }
      }
    });
  }

  void unfuse() {
    weights_ = own_weights_;
    bias_ = own_bias_;
    slope_ = 0;
    has_activation_ = false;
  }

  // Leaky ReLU's slope; 1 without an activation, so x > 0 ? x : x * 1 is x.
  float slope() const { return has_activation_ ? slope_ : 1.0f; }

  ConvolutionShape shape_;
  std::vector<float> own_weights_;  // K x (C or 1) x k x k, as read
  std::vector<float> own_bias_;
  std::vector<float> weights_;  // the same with the batch normalisation folded in
  std::vector<float> bias_;
  float slope_ = 0;
  bool has_activation_ = false;
};

cv::Ptr<cv::dnn::Layer> createConvolution(cv::dnn::LayerParams& params) {
  ConvolutionShape shape;
  if (ownShape(params, shape)) return cv::makePtr<OwnConvolution>(params, shape);
  return cv::dnn::ConvolutionLayer::create(params);
}

}  // namespace

cv::dnn::Net readDarknetWithOwnConvolutions(const std::vector<uchar>& cfg, const std::vector<uchar>& weights) {
  static std::mutex registration;
  const std::lock_guard<std::mutex> lock(registration);
  cv::dnn::LayerFactory::registerLayer("Convolution", createConvolution);
  struct Unregister {
    ~Unregister() { cv::dnn::LayerFactory::unregisterLayer("Convolution"); }
  } unregister;
  cv::dnn::Net net = cv::dnn::readNetFromDarknet(cfg, weights);
  // OpenCV creates a layer when it is first asked for: ask for all of them now.
  for (const std::string& name : net.getLayerNames()) net.getLayer(name);
  return net;
}

}  // namespace odamot::features::detail
