#include "odamot/eval/sequence.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <unordered_map>
#include <utility>

#include "odamot/common/error.hpp"

namespace odamot::eval {

SequenceBoxes::SequenceBoxes(SequenceRange sequence_range, std::string source_name)
    : range(std::move(sequence_range)), source(std::move(source_name)) {
  if (range.first_frame < 0 || range.numFrames() <= 0) {
    throw std::invalid_argument("sequence " + range.name + ": frame range [" + std::to_string(range.first_frame) +
                                ", " + std::to_string(range.end_frame) + ") is empty or negative");
  }
  frames.resize(static_cast<std::size_t>(range.numFrames()));
}

void SequenceBoxes::add(int frame, TrackBox box) {
  if (frame >= range.end_frame) {
    throw InputError(source, box.record,
                     "frame " + std::to_string(frame) + " is beyond the end of sequence " + range.name + " (" +
                         std::to_string(range.numFrames()) + " frames, " + std::to_string(range.first_frame) + " .. " +
                         std::to_string(range.end_frame - 1) + ")");
  }
  const Box& b = box.box;
  if (!std::isfinite(b.x) || !std::isfinite(b.y) || !std::isfinite(b.w) || !std::isfinite(b.h)) {
    throw InputError(source, box.record, "box has a non-finite coordinate");
  }
  if (frame < range.first_frame) return;
  frames[static_cast<std::size_t>(frame - range.first_frame)].push_back(std::move(box));
}

void SequenceBoxes::requireUniqueIds() const {
  std::unordered_map<int, int> first_record;
  for (std::size_t f = 0; f < frames.size(); ++f) {
    first_record.clear();
    for (const TrackBox& b : frames[f]) {
      const auto [it, inserted] = first_record.emplace(b.id, b.record);
      if (!inserted) {
        throw InputError(source, b.record,
                         "id " + std::to_string(b.id) + " appears twice in frame " +
                             std::to_string(range.first_frame + static_cast<int>(f)) + " (first at " + source + ":" +
                             std::to_string(it->second) + "); a result must have unique (frame, id)");
      }
    }
  }
}

}  // namespace odamot::eval
