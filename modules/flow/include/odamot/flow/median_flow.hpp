#pragma once

#include <optional>

#include <opencv2/core.hpp>

#include "odamot/common/box.hpp"
#include "odamot/flow/flow_field.hpp"

namespace odamot::flow {

// Robust velocity of the target in `box` (paper §4.1: median filtering of the
// dense flow): the per-component median of the samples whose centres lie in
// the box, clipped to the image. A box smaller than one sample uses the sample
// under its centre. Returns nullopt for an empty or invalid box, or one that
// lies entirely outside the image. Even counts average the two middle values.
std::optional<cv::Point2f> medianFlow(const FlowField& flow, const Box& box);

}  // namespace odamot::flow
