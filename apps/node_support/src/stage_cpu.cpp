#include "odamot/nodes/stage_cpu.hpp"

#include <time.h>

#include <cstdio>

namespace odamot::nodes {

double processCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

void StageCpuMeter::start() {
  started_at_ = processCpuSeconds();
  if (startup_s_ < 0) startup_s_ = started_at_;
}

void StageCpuMeter::stop() {
  stage_s_ += processCpuSeconds() - started_at_;
  ++frames_;
}

std::string StageCpuMeter::summary(const std::string& name, double total_s) const {
  if (frames_ == 0) return "";
  const double rest_s = total_s - startup_s_ - stage_s_;
  char line[256];
  std::snprintf(line, sizeof line, "%s: CPU s: start-up %.3f; per frame over %d frames: stage %.4f, the rest %.4f",
                name.c_str(), startup_s_, frames_, stage_s_ / frames_, rest_s / frames_);
  return line;
}

}  // namespace odamot::nodes
