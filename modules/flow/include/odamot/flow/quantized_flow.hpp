#pragma once

#include <cstdint>
#include <vector>

#include "odamot/flow/flow_field.hpp"

namespace odamot::flow {

// The content of an odamot flow_t message, without LCM: a block-averaged,
// int16-quantised flow field. Field for field the same as lcmtypes/flow_t.lcm.
struct QuantizedFlow {
  int image_width = 0;
  int image_height = 0;
  // Sample (r, c) is the mean flow over the image block
  // [c * step, (c + 1) * step) x [r * step, (r + 1) * step), cut at the image border.
  int step = 1;
  int rows = 0;  // ceil(image_height / step)
  int cols = 0;  // ceil(image_width / step)
  // Image pixels per quantum.
  float scale = 1.0f / 64;
  // rows * cols * 2 values, row-major, interleaved dx, dy, in quanta.
  std::vector<int16_t> data;
};

// Largest magnitude of a quantised component; larger flows are clamped.
constexpr int kMaxQuantum = 32767;

// Block-averages a full-resolution field (step 1) over step x step blocks and
// rounds to the nearest quantum. Per component, |dequantize(q) - block mean|
// <= scale / 2 unless clamped to kMaxQuantum * scale.
// Throws std::invalid_argument for a coarse input field, step < 1, a scale that
// is not positive and finite, or a non-finite flow value (named by its pixel).
QuantizedFlow quantize(const FlowField& flow, int step, float scale);

// The field on the message's grid (FlowField::step = message step), in pixels.
// Throws odamot::InputError naming the field when the message is inconsistent
// (sizes, step, scale, data length).
FlowField dequantize(const QuantizedFlow& message);

}  // namespace odamot::flow
