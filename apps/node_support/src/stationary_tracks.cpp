#include "odamot/nodes/stationary_tracks.hpp"

#include <cmath>
#include <map>
#include <stdexcept>
#include <string>

namespace odamot::nodes {
namespace {

struct Sighting {
  int frame;
  double x, y;  // box centre
};

StationaryStretch longestStretch(int id, const std::vector<Sighting>& seen, double radius_px) {
  StationaryStretch best{id, 0, 0};
  for (std::size_t start = 0; start < seen.size(); ++start) {
    std::size_t end = start + 1;
    while (end < seen.size() && seen[end].frame == seen[end - 1].frame + 1 &&
           std::hypot(seen[end].x - seen[start].x, seen[end].y - seen[start].y) <= radius_px) {
      ++end;
    }
    const int length = static_cast<int>(end - start);
    if (length > best.frames) best = {id, seen[start].frame, length};
  }
  return best;
}

}  // namespace

std::vector<StationaryStretch> stationaryTracks(const std::vector<pipeline::TrackFrame>& frames, int min_frames,
                                                double radius_px) {
  if (min_frames < 1 || !(radius_px >= 0)) {
    throw std::invalid_argument("stationaryTracks: expected min_frames >= 1 and radius_px >= 0, got " +
                                std::to_string(min_frames) + " and " + std::to_string(radius_px));
  }
  std::map<int, std::vector<Sighting>> by_id;
  for (const pipeline::TrackFrame& f : frames) {
    for (const tracking::TrackedObject& t : f.tracks) {
      if (t.state != tracking::TrackState::kTracked) continue;
      by_id[t.id].push_back({f.header.frame, t.box.x + t.box.w / 2, t.box.y + t.box.h / 2});
    }
  }
  std::vector<StationaryStretch> out;
  for (const auto& [id, seen] : by_id) {
    const StationaryStretch s = longestStretch(id, seen, radius_px);
    if (s.frames >= min_frames) out.push_back(s);
  }
  return out;
}

}  // namespace odamot::nodes
