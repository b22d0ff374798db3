#include <fstream>
#include <sstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "minifv_test_support.hpp"
#include "odamot/common/error.hpp"
#include "odamot/features/minifv_model.hpp"

namespace odamot::features {
namespace {

using ::testing::HasSubstr;

// 128-d rows driven by three latent factors of decreasing strength plus noise.
DescriptorRows correlatedRows(int n, uint64_t seed) {
  Rng rng(seed);
  Eigen::MatrixXf mixing(3, 128);
  for (int i = 0; i < mixing.size(); ++i) mixing.data()[i] = static_cast<float>(rng.normal());
  DescriptorRows rows(n, 128);
  for (int i = 0; i < n; ++i) {
    const Eigen::RowVector3f latent(5 * rng.normal(), 2 * rng.normal(), 1 * rng.normal());
    rows.row(i) = latent * mixing;
    for (int j = 0; j < 128; ++j) rows(i, j) += static_cast<float>(0.1 * rng.normal() + 0.5);
  }
  return rows;
}

TEST(MiniFvModel, FitDecorrelatesAndFitsTheGaussian) {
  const DescriptorRows x = correlatedRows(2000, 1);
  const MiniFvModel m = MiniFvModel::fit(x, {}, 8);
  ASSERT_EQ(m.components(), 8);
  ASSERT_EQ(m.inputDimension(), 128);
  // The projections, computed here: decorrelated, variances in decreasing
  // order, and the model's Gaussian is their mean and variance.
  const Eigen::MatrixXd y =
      ((x.cast<double>().rowwise() - m.mean.cast<double>().transpose()) * m.projection.cast<double>().transpose());
  const Eigen::RowVectorXd mean = y.colwise().mean();
  const Eigen::MatrixXd centred = y.rowwise() - mean;
  const Eigen::MatrixXd covariance = centred.transpose() * centred / y.rows();
  for (int a = 0; a < 8; ++a) {
    EXPECT_NEAR(m.gaussian_mean[a], mean[a], 1e-3);
    EXPECT_NEAR(m.gaussian_variance[a], covariance(a, a), 1e-3 * covariance(a, a));
    if (a > 0) {
      EXPECT_GE(covariance(a - 1, a - 1), covariance(a, a));
    }
    for (int b = 0; b < a; ++b) EXPECT_NEAR(covariance(a, b) / std::sqrt(covariance(a, a) * covariance(b, b)), 0, 1e-3);
  }
  // Three factors carry almost all the (scaled) variance.
  EXPECT_GT(m.explained_variance, 0.9);
  EXPECT_EQ(m.training_descriptors, 2000);
}

TEST(MiniFvModel, FitIsDeterministicAndRejectsBadInput) {
  const DescriptorRows x = correlatedRows(500, 2);
  const MiniFvModel a = MiniFvModel::fit(x, {}, 16), b = MiniFvModel::fit(x, {}, 16);
  EXPECT_EQ((a.projection - b.projection).norm(), 0.0f);
  EXPECT_THROW(MiniFvModel::fit(x.leftCols(100), {}, 16), std::invalid_argument);
  EXPECT_THROW(MiniFvModel::fit(x, {}, 0), std::invalid_argument);
  EXPECT_THROW(MiniFvModel::fit(x.topRows(100), {}, 16), std::invalid_argument);
}

std::string modelPath(const std::string& name) { return ::testing::TempDir() + "/" + name; }

TEST(MiniFvModel, SaveLoadRoundTripsBitExactly) {
  const MiniFvModel m = testing::textureModel();
  const std::string path = modelPath("minifv_roundtrip.yaml");
  m.save(path);
  const MiniFvModel back = MiniFvModel::load(path);
  EXPECT_EQ(back.descriptor, m.descriptor);
  EXPECT_EQ(back.projection, m.projection);
  EXPECT_EQ(back.mean, m.mean);
  EXPECT_EQ(back.gaussian_mean, m.gaussian_mean);
  EXPECT_EQ(back.gaussian_variance, m.gaussian_variance);
  EXPECT_EQ(back.training_descriptors, m.training_descriptors);
}

class CorruptModel : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const std::string path = modelPath("minifv_good.yaml");
    testing::textureModel({}, 4).save(path);
    std::ifstream in(path);
    std::stringstream s;
    s << in.rdbuf();
    good_ = s.str();
  }
  // The load error of the good file with `from` replaced by `to`.
  static std::string errorWith(const std::string& from, const std::string& to) {
    std::string text = good_;
    const size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) text.replace(at, from.size(), to);
    const std::string path = modelPath("minifv_bad.yaml");
    std::ofstream(path) << text;
    try {
      MiniFvModel::load(path);
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  }
  static std::string good_;
};
std::string CorruptModel::good_;

TEST_F(CorruptModel, GoodFileLoads) { EXPECT_EQ(errorWith("version: 1", "version: 1"), ""); }

TEST_F(CorruptModel, MissingOrUnparsableFile) {
  EXPECT_THROW(MiniFvModel::load("/nonexistent/minifv.yaml"), InputError);
  EXPECT_THAT(errorWith("mean: [", "mean: [[ "), HasSubstr("invalid YAML"));
}

TEST_F(CorruptModel, WrongFormatOrVersion) {
  EXPECT_THAT(errorWith("format: odamot-minifv-model", "format: fhog"),
              HasSubstr(":3: key 'format': expected 'odamot-minifv-model', got 'fhog'"));
  EXPECT_THAT(errorWith("version: 1", "version: 2"), HasSubstr("unsupported version 2"));
}

TEST_F(CorruptModel, SizesThatDoNotMatch) {
  EXPECT_THAT(errorWith("components: 4", "components: 5"),
              HasSubstr("key 'projection': expected 640 values (components x input_dimension, row-major), got 512"));
  EXPECT_THAT(errorWith("gaussian_mean: [", "gaussian_mean: [1, "),
              HasSubstr("key 'gaussian_mean': expected 4 values"));
  EXPECT_THAT(errorWith("  colour: false", "  colour: true"),
              HasSubstr("key 'input_dimension': is 128 but the descriptor parameters (colour true) give 224"));
}

TEST_F(CorruptModel, BadValuesAndUnknownKeys) {
  EXPECT_THAT(errorWith("gaussian_variance: [", "gaussian_variance: [1, .nan, 1, 1]\nx: ["),
              HasSubstr("key 'gaussian_variance': element 1 is not finite"));
  EXPECT_THAT(errorWith("gaussian_variance: [", "gaussian_variance: [0, 1, 1, 1]\nx: ["),
              HasSubstr("key 'gaussian_variance': element 0 is 0.000000, variances must be positive"));
  EXPECT_THAT(errorWith("mean: [", "mean: [0.5, "),
              HasSubstr("key 'mean': expected 128 values (input_dimension), got 129"));
  EXPECT_THAT(errorWith("version: 1", "version: 1\ncomment: x"), HasSubstr("unknown key 'comment'"));
}

}  // namespace
}  // namespace odamot::features
