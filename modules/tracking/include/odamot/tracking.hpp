#pragma once

// Umbrella header of odamot::tracking: the per-target particle filter, the
// ODAMOT tracker (paper §4, Algorithm 1) and the SORT-style baseline.
#include "odamot/tracking/appearance_scorer.hpp"
#include "odamot/tracking/detections.hpp"
#include "odamot/tracking/linear_appearance_scorer.hpp"
#include "odamot/tracking/particle_filter.hpp"
#include "odamot/tracking/sort_tracker.hpp"
#include "odamot/tracking/tracked_object.hpp"
#include "odamot/tracking/tracker.hpp"
