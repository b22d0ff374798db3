#pragma once

#include <cstdint>
#include <string>

namespace odamot {

// Identifies one frame of one sequence; mirrors odamot::header_t on the wire.
struct FrameHeader {
  int64_t utime = 0;     // microseconds, from the source (frame / fps), never the wall clock
  std::string sequence;  // sequence name
  int frame = 0;         // 0-based frame index

  bool operator==(const FrameHeader& o) const { return utime == o.utime && sequence == o.sequence && frame == o.frame; }
};

// The source timestamp of a frame: frame / fps, in microseconds, rounded.
int64_t frameTimestampUs(int frame, double fps);
FrameHeader makeFrameHeader(const std::string& sequence, int frame, double fps);

}  // namespace odamot
