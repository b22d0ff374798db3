#include "odamot/tracking/particle_filter.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "odamot/common/random.hpp"
#include "odamot/flow/median_flow.hpp"
#include "random_streams.hpp"

namespace odamot::tracking {

ParticleFilterParams ParticleFilterParams::fromConfig(const ConfigSection& s) {
  ParticleFilterParams p;
  s.read("num_particles", p.num_particles, Range<int>{1, 100000});
  s.read("initial_relative_sigma", p.initial_relative_sigma, Range<double>{0.0, 1.0});
  s.read("min_relative_sigma", p.min_relative_sigma, Range<double>{0.0, 1.0});
  s.read("resample_ess_fraction", p.resample_ess_fraction, Range<double>{0.0, 1.0});
  s.read("min_box_side", p.min_box_side, Range<double>{0.1, 1e4});
  s.finish();
  return p;
}

ParticleFilter::ParticleFilter(const ParticleFilterParams& params, const Box& initial, uint64_t seed, int target_id,
                               int frame)
    : params_(params), seed_(seed), target_id_(target_id) {
  if (!initial.isValid())
    throw std::invalid_argument("ParticleFilter: invalid initial box for target " + std::to_string(target_id));
  scatter(initial, params_.initial_relative_sigma, streamOf(frame, RngStream::kScatter));
}

Box ParticleFilter::sanitised(const Box& b) const {
  const double w = std::max(b.w, params_.min_box_side), h = std::max(b.h, params_.min_box_side);
  return {b.cx() - w / 2, b.cy() - h / 2, w, h};
}

void ParticleFilter::scatter(const Box& c, double sigma, uint64_t stream) {
  Rng rng = Rng::forStream(seed_, static_cast<uint64_t>(target_id_), stream);
  particles_.resize(params_.num_particles);
  for (Box& p : particles_) {
    const double dx = rng.normal() * sigma * c.w, dy = rng.normal() * sigma * c.h;
    const double dw = rng.normal() * sigma * c.w, dh = rng.normal() * sigma * c.h;
    p = sanitised({c.x + dx, c.y + dy, c.w + dw, c.h + dh});
  }
  weights_.assign(params_.num_particles, 1.0 / params_.num_particles);
}

void ParticleFilter::reset(const Box& box, int frame) {
  scatter(box, params_.initial_relative_sigma, streamOf(frame, RngStream::kScatter));
}

double ParticleFilter::transitionRelativeSigma() const {
  return std::max(params_.initial_relative_sigma / std::max(1, successful_updates_), params_.min_relative_sigma);
}

void ParticleFilter::predict(const flow::FlowField& flow, int frame) {
  Rng rng = Rng::forStream(seed_, static_cast<uint64_t>(target_id_), streamOf(frame, RngStream::kPredict));
  const double sigma = transitionRelativeSigma();
  for (Box& p : particles_) {
    const auto v = flow::medianFlow(flow, p);
    const double vx = v ? v->x : 0.0, vy = v ? v->y : 0.0;
    const double dx = rng.normal() * sigma * p.w, dy = rng.normal() * sigma * p.h;
    const double dw = rng.normal() * sigma * p.w, dh = rng.normal() * sigma * p.h;
    p = sanitised({p.x + vx + dx, p.y + vy + dy, p.w + dw, p.h + dh});
  }
}

void ParticleFilter::weigh(const std::vector<double>& likelihoods) {
  if (likelihoods.size() != particles_.size()) {
    throw std::invalid_argument("ParticleFilter::weigh: " + std::to_string(likelihoods.size()) + " likelihoods for " +
                                std::to_string(particles_.size()) + " particles");
  }
  double total = 0;
  for (std::size_t i = 0; i < weights_.size(); ++i) {
    const double l = likelihoods[i];
    if (!(l >= 0) || !std::isfinite(l)) {
      throw std::invalid_argument("ParticleFilter::weigh: likelihood " + std::to_string(i) +
                                  " is not a finite "
                                  "non-negative number");
    }
    weights_[i] *= l;
    total += weights_[i];
  }
  if (total <= 0) {
    weights_.assign(weights_.size(), 1.0 / weights_.size());
    return;
  }
  for (double& w : weights_) w /= total;
}

double ParticleFilter::effectiveSampleSize() const {
  double s = 0;
  for (double w : weights_) s += w * w;
  return s > 0 ? 1.0 / s : 0.0;
}

bool ParticleFilter::resampleIfDegenerate(int frame) {
  const int n = static_cast<int>(particles_.size());
  if (effectiveSampleSize() >= params_.resample_ess_fraction * n) return false;
  Rng rng = Rng::forStream(seed_, static_cast<uint64_t>(target_id_), streamOf(frame, RngStream::kResample));
  const double step = 1.0 / n;
  double u = rng.uniform() * step, cumulative = weights_[0];
  std::vector<Box> resampled(n);
  int i = 0;
  for (int k = 0; k < n; ++k, u += step) {
    while (u > cumulative && i < n - 1) cumulative += weights_[++i];
    resampled[k] = particles_[i];
  }
  particles_ = std::move(resampled);
  weights_.assign(n, step);
  return true;
}

Box ParticleFilter::estimate() const {
  double x = 0, y = 0, w = 0, h = 0;
  for (std::size_t i = 0; i < particles_.size(); ++i) {
    x += weights_[i] * particles_[i].x;
    y += weights_[i] * particles_[i].y;
    w += weights_[i] * particles_[i].w;
    h += weights_[i] * particles_[i].h;
  }
  return {x, y, w, h};
}

void ParticleFilter::saveState(CheckpointWriter& out) const {
  out.u64(seed_);
  out.i32(target_id_);
  out.i32(successful_updates_);
  std::vector<double> boxes;
  boxes.reserve(particles_.size() * 4);
  for (const Box& p : particles_) boxes.insert(boxes.end(), {p.x, p.y, p.w, p.h});
  out.f64s(boxes);
  out.f64s(weights_);
}

ParticleFilter ParticleFilter::restoreState(const ParticleFilterParams& params, CheckpointReader& in) {
  const uint64_t seed = in.u64("particle filter seed");
  const int target_id = in.i32("particle filter target id", 0, 1 << 30);
  ParticleFilter filter(params, seed, target_id);
  filter.successful_updates_ = in.i32("successful updates", 0, 1 << 30);
  const std::vector<double> boxes = in.f64s("particles");
  filter.weights_ = in.f64s("particle weights");
  if (filter.weights_.size() != static_cast<std::size_t>(params.num_particles) ||
      boxes.size() != 4 * filter.weights_.size()) {
    in.fail("particle weights", std::to_string(boxes.size()) + " particle coordinates and " +
                                    std::to_string(filter.weights_.size()) + " weights, expected " +
                                    std::to_string(params.num_particles) + " particles (tracker.particle_filter)");
  }
  for (std::size_t i = 0; i < filter.weights_.size(); ++i) {
    const Box b{boxes[4 * i], boxes[4 * i + 1], boxes[4 * i + 2], boxes[4 * i + 3]};
    if (!b.isValid() || !std::isfinite(filter.weights_[i]) || filter.weights_[i] < 0) {
      in.fail("particles", "particle " + std::to_string(i) + " of target " + std::to_string(target_id) +
                               " is not a valid box with a finite non-negative weight");
    }
    filter.particles_.push_back(b);
  }
  return filter;
}

}  // namespace odamot::tracking
