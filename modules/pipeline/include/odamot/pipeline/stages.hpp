#pragma once

#include <memory>
#include <optional>

#include <opencv2/core.hpp>

#include "odamot/detector/linear_model.hpp"
#include "odamot/features/darknet.hpp"
#include "odamot/features/extractor.hpp"
#include "odamot/flow/optical_flow.hpp"
#include "odamot/learning/multi_task_learner.hpp"
#include "odamot/pipeline/frames.hpp"
#include "odamot/pipeline/params.hpp"
#include "odamot/proposals/proposal.hpp"
#include "odamot/tracking/sort_tracker.hpp"
#include "odamot/tracking/tracker.hpp"

namespace odamot::pipeline {

// The generic detector of `params`, validated against the pooler; DPM models
// get the configured calibration, "heads" are imported from the cnn pooler's
// network files (features::CnnPooler or CnnExtractor; InputError otherwise).
detector::CategoryModel loadGenericDetector(const DetectorParams& params, const features::FeaturePooler& pooler);

// The profile's feature extractor, for the features stage (cnn: with the
// network). Load it once per process and share it.
std::shared_ptr<const features::FeatureExtractor> createExtractor(const FeatureStageParams& params);
// What the tracker and the learner pool with: the extractor itself for fhog
// and minifv, the model files without the network for cnn (features::CnnPooler).
std::shared_ptr<const features::FeaturePooler> createPooler(const FeatureStageParams& params);

// MODELS(-1): the generic detector's models before any frame (header frame
// -1), exactly as the learner starts from them (a DPM calibration folded into
// the weights, counts N_bar(t0) = learner.category_prior_count), so the
// tracker can compute them from its profile instead of waiting for a message.
// Loads the detector and checks it against `pooler`.
ModelFrame initialModels(const PipelineParams& params, const features::FeaturePooler& pooler,
                         const std::string& sequence = "");

// Per window of `negatives`, the proposal method's own score
// (Proposal::objectness) of the proposal with that very box (the tracker
// copies its far negatives from the proposals, box for box; the highest if
// several share it), NaN for a window that is no proposal: what
// learning::TargetSamples::negative_proposal_scores holds.
std::vector<double> negativeProposalScores(const std::vector<proposals::Proposal>& proposals,
                                           const std::vector<Box>& negatives);

// Proposals and the dense feature map of a frame (process `features`).
class FeatureStage {
 public:
  FeatureStage(const PipelineParams& params, std::shared_ptr<const features::FeatureExtractor> extractor);
  FeatureFrame process(const FrameHeader& header, const cv::Mat& image) const;
  const features::FeatureExtractor& extractor() const { return *extractor_; }

 private:
  std::shared_ptr<const features::FeatureExtractor> extractor_;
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
  TrackerStage(const PipelineParams& params, std::shared_ptr<const features::FeaturePooler> pooler);
  TrackFrame process(const FeatureFrame& features, const FlowFrame& flow, const ModelFrame& models);
  // What the tracker pools windows with.
  const features::FeaturePooler& pooler() const { return *pooler_; }
  // The state after the last frame (the ODAMOT tracker's and the SORT
  // baseline's), for a restarted tracker; restoreState() throws CheckpointError.
  void saveState(CheckpointWriter& out) const;
  void restoreState(CheckpointReader& in);

 private:
  Mode mode_;
  TrackerStageParams params_;
  std::shared_ptr<const features::FeaturePooler> pooler_;
  // The detection heads the category components were imported from
  // (detector.model heads), whose boxes the tracker may decode; else null.
  const std::vector<features::YoloHead>* heads_ = nullptr;
  tracking::Tracker tracker_;
  tracking::SortTracker sort_;
};

// The learner and category adapter (process `learner`): FEATURES(t), SAMPLES(t) -> MODELS(t).
class LearnerStage {
 public:
  LearnerStage(const PipelineParams& params, std::shared_ptr<const features::FeaturePooler> pooler);
  ModelFrame process(const FeatureFrame& features, const TrackFrame& tracks);
  const features::FeaturePooler& pooler() const { return *pooler_; }
  // MODELS as the learner holds them now, under `header` (what process()
  // returned for that frame).
  ModelFrame currentModels(const FrameHeader& header) const;
  // The learner's state after the last frame, for a restarted learner;
  // restoreState() throws CheckpointError.
  void saveState(CheckpointWriter& out) const { learner_.saveState(out); }
  void restoreState(CheckpointReader& in) { learner_.restoreState(in); }

 private:
  std::shared_ptr<const features::FeaturePooler> pooler_;
  learning::MultiTaskLearner learner_;
};

}  // namespace odamot::pipeline
