#include "odamot/features/minifv.hpp"

#include "odamot/common/fingerprint.hpp"
#include "odamot/common/integer_math.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

namespace odamot::features {
namespace {

constexpr int kGrid = 4;

// The first cell of an axis whose centre (i + 0.5) * step is at or after
// `position`, within [0, count]: cells [from(lo), from(hi)) have centres in [lo, hi).
int firstCellFrom(double position, int step, int count) {
  const double cell = std::ceil(position / step - 0.5);
  return static_cast<int>(std::clamp(cell, 0.0, static_cast<double>(count)));
}

}  // namespace

MiniFvParams MiniFvParams::fromConfig(const ConfigSection& section) {
  MiniFvParams p;
  section.readRequired("model", p.model);
  p.model = section.resolvePath(p.model);
  section.read("step", p.step, Range<int>{1, 64});
  section.finish();
  return p;
}

MiniFvExtractor::MiniFvExtractor(const MiniFvParams& params)
    : MiniFvExtractor(MiniFvModel::load(params.model), params.step) {}

MiniFvExtractor::MiniFvExtractor(MiniFvModel model, int step) : model_(std::move(model)), step_(step) {
  if (step_ < 1) throw std::invalid_argument("MiniFvExtractor: step must be >= 1, got " + std::to_string(step_));
  const int k = model_.components(), d = model_.inputDimension();
  if (k < 1 || d != model_.descriptor.dimension() || model_.mean.size() != d || model_.gaussian_mean.size() != k ||
      model_.gaussian_variance.size() != k || (model_.gaussian_variance.array() <= 0).any()) {
    throw std::invalid_argument("MiniFvExtractor: inconsistent model (components " + std::to_string(k) +
                                ", input dimension " + std::to_string(d) + ", descriptor dimension " +
                                std::to_string(model_.descriptor.dimension()) + ")");
  }
  const Eigen::VectorXf inverse_sigma = model_.gaussian_variance.cwiseSqrt().cwiseInverse();
  whitening_ = model_.projection.transpose() * inverse_sigma.asDiagonal();
  offset_ = -((model_.projection * model_.mean + model_.gaussian_mean).cwiseProduct(inverse_sigma)).transpose();

  Fingerprint f;
  f.add(step_);
  f.add(model_.descriptor.bin_size);
  f.add(model_.descriptor.colour);
  f.add(model_.descriptor.min_gradient);
  f.add(k);
  f.add(d);
  const Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> rows = model_.projection;
  f.add(rows.data(), sizeof(float) * rows.size());
  f.add(model_.mean.data(), sizeof(float) * d);
  f.add(model_.gaussian_mean.data(), sizeof(float) * k);
  f.add(model_.gaussian_variance.data(), sizeof(float) * k);
  hash_ = f.value();
}

int MiniFvExtractor::dimension(const TemplateGeometry&) const { return kRegions * 2 * model_.components(); }

FeatureMap MiniFvExtractor::computeMap(const cv::Mat& image) const {
  const DenseDescriptors descriptors = computeDenseDescriptors(image, step_, model_.descriptor);
  const int k = model_.components();
  DescriptorRows z(descriptors.values.rows(), k);
  z.noalias() = descriptors.values * whitening_;
  z.rowwise() += offset_;

  FeatureMap map;
  map.kind = kind();
  map.params_hash = hash_;
  map.image_width = image.cols;
  map.image_height = image.rows;
  FeatureLevel level;
  level.scale = 1;
  level.cell_size = static_cast<float>(step_);
  level.rows = descriptors.rows;
  level.cols = descriptors.cols;
  level.channels = 2 * k;
  level.data.resize(static_cast<size_t>(level.rows) * level.cols * level.channels);
  for (Eigen::Index i = 0; i < z.rows(); ++i) {
    float* cell = &level.data[static_cast<size_t>(i) * level.channels];
    for (int j = 0; j < k; ++j) {
      const float v = z(i, j);
      cell[j] = v;
      cell[k + j] = v * v - 1;
    }
  }
  map.levels.push_back(std::move(level));
  return map;
}

MiniFvIntegral MiniFvExtractor::integrate(const FeatureMap& map) const {
  if (map.kind != kind() || map.params_hash != hash_) {
    throw std::invalid_argument("MiniFvExtractor: the map is of kind '" + map.kind + "' with params hash " +
                                hashText(map.params_hash) + ", expected 'minifv' with " + hashText(hash_) +
                                " (computed with another model or step?)");
  }
  if (map.levels.size() != 1) {
    throw std::invalid_argument("MiniFvExtractor: a minifv map has one level, got " +
                                std::to_string(map.levels.size()));
  }
  const FeatureLevel& level = map.levels[0];
  const int expected_rows = ceilDiv(map.image_height, step_), expected_cols = ceilDiv(map.image_width, step_);
  if (level.channels != 2 * model_.components() || level.rows != expected_rows || level.cols != expected_cols ||
      level.data.size() != static_cast<size_t>(level.rows) * level.cols * level.channels) {
    throw std::invalid_argument("MiniFvExtractor: map level of " + std::to_string(level.rows) + "x" +
                                std::to_string(level.cols) + "x" + std::to_string(level.channels) + " with " +
                                std::to_string(level.data.size()) + " values, expected " +
                                std::to_string(expected_rows) + "x" + std::to_string(expected_cols) + "x" +
                                std::to_string(2 * model_.components()) + " for a " + std::to_string(map.image_width) +
                                "x" + std::to_string(map.image_height) + " image");
  }
  MiniFvIntegral integral;
  integral.rows = level.rows;
  integral.cols = level.cols;
  integral.channels = level.channels;
  integral.step = step_;
  const size_t ch = static_cast<size_t>(level.channels);
  const size_t stride = (static_cast<size_t>(level.cols) + 1) * ch;
  integral.sums.assign((static_cast<size_t>(level.rows) + 1) * stride, 0.0);
  std::vector<double> row_sum(ch);
  for (int r = 0; r < level.rows; ++r) {
    std::fill(row_sum.begin(), row_sum.end(), 0.0);
    const double* above = &integral.sums[static_cast<size_t>(r) * stride];
    double* out = &integral.sums[static_cast<size_t>(r + 1) * stride];
    for (int c = 0; c < level.cols; ++c) {
      const float* cell = &level.data[(static_cast<size_t>(r) * level.cols + c) * ch];
      const size_t at = (static_cast<size_t>(c) + 1) * ch;
      for (size_t j = 0; j < ch; ++j) {
        row_sum[j] += cell[j];
        out[at + j] = above[at + j] + row_sum[j];
      }
    }
  }
  return integral;
}

DescriptorMatrix MiniFvExtractor::pool(const FeatureMap& map, const std::vector<Box>& boxes,
                                       const TemplateGeometry&) const {
  return pool(integrate(map), boxes);
}

DescriptorMatrix MiniFvExtractor::pool(const MiniFvIntegral& integral, const std::vector<Box>& boxes) const {
  const int k = model_.components();
  const size_t ch = static_cast<size_t>(2 * k);
  if (integral.channels != 2 * k || integral.step != step_) {
    throw std::invalid_argument("MiniFvExtractor::pool: the integral has " + std::to_string(integral.channels) +
                                " channels at step " + std::to_string(integral.step) + ", expected " +
                                std::to_string(2 * k) + " at step " + std::to_string(step_));
  }
  const size_t stride = (static_cast<size_t>(integral.cols) + 1) * ch;
  const double inverse_sqrt2 = 1 / std::sqrt(2.0);
  const size_t half = static_cast<size_t>(k);
  DescriptorMatrix out = DescriptorMatrix::Zero(static_cast<Eigen::Index>(boxes.size()), dimension());
  for (size_t b = 0; b < boxes.size(); ++b) {
    const Box& box = boxes[b];
    if (!std::isfinite(box.x) || !std::isfinite(box.y) || !std::isfinite(box.w) || !std::isfinite(box.h)) {
      throw std::invalid_argument("MiniFvExtractor::pool: box " + std::to_string(b) + " has a non-finite coordinate");
    }
    if (!(box.w > 0 && box.h > 0)) continue;
    // Grid lines of the 4x4 regions, in cells; region (i, j) is
    // rows [ys[i], ys[i+1]) x cols [xs[j], xs[j+1]); the 1x1 region is all of them.
    int xs[kGrid + 1], ys[kGrid + 1];
    for (int g = 0; g <= kGrid; ++g) {
      xs[g] = firstCellFrom(box.x + box.w * g / kGrid, step_, integral.cols);
      ys[g] = firstCellFrom(box.y + box.h * g / kGrid, step_, integral.rows);
    }
    float* row = out.row(static_cast<Eigen::Index>(b)).data();
    auto addRegion = [&](int region_index, int r0, int r1, int c0, int c1) {
      const double n = static_cast<double>(r1 - r0) * (c1 - c0);
      if (n <= 0) return;
      const double* top = &integral.sums[static_cast<size_t>(r0) * stride];
      const double* bottom = &integral.sums[static_cast<size_t>(r1) * stride];
      const double* tl = top + static_cast<size_t>(c0) * ch;
      const double* tr = top + static_cast<size_t>(c1) * ch;
      const double* bl = bottom + static_cast<size_t>(c0) * ch;
      const double* br = bottom + static_cast<size_t>(c1) * ch;
      float* fv = row + static_cast<size_t>(region_index) * ch;
      // Mean gradient: sum z / N; variance gradient: sum (z^2 - 1) / (N sqrt 2).
      const double mean_factor = 1 / n, variance_factor = inverse_sqrt2 / n;
      for (size_t j = 0; j < half; ++j) fv[j] = static_cast<float>((br[j] - bl[j] - tr[j] + tl[j]) * mean_factor);
      for (size_t j = half; j < ch; ++j) {
        fv[j] = static_cast<float>((br[j] - bl[j] - tr[j] + tl[j]) * variance_factor);
      }
    };
    addRegion(0, ys[0], ys[kGrid], xs[0], xs[kGrid]);
    for (int i = 0; i < kGrid; ++i)
      for (int j = 0; j < kGrid; ++j) addRegion(1 + i * kGrid + j, ys[i], ys[i + 1], xs[j], xs[j + 1]);
    // Power then L2 normalisation (Perronnin et al. 2010).
    const int d = dimension();
    float squared_norm = 0;
    for (int j = 0; j < d; ++j) {
      const float magnitude = std::abs(row[j]);
      squared_norm += magnitude;  // (sqrt |x|)^2
      row[j] = std::copysign(std::sqrt(magnitude), row[j]);
    }
    if (squared_norm > 0) {
      const float inverse_norm = 1 / std::sqrt(squared_norm);
      for (int j = 0; j < d; ++j) row[j] *= inverse_norm;
    }
  }
  return out;
}

}  // namespace odamot::features
