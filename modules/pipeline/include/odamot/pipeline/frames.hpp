#pragma once

#include <vector>

#include "odamot/common/header.hpp"
#include "odamot/features/feature_map.hpp"
#include "odamot/features/quantization.hpp"
#include "odamot/flow/flow_field.hpp"
#include "odamot/flow/quantized_flow.hpp"
#include "odamot/proposals/proposal.hpp"
#include "odamot/tracking/linear_appearance_scorer.hpp"
#include "odamot/tracking/tracked_object.hpp"
#include "odamot/tracking/tracker.hpp"

namespace odamot::pipeline {

// What each stage hands to the next, one value type per channel of
// docs/architecture.md. The multi-process nodes convert these to and from
// LCM messages field by field; the single-process runner passes them in
// memory. Both go through the same quantisation, so both see identical data.

// Boxes and scores travel as float32 (features_t, track_t, target_samples_t).
// The stages round what they output to it once, so that the in-memory and the
// multi-process runs compute on the same values (docs/architecture.md §5).
double toWirePrecision(double value);
Box toWirePrecision(const Box& box);

// FEATURES(t).
struct FeatureFrame {
  FrameHeader header;
  int image_width = 0;
  int image_height = 0;
  std::vector<proposals::Proposal> proposals;
  features::QuantizedMap quantized;  // what travels
  features::FeatureMap map;          // dequantize(quantized): what everyone pools from

  // Fills `map` from `quantized` (after receiving a message).
  void decode();
  std::vector<Box> proposalBoxes() const;
  // Per proposal, the category component that alone scores it (-1: all).
  std::vector<int> proposalComponents() const;
  // Per proposal, the proposal method's own score (Proposal::objectness).
  std::vector<double> proposalScores() const;
};

// FLOW(t): the flow from frame t-1 to t.
struct FlowFrame {
  FrameHeader header;
  int previous_frame = -1;  // -1: first frame, no flow
  flow::QuantizedFlow quantized;
  flow::FlowField field;  // dequantize(quantized)

  void decode();
};

// TRACKS(t) and SAMPLES(t).
struct TrackFrame {
  FrameHeader header;
  std::vector<tracking::TrackedObject> tracks;
  std::vector<tracking::SampleBoxes> samples;
};

// MODELS(t): w_bar(t) per component with N_bar(t), and w_i(t) per live target.
struct ModelFrame {
  FrameHeader header;  // frame -1 for the pre-trained models
  tracking::AppearanceModels models;
  std::vector<double> category_counts;
};

}  // namespace odamot::pipeline
