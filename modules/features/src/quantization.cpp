#include "odamot/features/quantization.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace odamot::features {
namespace {

constexpr float kMaxQuantum = 32767.0f;

size_t gridValues(int rows, int cols, int channels) {
  return static_cast<size_t>(rows) * static_cast<size_t>(cols) * static_cast<size_t>(channels);
}

std::string levelName(size_t index) { return "level " + std::to_string(index); }

QuantizedLevel quantizeLevel(const FeatureLevel& level, const std::string& name) {
  if (level.rows < 0 || level.cols < 0 || level.channels < 0 ||
      level.data.size() != gridValues(level.rows, level.cols, level.channels)) {
    throw std::invalid_argument("quantize: " + name + ": data holds " + std::to_string(level.data.size()) +
                                " values, the grid " + std::to_string(level.rows) + "x" + std::to_string(level.cols) +
                                "x" + std::to_string(level.channels) + " needs " +
                                std::to_string(gridValues(level.rows, level.cols, level.channels)));
  }
  QuantizedLevel q;
  q.scale = level.scale;
  q.cell_size = level.cell_size;
  q.rows = level.rows;
  q.cols = level.cols;
  q.channels = level.channels;
  const size_t channels = static_cast<size_t>(level.channels);
  const size_t cells = channels == 0 ? 0 : level.data.size() / channels;
  const float* values = level.data.data();
  // Cell by cell, channel by channel (no index modulo): loops the compiler
  // vectorises. v - v is 0 unless v is NaN or infinite, which turns its
  // channel's `nonfinite` into NaN; the value is located after.
  std::vector<float> max_abs(channels, 0.0f), nonfinite(channels, 0.0f);
  for (size_t cell = 0; cell < cells; ++cell) {
    const float* v = values + cell * channels;
    for (size_t k = 0; k < channels; ++k) {
      const float a = std::fabs(v[k]);
      nonfinite[k] += v[k] - v[k];
      max_abs[k] = a > max_abs[k] ? a : max_abs[k];
    }
  }
  if (std::any_of(nonfinite.begin(), nonfinite.end(), [](float x) { return std::isnan(x); })) {
    const auto bad = std::find_if(level.data.begin(), level.data.end(), [](float v) { return !std::isfinite(v); });
    throw std::invalid_argument("quantize: " + name + ": value " + std::to_string(bad - level.data.begin()) +
                                " is not finite");
  }
  q.channel_scale.resize(channels);
  for (size_t k = 0; k < channels; ++k) q.channel_scale[k] = max_abs[k] / kMaxQuantum;
  q.data.resize(level.data.size());
  int16_t* quanta = q.data.data();
  // With a normal scale, |v / scale| is within rounding of 32767 at most,
  // so the quotient converts to int as it is and its integer clamp is all
  // the clamping needed: a loop without float comparisons, which vectorises
  // (compilers do not turn a float comparison that could trap into a
  // vector select). A channel of zeros has its quotient (by 1) multiplied
  // by 0; one with a subnormal scale (a largest magnitude below about
  // 4e-34) is quantised again after, with the clamp before the conversion.
  std::vector<float> divisor(channels, 1.0f), kept(channels, 0.0f);
  std::vector<size_t> subnormal;
  for (size_t k = 0; k < channels; ++k) {
    const float s = q.channel_scale[k];
    if (s >= std::numeric_limits<float>::min()) {
      divisor[k] = s;
      kept[k] = 1.0f;
    } else if (s > 0) {
      subnormal.push_back(k);
    }
  }
  const float* by = divisor.data();
  const float* keep = kept.data();
  for (size_t cell = 0; cell < cells; ++cell) {
    const float* v = values + cell * channels;
    int16_t* out = quanta + cell * channels;
    for (size_t k = 0; k < channels; ++k) {
      // std::round(x) (half away from zero): the truncation t is exact, and
      // so are rest = x - t in (-1, 1) and 2 * rest, whose truncation is 1
      // from rest >= 0.5 and -1 from rest <= -0.5.
      const float x = (v[k] / by[k]) * keep[k];
      const int t = static_cast<int>(x);
      const float rest = x - static_cast<float>(t);
      const int rounded = t + static_cast<int>(rest + rest);
      out[k] = static_cast<int16_t>(std::min(std::max(rounded, -32767), 32767));
    }
  }
  for (const size_t k : subnormal) {
    for (size_t cell = 0; cell < cells; ++cell) {
      const float x = std::clamp(values[cell * channels + k] / q.channel_scale[k], -kMaxQuantum, kMaxQuantum);
      quanta[cell * channels + k] = static_cast<int16_t>(std::round(x));
    }
  }
  return q;
}

FeatureLevel dequantizeLevel(const QuantizedLevel& q, const std::string& name) {
  if (q.rows < 0 || q.cols < 0 || q.channels < 0) {
    throw std::invalid_argument("dequantize: " + name + ": negative grid size " + std::to_string(q.rows) + "x" +
                                std::to_string(q.cols) + "x" + std::to_string(q.channels));
  }
  if (q.channel_scale.size() != static_cast<size_t>(q.channels)) {
    throw std::invalid_argument("dequantize: " + name + ": channel_scale has " +
                                std::to_string(q.channel_scale.size()) + " entries for " + std::to_string(q.channels) +
                                " channels");
  }
  if (q.data.size() != gridValues(q.rows, q.cols, q.channels)) {
    throw std::invalid_argument("dequantize: " + name + ": data holds " + std::to_string(q.data.size()) +
                                " values, the grid needs " + std::to_string(gridValues(q.rows, q.cols, q.channels)));
  }
  for (int k = 0; k < q.channels; ++k) {
    if (!std::isfinite(q.channel_scale[k]) || q.channel_scale[k] < 0) {
      throw std::invalid_argument("dequantize: " + name + ": channel_scale[" + std::to_string(k) +
                                  "] is negative or not finite");
    }
  }
  if (!std::isfinite(q.scale) || q.scale <= 0 || !std::isfinite(q.cell_size) || q.cell_size <= 0) {
    throw std::invalid_argument("dequantize: " + name + ": scale and cell_size must be positive and finite");
  }
  FeatureLevel level;
  level.scale = q.scale;
  level.cell_size = q.cell_size;
  level.rows = q.rows;
  level.cols = q.cols;
  level.channels = q.channels;
  level.data.resize(q.data.size());
  const size_t channels = static_cast<size_t>(q.channels);
  const size_t cells = channels == 0 ? 0 : q.data.size() / channels;
  const float* scale = q.channel_scale.data();
  for (size_t cell = 0; cell < cells; ++cell) {
    const int16_t* in = q.data.data() + cell * channels;
    float* out = level.data.data() + cell * channels;
    for (size_t k = 0; k < channels; ++k) out[k] = in[k] * scale[k];
  }
  return level;
}

}  // namespace

QuantizedLevel quantize(const FeatureLevel& level) { return quantizeLevel(level, "level"); }

QuantizedMap quantize(const FeatureMap& map) {
  QuantizedMap q;
  q.kind = map.kind;
  q.params_hash = map.params_hash;
  q.image_width = map.image_width;
  q.image_height = map.image_height;
  q.levels.reserve(map.levels.size());
  for (size_t l = 0; l < map.levels.size(); ++l) q.levels.push_back(quantizeLevel(map.levels[l], levelName(l)));
  return q;
}

FeatureLevel dequantize(const QuantizedLevel& level) { return dequantizeLevel(level, "level"); }

FeatureMap dequantize(const QuantizedMap& q) {
  FeatureMap map;
  map.kind = q.kind;
  map.params_hash = q.params_hash;
  map.image_width = q.image_width;
  map.image_height = q.image_height;
  map.levels.reserve(q.levels.size());
  for (size_t l = 0; l < q.levels.size(); ++l) map.levels.push_back(dequantizeLevel(q.levels[l], levelName(l)));
  return map;
}

float maxQuantizationError(const QuantizedLevel& level) {
  float worst = 0;
  for (const float s : level.channel_scale) worst = std::max(worst, s / 2);
  return worst;
}

size_t encodedLevelsBytes(const QuantizedMap& map) {
  size_t bytes = 0;
  for (const QuantizedLevel& level : map.levels) {
    bytes += 5 * 4 + level.channel_scale.size() * 4 + 4 + level.data.size() * 2;
  }
  return bytes;
}

}  // namespace odamot::features
