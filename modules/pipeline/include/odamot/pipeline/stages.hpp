#pragma once

#include <memory>
#include <optional>

#include <opencv2/core.hpp>

#include "odamot/detector/linear_model.hpp"
#include "odamot/features/extractor.hpp"
#include "odamot/flow/optical_flow.hpp"
#include "odamot/learning/multi_task_learner.hpp"
#include "odamot/pipeline/frames.hpp"
#include "odamot/pipeline/params.hpp"
#include "odamot/proposals/proposal.hpp"
#include "odamot/tracking/sort_tracker.hpp"
#include "odamot/tracking/tracker.hpp"

namespace odamot::pipeline {

// The generic detector of `params`, validated against the extractor; DPM
// models get the configured calibration.
detector::CategoryModel loadGenericDetector(const DetectorParams& params, const features::FeatureExtractor& extractor);
std::unique_ptr<features::FeatureExtractor> createExtractor(const FeatureStageParams& params);

// Proposals and the dense feature map of a frame (process `features`).
class FeatureStage {
 public:
  FeatureStage(const FeatureStageParams& params, const DetectorParams& detector);
  FeatureFrame process(const FrameHeader& header, const cv::Mat& image) const;
  const features::FeatureExtractor& extractor() const { return *extractor_; }

 private:
  std::unique_ptr<features::FeatureExtractor> extractor_;
  std::unique_ptr<proposals::ProposalGenerator> proposer_;
};

// Dense flow from the previous frame (process `flow`). Frames must arrive in
// order; the first one gets an empty flow.
class FlowStage {
 public:
  explicit FlowStage(const flow::FlowParams& params);
  FlowFrame process(const FrameHeader& header, const cv::Mat& image);

 private:
  flow::OpticalFlow flow_;
  cv::Mat previous_;
  int previous_frame_ = -1;
};

// The tracker (process `tracker`): FEATURES(t), FLOW(t), MODELS(t-1) -> TRACKS(t), SAMPLES(t).
class TrackerStage {
 public:
  TrackerStage(const PipelineParams& params);
  TrackFrame process(const FeatureFrame& features, const FlowFrame& flow, const ModelFrame& models);

 private:
  Mode mode_;
  TrackerStageParams params_;
  std::unique_ptr<features::FeatureExtractor> extractor_;
  tracking::Tracker tracker_;
  tracking::SortTracker sort_;
};

// The learner and category adapter (process `learner`): FEATURES(t), SAMPLES(t) -> MODELS(t).
class LearnerStage {
 public:
  LearnerStage(const PipelineParams& params);
  // MODELS(-1): the generic detector, before any frame.
  ModelFrame initialModels(const std::string& sequence) const;
  ModelFrame process(const FeatureFrame& features, const TrackFrame& tracks);

 private:
  ModelFrame snapshot(const FrameHeader& header) const;

  std::unique_ptr<features::FeatureExtractor> extractor_;
  learning::MultiTaskLearner learner_;
};

}  // namespace odamot::pipeline
