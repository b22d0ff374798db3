#include "odamot/features/quantization.hpp"

#include <algorithm>
#include <cmath>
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
  const float* scale = q.channel_scale.data();
  for (size_t cell = 0; cell < cells; ++cell) {
    const float* v = values + cell * channels;
    int16_t* out = quanta + cell * channels;
    for (size_t k = 0; k < channels; ++k) {
      // std::round(x) (half away from zero), written so that it vectorises:
      // the channel's largest value maps to about 32767 (clamped against a
      // denormal scale), so the truncation to int is exact and so is x - t.
      const float x = std::clamp(scale[k] > 0 ? v[k] / scale[k] : 0.0f, -kMaxQuantum - 1, kMaxQuantum + 1);
      const int t = static_cast<int>(x);
      const float rest = x - static_cast<float>(t);
      const int rounded = t + (rest >= 0.5f) - (rest <= -0.5f);
      out[k] = static_cast<int16_t>(std::clamp(rounded, -32767, 32767));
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
