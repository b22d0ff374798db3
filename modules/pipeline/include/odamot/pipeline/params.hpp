#pragma once

#include <string>

#include "odamot/common/config.hpp"
#include "odamot/detector/head_import.hpp"
#include "odamot/features/cnn.hpp"
#include "odamot/features/fhog.hpp"
#include "odamot/features/minifv.hpp"
#include "odamot/flow/optical_flow.hpp"
#include "odamot/learning/multi_task_learner.hpp"
#include "odamot/proposals/factory.hpp"
#include "odamot/tracking/sort_tracker.hpp"
#include "odamot/tracking/tracker.hpp"

namespace odamot::pipeline {

// The tracker variants of the paper's Table 2, plus the SORT-style baseline.
enum class Mode { kOdamot, kCit, kCft, kSort };
Mode parseMode(const std::string& name);  // "odamot", "cit", "cft", "sort"
std::string modeName(Mode mode);

// Section `detector`: the generic pre-trained category detector w(t0).
struct DetectorParams {
  // A DPM model in OpenCV's cv::dpm XML format (root filters are used), a
  // model file of odamot-pretrain (.yaml), both relative to the config file,
  // or "heads": the detection heads of the cnn features' network (`heads`).
  std::string model = "/usr/share/doc/opencv-doc/examples/dpm/data/inriaperson.xml";
  // The category the model detects (KITTI class name: "pedestrian", "car").
  std::string category = "pedestrian";
  // Platt calibration of imported DPM margins, P = sigma(a s + b): one pair
  // [a, b] for every component, or [a0, b0, a1, b1, ...] one per component
  // (fitted by `odamot-pretrain calibrate`). Model files carry their own.
  std::vector<double> calibration{1.0, 0.0};
  // model "heads": the COCO class, the score and the template of the import.
  detector::HeadImportParams heads;

  static DetectorParams fromConfig(const ConfigSection& section);
};

// Section `features`: the proposals+features process.
struct FeatureStageParams {
  // "fhog" (DPM-compatible HOG), "minifv" (the paper's mini Fisher vector) or
  // "cnn" (the maps of a COCO-trained YOLO's detection heads).
  std::string extractor = "fhog";
  features::FhogParams fhog;
  features::MiniFvParams minifv;
  features::CnnParams cnn;
  proposals::ProposalParams proposals;

  static FeatureStageParams fromConfig(const ConfigSection& section);
};

// Section `tracker`.
struct TrackerStageParams {
  tracking::TrackerParams odamot;
  tracking::SortParams sort;
  // SORT-style baseline: the generic detector's detections on the proposals,
  // scored by "category" (P of the category model at the box, the linear
  // detector the other modes start from) or "proposal" (the proposal method's
  // own score: YOLO's sigmoid(objectness) * sigmoid(class logit) for
  // yolo_heads, which is what a user would threshold).
  std::string sort_detection_score = "category";
  double sort_detection_threshold = 0.6;
  double sort_detection_nms_iou = 0.3;

  static TrackerStageParams fromConfig(const ConfigSection& section);
};

// Section `runtime`: what every process shares.
struct RuntimeParams {
  // OpenCV's worker threads (cv::setNumThreads); fixed so results never
  // depend on the machine.
  int opencv_threads = 1;
  // odamot-run's stage threads (InMemoryPipeline): 1 runs the stages one
  // after the other; 2 runs the features of frame t+1 on a second thread
  // while flow, tracker and learner do frame t. Same outputs either way, byte
  // for byte; the nodes of the process set, one stage each, ignore it.
  int pipeline_threads = 2;

  static RuntimeParams fromConfig(const ConfigSection& section);
};

// A whole profile (config/<profile>.yaml). Every process reads the same file
// and uses its own sections.
struct PipelineParams {
  Mode mode = Mode::kOdamot;
  RuntimeParams runtime;
  DetectorParams detector;
  FeatureStageParams features;
  flow::FlowParams flow;
  TrackerStageParams tracker;
  learning::LearnerParams learner;

  // Reads every section; `mode:` at the top level selects the variant.
  // `overrides` are "dotted.key=value" settings applied over the file.
  static PipelineParams load(const std::string& path, const std::vector<std::string>& overrides = {});
  static PipelineParams fromConfig(const ConfigSection& root);
  // Sets the learner's switches for a variant (CIT: warm start only; CFT:
  // none; ODAMOT: all three). The only way to set them: a profile's learner
  // section may not name them (LearnerParams::fromConfig).
  void setMode(Mode m);
};

}  // namespace odamot::pipeline
