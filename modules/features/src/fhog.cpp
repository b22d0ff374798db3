#include "odamot/features/fhog.hpp"

#include "odamot/common/fingerprint.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <stdexcept>

#include <Eigen/Core>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

namespace odamot::features {
namespace {

constexpr int kOrientations = 18;
constexpr int kHalfOrientations = 9;
// voc-release's constants: block normalisation floor, clipping value, and the
// texture weight 1/sqrt(18).
constexpr float kNormEpsilon = 0.0001f;
constexpr float kClip = 0.2f;
constexpr float kTextureWeight = 0.2357f;

// Orientation bin of every integer gradient (dx, dy) in [-255, 255]^2: the
// direction among 18 (20 degrees apart) with the largest dot product, ties
// resolved as voc-release does (first maximum, the positive direction before
// the negative one). A table, so the per-pixel cost is one load.
class OrientationTable {
 public:
  static constexpr int kRange = 255;
  static constexpr int kSide = 2 * kRange + 1;

  OrientationTable() : bins_(static_cast<size_t>(kSide) * kSide) {
    const double uu[kHalfOrientations] = {1.0000, 0.9397, 0.7660, 0.5000, 0.1736, -0.1736, -0.5000, -0.7660, -0.9397};
    const double vv[kHalfOrientations] = {0.0000, 0.3420, 0.6428, 0.8660, 0.9848, 0.9848, 0.8660, 0.6428, 0.3420};
    for (int dy = -kRange; dy <= kRange; ++dy) {
      for (int dx = -kRange; dx <= kRange; ++dx) {
        double best_dot = 0;
        int best = 0;
        for (int o = 0; o < kHalfOrientations; ++o) {
          const double dot = uu[o] * dx + vv[o] * dy;
          if (dot > best_dot) {
            best_dot = dot;
            best = o;
          } else if (-dot > best_dot) {
            best_dot = -dot;
            best = o + kHalfOrientations;
          }
        }
        bins_[index(dx, dy)] = static_cast<uint8_t>(best);
      }
    }
  }
  static size_t index(int dx, int dy) { return static_cast<size_t>(dy + kRange) * kSide + (dx + kRange); }
  const uint8_t* data() const { return bins_.data(); }

 private:
  std::vector<uint8_t> bins_;
};

const OrientationTable& orientationTable() {
  static const OrientationTable table;
  return table;
}

// Per-pixel orientation bin and gradient magnitude of an 8-bit image; the
// one-pixel border has no gradient (as in voc-release, which skips it).
struct OrientedGradients {
  int width = 0;
  int height = 0;
  std::vector<uint8_t> bin;
  std::vector<float> magnitude;
};

OrientedGradients orientedGradients(const cv::Mat& image) {
  OrientedGradients g;
  g.width = image.cols;
  g.height = image.rows;
  g.bin.assign(static_cast<size_t>(g.width) * g.height, 0);
  g.magnitude.assign(g.bin.size(), 0.0f);
  // Planar channels, so that every loop below runs over contiguous pixels
  // and vectorises.
  std::vector<cv::Mat> planes;
  cv::split(image, planes);
  const uint8_t* table = orientationTable().data();
  const int inner = g.width - 2;
  std::vector<int> best_dx(g.width), best_dy(g.width), best_v(g.width);
  for (int y = 1; y + 1 < g.height; ++y) {
    // voc-release starts from the last channel (red in BGR) and takes another
    // channel only if its gradient is strictly stronger.
    for (int ch = static_cast<int>(planes.size()) - 1; ch >= 0; --ch) {
      const uint8_t* __restrict up = planes[ch].ptr<uint8_t>(y - 1) + 1;
      const uint8_t* __restrict row = planes[ch].ptr<uint8_t>(y) + 1;
      const uint8_t* __restrict down = planes[ch].ptr<uint8_t>(y + 1) + 1;
      int* __restrict bdx = best_dx.data() + 1;
      int* __restrict bdy = best_dy.data() + 1;
      int* __restrict bv = best_v.data() + 1;
      if (ch == static_cast<int>(planes.size()) - 1) {
        for (int x = 0; x < inner; ++x) {
          const int dx = static_cast<int>(row[x + 1]) - static_cast<int>(row[x - 1]);
          const int dy = static_cast<int>(down[x]) - static_cast<int>(up[x]);
          bdx[x] = dx;
          bdy[x] = dy;
          bv[x] = dx * dx + dy * dy;
        }
        continue;
      }
      for (int x = 0; x < inner; ++x) {
        const int dx = static_cast<int>(row[x + 1]) - static_cast<int>(row[x - 1]);
        const int dy = static_cast<int>(down[x]) - static_cast<int>(up[x]);
        const int v = dx * dx + dy * dy;
        // Branch-free select (all ones where this channel wins), so it vectorises.
        const int take = -static_cast<int>(v > bv[x]);
        bv[x] ^= (bv[x] ^ v) & take;
        bdx[x] ^= (bdx[x] ^ dx) & take;
        bdy[x] ^= (bdy[x] ^ dy) & take;
      }
    }
    uint8_t* __restrict bin = &g.bin[static_cast<size_t>(y) * g.width];
    const int* __restrict bdx = best_dx.data();
    const int* __restrict bdy = best_dy.data();
    for (int x = 1; x <= inner; ++x) bin[x] = table[OrientationTable::index(bdx[x], bdy[x])];
    Eigen::Map<Eigen::ArrayXf>(&g.magnitude[static_cast<size_t>(y) * g.width + 1], inner) =
        Eigen::Map<const Eigen::ArrayXi>(best_v.data() + 1, inner).cast<float>().sqrt();
  }
  return g;
}

// Where pixel coordinate p votes: cells i and i + 1 of a grid that has one
// extra cell before the first (index 0 here is cell -1), with weight
// `upper` for i + 1 (bilinear in space, as in voc-release).
struct Vote {
  int lower;
  float upper;
};

std::vector<Vote> votesAlong(int pixels, int cell_pixels) {
  std::vector<Vote> votes(pixels);
  for (int p = 0; p < pixels; ++p) {
    const double pos = (p + 0.5) / cell_pixels - 0.5;
    const double cell = std::floor(pos);
    votes[p] = {static_cast<int>(cell) + 1, static_cast<float>(pos - cell)};
  }
  return votes;
}

}  // namespace

FhogParams FhogParams::fromConfig(const ConfigSection& section) {
  FhogParams p;
  section.read("cell_size", p.cell_size, Range<int>{2, 64});
  section.read("levels_per_octave", p.levels_per_octave, Range<int>{1, 20});
  section.read("upsampled_octave", p.upsampled_octave);
  section.read("min_level_cells", p.min_level_cells, Range<int>{1, 100});
  section.finish();
  if (p.upsampled_octave && p.cell_size % 2 != 0) {
    throw ConfigError(section.where("cell_size") + ": must be even when upsampled_octave is on (got " +
                      std::to_string(p.cell_size) + ")");
  }
  return p;
}

namespace {

// Orientation histograms of a grid of hist_rows x hist_cols cells, with
// kOrientations bins each: every interior pixel votes its gradient magnitude
// into its bin of the four nearest cells (bilinear in space).
std::vector<float> orientationHistograms(const OrientedGradients& gradients, int cell_pixels, int hist_rows,
                                         int hist_cols) {
  std::vector<float> hist(static_cast<size_t>(hist_rows) * hist_cols * kOrientations, 0.0f);
  const int width = gradients.width;
  const std::vector<Vote> xvotes = votesAlong(width, cell_pixels);
  const std::vector<Vote> yvotes = votesAlong(gradients.height, cell_pixels);
  for (int y = 1; y + 1 < gradients.height; ++y) {
    const Vote vy = yvotes[y];
    if (vy.lower < 0 || vy.lower + 1 >= hist_rows) continue;
    float* top = &hist[static_cast<size_t>(vy.lower) * hist_cols * kOrientations];
    float* bottom = top + static_cast<size_t>(hist_cols) * kOrientations;
    const uint8_t* bins = &gradients.bin[static_cast<size_t>(y) * width];
    const float* magnitudes = &gradients.magnitude[static_cast<size_t>(y) * width];
    for (int x = 1; x + 1 < width; ++x) {
      const Vote vx = xvotes[x];
      if (vx.lower + 1 >= hist_cols) continue;
      const float m = magnitudes[x];
      const size_t left = static_cast<size_t>(vx.lower) * kOrientations + bins[x];
      const size_t right = left + kOrientations;
      const float m_top = m * (1.0f - vy.upper);
      const float m_bottom = m * vy.upper;
      top[left] += m_top * (1.0f - vx.upper);
      top[right] += m_top * vx.upper;
      bottom[left] += m_bottom * (1.0f - vx.upper);
      bottom[right] += m_bottom * vx.upper;
    }
  }
  return hist;
}

// 1 / norm of every 2x2 block of cells ((hist_rows - 1) x (hist_cols - 1)),
// from the cells' contrast-insensitive energy.
std::vector<float> inverseBlockNorms(const std::vector<float>& hist, int hist_rows, int hist_cols) {
  std::vector<float> energy(static_cast<size_t>(hist_rows) * hist_cols);
  for (size_t cell = 0; cell < energy.size(); ++cell) {
    const float* h = &hist[cell * kOrientations];
    float e = 0;
    for (int o = 0; o < kHalfOrientations; ++o) {
      const float s = h[o] + h[o + kHalfOrientations];
      e += s * s;
    }
    energy[cell] = e;
  }
  const int block_cols = hist_cols - 1;
  std::vector<float> inv_norm(static_cast<size_t>(hist_rows - 1) * block_cols);
  for (int r = 0; r + 1 < hist_rows; ++r) {
    for (int c = 0; c < block_cols; ++c) {
      const float* e = &energy[static_cast<size_t>(r) * hist_cols + c];
      inv_norm[static_cast<size_t>(r) * block_cols + c] =
          1.0f / std::sqrt(e[0] + e[1] + e[hist_cols] + e[hist_cols + 1] + kNormEpsilon);
    }
  }
  return inv_norm;
}

// The kFhogChannels features of one cell from its histogram `h` and the
// inverse norms `n` of its four blocks: clipped contrast-sensitive and
// -insensitive orientations summed over the blocks, and four texture
// (gradient energy) features.
void fhogCellFeatures(const float* h, const float n[4], float* out) {
  float texture[4] = {0, 0, 0, 0};
  for (int o = 0; o < kOrientations; ++o) {
    float sum = 0;
    for (int k = 0; k < 4; ++k) {
      const float v = std::min(h[o] * n[k], kClip);
      sum += v;
      texture[k] += v;
    }
    out[o] = 0.5f * sum;
  }
  for (int o = 0; o < kHalfOrientations; ++o) {
    const float merged = h[o] + h[o + kHalfOrientations];
    float sum = 0;
    for (int k = 0; k < 4; ++k) sum += std::min(merged * n[k], kClip);
    out[kOrientations + o] = 0.5f * sum;
  }
  for (int k = 0; k < 4; ++k) out[kOrientations + kHalfOrientations + k] = kTextureWeight * texture[k];
  out[kFhogTruncationChannel] = 0;
}

// The cells of computeFhogLevel from the image's gradients.
FeatureLevel fhogCells(const OrientedGradients& gradients, int cell_pixels) {
  FeatureLevel level;
  level.scale = 1;
  level.cell_size = static_cast<float>(cell_pixels);
  level.channels = kFhogChannels;
  level.cols = static_cast<int>(std::lround(static_cast<double>(gradients.width) / cell_pixels));
  level.rows = static_cast<int>(std::lround(static_cast<double>(gradients.height) / cell_pixels));
  if (level.rows <= 0 || level.cols <= 0) {
    level.rows = level.cols = 0;
    return level;
  }

  // Histograms of a grid with one extra ring of cells, so that every output
  // cell has the 3x3 neighbourhood its four block normalisations need.
  const int hist_cols = level.cols + 2;
  const int hist_rows = level.rows + 2;
  const std::vector<float> hist = orientationHistograms(gradients, cell_pixels, hist_rows, hist_cols);
  const std::vector<float> inv_norm = inverseBlockNorms(hist, hist_rows, hist_cols);
  const int block_cols = hist_cols - 1;
  level.data.assign(static_cast<size_t>(level.rows) * level.cols * kFhogChannels, 0.0f);
  for (int r = 0; r < level.rows; ++r) {
    for (int c = 0; c < level.cols; ++c) {
      // Output cell (r, c) is histogram cell (r + 1, c + 1). Its four blocks,
      // in voc-release's order: below-right, above-right, below-left, above-left.
      const float* b = &inv_norm[static_cast<size_t>(r) * block_cols + c];
      const float n[4] = {b[block_cols + 1], b[1], b[block_cols], b[0]};
      fhogCellFeatures(&hist[(static_cast<size_t>(r + 1) * hist_cols + (c + 1)) * kOrientations], n,
                       &level.data[(static_cast<size_t>(r) * level.cols + c) * kFhogChannels]);
    }
  }
  return level;
}

void checkImage(const cv::Mat& image, const char* where) {
  if (image.empty() || image.depth() != CV_8U || (image.channels() != 1 && image.channels() != 3)) {
    throw std::invalid_argument(std::string(where) + ": expected a non-empty 8-bit grey or BGR image, got " +
                                (image.empty() ? std::string("an empty image") : cv::typeToString(image.type())));
  }
}

}  // namespace

FeatureLevel computeFhogLevel(const cv::Mat& image, int cell_pixels) {
  checkImage(image, "computeFhogLevel");
  if (cell_pixels < 1) throw std::invalid_argument("computeFhogLevel: cell_pixels must be positive");
  return fhogCells(orientedGradients(image), cell_pixels);
}

void readFhogCell(const FeatureLevel& level, int row, int col, float* out) {
  if (row >= 0 && row < level.rows && col >= 0 && col < level.cols) {
    const float* cell = &level.data[(static_cast<size_t>(row) * level.cols + col) * kFhogChannels];
    std::copy(cell, cell + kFhogChannels, out);
  } else {
    std::fill(out, out + kFhogChannels, 0.0f);
    out[kFhogTruncationChannel] = 1.0f;
  }
}

FhogExtractor::FhogExtractor(FhogParams params) : params_(params) {
  if (params_.cell_size < 2 || params_.levels_per_octave < 1 || params_.min_level_cells < 1 ||
      (params_.upsampled_octave && params_.cell_size % 2 != 0)) {
    throw std::invalid_argument("FhogExtractor: invalid parameters (cell_size " + std::to_string(params_.cell_size) +
                                ", levels_per_octave " + std::to_string(params_.levels_per_octave) + ")");
  }
}

uint64_t FhogExtractor::paramsHash() const {
  // Over the parameters that change the map.
  Fingerprint f;
  for (const int32_t v :
       {params_.cell_size, params_.levels_per_octave, params_.upsampled_octave ? 1 : 0, params_.min_level_cells}) {
    f.add(v);
  }
  return f.value();
}

FeatureMap FhogExtractor::computeMap(const cv::Mat& image) const {
  checkImage(image, "FhogExtractor::computeMap");
  FeatureMap map;
  map.kind = kind();
  map.params_hash = paramsHash();
  map.image_width = image.cols;
  map.image_height = image.rows;

  const int cells = params_.cell_size;
  const int min_side = cells * params_.min_level_cells;
  auto levelOf = [&](const OrientedGradients& gradients, int cell_pixels, double image_scale) {
    FeatureLevel level = fhogCells(gradients, cell_pixels);
    // FeatureLevel::scale is the resize factor at which cells are cell_size
    // pixels: twice the image's for the half-size cells of the upsampled octave.
    level.scale = static_cast<float>(image_scale * cells / cell_pixels);
    level.cell_size = static_cast<float>(cell_pixels / image_scale);
    return level;
  };

  // The first octave's scales: its images are resized from the input
  // (bilinear, as cv::dpm does).
  std::vector<double> scales;
  for (int i = 0; i < params_.levels_per_octave; ++i) {
    const double scale = std::pow(2.0, -static_cast<double>(i) / params_.levels_per_octave);
    if (std::min(std::lround(image.cols * scale), std::lround(image.rows * scale)) < min_side) break;
    scales.push_back(scale);
  }
  // Level i of the first octave and its halvings (2x2 averaging, each from
  // the one before) depend on nothing else: one chain of levels per first-
  // octave level, the chains on OpenCV's threads (runtime.opencv_threads).
  // Each level is computed by the same code whatever the thread, so the map
  // does not depend on the thread count.
  struct Chain {
    std::optional<FeatureLevel> upsampled;  // the half-size cells of the first octave's image
    std::vector<FeatureLevel> octaves;      // octave 0, 1, ...
  };
  std::vector<Chain> chains(scales.size());
  cv::parallel_for_(cv::Range(0, static_cast<int>(scales.size())), [&](const cv::Range& range) {
    for (int i = range.start; i < range.end; ++i) {
      Chain& chain = chains[i];
      double scale = scales[i];
      cv::Mat level_image = image;
      if (i > 0) {
        cv::resize(image, level_image,
                   cv::Size(static_cast<int>(std::lround(image.cols * scale)),
                            static_cast<int>(std::lround(image.rows * scale))),
                   0, 0, cv::INTER_LINEAR);
      }
      {
        // The upsampled octave and the first octave share their gradients.
        const OrientedGradients first = orientedGradients(level_image);
        if (params_.upsampled_octave) chain.upsampled = levelOf(first, cells / 2, scale);
        chain.octaves.push_back(levelOf(first, cells, scale));
      }
      // Levels shrink along a chain, so the first one too small ends it.
      while (std::min(level_image.cols / 2, level_image.rows / 2) >= min_side) {
        // An even size lets INTER_AREA take its exact 2x2 path; dropping the
        // last row/column does not move the grid.
        cv::Mat half;
        cv::resize(level_image(cv::Rect(0, 0, level_image.cols & ~1, level_image.rows & ~1)), half,
                   cv::Size(level_image.cols / 2, level_image.rows / 2), 0, 0, cv::INTER_AREA);
        scale /= 2;
        chain.octaves.push_back(levelOf(orientedGradients(half), cells, scale));
        level_image = half;
      }
    }
  });
  // The map's order: the upsampled octave, then octave by octave, each from
  // the largest level down. Chains shrink with i, so the chains that reach an
  // octave are the first ones.
  if (params_.upsampled_octave) {
    for (Chain& chain : chains) map.levels.push_back(std::move(*chain.upsampled));
  }
  for (size_t octave = 0; !chains.empty() && octave < chains.front().octaves.size(); ++octave) {
    for (Chain& chain : chains) {
      if (octave >= chain.octaves.size()) break;
      map.levels.push_back(std::move(chain.octaves[octave]));
    }
  }
  return map;
}

int FhogExtractor::dimension(const TemplateGeometry& geometry) const {
  return geometry.rows * geometry.cols * kFhogChannels;
}

void FhogExtractor::checkMap(const FeatureMap& map) const {
  if (map.kind != kind() || map.params_hash != paramsHash()) {
    throw std::invalid_argument("FhogExtractor::pool: the map is of kind '" + map.kind + "' with params hash " +
                                hashText(map.params_hash) + ", expected 'fhog' with " + hashText(paramsHash()));
  }
  if (map.levels.empty()) throw std::invalid_argument("FhogExtractor::pool: the map has no levels");
  for (const FeatureLevel& level : map.levels) {
    if (level.channels != kFhogChannels ||
        level.data.size() != static_cast<size_t>(level.rows) * level.cols * kFhogChannels) {
      throw std::invalid_argument("FhogExtractor::pool: a level has " + std::to_string(level.channels) +
                                  " channels or a data size that does not match its grid");
    }
  }
}

int FhogExtractor::bestLevel(const FeatureMap& map, const Box& box, const TemplateGeometry& geometry) {
  const double wanted = std::log(std::sqrt((box.w / geometry.cols) * (box.h / geometry.rows)));
  int best = 0;
  double best_gap = std::abs(std::log(map.levels[0].cell_size) - wanted);
  for (int l = 1; l < static_cast<int>(map.levels.size()); ++l) {
    const double gap = std::abs(std::log(map.levels[l].cell_size) - wanted);
    if (gap < best_gap) {
      best_gap = gap;
      best = l;
    }
  }
  return best;
}

DescriptorMatrix FhogExtractor::pool(const FeatureMap& map, const std::vector<Box>& boxes,
                                     const TemplateGeometry& geometry) const {
  if (geometry.rows <= 0 || geometry.cols <= 0) {
    throw std::invalid_argument("FhogExtractor::pool: the template geometry must have rows, cols > 0, got " +
                                std::to_string(geometry.rows) + "x" + std::to_string(geometry.cols));
  }
  checkMap(map);
  DescriptorMatrix out(static_cast<Eigen::Index>(boxes.size()), dimension(geometry));
  std::array<float, kFhogChannels> c00{}, c01{}, c10{}, c11{};
  // A grid coordinate within this of an integer is that integer, so a box
  // that lies on the grid copies cells exactly.
  constexpr double kSnap = 1e-6;
  auto gridCoordinate = [](double pixel, double cell_size) {
    const double u = pixel / cell_size - 0.5;
    const double nearest = std::round(u);
    return std::abs(u - nearest) < kSnap ? nearest : u;
  };
  for (size_t b = 0; b < boxes.size(); ++b) {
    const Box& box = boxes[b];
    if (!box.isValid()) {
      throw std::invalid_argument("FhogExtractor::pool: box " + std::to_string(b) +
                                  " is not a finite box with positive size");
    }
    const FeatureLevel& level = map.levels[bestLevel(map, box, geometry)];
    float* row = out.row(static_cast<Eigen::Index>(b)).data();
    const double step_x = box.w / geometry.cols;
    const double step_y = box.h / geometry.rows;
    for (int i = 0; i < geometry.rows; ++i) {
      const double v = gridCoordinate(box.y + (i + 0.5) * step_y, level.cell_size);
      const int r0 = static_cast<int>(std::floor(v));
      const float wy = static_cast<float>(v - r0);
      for (int j = 0; j < geometry.cols; ++j) {
        const double u = gridCoordinate(box.x + (j + 0.5) * step_x, level.cell_size);
        const int q0 = static_cast<int>(std::floor(u));
        const float wx = static_cast<float>(u - q0);
        float* dst = row + (static_cast<size_t>(i) * geometry.cols + j) * kFhogChannels;
        readFhogCell(level, r0, q0, c00.data());
        if (wx == 0 && wy == 0) {
          std::copy(c00.begin(), c00.end(), dst);
          continue;
        }
        readFhogCell(level, r0, q0 + 1, c01.data());
        readFhogCell(level, r0 + 1, q0, c10.data());
        readFhogCell(level, r0 + 1, q0 + 1, c11.data());
        const float w00 = (1 - wy) * (1 - wx), w01 = (1 - wy) * wx, w10 = wy * (1 - wx), w11 = wy * wx;
        for (int k = 0; k < kFhogChannels; ++k) {
          dst[k] = w00 * c00[k] + w01 * c01[k] + w10 * c10[k] + w11 * c11[k];
        }
      }
    }
  }
  return out;
}

}  // namespace odamot::features
