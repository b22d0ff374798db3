#pragma once

#include <functional>
#include <memory>

#include "odamot/io/sequence_source.hpp"
#include "odamot/pipeline/stages.hpp"

namespace odamot::pipeline {

// Every stage of the process graph, run in memory, frame by frame, with the
// data flow of the multi-process lockstep run: features and flow of frame t,
// the tracker with MODELS(t-1), then the learner. Its output equals the
// multi-process output on the same input and config. The stages share one
// feature extractor (for cnn: one network).
//
// runtime.pipeline_threads picks how the stages are scheduled, never what
// they compute: 1 runs them one after the other on the caller's thread; 2
// runs the features stage of frame t+1 on a worker thread while the caller's
// thread does flow, tracker and learner of frame t (only the image goes into
// the features stage, so it can run ahead; the tracker still waits for
// MODELS(t-1)). Each stage sees the same inputs in the same order either way,
// so the outputs are byte-identical (InMemoryPipeline tests, run_determinism).
class InMemoryPipeline {
 public:
  explicit InMemoryPipeline(const PipelineParams& params);

  // Called after each frame, in frame order and on the caller's thread, with
  // its stage outputs.
  using FrameCallback = std::function<void(const FeatureFrame&, const TrackFrame&, const ModelFrame&)>;
  // Runs the whole source; returns the number of frames. An exception of any
  // stage is rethrown here (with pipeline_threads 2, once the worker stopped).
  int run(io::SequenceSource& source, const FrameCallback& on_frame);

  // CPU seconds of the last run() on the threads that ran the stages: the
  // features stage, and the caller's thread without it (reading the source,
  // flow, tracker, learner, the callback). With pipeline_threads 2 each is
  // one thread's, so the larger over the frames bounds the frame rate an idle
  // machine with two cores can reach, whatever the load when measured.
  // OpenCV's own workers (opencv_threads > 1) are counted in neither.
  struct StageCpu {
    double features_s = 0;
    double others_s = 0;
  };
  const StageCpu& lastRunCpu() const { return cpu_; }

 private:
  int runSequential(io::SequenceSource& source, const FrameCallback& on_frame);
  int runOverlapped(io::SequenceSource& source, const FrameCallback& on_frame);
  // Tracker and learner of frame t: `models` goes in as MODELS(t-1) and
  // comes out as MODELS(t).
  void finishFrame(const FeatureFrame& features, const FlowFrame& flow, ModelFrame& models,
                   const FrameCallback& on_frame);

  PipelineParams params_;
  std::shared_ptr<const features::FeatureExtractor> extractor_;
  FeatureStage features_;
  FlowStage flow_;
  TrackerStage tracker_;
  LearnerStage learner_;
  StageCpu cpu_;
};

}  // namespace odamot::pipeline
