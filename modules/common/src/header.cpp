#include "odamot/common/header.hpp"

#include <cmath>
#include <stdexcept>

namespace odamot {

int64_t frameTimestampUs(int frame, double fps) {
  if (!(fps > 0) || !std::isfinite(fps)) {
    throw std::invalid_argument("frameTimestampUs: frame rate must be positive and finite, got " + std::to_string(fps));
  }
  return std::llround(frame * 1e6 / fps);
}

FrameHeader makeFrameHeader(const std::string& sequence, int frame, double fps) {
  return {frameTimestampUs(frame, fps), sequence, frame};
}

}  // namespace odamot
