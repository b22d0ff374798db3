#pragma once

// Checks that what another process sent was computed with this node's
// profile: the same feature kind and parameters, models that fit its
// templates.

#include "odamot/features/extractor.hpp"
#include "odamot/pipeline/frames.hpp"

namespace odamot::nodes {

// Throw MessageError unless `pooler` (the node's own, from its profile) can
// pool this map (same feature kind and parameters), or score with these models
// (same kind, every model's dimension that of its template geometry): a
// producer started with another profile.
void requireCompatible(const pipeline::FeatureFrame& frame, const features::FeaturePooler& pooler);
void requireCompatible(const pipeline::ModelFrame& frame, const features::FeaturePooler& pooler);

}  // namespace odamot::nodes
