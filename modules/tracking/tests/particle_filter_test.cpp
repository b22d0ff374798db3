#include <cmath>

#include <gtest/gtest.h>

#include "odamot/tracking/particle_filter.hpp"

namespace odamot::tracking {
namespace {

flow::FlowField uniformFlow(float dx, float dy, int width = 320, int height = 240, int step = 4) {
  flow::FlowField f;
  f.image_width = width;
  f.image_height = height;
  f.step = step;
  f.vectors = cv::Mat(height / step, width / step, CV_32FC2, cv::Scalar(dx, dy));
  return f;
}

// A likelihood that peaks on the true box, as a well-trained detector would.
std::vector<double> likelihoodsAround(const ParticleFilter& pf, const Box& truth) {
  std::vector<double> l;
  for (const Box& p : pf.particles()) l.push_back(std::exp(-20.0 * (1.0 - iou(p, truth))));
  return l;
}

TEST(ParticleFilter, FollowsABoxMovingWithTheFlow) {
  ParticleFilterParams params;
  Box truth{40, 60, 30, 60};
  ParticleFilter pf(params, truth, 11, 1, 0);
  const auto flow = uniformFlow(3.0f, -1.0f);
  for (int frame = 1; frame <= 30; ++frame) {
    truth.x += 3;
    truth.y -= 1;
    pf.predict(flow, frame);
    pf.weigh(likelihoodsAround(pf, truth));
    pf.resampleIfDegenerate(frame);
    pf.markSuccessfulUpdate();
    ASSERT_GT(iou(pf.estimate(), truth), 0.85) << "frame " << frame;
  }
  EXPECT_NEAR(pf.estimate().cx(), truth.cx(), 2.0);
}

TEST(ParticleFilter, FlowAloneMovesTheCloud) {
  ParticleFilterParams params;
  params.initial_relative_sigma = 0;
  params.min_relative_sigma = 0;
  ParticleFilter pf(params, Box{100, 100, 20, 40}, 1, 1, 0);
  pf.predict(uniformFlow(5.0f, 2.0f), 1);
  for (const Box& p : pf.particles()) EXPECT_EQ(p, (Box{105, 102, 20, 40}));
}

TEST(ParticleFilter, NoiseShrinksWithSuccessfulUpdates) {
  ParticleFilterParams params;
  params.min_relative_sigma = 0.001;
  ParticleFilter pf(params, Box{0, 0, 10, 10}, 1, 1, 0);
  EXPECT_DOUBLE_EQ(pf.transitionRelativeSigma(), 0.05);
  for (int i = 0; i < 10; ++i) pf.markSuccessfulUpdate();
  EXPECT_DOUBLE_EQ(pf.transitionRelativeSigma(), 0.005);
  for (int i = 0; i < 100; ++i) pf.markSuccessfulUpdate();
  EXPECT_DOUBLE_EQ(pf.transitionRelativeSigma(), 0.001);
}

TEST(ParticleFilter, ResamplesSystematicallyWhenDegenerate) {
  ParticleFilterParams params;
  params.num_particles = 10;
  ParticleFilter pf(params, Box{50, 50, 20, 20}, 3, 2, 0);
  EXPECT_FALSE(pf.resampleIfDegenerate(0));  // uniform weights: ESS = N
  std::vector<double> l(10, 0.0);
  l[3] = 1.0;
  l[7] = 1.0;
  const Box a = pf.particles()[3], b = pf.particles()[7];
  pf.weigh(l);
  EXPECT_DOUBLE_EQ(pf.effectiveSampleSize(), 2.0);
  EXPECT_TRUE(pf.resampleIfDegenerate(1));
  int copies_a = 0, copies_b = 0;
  for (const Box& p : pf.particles()) {
    copies_a += p == a;
    copies_b += p == b;
  }
  // Systematic resampling gives each of two equal weights exactly N/2 copies.
  EXPECT_EQ(copies_a, 5);
  EXPECT_EQ(copies_b, 5);
  EXPECT_DOUBLE_EQ(pf.effectiveSampleSize(), 10.0);
}

TEST(ParticleFilter, SameSeedTargetAndFrameGiveTheSameParticles) {
  ParticleFilterParams params;
  ParticleFilter a(params, Box{10, 10, 20, 30}, 5, 4, 7), b(params, Box{10, 10, 20, 30}, 5, 4, 7);
  ParticleFilter c(params, Box{10, 10, 20, 30}, 5, 5, 7);
  EXPECT_EQ(a.particles(), b.particles());
  EXPECT_NE(a.particles(), c.particles());
}

TEST(ParticleFilter, RejectsBadInput) {
  ParticleFilterParams params;
  EXPECT_THROW(ParticleFilter(params, Box{0, 0, 0, 5}, 1, 1, 0), std::invalid_argument);
  ParticleFilter pf(params, Box{0, 0, 10, 10}, 1, 1, 0);
  EXPECT_THROW(pf.weigh(std::vector<double>(3, 1.0)), std::invalid_argument);
  std::vector<double> l(params.num_particles, 1.0);
  l[0] = std::nan("");
  EXPECT_THROW(pf.weigh(l), std::invalid_argument);
}

}  // namespace
}  // namespace odamot::tracking
