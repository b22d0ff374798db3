#include "odamot/pipeline/results.hpp"

namespace odamot::pipeline {

void appendKittiResults(const TrackFrame& frame, const std::string& type, std::vector<io::KittiObject>& rows) {
  for (const tracking::TrackedObject& t : frame.tracks) {
    if (t.state != tracking::TrackState::kTracked) continue;
    io::KittiObject row;
    row.frame = frame.header.frame;
    row.id = t.id;
    row.type = type;
    row.box = t.box;
    row.score = t.score;
    rows.push_back(row);
  }
}

void appendMotResults(const TrackFrame& frame, std::vector<io::MotObject>& rows) {
  for (const tracking::TrackedObject& t : frame.tracks) {
    if (t.state != tracking::TrackState::kTracked) continue;
    io::MotObject row;
    row.frame = frame.header.frame + 1;
    row.id = t.id;
    row.box = t.box;
    row.confidence = t.score;
    rows.push_back(row);
  }
}

std::string kittiTypeName(const std::string& category) { return category == "car" ? "Car" : "Pedestrian"; }

}  // namespace odamot::pipeline
