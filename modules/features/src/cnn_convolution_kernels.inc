// The own convolution kernels, included once per instruction set by
// cnn_convolutions.cpp, each time in its own namespace and under its own
// `#pragma GCC target`, with that namespace's multiplyAdd(a, b, c): a * b + c
// rounded once, lane by lane. Every product is added by one fused
// multiply-add in the order given here, so each instruction set computes
// the same floats.

// Block outputs x Vectors * kLanes pixels, all in registers:
// dst[j * dst_stride + i] = bias[j] + sum over c of
// w[j * channels + c] * src[c * src_stride + i].
template <int Block, int Vectors>
__attribute__((always_inline)) inline void pointwiseKernel(const float* src, size_t src_stride, int channels,
                                                           const float* w, const float* bias, float slope, float* dst,
                                                           size_t dst_stride) {
  Vec acc[Block][Vectors];
  for (int j = 0; j < Block; ++j) {
    for (int v = 0; v < Vectors; ++v) acc[j][v] = Vec{} + bias[j];
  }
  for (int c = 0; c < channels; ++c) {
    const float* a = src + static_cast<size_t>(c) * src_stride;
    // The next tiles of this channel: one read stream per channel is more
    // than the hardware prefetcher follows.
    __builtin_prefetch(a + 2 * Vectors * kLanes);
    Vec in[Vectors];
    for (int v = 0; v < Vectors; ++v) in[v] = ODAMOT_VEC_AT(a + v * kLanes);
    for (int j = 0; j < Block; ++j) {
      const float wj = w[static_cast<size_t>(j) * channels + c];
      for (int v = 0; v < Vectors; ++v) acc[j][v] = multiplyAdd(in[v], Vec{} + wj, acc[j][v]);
    }
  }
  for (int j = 0; j < Block; ++j) {
    for (int v = 0; v < Vectors; ++v) {
      ODAMOT_VEC_STORE(dst + static_cast<size_t>(j) * dst_stride + v * kLanes, ODAMOT_VEC_LEAKY(acc[j][v], slope));
    }
  }
}

// 8 outputs x 32 pixels, and 4 outputs x 64 pixels (layers of 4 filters).
void pointwiseBlock(const float* src, size_t src_stride, int channels, const float* w, const float* bias, float slope,
                    float* dst, size_t dst_stride) {
  pointwiseKernel<kPointwiseBlock, kPointwiseTile / kLanes>(src, src_stride, channels, w, bias, slope, dst, dst_stride);
}

void pointwiseHalfBlock(const float* src, size_t src_stride, int channels, const float* w, const float* bias,
                        float slope, float* dst, size_t dst_stride) {
  pointwiseKernel<kPointwiseBlock / 2, 2 * kPointwiseTile / kLanes>(src, src_stride, channels, w, bias, slope, dst,
                                                                    dst_stride);
}

// The same sums for any block of outputs and pixels (the edges).
void pointwiseAny(const float* __restrict src, size_t src_stride, int channels, const float* __restrict w,
                  const float* bias, int outputs, int count, float* __restrict dst, size_t dst_stride) {
  for (int j = 0; j < outputs; ++j) {
    float* __restrict out = dst + static_cast<size_t>(j) * dst_stride;
    std::fill(out, out + count, bias[j]);
    for (int c = 0; c < channels; ++c) {
      const float wj = w[static_cast<size_t>(j) * channels + c];
      const float* a = src + static_cast<size_t>(c) * src_stride;
      for (int i = 0; i < count; ++i) out[i] = __builtin_fmaf(a[i], wj, out[i]);
    }
  }
}

// Outputs x in [0, count) of one row of a depthwise convolution: tap t
// reads tapAt(t)[x], acc = bias, then the taps in row-major order. Every tap
// can be read a whole vector past count - 1, rounded up to kLanes; only
// count values are stored. Four vectors at a time, so that four chains of
// additions overlap.
template <class TapAt>
__attribute__((always_inline)) inline void depthwiseRowKernel(TapAt tapAt, int tap_count, const float* w, float bias,
                                                              float slope, int count, float* out) {
  int x = 0;
  for (; x + 4 * kLanes <= count; x += 4 * kLanes) {
    Vec a0 = Vec{} + bias, a1 = a0, a2 = a0, a3 = a0;
    for (int t = 0; t < tap_count; ++t) {
      const float* at = tapAt(t) + x;
      const Vec weight = Vec{} + w[t];
      a0 = multiplyAdd(ODAMOT_VEC_AT(at), weight, a0);
      a1 = multiplyAdd(ODAMOT_VEC_AT(at + kLanes), weight, a1);
      a2 = multiplyAdd(ODAMOT_VEC_AT(at + 2 * kLanes), weight, a2);
      a3 = multiplyAdd(ODAMOT_VEC_AT(at + 3 * kLanes), weight, a3);
    }
    ODAMOT_VEC_STORE(out + x, ODAMOT_VEC_LEAKY(a0, slope));
    ODAMOT_VEC_STORE(out + x + kLanes, ODAMOT_VEC_LEAKY(a1, slope));
    ODAMOT_VEC_STORE(out + x + 2 * kLanes, ODAMOT_VEC_LEAKY(a2, slope));
    ODAMOT_VEC_STORE(out + x + 3 * kLanes, ODAMOT_VEC_LEAKY(a3, slope));
  }
  for (; x < count; x += kLanes) {
    Vec acc = Vec{} + bias;
    for (int t = 0; t < tap_count; ++t) acc = multiplyAdd(ODAMOT_VEC_AT(tapAt(t) + x), Vec{} + w[t], acc);
    acc = ODAMOT_VEC_LEAKY(acc, slope);
    if (x + kLanes <= count) {
      ODAMOT_VEC_STORE(out + x, acc);
    } else {
      for (int i = 0; i < count - x; ++i) out[x + i] = acc[i];
    }
  }
}

// Tap t at taps[t] (a plane read in place: each row's taps point anywhere).
void depthwiseRow(const float* const* taps, int tap_count, const float* w, float bias, float slope, int count,
                  float* out) {
  depthwiseRowKernel([taps](int t) { return taps[t]; }, tap_count, w, bias, slope, count, out);
}

// Tap t at row + offsets[t] (a padded copy: the same offsets for every row).
void depthwiseRowAtOffsets(const float* row, const size_t* offsets, int tap_count, const float* w, float bias,
                           float slope, int count, float* out) {
  depthwiseRowKernel([row, offsets](int t) { return row + offsets[t]; }, tap_count, w, bias, slope, count, out);
}

// Block outputs x Vectors * kLanes pixels of a convolution over all input
// channels, all in registers: dst[j * dst_stride + i] = bias[j] + sum over
// taps t (channel, then row, then column of the kernel) of
// w[j * tap_count + t] * taps[t][i].
template <int Block, int Vectors>
__attribute__((always_inline)) inline void denseKernel(const float* const* taps, int tap_count, const float* w,
                                                       const float* bias, float slope, float* dst, size_t dst_stride) {
  Vec acc[Block][Vectors];
  for (int j = 0; j < Block; ++j) {
    for (int v = 0; v < Vectors; ++v) acc[j][v] = Vec{} + bias[j];
  }
  for (int t = 0; t < tap_count; ++t) {
    Vec in[Vectors];
    for (int v = 0; v < Vectors; ++v) in[v] = ODAMOT_VEC_AT(taps[t] + v * kLanes);
    for (int j = 0; j < Block; ++j) {
      const Vec weight = Vec{} + w[static_cast<size_t>(j) * tap_count + t];
      for (int v = 0; v < Vectors; ++v) acc[j][v] = multiplyAdd(in[v], weight, acc[j][v]);
    }
  }
  for (int j = 0; j < Block; ++j) {
    for (int v = 0; v < Vectors; ++v) {
      ODAMOT_VEC_STORE(dst + static_cast<size_t>(j) * dst_stride + v * kLanes, ODAMOT_VEC_LEAKY(acc[j][v], slope));
    }
  }
}

// kDenseBlock outputs, and one output, x kDenseTile pixels.
void denseBlock(const float* const* taps, int tap_count, const float* w, const float* bias, float slope, float* dst,
                size_t dst_stride) {
  denseKernel<kDenseBlock, kDenseTile / kLanes>(taps, tap_count, w, bias, slope, dst, dst_stride);
}

void denseSingle(const float* const* taps, int tap_count, const float* w, const float* bias, float slope, float* dst,
                 size_t dst_stride) {
  denseKernel<1, kDenseTile / kLanes>(taps, tap_count, w, bias, slope, dst, dst_stride);
}
