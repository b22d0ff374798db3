#pragma once

#include <cstdint>
#include <vector>

#include "odamot/common/box.hpp"
#include "odamot/common/checkpoint.hpp"
#include "odamot/common/config.hpp"
#include "odamot/flow/flow_field.hpp"

namespace odamot::tracking {

struct ParticleFilterParams {
  // N (paper §4.2: 100 is a good trade-off).
  int num_particles = 100;
  // sigma_0: relative noise, as a fraction of the box width (x, w) and height
  // (y, h), used at initialisation and divided by the number of successful
  // updates in the transition (paper §4.2).
  double initial_relative_sigma = 0.05;
  // Floor of the relative transition noise, so that a long-tracked target
  // still explores (the paper's 1/n schedule reaches 0.1 % after 50 frames).
  double min_relative_sigma = 0.01;
  // Systematic resampling when ESS < fraction * N.
  double resample_ess_fraction = 0.5;
  // Smallest particle side, pixels: particles never collapse to empty boxes.
  double min_box_side = 4.0;

  static ParticleFilterParams fromConfig(const ConfigSection& section);
};

// Bootstrap particle filter over boxes (x, y, w, h): Sequential Importance
// Sampling with systematic resampling (paper §4.1-4.2). Random draws come
// from streams keyed by (seed, target id, frame), so the result does not
// depend on the order in which targets are processed.
class ParticleFilter {
 public:
  // Particles ~ N(initial, Sigma_0) with relative sigma_0.
  ParticleFilter(const ParticleFilterParams& params, const Box& initial, uint64_t seed, int target_id, int frame);

  // Transition: x_t = x_{t-1} + v(x_{t-1}) dt + eps, with v the median flow
  // inside each particle's box (dt = one frame) and eps the relative noise
  // sigma_0 / max(1, successful updates).
  void predict(const flow::FlowField& flow, int frame);
  // Importance weights times the likelihoods (one per particle), normalised.
  // All-zero likelihoods leave the weights uniform.
  void weigh(const std::vector<double>& likelihoods);
  // Systematic resampling when the effective sample size is below the
  // configured fraction of N; returns whether it resampled.
  bool resampleIfDegenerate(int frame);
  // Weighted mean of the particles (paper §4.2).
  Box estimate() const;
  double effectiveSampleSize() const;
  // Re-centres the particles on `box` (re-initialisation of a lost target).
  void reset(const Box& box, int frame);
  void markSuccessfulUpdate() { ++successful_updates_; }
  double transitionRelativeSigma() const;

  const std::vector<Box>& particles() const { return particles_; }
  const std::vector<double>& weights() const { return weights_; }

  // Everything the next frames depend on (a restarted tracker's checkpoint):
  // the particles, their weights, the successful updates, the stream keys.
  // restoreState() checks what it reads and throws CheckpointError.
  void saveState(CheckpointWriter& out) const;
  static ParticleFilter restoreState(const ParticleFilterParams& params, CheckpointReader& in);

 private:
  ParticleFilter(const ParticleFilterParams& params, uint64_t seed, int target_id)
      : params_(params), seed_(seed), target_id_(target_id) {}
  void scatter(const Box& centre, double relative_sigma, uint64_t stream);
  Box sanitised(const Box& b) const;

  ParticleFilterParams params_;
  uint64_t seed_;
  int target_id_;
  std::vector<Box> particles_;
  std::vector<double> weights_;
  int successful_updates_ = 0;
};

}  // namespace odamot::tracking
