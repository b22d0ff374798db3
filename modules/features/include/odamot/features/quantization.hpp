#pragma once

// The int16 form of a feature map, as it travels in features_t (the
// lcmtypes/feature_level_t.lcm fields mirror QuantizedLevel one to one; the
// conversion lives in modules/transport). Each channel of a level has its own
// scale, max |value| / 32767, so a value is restored within scale / 2.
// Pooling interpolates cells with weights that sum to 1, so a pooled
// descriptor value is also within max(channel_scale) / 2 of the in-memory one.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "odamot/features/feature_map.hpp"

namespace odamot::features {

struct QuantizedLevel {
  float scale = 1;
  float cell_size = 8;
  int rows = 0;
  int cols = 0;
  int channels = 0;
  // Value units per quantum, one per channel.
  std::vector<float> channel_scale;
  // rows * cols * channels values, the layout of FeatureLevel::data.
  std::vector<int16_t> data;
};

struct QuantizedMap {
  std::string kind;
  uint64_t params_hash = 0;
  int image_width = 0;
  int image_height = 0;
  std::vector<QuantizedLevel> levels;
};

// Throws std::invalid_argument for a non-finite value or a level whose data
// size does not match its grid.
QuantizedLevel quantize(const FeatureLevel& level);
QuantizedMap quantize(const FeatureMap& map);

// Throws std::invalid_argument, naming the level and field, for a level whose
// sizes disagree or whose scales are negative or not finite (a corrupt message).
FeatureLevel dequantize(const QuantizedLevel& level);
FeatureMap dequantize(const QuantizedMap& map);

// The largest error quantisation can make in one value of the level.
float maxQuantizationError(const QuantizedLevel& level);

// Bytes of the levels in an encoded features_t (LCM's encoding of
// feature_level_t: 5 scalars, the scales, the count and the int16 data).
size_t encodedLevelsBytes(const QuantizedMap& map);

}  // namespace odamot::features
