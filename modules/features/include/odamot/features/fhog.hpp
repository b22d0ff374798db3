#pragma once

// Felzenszwalb HOG ("fhog"): the 32-channel cell features of the DPM detector
// (Felzenszwalb et al., PAMI 2010, §6), with the layout and normalisation of
// voc-release's features.cc and OpenCV's cv::dpm, so that their root filters
// score our maps unchanged. Channels of one cell:
//   0..17  contrast-sensitive orientations (bin o: angle o * 20 degrees)
//   18..26 contrast-insensitive orientations (bins o and o + 9 merged)
//   27..30 texture: the gradient energy of the cell under each of its 4 block
//          normalisations
//   31     truncation: 0 inside the image, 1 for cells outside it
// Cells outside a level's grid read as the truncation cell (all 0, channel 31
// at 1): this is the padding of DPM, applied virtually by pool() and
// scoreDense() instead of being stored.

#include <cstdint>
#include <string>
#include <vector>

#include "odamot/common/config.hpp"
#include "odamot/features/extractor.hpp"

namespace odamot::features {

constexpr int kFhogChannels = 32;
constexpr int kFhogTruncationChannel = 31;

struct FhogParams {
  // Pixels per cell side at a level's own resolution (DPM models use 8).
  int cell_size = 8;
  // Pyramid levels per octave (DPM's "interval": 10 for the VOC models, 5 for
  // INRIA person); each octave halves the resolution.
  int levels_per_octave = 10;
  // Adds one octave of levels with half-size cells (cell_size / 2 image
  // pixels at scale 1), as DPM does, so objects down to about half the
  // template size are found.
  bool upsampled_octave = true;
  // The coarsest level keeps at least this many cells along the shorter image side.
  int min_level_cells = 5;

  static FhogParams fromConfig(const ConfigSection& section);
};

// The 32-channel cells of one image at its own resolution (8-bit, 1 or 3
// channels; colour images take the gradient of the channel with the largest
// magnitude, as DPM does). Cell (r, c) covers pixels [c*cs, (c+1)*cs) x
// [r*cs, (r+1)*cs) of `image`, cs = `cell_pixels`; the grid has
// round(width / cs) x round(height / cs) cells. The returned level has
// scale 1 and cell_size cs; the pyramid rescales both.
FeatureLevel computeFhogLevel(const cv::Mat& image, int cell_pixels);

// The value of a cell read at (row, col), which may lie outside the grid
// (then it is the truncation cell). `out` receives kFhogChannels values.
void readFhogCell(const FeatureLevel& level, int row, int col, float* out);

class FhogExtractor : public FeatureExtractor {
 public:
  explicit FhogExtractor(FhogParams params = {});

  std::string kind() const override { return "fhog"; }
  uint64_t paramsHash() const override;
  // The pyramid, finest level first: the upsampled octave (if enabled), then
  // the image and its halvings, `levels_per_octave` levels per octave.
  FeatureMap computeMap(const cv::Mat& image) const override;
  int dimension(const TemplateGeometry& geometry) const override;
  // For each box: the level whose cell size best fits the box on the template
  // grid (nearest in log scale), then each template cell bilinearly
  // interpolated from the level's cells at the template cell's centre. Rows
  // are rows*cols*32 floats, row-major cells with channels interleaved: the
  // layout of DPM filter weights. Throws std::invalid_argument for an empty
  // geometry, a map of another kind or parameters, or an invalid box.
  DescriptorMatrix pool(const FeatureMap& map, const std::vector<Box>& boxes,
                        const TemplateGeometry& geometry) const override;

  // The pyramid level pool() uses for a box.
  static int bestLevel(const FeatureMap& map, const Box& box, const TemplateGeometry& geometry);

  const FhogParams& params() const { return params_; }

 private:
  void checkMap(const FeatureMap& map) const;

  FhogParams params_;
};

}  // namespace odamot::features
