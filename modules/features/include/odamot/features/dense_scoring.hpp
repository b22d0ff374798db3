#pragma once

// Sliding-window scoring of linear templates over an fhog map: the
// correlation of each filter with every placement on a level, as in DPM and
// HOG detectors. It serves the dense-window proposals (modules/proposals) and
// the sliding-window detector (modules/detector). A placement's descriptor is
// exactly what FhogExtractor::pool() returns for the box
// placementBox(), so dense scores equal pooled-window scores.

#include <vector>

#include <opencv2/core.hpp>

#include "odamot/common/box.hpp"
#include "odamot/features/extractor.hpp"
#include "odamot/features/feature_map.hpp"

namespace odamot::features {

// A linear template over rows x cols cells: weights in the layout of pool()
// (row-major cells, channels interleaved), score = weights . x + bias.
struct GridFilter {
  TemplateGeometry geometry;
  std::vector<float> weights;
  float bias = 0;
};

// The scores of one filter on one level. scores(i, j) is the placement whose
// top-left cell is (i - pad_rows, j - pad_cols); placements may hang outside
// the grid by up to the padding, over truncation cells.
struct DenseScores {
  cv::Mat scores;  // CV_32F
  int pad_rows = 0;
  int pad_cols = 0;
  float cell_size = 8;  // of the level, image pixels
  TemplateGeometry geometry;

  // The image box of placement (i, j).
  Box placementBox(int i, int j) const;
};

// Scores of every filter at every placement of `level`, through one matrix
// product for all filters (cells x channels times channels x filter cells),
// then shifted sums. `pad_rows` / `pad_cols` cells of truncation padding are
// added on each side. A filter larger than the padded level gets an empty
// score matrix. Throws std::invalid_argument for a level that is not fhog
// (32 channels) or a weight count that does not match the geometry.
std::vector<DenseScores> scoreDense(const FeatureLevel& level, const std::vector<GridFilter>& filters, int pad_rows,
                                    int pad_cols);
// One filter.
DenseScores scoreDense(const FeatureLevel& level, const GridFilter& filter, int pad_rows, int pad_cols);

}  // namespace odamot::features
