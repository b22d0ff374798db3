#include "cnn_convolutions.hpp"

#include <immintrin.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>
#include <set>
#include <stdexcept>
#include <vector>

#include <opencv2/core/utility.hpp>
#include <opencv2/dnn/all_layers.hpp>
#include <opencv2/dnn/layer.hpp>

namespace odamot::features::detail {
namespace {

// A convolution that the kernels below handle: depthwise (one filter per
// channel, any odd square kernel, stride 1 or 2, "same" padding as Darknet
// pads), dense (over all channels, the same kernels, strides and padding:
// Yolo-Fastest's first layer) or 1x1 over all channels at stride 1 without
// padding.
struct ConvolutionShape {
  int outputs = 0;  // K
  int inputs = 0;   // C
  int kernel = 0;   // square kernel size
  int stride = 1;
  int pad = 0;
  bool depthwise = false;
  bool dense = false;  // k x k over all channels (k > 1)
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
  if (group == 1 && shape.kernel > 1 && shape.kernel % 2 == 1 && shape.pad == shape.kernel / 2 &&
      (shape.stride == 1 || shape.stride == 2)) {
    shape.dense = true;
    shape.inputs = w.size[1];
    return true;
  }
  return false;
}

// The leaky ReLU as the vector kernels apply it (ODAMOT_VEC_LEAKY).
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
constexpr int kPointwiseRangeTile = 2 * kPointwiseTile;
// A fused block's stripe: its expanded and depthwise rows in about 768 kB,
// within the 1 MB L2 cache per core of the machine measured.
constexpr size_t kBlockStripeFloats = 196608;
constexpr int kDenseBlock = 8;          // output channels at a time
constexpr int kDenseTile = 2 * kLanes;  // pixels at a time

// Depthwise planes of at least this many values (312x96 and larger) are
// read in place, and the blocks of fuseBlocks run as one: their padded copy
// and intermediate maps would not stay in cache. Over a copy and layer by
// layer, the smaller ones need fewer, longer rows of vectors (measured per
// layer, docs/benchmarks.md).
constexpr size_t kLargePlane = 16384;

int ceilToLanes(int count) { return (count + kLanes - 1) / kLanes * kLanes; }

// Vec's alignment is a float's, so these are unaligned loads and stores.
#define ODAMOT_VEC_AT(pointer) (*reinterpret_cast<const Vec*>(pointer))
#define ODAMOT_VEC_STORE(pointer, value) (*reinterpret_cast<Vec*>(pointer) = (value))
// The leaky ReLU of every lane (slope 1: none).
#define ODAMOT_VEC_LEAKY(value, slope) ((value) > 0 ? (value) : (value) * (slope))

// The arithmetic kernels, compiled for AVX-512, for AVX2 and for the x86-64
// baseline (chosen per CPU at the layer's creation). A fused multiply-add is
// exactly rounded on every one of them (the baseline calls std::fma, which
// is slow without FMA hardware but exact), so the map does not depend on
// which one runs; -ffp-contract=off keeps the compiler from fusing anything
// else. GCC and Clang spell "compile this region for an instruction set"
// differently.
#if defined(__clang__)
#define ODAMOT_TARGET_BEGIN(isa) \
  _Pragma(ODAMOT_STRINGIFY(clang attribute push(__attribute__((target(isa))), apply_to = function)))
#define ODAMOT_TARGET_END _Pragma("clang attribute pop")
#else
#define ODAMOT_TARGET_BEGIN(isa) _Pragma("GCC push_options") _Pragma(ODAMOT_STRINGIFY(GCC target(isa)))
#define ODAMOT_TARGET_END _Pragma("GCC pop_options")
#endif
#define ODAMOT_STRINGIFY(text) #text

ODAMOT_TARGET_BEGIN("avx512f,fma")
namespace avx512 {
inline Vec multiplyAdd(Vec a, Vec b, Vec c) {
  return reinterpret_cast<Vec>(
      _mm512_fmadd_ps(reinterpret_cast<__m512>(a), reinterpret_cast<__m512>(b), reinterpret_cast<__m512>(c)));
}
#include "cnn_convolution_kernels.inc"
}  // namespace avx512
ODAMOT_TARGET_END

ODAMOT_TARGET_BEGIN("avx2,fma")
namespace avx2 {
using Half = float __attribute__((vector_size(32)));
inline Half lowHalf(Vec v) { return __builtin_shufflevector(v, v, 0, 1, 2, 3, 4, 5, 6, 7); }
inline Half highHalf(Vec v) { return __builtin_shufflevector(v, v, 8, 9, 10, 11, 12, 13, 14, 15); }
inline Vec multiplyAdd(Vec a, Vec b, Vec c) {
  const Half low =
      reinterpret_cast<Half>(_mm256_fmadd_ps(reinterpret_cast<__m256>(lowHalf(a)), reinterpret_cast<__m256>(lowHalf(b)),
                                             reinterpret_cast<__m256>(lowHalf(c))));
  const Half high = reinterpret_cast<Half>(_mm256_fmadd_ps(reinterpret_cast<__m256>(highHalf(a)),
                                                           reinterpret_cast<__m256>(highHalf(b)),
                                                           reinterpret_cast<__m256>(highHalf(c))));
  return __builtin_shufflevector(low, high, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
}
#include "cnn_convolution_kernels.inc"
}  // namespace avx2
ODAMOT_TARGET_END
#undef ODAMOT_TARGET_BEGIN
#undef ODAMOT_TARGET_END
#undef ODAMOT_STRINGIFY

namespace baseline {
inline Vec multiplyAdd(Vec a, Vec b, Vec c) {
  Vec sum;
  for (int i = 0; i < kLanes; ++i) sum[i] = std::fma(a[i], b[i], c[i]);
  return sum;
}
#include "cnn_convolution_kernels.inc"
}  // namespace baseline

// One instruction set's kernels.
struct Kernels {
  decltype(&baseline::pointwiseBlock) pointwiseBlock;
  decltype(&baseline::pointwiseHalfBlock) pointwiseHalfBlock;
  decltype(&baseline::pointwiseAny) pointwiseAny;
  decltype(&baseline::depthwiseRow) depthwiseRow;
  decltype(&baseline::depthwiseRowAtOffsets) depthwiseRowAtOffsets;
  decltype(&baseline::denseBlock) denseBlock;
  decltype(&baseline::denseSingle) denseSingle;
};

#define ODAMOT_KERNELS_OF(isa)                                                                                      \
  Kernels {                                                                                                         \
    isa::pointwiseBlock, isa::pointwiseHalfBlock, isa::pointwiseAny, isa::depthwiseRow, isa::depthwiseRowAtOffsets, \
        isa::denseBlock, isa::denseSingle                                                                           \
  }
const Kernels kAvx512Kernels = ODAMOT_KERNELS_OF(avx512);
const Kernels kAvx2Kernels = ODAMOT_KERNELS_OF(avx2);
const Kernels kBaselineKernels = ODAMOT_KERNELS_OF(baseline);
#undef ODAMOT_KERNELS_OF

const Kernels& kernelsFor(KernelIsa isa) {
  if (!kernelIsaAvailable(isa)) throw std::invalid_argument("cnn: this CPU cannot run the requested kernels");
  if (isa == KernelIsa::kBest) {
    isa = kernelIsaAvailable(KernelIsa::kAvx512) ? KernelIsa::kAvx512
          : kernelIsaAvailable(KernelIsa::kAvx2) ? KernelIsa::kAvx2
                                                 : KernelIsa::kBaseline;
  }
  return isa == KernelIsa::kAvx512 ? kAvx512Kernels : isa == KernelIsa::kAvx2 ? kAvx2Kernels : kBaselineKernels;
}

// The k x k taps of a depthwise window over k rows, from column `column`.
void pointTaps(const float* const* rows, int k, int column, const float** taps) {
  for (int ky = 0; ky < k; ++ky) {
    for (int kx = 0; kx < k; ++kx) *taps++ = rows[ky] + column + kx;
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
  OwnConvolution(const cv::dnn::LayerParams& params, const ConvolutionShape& shape, const Kernels& kernels)
      : Layer(params), shape_(shape), kernels_(kernels) {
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
    if (keep_input_) kept_input_ = inputs[0];
    if (!computed_) return;
    const cv::Mat& in = inputs[0];
    cv::Mat& out = outputs[0];
    CV_Assert(in.isContinuous() && out.isContinuous() && in.type() == CV_32F && out.type() == CV_32F);
    // Smaller planes stay in cache anyway, and run faster layer by layer.
    const bool as_block =
        block_role_ != BlockRole::kNone && in.dims == 4 && static_cast<size_t>(in.size[2]) * in.size[3] >= kLargePlane;
    if (as_block && block_role_ == BlockRole::kDepthwise) return;
    if (as_block && block_role_ == BlockRole::kExpand) {
      block_input_ = in;
      return;
    }
    if (as_block && block_role_ == BlockRole::kProject) {
      const cv::Mat& block_input = block_expand_->block_input_;
      CV_Assert(block_input.dims == 4 && block_input.size[0] == in.size[0] && block_input.size[2] == in.size[2] &&
                block_input.size[3] == in.size[3]);
      for (int n = 0; n < in.size[0]; ++n)
        fusedBlock(block_input.ptr<float>(n), in.size[2], in.size[3], out.ptr<float>(n));
      block_expand_->block_input_.release();
      return;
    }
    for (int n = 0; n < in.size[0]; ++n) {
      const float* src = in.ptr<float>(n);
      float* dst = out.ptr<float>(n);
      if (shape_.depthwise) {
        depthwise(src, in.size[2], in.size[3], dst, out.size[2], out.size[3]);
      } else if (shape_.dense) {
        dense(src, in.size[2], in.size[3], dst, out.size[2], out.size[3]);
      } else {
        pointwise(src, in.size[2] * in.size[3], dst);
      }
    }
  }

  // For a layer whose output nothing reads: forward writes nothing.
  void leaveUncomputed() { computed_ = false; }

  void keepInput() { keep_input_ = true; }
  const cv::Mat& keptInput() const { return kept_input_; }

  const ConvolutionShape& shape() const { return shape_; }

  // This layer (a 1x1 one) computes the block expand -> depthwise -> this
  // from expand's input, which must stay unchanged until this layer has run;
  // expand and depthwise compute nothing, so nothing else may read their
  // outputs.
  void computeBlock(const cv::Ptr<OwnConvolution>& expand, const cv::Ptr<OwnConvolution>& depthwise) {
    expand->block_role_ = BlockRole::kExpand;
    depthwise->block_role_ = BlockRole::kDepthwise;
    block_role_ = BlockRole::kProject;
    block_expand_ = expand;
    block_depthwise_ = depthwise;
  }

 private:
  void depthwise(const float* src, int rows, int cols, float* dst, int out_rows, int out_cols) const {
    if (shape_.stride == 1 && static_cast<size_t>(rows) * cols >= kLargePlane) {
      depthwiseInPlace(src, rows, cols, dst);
    } else {
      depthwiseOverACopy(src, rows, cols, dst, out_rows, out_cols);
    }
  }

  // Every output vector whose taps all fall inside the plane reads the input
  // plane itself; rows above and below it read a row of zeros, and the
  // vectors at the left and right edges a small zero-padded copy of their
  // k x (kLanes + k - 1) window. The taps see exactly the values of a
  // zero-padded plane, without copying the plane. Stride 1 only.
  void depthwiseInPlace(const float* src, int rows, int cols, float* dst) const {
    const int k = shape_.kernel, p = shape_.pad;
    cv::parallel_for_(cv::Range(0, shape_.outputs), [&](const cv::Range& range) {
      // A zero row a vector wider than the plane on both sides; the
      // thread's, kept from layer to layer.
      thread_local std::vector<float> zeros;
      zeros.assign(static_cast<size_t>(cols) + 2 * kLanes, 0.0f);
      InPlaceScratch scratch(k);
      std::vector<const float*> row_at(static_cast<size_t>(k));
      for (int c = range.start; c < range.end; ++c) {
        const float* plane = src + static_cast<size_t>(c) * rows * cols;
        float* out_plane = dst + static_cast<size_t>(c) * rows * cols;
        for (int y = 0; y < rows; ++y) {
          for (int ky = 0; ky < k; ++ky) {
            const int row = y + ky - p;
            row_at[static_cast<size_t>(ky)] =
                row >= 0 && row < rows ? plane + static_cast<size_t>(row) * cols : zeros.data() + kLanes;
          }
          depthwiseRowInPlace(row_at.data(), cols, c, out_plane + static_cast<size_t>(y) * cols, scratch);
        }
      }
    });
  }

  // One thread's buffers for depthwiseRowInPlace.
  struct InPlaceScratch {
    explicit InPlaceScratch(int k)
        : tap_at(static_cast<size_t>(k) * k), edge(static_cast<size_t>(k) * (kLanes + k - 1)), edge_at(k) {}
    std::vector<const float*> tap_at;
    std::vector<float> edge;
    std::vector<const float*> edge_at;
  };

  // One output row of channel c (stride 1) from the k input rows at row_at,
  // each readable over columns [0, cols) (a row of zeros: [-kLanes,
  // cols + kLanes)).
  void depthwiseRowInPlace(const float* const* row_at, int cols, int c, float* out, InPlaceScratch& scratch) const {
    const int k = shape_.kernel, p = shape_.pad, taps = k * k, window = kLanes + k - 1;
    const float* w = weights_.data() + static_cast<size_t>(c) * taps;
    const float bias = bias_[static_cast<size_t>(c)];
    // Interior vectors, [first_inner, inner_end), read the rows themselves;
    // the edge vectors before and after them a zero-padded window.
    const int first_inner = std::min(ceilToLanes(p), cols);
    const int inner_end =
        cols - first_inner - p >= kLanes ? first_inner + (cols - first_inner - p) / kLanes * kLanes : first_inner;
    if (inner_end > first_inner) {
      pointTaps(row_at, k, first_inner - p, scratch.tap_at.data());
      kernels_.depthwiseRow(scratch.tap_at.data(), taps, w, bias, slope(), inner_end - first_inner, out + first_inner);
    }
    for (int x = 0; x < cols; x += kLanes) {
      if (x == first_inner && inner_end > first_inner) x = inner_end;
      if (x >= cols) break;
      // Image column x - p + i is edge column i.
      const int first = std::max(0, p - x), last = std::min(window, cols - x + p);
      for (int ky = 0; ky < k; ++ky) {
        float* to = scratch.edge.data() + static_cast<size_t>(ky) * window;
        const float* from = row_at[ky] + x - p;
        std::fill(to, to + first, 0.0f);
        std::copy(from + first, from + last, to + first);
        std::fill(to + last, to + window, 0.0f);
        scratch.edge_at[static_cast<size_t>(ky)] = to;
      }
      pointTaps(scratch.edge_at.data(), k, 0, scratch.tap_at.data());
      kernels_.depthwiseRow(scratch.tap_at.data(), taps, w, bias, slope(), std::min(kLanes, cols - x), out + x);
    }
  }

  // One channel at a time over a zero-padded copy of its plane. At stride 2
  // the padded plane is split into its even and odd columns, so that every
  // tap reads consecutive values: output x, tap kx reads padded column
  // 2x + kx, that is column x + kx / 2 of the phase of parity kx % 2.
  void depthwiseOverACopy(const float* src, int rows, int cols, float* dst, int out_rows, int out_cols) const {
    const int k = shape_.kernel, s = shape_.stride, p = shape_.pad;
    const int vector_cols = ceilToLanes(out_cols);
    const int padded_cols = vector_cols + k;  // per phase
    const int padded_rows = out_rows * s + k;
    const size_t phase_size = static_cast<size_t>(padded_rows) * padded_cols;
    const int taps = k * k;
    std::vector<size_t> offsets(static_cast<size_t>(taps));
    for (int ky = 0; ky < k; ++ky) {
      for (int kx = 0; kx < k; ++kx) {
        offsets[static_cast<size_t>(ky) * k + kx] = static_cast<size_t>(kx % s) * phase_size +
                                                    static_cast<size_t>(ky) * padded_cols + static_cast<size_t>(kx / s);
      }
    }
    cv::parallel_for_(cv::Range(0, shape_.outputs), [&](const cv::Range& range) {
      // The zeros of the border are the same for every channel: only the
      // interior is written per channel. The buffer is the thread's, kept
      // from layer to layer (a fresh one of this size would be mapped and
      // faulted in by the kernel every time).
      thread_local std::vector<float> padded;
      padded.assign(phase_size * s, 0.0f);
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
        const float* w = weights_.data() + static_cast<size_t>(c) * taps;
        float* out_plane = dst + static_cast<size_t>(c) * out_rows * out_cols;
        for (int oy = 0; oy < out_rows; ++oy) {
          kernels_.depthwiseRowAtOffsets(padded.data() + static_cast<size_t>(oy) * s * padded_cols, offsets.data(),
                                         taps, w, bias_[static_cast<size_t>(c)], slope(), out_cols,
                                         out_plane + static_cast<size_t>(oy) * out_cols);
        }
      }
    });
  }

  // Output rows on OpenCV's threads; per row, each tap's input row (channel
  // c, kernel row ky) zero-padded and, at stride 2, split into its even and
  // odd columns (as in depthwiseOverACopy), so that every tap reads
  // consecutive values. Blocks of kDenseBlock outputs x kDenseTile pixels.
  void dense(const float* src, int rows, int cols, float* dst, int out_rows, int out_cols) const {
    const int k = shape_.kernel, s = shape_.stride, p = shape_.pad, channels = shape_.inputs;
    const int vector_cols = (out_cols + kDenseTile - 1) / kDenseTile * kDenseTile;
    const int phase_cols = vector_cols + k;
    const size_t padded_row = static_cast<size_t>(phase_cols) * s;  // every phase of one input row
    const int taps = channels * k * k;
    const size_t out_plane = static_cast<size_t>(out_rows) * out_cols;
    cv::parallel_for_(cv::Range(0, out_rows), [&](const cv::Range& range) {
      // The zeros around each row stay: every row writes the same columns.
      thread_local std::vector<float> padded, zeros, edge;
      padded.assign(padded_row * channels * k, 0.0f);
      zeros.assign(padded_row, 0.0f);
      edge.assign(static_cast<size_t>(kDenseBlock) * kDenseTile, 0.0f);
      std::vector<const float*> tap_at(static_cast<size_t>(taps));
      for (int oy = range.start; oy < range.end; ++oy) {
        for (int c = 0; c < channels; ++c) {
          for (int ky = 0; ky < k; ++ky) {
            const int y = oy * s + ky - p;
            const size_t row_index = static_cast<size_t>(c) * k + ky;
            const float* row = zeros.data();
            if (y >= 0 && y < rows) {
              float* to = padded.data() + row_index * padded_row;
              const float* from = src + (static_cast<size_t>(c) * rows + y) * cols;
              if (s == 1) {
                std::copy(from, from + cols, to + p);
              } else {
                deinterleave(from, cols, p, to, static_cast<size_t>(phase_cols));
              }
              row = to;
            }
            for (int kx = 0; kx < k; ++kx) {
              tap_at[row_index * k + kx] = row + static_cast<size_t>(kx % s) * phase_cols + kx / s;
            }
          }
        }
        float* out_row = dst + static_cast<size_t>(oy) * out_cols;
        for (int x = 0; x < out_cols; x += kDenseTile) {
          if (x > 0) {
            for (const float*& tap : tap_at) tap += kDenseTile;
          }
          // The last tile of a row not a multiple of kDenseTile goes through
          // `edge`: a whole tile would run into the next row.
          const bool whole = x + kDenseTile <= out_cols;
          for (int k0 = 0; k0 < shape_.outputs;) {
            const bool block = k0 + kDenseBlock <= shape_.outputs;
            const float* w = weights_.data() + static_cast<size_t>(k0) * taps;
            float* to = whole ? out_row + static_cast<size_t>(k0) * out_plane + x : edge.data();
            const size_t stride = whole ? out_plane : static_cast<size_t>(kDenseTile);
            if (block) {
              kernels_.denseBlock(tap_at.data(), taps, w, bias_.data() + k0, slope(), to, stride);
            } else {
              kernels_.denseSingle(tap_at.data(), taps, w, bias_.data() + k0, slope(), to, stride);
            }
            const int done = block ? kDenseBlock : 1;
            if (!whole) {
              for (int j = 0; j < done; ++j) {
                std::copy(edge.data() + static_cast<size_t>(j) * kDenseTile,
                          edge.data() + static_cast<size_t>(j) * kDenseTile + (out_cols - x),
                          out_row + static_cast<size_t>(k0 + j) * out_plane + x);
              }
            }
            k0 += done;
          }
        }
      }
    });
  }

  // out(k, p) = b(k) + sum over c in order of w(k, c) in(c, p), in blocks of
  // kPointwiseBlock outputs x kPointwiseTile pixels held in registers.
  void pointwise(const float* src, int pixels, float* dst) const {
    const size_t n = static_cast<size_t>(pixels);
    const int tiles = (pixels + kPointwiseRangeTile - 1) / kPointwiseRangeTile;
    cv::parallel_for_(cv::Range(0, tiles), [&](const cv::Range& range) {
      const int p0 = range.start * kPointwiseRangeTile;
      const int p1 = std::min(pixels, range.end * kPointwiseRangeTile);
      pointwiseRange(src + p0, n, dst + p0, n, p1 - p0);
    });
  }

  // Pixels [0, count) of the planes at src (channel stride src_stride) into
  // those at dst (dst_stride), on the calling thread: whole tiles of two
  // kPointwiseTile in place, and the pixels after the last whole tile as a
  // tile of their own, copied out and padded with zeros, so that they too go
  // through the vector kernels (the padding's sums are not stored).
  void pointwiseRange(const float* src, size_t src_stride, float* dst, size_t dst_stride, int count) const {
    const int whole = count / kPointwiseRangeTile * kPointwiseRangeTile;
    pointwiseTiles(src, src_stride, dst, dst_stride, whole);
    const int left = count - whole;
    if (left == 0) return;
    const size_t tile = kPointwiseRangeTile;
    thread_local std::vector<float> in, out;
    in.resize(static_cast<size_t>(shape_.inputs) * tile);
    out.resize(static_cast<size_t>(shape_.outputs) * tile);
    for (int c = 0; c < shape_.inputs; ++c) {
      const float* from = src + static_cast<size_t>(c) * src_stride + whole;
      float* to = in.data() + static_cast<size_t>(c) * tile;
      for (int i = 0; i < left; ++i) to[i] = from[i];
      for (int i = left; i < kPointwiseRangeTile; ++i) to[i] = 0.0f;
    }
    pointwiseTiles(in.data(), tile, out.data(), tile, kPointwiseRangeTile);
    for (int k = 0; k < shape_.outputs; ++k) {
      const float* from = out.data() + static_cast<size_t>(k) * tile;
      float* to = dst + static_cast<size_t>(k) * dst_stride + whole;
      for (int i = 0; i < left; ++i) to[i] = from[i];
    }
  }

  // pointwiseRange's whole tiles (count a multiple of kPointwiseRangeTile),
  // each done as two full blocks of outputs, or as one half block over the
  // whole tile for the last 4 outputs; outputs left over one value at a time.
  void pointwiseTiles(const float* src, size_t src_stride, float* dst, size_t dst_stride, int count) const {
    const int channels = shape_.inputs, outputs = shape_.outputs;
    for (int p0 = 0; p0 < count; p0 += kPointwiseRangeTile) {
      for (int k0 = 0; k0 < outputs;) {
        const int left = outputs - k0;
        const int block = left >= kPointwiseBlock       ? kPointwiseBlock
                          : left >= kPointwiseBlock / 2 ? kPointwiseBlock / 2
                                                        : left;
        const float* w = weights_.data() + static_cast<size_t>(k0) * channels;
        const float* b = bias_.data() + k0;
        const float* in = src + p0;
        float* out = dst + static_cast<size_t>(k0) * dst_stride + p0;
        if (block == kPointwiseBlock) {
          kernels_.pointwiseBlock(in, src_stride, channels, w, b, slope(), out, dst_stride);
          kernels_.pointwiseBlock(in + kPointwiseTile, src_stride, channels, w, b, slope(), out + kPointwiseTile,
                                  dst_stride);
        } else if (block == kPointwiseBlock / 2) {
          kernels_.pointwiseHalfBlock(in, src_stride, channels, w, b, slope(), out, dst_stride);
        } else {
          kernels_.pointwiseAny(in, src_stride, channels, w, b, block, kPointwiseRangeTile, out, dst_stride);
          for (int j = 0; j < block; ++j) {
            applyActivation(out + static_cast<size_t>(j) * dst_stride, kPointwiseRangeTile, slope());
          }
        }
        k0 += block;
      }
    }
  }

  // The block of computeBlock over stripes of output rows: the expanded
  // rows a stripe needs (its rows and k / 2 more on each side), the
  // depthwise rows, then this layer's, so that the two intermediate maps
  // (up to 96 channels at 156x48, 3 MB each) stay in cache instead of going
  // to memory and back. Each value is the same sum as computed layer by
  // layer. A thread's stripes are consecutive: the expanded rows a stripe
  // shares with the next are moved, not computed again.
  void fusedBlock(const float* src, int rows, int cols, float* dst) const {
    const OwnConvolution& expand = *block_expand_;
    const OwnConvolution& depthwise = *block_depthwise_;
    const int channels = expand.shape_.outputs, p = depthwise.shape_.pad, k = depthwise.shape_.kernel;
    CV_Assert(depthwise.shape_.outputs == channels && shape_.inputs == channels && depthwise.shape_.stride == 1);
    const size_t plane = static_cast<size_t>(rows) * cols;
    const size_t row_floats = static_cast<size_t>(channels) * cols;
    const long budget_rows = static_cast<long>(kBlockStripeFloats / row_floats);
    const int stripe = static_cast<int>(std::clamp((budget_rows - 2 * p) / 2, 1L, static_cast<long>(rows)));
    const int stripes = (rows + stripe - 1) / stripe;
    const size_t expanded_stride = static_cast<size_t>(stripe + 2 * p) * cols;  // per channel
    const size_t depthwise_stride = static_cast<size_t>(stripe) * cols;
    cv::parallel_for_(
        cv::Range(0, stripes),
        [&](const cv::Range& range) {
          thread_local std::vector<float> expanded, depthwise_rows, zeros;
          expanded.resize(expanded_stride * channels);
          depthwise_rows.resize(depthwise_stride * channels);
          zeros.assign(static_cast<size_t>(cols) + 2 * kLanes, 0.0f);
          InPlaceScratch scratch(k);
          std::vector<const float*> row_at(static_cast<size_t>(k));
          for (int s = range.start; s < range.end; ++s) {
            const int y0 = s * stripe, count = std::min(stripe, rows - y0);
            // Expanded row i of a channel is image row y0 - p + i.
            int first_new = y0 - p;
            if (s > range.start) {
              for (int c = 0; c < channels; ++c) {
                float* at = expanded.data() + c * expanded_stride;
                std::copy(at + depthwise_stride, at + depthwise_stride + 2 * p * cols, at);
              }
              first_new += 2 * p;
            }
            const int from = std::max(first_new, 0), to = std::min(y0 + count + p, rows);
            if (to > from) {
              expand.pointwiseRange(src + static_cast<size_t>(from) * cols, plane,
                                    expanded.data() + static_cast<size_t>(from - (y0 - p)) * cols, expanded_stride,
                                    (to - from) * cols);
            }
            for (int c = 0; c < channels; ++c) {
              const float* channel = expanded.data() + c * expanded_stride;
              for (int y = y0; y < y0 + count; ++y) {
                for (int ky = 0; ky < k; ++ky) {
                  const int row = y + ky - p;
                  row_at[static_cast<size_t>(ky)] = row >= 0 && row < rows
                                                        ? channel + static_cast<size_t>(row - (y0 - p)) * cols
                                                        : zeros.data() + kLanes;
                }
                depthwise.depthwiseRowInPlace(
                    row_at.data(), cols, c,
                    depthwise_rows.data() + c * depthwise_stride + static_cast<size_t>(y - y0) * cols, scratch);
              }
            }
            pointwiseRange(depthwise_rows.data(), depthwise_stride, dst + static_cast<size_t>(y0) * cols, plane,
                           count * cols);
          }
        },
        cv::getNumThreads());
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
  const Kernels& kernels_;
  std::vector<float> own_weights_;  // K x (C or 1) x k x k, as read
  std::vector<float> own_bias_;
  std::vector<float> weights_;  // the same with the batch normalisation folded in
  std::vector<float> bias_;
  float slope_ = 0;
  bool has_activation_ = false;
  bool computed_ = true;
  bool keep_input_ = false;
  cv::Mat kept_input_;  // the input of the last forward pass, with keep_input_
  // computeBlock's roles; the project layer holds the other two.
  enum class BlockRole { kNone, kExpand, kDepthwise, kProject };
  BlockRole block_role_ = BlockRole::kNone;
  cv::Ptr<OwnConvolution> block_expand_, block_depthwise_;
  cv::Mat block_input_;  // expand's input of the forward pass under way
};

// The kernels of the network being read (set under the registration lock:
// LayerFactory takes a plain function).
const Kernels* kernels_of_the_network_read = nullptr;

cv::Ptr<cv::dnn::Layer> createConvolution(cv::dnn::LayerParams& params) {
  ConvolutionShape shape;
  if (ownShape(params, shape)) return cv::makePtr<OwnConvolution>(params, shape, *kernels_of_the_network_read);
  return cv::dnn::ConvolutionLayer::create(params);
}

}  // namespace

bool leaveUncomputed(cv::dnn::Net& net, const std::string& name) {
  const cv::Ptr<OwnConvolution> own = net.getLayer(name).dynamicCast<OwnConvolution>();
  if (own.empty()) return false;
  own->leaveUncomputed();
  return true;
}

bool keepInput(cv::dnn::Net& net, const std::string& name) {
  const cv::Ptr<OwnConvolution> own = net.getLayer(name).dynamicCast<OwnConvolution>();
  if (own.empty()) return false;
  own->keepInput();
  return true;
}

cv::Mat keptInput(cv::dnn::Net& net, const std::string& name) {
  const cv::Ptr<OwnConvolution> own = net.getLayer(name).dynamicCast<OwnConvolution>();
  return own.empty() ? cv::Mat() : own->keptInput();
}

bool kernelIsaAvailable(KernelIsa isa) {
  switch (isa) {
    case KernelIsa::kAvx512:
      return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("fma");
    case KernelIsa::kAvx2:
      return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
    case KernelIsa::kBest:
    case KernelIsa::kBaseline:
      return true;
  }
  return false;
}

int fuseBlocks(cv::dnn::Net& net, const std::vector<std::string>& outputs) {
  // The layers that read each layer's output, by id (OpenCV's ids follow the
  // order the layers run in).
  const std::vector<std::string> names = net.getLayerNames();
  std::map<int, std::vector<int>> readers;
  std::map<int, std::string> type_of;
  for (const std::string& name : names) {
    const int id = net.getLayerId(name);
    type_of[id] = net.getLayer(id)->type;
    for (const cv::Ptr<cv::dnn::Layer>& input : net.getLayerInputs(id))
      readers[net.getLayerId(input->name)].push_back(id);
  }
  std::set<int> asked;
  for (const std::string& name : outputs) asked.insert(net.getLayerId(name));
  // A convolution's output as the next layers see it: after the batch
  // normalisation and activation that it folds in.
  auto outputOf = [&](int id) {
    while (readers[id].size() == 1 && (type_of[readers[id][0]] == "BatchNorm" || type_of[readers[id][0]] == "ReLU")) {
      id = readers[id][0];
    }
    return id;
  };
  auto own = [&](int id) { return net.getLayer(id).dynamicCast<OwnConvolution>(); };
  auto onlyReader = [&](int id) {
    const int out = outputOf(id);
    return readers[out].size() == 1 && asked.count(out) == 0 ? readers[out][0] : -1;
  };
  int fused = 0;
  for (const std::string& name : names) {
    const int expand_id = net.getLayerId(name);
    const cv::Ptr<OwnConvolution> expand = own(expand_id);
    if (expand.empty() || expand->shape().depthwise || expand->shape().dense) continue;
    const int depthwise_id = onlyReader(expand_id);
    const cv::Ptr<OwnConvolution> depthwise = depthwise_id < 0 ? nullptr : own(depthwise_id);
    if (depthwise.empty() || !depthwise->shape().depthwise || depthwise->shape().stride != 1) continue;
    const int project_id = onlyReader(depthwise_id);
    const cv::Ptr<OwnConvolution> project = project_id < 0 ? nullptr : own(project_id);
    if (project.empty() || project->shape().depthwise || project->shape().dense) continue;
    // The block's input must outlive the project layer: another reader after
    // it keeps OpenCV from reusing its memory before then.
    const std::vector<cv::Ptr<cv::dnn::Layer>> inputs = net.getLayerInputs(expand_id);
    if (inputs.size() != 1) continue;
    const std::vector<int>& input_readers = readers[net.getLayerId(inputs[0]->name)];
    if (std::none_of(input_readers.begin(), input_readers.end(), [&](int id) { return id > project_id; })) continue;
    project->computeBlock(expand, depthwise);
    ++fused;
  }
  return fused;
}

cv::dnn::Net readDarknetWithOwnConvolutions(const std::vector<uchar>& cfg, const std::vector<uchar>& weights,
                                            KernelIsa isa) {
  const Kernels& kernels = kernelsFor(isa);
  static std::mutex registration;
  const std::lock_guard<std::mutex> lock(registration);
  kernels_of_the_network_read = &kernels;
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
