#pragma once

// How tracks are drawn on a frame: one piece of code for odamot-overlay (a
// recorded run on its video) and odamot-view (live, or a recorded run).

#include <deque>
#include <map>
#include <vector>

#include <opencv2/core.hpp>

#include "odamot/tracking/tracked_object.hpp"

namespace odamot::nodes {

// A bright colour of its own for every id (golden-angle hues), the same in every run.
cv::Scalar trackColour(int id);

// The centres of every track's last boxes, for short trails.
class TrackTrails {
 public:
  explicit TrackTrails(int length) : length_(length) {}
  // Appends the centres of the TRACKED boxes of one frame, keeping the last
  // `length` of each; a track not tracked in the frame loses its trail.
  void update(const std::vector<tracking::TrackedObject>& tracks);
  const std::deque<cv::Point>* trail(int id) const;

 private:
  int length_;
  std::map<int, std::deque<cv::Point>> trails_;
};

// Draws every TRACKED box of `tracks` on `image`: a 2 px outline in the track's
// colour, "id score" above it, and its trail (a polyline through the centres)
// when `trails` is given. Returns the number of boxes drawn.
int drawTracks(cv::Mat& image, const std::vector<tracking::TrackedObject>& tracks, const TrackTrails* trails = nullptr);

}  // namespace odamot::nodes
