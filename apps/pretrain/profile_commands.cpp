#include "profile_commands.hpp"

#include <cstdio>
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/core/utility.hpp>
#include <opencv2/videoio.hpp>

#include "datasets.hpp"
#include "odamot/detector/average_precision.hpp"
#include "odamot/detector/head_import.hpp"
#include "odamot/features/cnn.hpp"
#include "odamot/pipeline/stages.hpp"
#include "odamot/tracking/linear_appearance_scorer.hpp"
#include "training.hpp"

namespace odamot::pretrain {
namespace {

pipeline::PipelineParams profileOf(const CommandLine& o) {
  pipeline::PipelineParams params = pipeline::PipelineParams::load(o.required("config"), o.all("set"));
  cv::setNumThreads(params.runtime.opencv_threads);
  return params;
}

// Detections of one image, best first after greedy NMS.
std::vector<detector::ScoredBox> bestAfterNms(int image, const std::vector<Box>& boxes,
                                              const std::vector<double>& scores) {
  constexpr double kNmsIou = 0.5;
  constexpr int kMaxDetections = 300;
  std::vector<detector::ScoredBox> out;
  for (const int k : nonMaximumSuppression(boxes, scores, kNmsIou, kMaxDetections)) {
    out.push_back({image, boxes[k], scores[k]});
  }
  return out;
}

void printAp(const std::string& name, const std::vector<detector::ImageGroundTruth>& truth,
             const std::vector<detector::ScoredBox>& detections) {
  const detector::PrecisionRecall ap5 = detector::averagePrecision(truth, detections, 0.5);
  const detector::PrecisionRecall ap7 = detector::averagePrecision(truth, detections, 0.7);
  std::printf("| %s | %zu | %d | %.3f | %.3f | %.3f |\n", name.c_str(), truth.size(), ap5.ground_truth,
              ap5.average_precision, ap7.average_precision, ap5.max_recall);
}

}  // namespace

int commandProfileAp(const CommandLine& o) {
  const pipeline::PipelineParams params = profileOf(o);
  const auto extractor = pipeline::createExtractor(params.features);
  const pipeline::FeatureStage stage(params, extractor);
  const pipeline::ModelFrame models = pipeline::initialModels(params, *extractor);
  std::printf("| source | images | objects | AP@0.5 | AP@0.7 | recall@0.5 |\n|---|---|---|---|---|---|\n");
  for (const std::string& spec : o.all("source")) {
    const std::vector<LabeledImage> images = loadLabeledImages(spec, GroundTruthRules{}, o.integerAtLeast("every", 1));
    std::vector<detector::ImageGroundTruth> truth;
    std::vector<detector::ScoredBox> category, own;
    for (size_t i = 0; i < images.size(); ++i) {
      const FrameHeader header{0, "ap", static_cast<int>(i)};
      const pipeline::FeatureFrame frame = stage.process(header, readImage(images[i].path));
      const tracking::LinearAppearanceScorer scorer(*extractor, frame.map, models.models);
      const std::vector<Box> boxes = frame.proposalBoxes();
      std::vector<double> p, objectness;
      for (const tracking::CategoryScore& s : scorer.scoreCategory(boxes, frame.proposalComponents())) {
        p.push_back(s.probability);
      }
      for (const proposals::Proposal& q : frame.proposals) objectness.push_back(q.objectness);
      const int image = static_cast<int>(i);
      for (const auto& d : bestAfterNms(image, boxes, p)) category.push_back(d);
      for (const auto& d : bestAfterNms(image, boxes, objectness)) own.push_back(d);
      truth.push_back({images[i].objects, images[i].ignored});
    }
    printAp(spec + " (category model)", truth, category);
    printAp(spec + " (" + params.features.proposals.method + " own score)", truth, own);
  }
  return 0;
}

int commandDistill(const CommandLine& o) {
  const pipeline::PipelineParams params = profileOf(o);
  if (params.features.extractor != "cnn") {
    throw std::invalid_argument("distill fits the cnn heads' score; the profile's features are '" +
                                params.features.extractor + "'");
  }
  const features::CnnExtractor extractor(params.features.cnn);
  detector::HeadScoreFit fit(extractor.pooler().model(), params.detector.heads.coco_class);
  const int every = o.integerAtLeast("every", 1), max_frames = o.integerAtLeast("max-frames", -1);
  if (every < 1) throw std::invalid_argument("--every must be >= 1");
  int frames = 0;
  for (const std::string& spec : o.all("source")) {
    if (spec.rfind("video:", 0) == 0) {
      cv::VideoCapture video(spec.substr(6));
      if (!video.isOpened()) throw std::invalid_argument("cannot open the video of " + spec);
      cv::Mat image;
      for (int index = 0; video.read(image) && (max_frames < 0 || frames < max_frames); ++index) {
        if (index % every != 0) continue;
        fit.add(extractor.computeMap(image));
        ++frames;
      }
      continue;
    }
    // Labelled sets serve as unlabelled frames: only YOLO's own scores are used.
    for (const LabeledImage& image : loadLabeledImages(spec, GroundTruthRules{}, every)) {
      if (max_frames >= 0 && frames >= max_frames) break;
      fit.add(extractor.computeMap(readImage(image.path)));
      ++frames;
    }
  }
  const std::array<double, 3> score = fit.fit();
  std::printf("%d frames, %zu cells x anchors of class '%s'\nscore: [%.4f, %.4f, %.4f]\n", frames, fit.samples(),
              params.detector.heads.coco_class.c_str(), score[0], score[1], score[2]);
  return 0;
}

}  // namespace odamot::pretrain
