#include <stdexcept>
#include <string>

#include <Eigen/Core>

#include "odamot/features/dense_scoring.hpp"
#include "odamot/features/fhog.hpp"

namespace odamot::features {

Box DenseScores::placementBox(int i, int j) const {
  return {static_cast<double>(j - pad_cols) * cell_size, static_cast<double>(i - pad_rows) * cell_size,
          static_cast<double>(geometry.cols) * cell_size, static_cast<double>(geometry.rows) * cell_size};
}

std::vector<DenseScores> scoreDense(const FeatureLevel& level, const std::vector<GridFilter>& filters, int pad_rows,
                                    int pad_cols) {
  if (level.channels != kFhogChannels ||
      level.data.size() != static_cast<size_t>(level.rows) * level.cols * kFhogChannels) {
    throw std::invalid_argument("scoreDense: expected an fhog level (" + std::to_string(kFhogChannels) +
                                " channels, data matching the grid), got " + std::to_string(level.channels) +
                                " channels");
  }
  if (pad_rows < 0 || pad_cols < 0) throw std::invalid_argument("scoreDense: padding must be >= 0");
  Eigen::Index filter_cells = 0;
  for (size_t f = 0; f < filters.size(); ++f) {
    const GridFilter& filter = filters[f];
    const size_t expected = static_cast<size_t>(filter.geometry.rows) * filter.geometry.cols * kFhogChannels;
    if (filter.geometry.rows <= 0 || filter.geometry.cols <= 0 || filter.weights.size() != expected) {
      throw std::invalid_argument("scoreDense: filter " + std::to_string(f) + " (" +
                                  std::to_string(filter.geometry.rows) + "x" + std::to_string(filter.geometry.cols) +
                                  " cells) has " + std::to_string(filter.weights.size()) + " weights, expected " +
                                  std::to_string(expected));
    }
    filter_cells += filter.geometry.rows * filter.geometry.cols;
  }

  // The padded level, one cell per row.
  const int rows = level.rows + 2 * pad_rows;
  const int cols = level.cols + 2 * pad_cols;
  using CellMatrix = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  CellMatrix cells(static_cast<Eigen::Index>(rows) * cols, kFhogChannels);
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      readFhogCell(level, r - pad_rows, c - pad_cols, cells.row(static_cast<Eigen::Index>(r) * cols + c).data());
    }
  }
  // Every filter cell's weights as a column: responses(cell, filter cell) is
  // the dot product of one level cell with one filter cell.
  Eigen::MatrixXf weights(kFhogChannels, filter_cells);
  Eigen::Index column = 0;
  for (const GridFilter& filter : filters) {
    const Eigen::Index n = filter.geometry.rows * filter.geometry.cols;
    weights.middleCols(column, n) = Eigen::Map<const Eigen::MatrixXf>(filter.weights.data(), kFhogChannels, n);
    column += n;
  }
  const Eigen::MatrixXf responses = cells * weights;

  std::vector<DenseScores> out(filters.size());
  column = 0;
  for (size_t f = 0; f < filters.size(); ++f) {
    const GridFilter& filter = filters[f];
    DenseScores& dense = out[f];
    dense.pad_rows = pad_rows;
    dense.pad_cols = pad_cols;
    dense.cell_size = level.cell_size;
    dense.geometry = filter.geometry;
    const int out_rows = rows - filter.geometry.rows + 1;
    const int out_cols = cols - filter.geometry.cols + 1;
    if (out_rows > 0 && out_cols > 0) {
      dense.scores = cv::Mat(out_rows, out_cols, CV_32F, cv::Scalar(filter.bias));
      for (int fr = 0; fr < filter.geometry.rows; ++fr) {
        for (int fc = 0; fc < filter.geometry.cols; ++fc) {
          const float* response = responses.col(column + fr * filter.geometry.cols + fc).data();
          for (int i = 0; i < out_rows; ++i) {
            float* dst = dense.scores.ptr<float>(i);
            const float* src = response + static_cast<size_t>(i + fr) * cols + fc;
            for (int j = 0; j < out_cols; ++j) dst[j] += src[j];
          }
        }
      }
    }
    column += filter.geometry.rows * filter.geometry.cols;
  }
  return out;
}

DenseScores scoreDense(const FeatureLevel& level, const GridFilter& filter, int pad_rows, int pad_cols) {
  return scoreDense(level, std::vector<GridFilter>{filter}, pad_rows, pad_cols).front();
}

}  // namespace odamot::features
