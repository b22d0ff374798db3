#pragma once

// A recording in parts. odamot-launch restarts a killed lcm-logger into a
// new file beside the first (docs/operations.md, "Restart and resume"):
//   outputs.lcmlog, outputs.part1.lcmlog, outputs.part2.lcmlog, ...
// and every reader of a recording reads the parts, in order, as one log.

#include <string>
#include <vector>

namespace odamot::transport {

// The file of part `part` of the log whose first part is `first` (part 0 is
// `first` itself): "<stem>.part<N>.lcmlog" for a ".lcmlog" file, else "<first>.part<N>".
std::string logPartPath(const std::string& first, int part);

// The parts of the log that starts at `first`: `first`, then part 1, 2, ...
// as long as they exist.
std::vector<std::string> logParts(const std::string& first);

}  // namespace odamot::transport
