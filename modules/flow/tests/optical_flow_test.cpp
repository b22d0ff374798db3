#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include "odamot/common/random.hpp"
#include "odamot/flow/median_flow.hpp"
#include "odamot/flow/optical_flow.hpp"

namespace odamot::flow {
namespace {

using ::testing::HasSubstr;

// Small images keep DeepFlow fast; the margin keeps out pixels that move in
// from outside the frame.
constexpr int kWidth = 160, kHeight = 120, kMargin = 16;

// A deterministic texture with blobs at several scales, like a real scene.
cv::Mat texture(uint64_t seed) {
  Rng rng(seed);
  cv::Mat sum(kHeight, kWidth, CV_32F, cv::Scalar(0));
  for (double sigma : {1.5, 4.0, 10.0}) {
    cv::Mat noise(kHeight, kWidth, CV_32F);
    for (int r = 0; r < kHeight; ++r)
      for (int c = 0; c < kWidth; ++c) noise.at<float>(r, c) = static_cast<float>(rng.normal());
    cv::GaussianBlur(noise, noise, cv::Size(), sigma);
    cv::normalize(noise, noise, -1, 1, cv::NORM_MINMAX);
    sum += noise;
  }
  cv::Mat image;
  cv::normalize(sum, sum, 20, 235, cv::NORM_MINMAX);
  sum.convertTo(image, CV_8U);
  return image;
}

// next(p) = previous(A^-1 p): a point at p moves to A p; the flow is A p - p.
struct Motion {
  cv::Mat next;
  cv::Mat truth;  // CV_32FC2
};

Motion warp(const cv::Mat& previous, const cv::Matx23d& a) {
  Motion m;
  cv::warpAffine(previous, m.next, cv::Mat(a), previous.size(), cv::INTER_CUBIC, cv::BORDER_REFLECT);
  m.truth.create(previous.size(), CV_32FC2);
  for (int r = 0; r < previous.rows; ++r)
    for (int c = 0; c < previous.cols; ++c) {
      const cv::Vec3d p(c, r, 1);
      const cv::Vec2d q = a * p;
      m.truth.at<cv::Point2f>(r, c) = cv::Point2f(static_cast<float>(q[0] - c), static_cast<float>(q[1] - r));
    }
  return m;
}

double meanEndPointError(const FlowField& flow, const cv::Mat& truth) {
  double sum = 0;
  int n = 0;
  for (int r = kMargin; r < truth.rows - kMargin; ++r)
    for (int c = kMargin; c < truth.cols - kMargin; ++c, ++n) {
      const cv::Point2f d = flow.at(r, c) - truth.at<cv::Point2f>(r, c);
      sum += std::hypot(d.x, d.y);
    }
  return sum / n;
}

FlowParams paramsFor(const std::string& method, const std::string& preset = "fast") {
  FlowParams p;
  p.method = method;
  p.dis_preset = preset;
  return p;
}

// Bounds on the mean end-point error (px), about twice what each method reaches here.
struct Case {
  std::string method;
  std::string preset;
  double max_translation_epe;
  double max_scaling_epe;
};

void PrintTo(const Case& c, std::ostream* os) { *os << c.method << " " << c.preset; }

class KnownMotion : public ::testing::TestWithParam<Case> {};

TEST_P(KnownMotion, TranslationBySubPixelShift) {
  const Case& k = GetParam();
  const cv::Mat previous = texture(1);
  const Motion m = warp(previous, cv::Matx23d(1, 0, 2.5, 0, 1, -1.25));
  const FlowField flow = OpticalFlow(paramsFor(k.method, k.preset)).compute(previous, m.next);
  ASSERT_EQ(flow.vectors.type(), CV_32FC2);
  ASSERT_EQ(flow.vectors.size(), previous.size());
  const double epe = meanEndPointError(flow, m.truth);
  RecordProperty("mean_epe", std::to_string(epe));
  EXPECT_LT(epe, k.max_translation_epe);
  // The robust velocity of a central box is the shift.
  const auto v = medianFlow(flow, Box{40, 30, 80, 60});
  ASSERT_TRUE(v.has_value());
  EXPECT_NEAR(v->x, 2.5, 0.1);
  EXPECT_NEAR(v->y, -1.25, 0.1);
}

TEST_P(KnownMotion, ScalingAboutTheCentre) {
  const Case& k = GetParam();
  const cv::Mat previous = texture(2);
  const double s = 1.05, cx = kWidth / 2.0, cy = kHeight / 2.0;
  const Motion m = warp(previous, cv::Matx23d(s, 0, (1 - s) * cx, 0, s, (1 - s) * cy));
  const FlowField flow = OpticalFlow(paramsFor(k.method, k.preset)).compute(previous, m.next);
  const double epe = meanEndPointError(flow, m.truth);
  RecordProperty("mean_epe", std::to_string(epe));
  EXPECT_LT(epe, k.max_scaling_epe);
}

INSTANTIATE_TEST_SUITE_P(Methods, KnownMotion,
                         ::testing::Values(Case{"dis", "ultrafast", 0.3, 0.6}, Case{"dis", "fast", 0.25, 0.35},
                                           Case{"dis", "medium", 0.06, 0.12}, Case{"deepflow", "", 0.1, 0.1}),
                         [](const auto& test_info) { return test_info.param.method + test_info.param.preset; });

TEST(OpticalFlow, ResizedComputationGivesFullResolutionFlowInImagePixels) {
  const cv::Mat previous = texture(6);
  const Motion m = warp(previous, cv::Matx23d(1, 0, 3.0, 0, 1, 2.0));
  FlowParams p = paramsFor("deepflow");
  p.resize_factor = 0.5;
  const FlowField flow = OpticalFlow(p).compute(previous, m.next);
  ASSERT_EQ(flow.vectors.size(), previous.size());
  EXPECT_LT(meanEndPointError(flow, m.truth), 0.2);
}

// The flow must not depend on the OpenCV thread count (determinism rule).
void expectSameFlowWithOneAndTwoThreads(const FlowParams& params) {
  const cv::Mat previous = texture(3);
  const Motion m = warp(previous, cv::Matx23d(1.02, 0.01, 1.3, -0.01, 1.02, 0.7));
  const int saved = cv::getNumThreads();
  cv::setNumThreads(1);
  const FlowField one = OpticalFlow(params).compute(previous, m.next);
  cv::setNumThreads(2);
  const FlowField two = OpticalFlow(params).compute(previous, m.next);
  cv::setNumThreads(saved);
  EXPECT_EQ(cv::norm(one.vectors, two.vectors, cv::NORM_INF), 0.0);
}

TEST(OpticalFlow, DisIsBitwiseIndependentOfThreadCount) {
  expectSameFlowWithOneAndTwoThreads(paramsFor("dis", "medium"));
}

TEST(OpticalFlow, DeepFlowIsBitwiseIndependentOfThreadCount) {
  expectSameFlowWithOneAndTwoThreads(paramsFor("deepflow"));
}

TEST(OpticalFlow, ColourInputEqualsItsGreyVersion) {
  const cv::Mat grey = texture(4);
  cv::Mat bgr;
  cv::cvtColor(grey, bgr, cv::COLOR_GRAY2BGR);
  const Motion m = warp(grey, cv::Matx23d(1, 0, 1, 0, 1, 1));
  cv::Mat next_bgr;
  cv::cvtColor(m.next, next_bgr, cv::COLOR_GRAY2BGR);
  const OpticalFlow dis(paramsFor("dis"));
  EXPECT_EQ(cv::norm(dis.compute(grey, m.next).vectors, dis.compute(bgr, next_bgr).vectors, cv::NORM_INF), 0.0);
}

TEST(OpticalFlow, RejectsMismatchedOrUnsupportedImages) {
  const OpticalFlow dis(paramsFor("dis"));
  const cv::Mat a = texture(5);
  try {
    dis.compute(a, a(cv::Rect(0, 0, 100, 80)).clone());
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("image sizes differ: previous 160x120, current 100x80"));
  }
  cv::Mat f;
  a.convertTo(f, CV_32F);
  EXPECT_THROW(dis.compute(f, f), std::invalid_argument);
  EXPECT_THROW(dis.compute(cv::Mat(), a), std::invalid_argument);
}

TEST(FlowParams, FromConfig) {
  const auto p = FlowParams::fromConfig(
      ConfigSection::loadString("flow:\n  method: dis\n  dis_preset: medium\n  message_step: 8\n").section("flow"));
  EXPECT_EQ(p.method, "dis");
  EXPECT_EQ(p.dis_preset, "medium");
  EXPECT_EQ(p.message_step, 8);
  EXPECT_DOUBLE_EQ(p.message_scale, FlowParams{}.message_scale);
  EXPECT_THROW(FlowParams::fromConfig(ConfigSection::loadString("flow:\n  method: farneback\n").section("flow")),
               ConfigError);
  EXPECT_THROW(FlowParams::fromConfig(ConfigSection::loadString("flow:\n  preset: fast\n").section("flow")),
               ConfigError);
}

}  // namespace
}  // namespace odamot::flow
