#pragma once

// The conversions between the pipeline's value types (odamot::pipeline,
// frames.hpp) and the LCM messages of the process graph, field by field.
//
// Everything a consumer computes on travels exactly: the quantised feature map
// and flow (int16, as the in-memory path quantises them), the boxes and scores
// (float32, which the stages round to; pipeline::toWirePrecision), the models
// (double). What does not travel:
// - proposals::Proposal::filter and ::sampled (the dense windows'
//   diagnostics; no consumer uses them): decoded proposals have -1 and false;
// - ModelFrame::category_counts: model_set_t has one category_count, N_bar
//   summed over the components; decoded frames have no per-component counts
//   (only the learner, which keeps its own, uses them).
// Decoding throws transport::MessageError naming the field for what the
// node's per-type validation cannot see (duplicate target ids, a component
// index out of order). Whether a producer ran this node's profile is checked
// by compatibility.hpp; images are image_codec.hpp's.

#include <string>

#include <opencv2/core.hpp>

#include "odamot/features_t.hpp"
#include "odamot/flow_t.hpp"
#include "odamot/header_t.hpp"
#include "odamot/model_set_t.hpp"
#include "odamot/pipeline/frames.hpp"
#include "odamot/sample_set_t.hpp"
#include "odamot/track_list_t.hpp"

namespace odamot::nodes {

header_t toMessage(const FrameHeader& header);
FrameHeader toFrameHeader(const header_t& header);

// FEATURES(t). Throws std::invalid_argument if the frame's and its map's image
// sizes differ (only one travels).
features_t toMessage(const pipeline::FeatureFrame& frame);
// The same, the map's values moved out of `frame` instead of copied (the
// features node, which sends its frame and keeps nothing of it).
features_t toMessage(pipeline::FeatureFrame&& frame);
// The frame with its map decoded (FeatureFrame::decode).
pipeline::FeatureFrame toFeatureFrame(const features_t& msg);

// FLOW(t). The first frame of a sequence has no field; its message still
// names the image size (`image_size`, which must match the field's otherwise).
flow_t toMessage(const pipeline::FlowFrame& frame, const cv::Size& image_size);
pipeline::FlowFrame toFlowFrame(const flow_t& msg);

// TRACKS(t) and SAMPLES(t) of one TrackFrame.
track_list_t toTrackList(const pipeline::TrackFrame& frame);
sample_set_t toSampleSet(const pipeline::TrackFrame& frame);
// Tracks only (samples empty), samples only (tracks empty), or both (the two
// headers must be equal).
pipeline::TrackFrame toTrackFrame(const track_list_t& tracks);
pipeline::TrackFrame toTrackFrame(const sample_set_t& samples);
pipeline::TrackFrame toTrackFrame(const track_list_t& tracks, const sample_set_t& samples);

// MODELS(t). Throws std::invalid_argument for a model that cannot travel: one
// with a Platt calibration (the learner folds it into the weights), or models
// of several feature kinds.
model_set_t toMessage(const pipeline::ModelFrame& frame);
pipeline::ModelFrame toModelFrame(const model_set_t& msg);

}  // namespace odamot::nodes
