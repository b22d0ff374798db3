#include "odamot/tracking/sort_tracker.hpp"

#include <algorithm>

#include <Eigen/Dense>

#include "odamot/common/assignment.hpp"

namespace odamot::tracking {

SortParams SortParams::fromConfig(const ConfigSection& s) {
  SortParams p;
  s.read("iou_threshold", p.iou_threshold, Range<double>{0.0, 1.0});
  s.read("max_age", p.max_age, Range<int>{0, 1000});
  s.read("min_hits", p.min_hits, Range<int>{0, 1000});
  s.read("process_noise", p.process_noise, Range<double>{0.0, 10.0});
  s.read("velocity_noise", p.velocity_noise, Range<double>{0.0, 10.0});
  s.read("measurement_noise", p.measurement_noise, Range<double>{1e-6, 10.0});
  s.finish();
  return p;
}

Box SortTracker::Track::box() const {
  return {x[0] - x[2] / 2, x[1] - x[3] / 2, std::max(x[2], 1.0), std::max(x[3], 1.0)};
}

SortTracker::Track SortTracker::create(const Detection& d) {
  Track t;
  t.id = next_id_++;
  t.x << d.box.cx(), d.box.cy(), d.box.w, d.box.h, 0, 0, 0, 0;
  const double s = std::max(d.box.w, d.box.h);
  t.P.setZero();
  t.P.diagonal() << Eigen::Vector4d::Constant(params_.measurement_noise * s).array().square(),
      Eigen::Vector4d::Constant(10 * params_.measurement_noise * s).array().square();
  t.hits = 1;
  t.score = d.score;
  return t;
}

void SortTracker::predict(Track& t) const {
  Eigen::Matrix<double, 8, 8> F = Eigen::Matrix<double, 8, 8>::Identity();
  F.topRightCorner<4, 4>().setIdentity();
  const double s = std::max(t.x[2], t.x[3]);
  Eigen::Matrix<double, 8, 1> q;
  q << Eigen::Vector4d::Constant(params_.process_noise * s), Eigen::Vector4d::Constant(params_.velocity_noise * s);
  t.x = F * t.x;
  t.P = F * t.P * F.transpose();
  t.P.diagonal() += q.array().square().matrix();
}

void SortTracker::correct(Track& t, const Box& m) const {
  Eigen::Matrix<double, 4, 8> H = Eigen::Matrix<double, 4, 8>::Zero();
  H.leftCols<4>().setIdentity();
  const Eigen::Vector4d z(m.cx(), m.cy(), m.w, m.h);
  const double s = std::max(m.w, m.h);
  const Eigen::Matrix4d R =
      Eigen::Vector4d::Constant(params_.measurement_noise * s).array().square().matrix().asDiagonal();
  const Eigen::Matrix4d S = H * t.P * H.transpose() + R;
  const Eigen::Matrix<double, 8, 4> K = t.P * H.transpose() * S.inverse();
  t.x += K * (z - H * t.x);
  t.P = (Eigen::Matrix<double, 8, 8>::Identity() - K * H) * t.P;
}

std::vector<TrackedObject> SortTracker::update(const std::vector<Detection>& detections) {
  ++frame_;
  for (Track& t : tracks_) predict(t);

  Eigen::MatrixXd cost(tracks_.size(), detections.size());
  for (std::size_t i = 0; i < tracks_.size(); ++i) {
    for (std::size_t j = 0; j < detections.size(); ++j) cost(i, j) = 1.0 - iou(tracks_[i].box(), detections[j].box);
  }
  std::vector<char> track_matched(tracks_.size(), 0), detection_matched(detections.size(), 0);
  for (const auto& [i, j] : matchWithGate(cost, 1.0 - params_.iou_threshold)) {
    correct(tracks_[i], detections[j].box);
    tracks_[i].score = detections[j].score;
    ++tracks_[i].hits;
    tracks_[i].misses = 0;
    track_matched[i] = detection_matched[j] = 1;
  }
  for (std::size_t i = 0; i < tracks_.size(); ++i) {
    if (!track_matched[i]) ++tracks_[i].misses;
  }
  for (std::size_t j = 0; j < detections.size(); ++j) {
    if (!detection_matched[j]) tracks_.push_back(create(detections[j]));
  }
  tracks_.erase(
      std::remove_if(tracks_.begin(), tracks_.end(), [&](const Track& t) { return t.misses > params_.max_age; }),
      tracks_.end());

  std::vector<TrackedObject> out;
  for (const Track& t : tracks_) {
    if (t.misses == 0 && (t.hits >= params_.min_hits || frame_ <= params_.min_hits)) {
      out.push_back({t.id, t.box(), t.score, TrackState::kTracked});
    }
  }
  return out;
}

void SortTracker::saveState(CheckpointWriter& out) const {
  out.str("tracking::SortTracker");
  out.i32(next_id_);
  out.i32(frame_);
  out.u64(tracks_.size());
  for (const Track& t : tracks_) {
    out.i32(t.id);
    out.f64s(t.x.data(), t.x.size());
    out.f64s(t.P.data(), t.P.size());
    out.i32(t.hits);
    out.i32(t.misses);
    out.f64(t.score);
  }
}

void SortTracker::restoreState(CheckpointReader& in) {
  if (in.str("section") != "tracking::SortTracker") in.fail("section", "expected the SORT tracker's state");
  const int next_id = in.i32("next track id", 1, 1 << 30);
  const int frame = in.i32("frames", 0, 1 << 30);
  std::vector<Track> tracks;
  const uint64_t count = in.u64("tracks");
  for (uint64_t k = 0; k < count; ++k) {
    Track t;
    t.id = in.i32("track id", 1, next_id - 1);
    const std::vector<double> x = in.f64s("track state");
    const std::vector<double> p = in.f64s("track covariance");
    if (x.size() != static_cast<std::size_t>(t.x.size()) || p.size() != static_cast<std::size_t>(t.P.size())) {
      in.fail("track covariance", "expected an 8-vector and an 8 x 8 matrix");
    }
    std::copy(x.begin(), x.end(), t.x.data());
    std::copy(p.begin(), p.end(), t.P.data());
    if (!t.x.allFinite() || !t.P.allFinite()) in.fail("track covariance", "a non-finite Kalman state");
    t.hits = in.i32("track hits", 0, 1 << 30);
    t.misses = in.i32("track misses", 0, 1 << 30);
    t.score = in.f64("track score");
    tracks.push_back(t);
  }
  next_id_ = next_id;
  frame_ = frame;
  tracks_ = std::move(tracks);
}

}  // namespace odamot::tracking
