#include "odamot/pipeline/params.hpp"

#include <stdexcept>

namespace odamot::pipeline {

Mode parseMode(const std::string& name) {
  if (name == "odamot") return Mode::kOdamot;
  if (name == "cit") return Mode::kCit;
  if (name == "cft") return Mode::kCft;
  if (name == "sort") return Mode::kSort;
  throw std::invalid_argument("unknown tracker mode '" + name + "' (expected odamot, cit, cft or sort)");
}

std::string modeName(Mode mode) {
  switch (mode) {
    case Mode::kOdamot:
      return "odamot";
    case Mode::kCit:
      return "cit";
    case Mode::kCft:
      return "cft";
    case Mode::kSort:
      return "sort";
  }
  return "?";
}

DetectorParams DetectorParams::fromConfig(const ConfigSection& s) {
  DetectorParams p;
  s.read("model", p.model);
  if (p.model != "heads") p.model = s.resolvePath(p.model);
  s.read("category", p.category, {"pedestrian", "car"});
  s.read("calibration", p.calibration);
  if (p.calibration.size() < 2 || p.calibration.size() % 2 != 0) {
    throw ConfigError(s.where("calibration") + ": expected pairs of numbers [a, b, ...], got " +
                      std::to_string(p.calibration.size()) + " numbers");
  }
  p.heads = detector::HeadImportParams::fromConfig(s.section("heads", true));
  s.finish();
  return p;
}

FeatureStageParams FeatureStageParams::fromConfig(const ConfigSection& s) {
  FeatureStageParams p;
  s.read("extractor", p.extractor, {"fhog", "minifv", "cnn"});
  p.fhog = features::FhogParams::fromConfig(s.section("fhog", true));
  // minifv and cnn need their model files; their sections are read only
  // when they are used.
  if (p.extractor == "minifv") {
    p.minifv = features::MiniFvParams::fromConfig(s.section("minifv"));
  } else if (s.has("minifv")) {
    s.section("minifv");
  }
  if (p.extractor == "cnn") {
    p.cnn = features::CnnParams::fromConfig(s.section("cnn"));
  } else if (s.has("cnn")) {
    s.section("cnn");
  }
  p.proposals = proposals::ProposalParams::fromConfig(s.section("proposals", true));
  s.finish();
  return p;
}

TrackerStageParams TrackerStageParams::fromConfig(const ConfigSection& s) {
  TrackerStageParams p;
  p.odamot = tracking::TrackerParams::fromConfig(s.section("odamot", true));
  p.sort = tracking::SortParams::fromConfig(s.section("sort", true));
  s.read("sort_detection_score", p.sort_detection_score, {"category", "proposal"});
  s.read("sort_detection_threshold", p.sort_detection_threshold, Range<double>{0.0, 1.0});
  s.read("sort_detection_nms_iou", p.sort_detection_nms_iou, Range<double>{0.0, 1.0});
  s.finish();
  return p;
}

RuntimeParams RuntimeParams::fromConfig(const ConfigSection& s) {
  RuntimeParams p;
  s.read("opencv_threads", p.opencv_threads, Range<int>{1, 256});
  s.read("pipeline_threads", p.pipeline_threads, Range<int>{1, 2});
  s.finish();
  return p;
}

PipelineParams PipelineParams::load(const std::string& path, const std::vector<std::string>& overrides) {
  return fromConfig(ConfigSection::loadFile(path, overrides));
}

PipelineParams PipelineParams::fromConfig(const ConfigSection& root) {
  PipelineParams p;
  std::string mode = modeName(p.mode);
  root.read("mode", mode, {"odamot", "cit", "cft", "sort"});
  p.runtime = RuntimeParams::fromConfig(root.section("runtime", true));
  p.detector = DetectorParams::fromConfig(root.section("detector", true));
  p.features = FeatureStageParams::fromConfig(root.section("features", true));
  p.flow = flow::FlowParams::fromConfig(root.section("flow", true));
  p.tracker = TrackerStageParams::fromConfig(root.section("tracker", true));
  p.learner = learning::LearnerParams::fromConfig(root.section("learner", true));
  root.finish();
  // The heads and their proposals exist only with the network that has them.
  if (p.features.extractor != "cnn") {
    if (p.detector.model == "heads") {
      throw ConfigError(root.section("detector").where("model") +
                        ": 'heads' are the cnn network's; features.extractor is '" + p.features.extractor + "'");
    }
    if (p.features.proposals.method == "yolo_heads") {
      throw ConfigError(root.section("features").section("proposals").where("method") +
                        ": yolo_heads needs features.extractor cnn, not '" + p.features.extractor + "'");
    }
  }
  p.setMode(parseMode(mode));
  return p;
}

void PipelineParams::setMode(Mode m) {
  mode = m;
  learner.warm_start = m == Mode::kOdamot || m == Mode::kCit;
  learner.multi_task = m == Mode::kOdamot;
  learner.adapt_category = m == Mode::kOdamot;
}

}  // namespace odamot::pipeline
