#pragma once

// odamot-view's picture and what it is made from: the frame's image, its
// tracks with short trails, and one status line per node from STATUS.

#include <map>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "odamot/module_status_t.hpp"
#include "odamot/nodes/track_drawing.hpp"
#include "odamot/pipeline/frames.hpp"

namespace odamot::view {

// The heartbeats of every module, and each one's frame rate from its last two.
class StatusBoard {
 public:
  void update(const module_status_t& status);
  // One line per module, in name order:
  // "tracker   f57   4.5/s  lag 100 ms  drop 12  err 0  running".
  std::vector<std::string> lines() const;

 private:
  struct Module {
    module_status_t last;
    double frames_per_s = 0;
  };
  std::map<std::string, Module> modules_;
};

struct ViewOptions {
  int trail_length = 12;  // centres kept per track
};

// Draws frames: the image with its tracks (trails kept across the frames it
// is given, in order), and below it a bar with the frame line and the status
// lines. The image keeps its pixel coordinates: a box at (x, y) in TRACKS is
// at (x, y) in the picture.
class FrameRenderer {
 public:
  explicit FrameRenderer(const ViewOptions& options) : trails_(options.trail_length) {}

  // `tracks`: null when the frame has none (dropped, or not yet computed).
  // `note` goes on the frame line (e.g. "PAUSED").
  cv::Mat render(const cv::Mat& image, int frame, const pipeline::TrackFrame* tracks, const StatusBoard& status,
                 const std::string& note);

  static constexpr int kLineHeight = 18;

 private:
  nodes::TrackTrails trails_;
};

}  // namespace odamot::view
