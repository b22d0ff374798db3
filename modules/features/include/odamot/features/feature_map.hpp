#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace odamot::features {

// One level of a dense feature map: a rows x cols grid of cells with
// `channels` values each, row-major and channel-interleaved:
//   value(r, c, k) = data[(r * cols + c) * channels + k]
struct FeatureLevel {
  float scale = 1;      // resize factor from the image to this level
  float cell_size = 8;  // image pixels per cell side at this level (cell pixels / scale)
  int rows = 0;
  int cols = 0;
  int channels = 0;
  std::vector<float> data;

  float at(int r, int c, int k) const { return data[(static_cast<size_t>(r) * cols + c) * channels + k]; }
};

// The dense, per-frame part of the features: computed once per frame by the
// features process, sent in features_t, and pooled into window descriptors by
// every consumer (paper §3.1: features are computed once per box and shared by
// the category model and all target models).
struct FeatureMap {
  std::string kind;          // "fhog" or "minifv"
  uint64_t params_hash = 0;  // fingerprint of the extractor's parameters
  int image_width = 0;
  int image_height = 0;
  std::vector<FeatureLevel> levels;  // finest first
};

}  // namespace odamot::features
