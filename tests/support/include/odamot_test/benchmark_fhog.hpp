#pragma once

// The fhog pyramids the benchmarks time (with odamot::features).

#include "odamot/features/fhog.hpp"

namespace odamot::benchmarking {

// `levels_per_octave` levels an octave, with or without the octave of
// half-size cells; the other parameters at their defaults.
inline features::FhogParams fhogParams(int levels_per_octave, bool upsampled) {
  features::FhogParams p;
  p.levels_per_octave = levels_per_octave;
  p.upsampled_octave = upsampled;
  return p;
}

}  // namespace odamot::benchmarking
