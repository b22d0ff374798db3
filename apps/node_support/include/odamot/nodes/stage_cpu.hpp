#pragma once

// Where a node's CPU goes: start-up, its stage, and the rest (receiving,
// decoding, encoding and publishing messages, heartbeats). odamot-run reports
// its features stage's CPU per frame; the features node's own split, printed
// when it ends, says how much of the process's CPU is the same stage, so that
// the set's ratio to odamot-run can be read as stage against transport
// (scripts/bench_set.py reads the line).

#include <string>

namespace odamot::nodes {

// CPU seconds of the whole process (every thread: OpenCV's workers run the
// stage's parallel loops).
double processCpuSeconds();

class StageCpuMeter {
 public:
  // Call around each frame's stage; the first start() ends the start-up.
  void start();
  void stop();

  int frames() const { return frames_; }
  // Process CPU before the first frame's stage (model loading, joining the buses).
  double startupSeconds() const { return startup_s_; }
  double stageSeconds() const { return stage_s_; }

  // "<name>: CPU s: start-up S; per frame over N frames: stage X, the rest Y"
  // with `total_s` the process's CPU so far; the rest is total minus start-up
  // minus stage, over the frames. Empty if no frame was processed.
  std::string summary(const std::string& name, double total_s) const;

 private:
  int frames_ = 0;
  double startup_s_ = -1;
  double stage_s_ = 0;
  double started_at_ = 0;
};

}  // namespace odamot::nodes
