#include "odamot/features/minifv_model.hpp"

#include <cmath>
#include <fstream>
#include <iomanip>
#include <limits>
#include <stdexcept>
#include <vector>

#include <Eigen/Eigenvalues>

#include "odamot/common/error.hpp"

namespace odamot::features {
namespace {

constexpr const char* kFormat = "odamot-minifv-model";
constexpr int kVersion = 1;
// Input dimensions whose spread is below this (relative to the largest) are
// not scaled up: they would only amplify noise.
constexpr double kRelativeDeviationFloor = 1e-4;
// Floor on the Gaussian variances relative to the largest one.
constexpr double kRelativeVarianceFloor = 1e-6;

void writeList(std::ostream& out, const char* key, const float* values, Eigen::Index count) {
  out << key << ": [";
  for (Eigen::Index i = 0; i < count; ++i) out << (i ? ", " : "") << values[i];
  out << "]\n";
}

Eigen::VectorXf readVector(const ConfigSection& s, const std::string& key, Eigen::Index expected,
                           const std::string& what) {
  std::vector<double> values;
  s.readRequired(key, values);
  if (static_cast<Eigen::Index>(values.size()) != expected) {
    throw InputError(s.where(key) + ": expected " + std::to_string(expected) + " values (" + what + "), got " +
                     std::to_string(values.size()));
  }
  Eigen::VectorXf v(expected);
  for (Eigen::Index i = 0; i < expected; ++i) {
    if (!std::isfinite(values[i])) throw InputError(s.where(key) + ": element " + std::to_string(i) + " is not finite");
    v[i] = static_cast<float>(values[i]);
  }
  return v;
}

MiniFvModel parse(const ConfigSection& root) {
  std::string format;
  root.readRequired("format", format);
  if (format != kFormat) {
    throw InputError(root.where("format") + ": expected '" + kFormat + "', got '" + format + "'");
  }
  int version = 0;
  root.readRequired("version", version);
  if (version != kVersion) {
    throw InputError(root.where("version") + ": unsupported version " + std::to_string(version) +
                     " (this build reads " + std::to_string(kVersion) + ")");
  }
  MiniFvModel m;
  m.descriptor = DenseDescriptorParams::fromConfig(root.section("descriptor"));
  int components = 0, input_dimension = 0;
  root.readRequired("input_dimension", input_dimension);
  if (input_dimension != m.descriptor.dimension()) {
    throw InputError(root.where("input_dimension") + ": is " + std::to_string(input_dimension) +
                     " but the descriptor parameters (colour " + (m.descriptor.colour ? "true" : "false") + ") give " +
                     std::to_string(m.descriptor.dimension()));
  }
  root.readRequired("components", components, Range<int>{1, input_dimension});
  int training = 0;
  root.read("training_descriptors", training, Range<int>{0, std::numeric_limits<int>::max()});
  m.training_descriptors = training;
  root.read("explained_variance", m.explained_variance, Range<double>{0.0, 1.0});
  m.mean = readVector(root, "mean", input_dimension, "input_dimension");
  const Eigen::VectorXf flat = readVector(root, "projection", static_cast<Eigen::Index>(components) * input_dimension,
                                          "components x input_dimension, row-major");
  m.projection = Eigen::Map<const Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
      flat.data(), components, input_dimension);
  m.gaussian_mean = readVector(root, "gaussian_mean", components, "components");
  m.gaussian_variance = readVector(root, "gaussian_variance", components, "components");
  for (int k = 0; k < components; ++k) {
    if (!(m.gaussian_variance[k] > 0)) {
      throw InputError(root.where("gaussian_variance") + ": element " + std::to_string(k) + " is " +
                       std::to_string(m.gaussian_variance[k]) + ", variances must be positive");
    }
  }
  root.finish();
  return m;
}

}  // namespace

MiniFvModel MiniFvModel::fit(const DescriptorRows& descriptors, const DenseDescriptorParams& descriptor,
                             int components) {
  const Eigen::Index n = descriptors.rows(), d = descriptors.cols();
  if (d != descriptor.dimension()) {
    throw std::invalid_argument("MiniFvModel::fit: descriptors have " + std::to_string(d) +
                                " columns, the descriptor parameters give " + std::to_string(descriptor.dimension()));
  }
  if (components < 1 || components > d) {
    throw std::invalid_argument("MiniFvModel::fit: components must be in [1, " + std::to_string(d) + "], got " +
                                std::to_string(components));
  }
  if (n <= d) {
    throw std::invalid_argument("MiniFvModel::fit: need more descriptors than dimensions (" + std::to_string(d) +
                                "), got " + std::to_string(n));
  }
  const Eigen::MatrixXd x = descriptors.cast<double>();
  const Eigen::VectorXd mean = x.colwise().mean();
  const Eigen::MatrixXd centred = x.rowwise() - mean.transpose();
  Eigen::VectorXd deviation = (centred.colwise().squaredNorm() / static_cast<double>(n - 1)).cwiseSqrt();
  const double floor = std::max(deviation.maxCoeff() * kRelativeDeviationFloor, std::numeric_limits<double>::min());
  deviation = deviation.cwiseMax(floor);
  const Eigen::MatrixXd scaled = centred * deviation.cwiseInverse().asDiagonal();
  const Eigen::MatrixXd covariance = scaled.transpose() * scaled / static_cast<double>(n - 1);
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(covariance);
  if (eigen.info() != Eigen::Success) throw std::runtime_error("MiniFvModel::fit: eigendecomposition failed");

  MiniFvModel m;
  m.descriptor = descriptor;
  m.mean = mean.cast<float>();
  Eigen::MatrixXd axes(components, d);
  for (int k = 0; k < components; ++k) {
    Eigen::VectorXd axis = eigen.eigenvectors().col(d - 1 - k);  // eigenvalues ascend
    Eigen::Index largest;
    axis.cwiseAbs().maxCoeff(&largest);
    if (axis[largest] < 0) axis = -axis;
    axes.row(k) = axis.transpose();
  }
  const Eigen::MatrixXd projection = axes * deviation.cwiseInverse().asDiagonal();
  m.projection = projection.cast<float>();
  // The projections of the training descriptors, as the extractor computes them.
  const Eigen::MatrixXd y =
      (m.projection.cast<double>() * (x.rowwise() - m.mean.cast<double>().transpose()).transpose());
  const Eigen::VectorXd y_mean = y.rowwise().mean();
  Eigen::VectorXd y_variance = (y.colwise() - y_mean).rowwise().squaredNorm() / static_cast<double>(n);
  y_variance =
      y_variance.cwiseMax(std::max(y_variance.maxCoeff() * kRelativeVarianceFloor, std::numeric_limits<double>::min()));
  m.gaussian_mean = y_mean.cast<float>();
  m.gaussian_variance = y_variance.cast<float>();
  m.training_descriptors = n;
  const double total = eigen.eigenvalues().sum();
  m.explained_variance = total > 0 ? std::clamp(eigen.eigenvalues().tail(components).sum() / total, 0.0, 1.0) : 0.0;
  return m;
}

void MiniFvModel::save(const std::string& path) const {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path + ": cannot open for writing");
  out << std::setprecision(std::numeric_limits<float>::max_digits10);
  out << "# Mini Fisher Vector model (paper section 3.1): PCA of dense descriptors and one\n"
         "# diagonal Gaussian, written by odamot-minifv-train. projection is row-major.\n";
  out << "format: " << kFormat << "\nversion: " << kVersion << "\n";
  out << "descriptor:\n  bin_size: " << descriptor.bin_size << "\n  colour: " << (descriptor.colour ? "true" : "false")
      << "\n  min_gradient: " << std::setprecision(std::numeric_limits<double>::max_digits10) << descriptor.min_gradient
      << "\n";
  out << "input_dimension: " << inputDimension() << "\ncomponents: " << components() << "\n";
  out << "training_descriptors: " << training_descriptors << "\nexplained_variance: " << explained_variance << "\n";
  out << std::setprecision(std::numeric_limits<float>::max_digits10);
  writeList(out, "mean", mean.data(), mean.size());
  const Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> rows = projection;
  writeList(out, "projection", rows.data(), rows.size());
  writeList(out, "gaussian_mean", gaussian_mean.data(), gaussian_mean.size());
  writeList(out, "gaussian_variance", gaussian_variance.data(), gaussian_variance.size());
  out.close();
  if (!out) throw std::runtime_error(path + ": write failed");
}

MiniFvModel MiniFvModel::load(const std::string& path) {
  try {
    return parse(ConfigSection::loadFile(path));
  } catch (const ConfigError& e) {
    throw InputError(std::string("minifv model: ") + e.what());
  }
}

}  // namespace odamot::features
