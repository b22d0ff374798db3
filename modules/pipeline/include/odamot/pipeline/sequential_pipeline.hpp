#pragma once

#include <functional>

#include "odamot/io/sequence_source.hpp"
#include "odamot/pipeline/stages.hpp"

namespace odamot::pipeline {

// Every stage of the process graph, run in memory, frame by frame, in the
// order the multi-process lockstep run uses: features and flow of frame t,
// the tracker with MODELS(t-1), then the learner. Its output equals the
// multi-process output on the same input and config. The stages share one
// feature extractor (for cnn: one network).
class SequentialPipeline {
 public:
  explicit SequentialPipeline(const PipelineParams& params);

  // Called after each frame with its stage outputs.
  using FrameCallback = std::function<void(const FeatureFrame&, const TrackFrame&, const ModelFrame&)>;
  // Runs the whole source; returns the number of frames.
  int run(io::SequenceSource& source, const FrameCallback& on_frame);

 private:
  PipelineParams params_;
  std::shared_ptr<const features::FeatureExtractor> extractor_;
  FeatureStage features_;
  FlowStage flow_;
  TrackerStage tracker_;
  LearnerStage learner_;
};

}  // namespace odamot::pipeline
