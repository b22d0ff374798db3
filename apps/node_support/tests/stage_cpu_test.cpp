#include "odamot/nodes/stage_cpu.hpp"

#include <gtest/gtest.h>

#include <regex>
#include <string>

namespace odamot::nodes {
namespace {

// Keeps this thread busy until the process has spent `seconds` more CPU.
void burn(double seconds) {
  const double until = processCpuSeconds() + seconds;
  volatile double sink = 0;
  while (processCpuSeconds() < until) sink = sink + 1.0;
}

TEST(StageCpuMeter, SplitsStartupStageAndTheRest) {
  const double before = processCpuSeconds();
  StageCpuMeter meter;
  EXPECT_EQ(meter.summary("features", processCpuSeconds()), "");
  burn(0.02);  // start-up
  for (int i = 0; i < 3; ++i) {
    meter.start();
    burn(0.03);  // the stage
    meter.stop();
    burn(0.01);  // the rest
  }
  const double total = processCpuSeconds();
  EXPECT_EQ(meter.frames(), 3);
  EXPECT_GE(meter.startupSeconds(), before + 0.02);
  EXPECT_GE(meter.stageSeconds(), 0.09);
  EXPECT_LT(meter.stageSeconds(), 0.09 + 0.03);
  const std::string line = meter.summary("features", total);
  std::smatch m;
  ASSERT_TRUE(std::regex_match(
      line, m,
      std::regex(R"(features: CPU s: start-up ([\d.]+); per frame over 3 frames: stage ([\d.]+), the rest ([\d.]+))")))
      << line;
  EXPECT_NEAR(std::stod(m[2]), meter.stageSeconds() / 3, 1e-4);
  const double rest = std::stod(m[3]);
  EXPECT_GE(rest, 0.01 - 1e-4);
  EXPECT_LT(rest, 0.01 + 0.01);
}

}  // namespace
}  // namespace odamot::nodes
