#pragma once

#include <vector>

#include <Eigen/Core>

#include "odamot/common/checkpoint.hpp"
#include "odamot/common/config.hpp"
#include "odamot/tracking/detections.hpp"
#include "odamot/tracking/tracked_object.hpp"

namespace odamot::tracking {

struct SortParams {
  // Minimum IoU between a prediction and a detection to associate them.
  double iou_threshold = 0.3;
  // Frames a track survives without a matched detection.
  int max_age = 3;
  // Matched frames before a track is output (the first frames of a sequence
  // are output at once, as in SORT).
  int min_hits = 3;
  // Kalman noise: process noise on position / size and on their velocities,
  // relative to the box size; measurement noise relative to the box size.
  double process_noise = 0.05;
  double velocity_noise = 0.01;
  double measurement_noise = 0.05;

  static SortParams fromConfig(const ConfigSection& section);
};

// A SORT-style tracker (what users typically pick instead of ODAMOT): a
// constant-velocity Kalman filter per track on (cx, cy, w, h), Hungarian
// matching on IoU against the frame's detections (odamot::matchWithGate).
class SortTracker {
 public:
  explicit SortTracker(SortParams params) : params_(params) {}

  // One frame: predict, associate, update, create, age out. Returns the
  // confirmed tracks matched in this frame.
  std::vector<TrackedObject> update(const std::vector<Detection>& detections);

  // Every track's Kalman state, hits, misses and score, the next id and the
  // frame count: a restarted tracker's checkpoint. restoreState() throws
  // CheckpointError for anything inconsistent.
  void saveState(CheckpointWriter& out) const;
  void restoreState(CheckpointReader& in);

 private:
  struct Track {
    int id;
    Eigen::Matrix<double, 8, 1> x;  // cx, cy, w, h and their velocities
    Eigen::Matrix<double, 8, 8> P;
    int hits = 0;
    int misses = 0;
    double score = 0;
    Box box() const;
  };
  void predict(Track& t) const;
  void correct(Track& t, const Box& measured) const;
  Track create(const Detection& d);

  SortParams params_;
  std::vector<Track> tracks_;
  int next_id_ = 1;
  int frame_ = 0;
};

}  // namespace odamot::tracking
