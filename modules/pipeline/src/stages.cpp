#include "odamot/pipeline/stages.hpp"

#include <algorithm>
#include <array>
#include <exception>
#include <limits>
#include <map>
#include <stdexcept>

#include <opencv2/core/utility.hpp>

#include "odamot/common/error.hpp"
#include "odamot/detector/dpm_import.hpp"
#include "odamot/detector/head_import.hpp"
#include "odamot/detector/model_file.hpp"
#include "odamot/features/cnn.hpp"
#include "odamot/features/fhog.hpp"
#include "odamot/features/minifv.hpp"
#include "odamot/proposals/factory.hpp"
#include "odamot/tracking/linear_appearance_scorer.hpp"

namespace odamot::pipeline {
namespace {

bool endsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

features::DescriptorMatrix poolOrEmpty(const features::FeaturePooler& pooler, const features::FeatureMap& map,
                                       const std::vector<Box>& boxes, const features::TemplateGeometry& geometry) {
  if (boxes.empty()) return features::DescriptorMatrix(0, pooler.dimension(geometry));
  return pooler.pool(map, boxes, geometry);
}

// The model files behind a cnn pooler or extractor, or null for other features.
const features::CnnPooler* cnnPoolerOf(const features::FeaturePooler& pooler) {
  if (const auto* p = dynamic_cast<const features::CnnPooler*>(&pooler)) return p;
  if (const auto* e = dynamic_cast<const features::CnnExtractor*>(&pooler)) return &e->pooler();
  return nullptr;
}

// TRACKS and SAMPLES as they travel: the tracker's own state keeps full precision.
void roundToWirePrecision(TrackFrame& frame) {
  for (tracking::TrackedObject& t : frame.tracks) {
    t.box = toWirePrecision(t.box);
    t.score = toWirePrecision(t.score);
  }
  for (tracking::SampleBoxes& s : frame.samples) {
    for (Box& b : s.positives) b = toWirePrecision(b);
    for (Box& b : s.negatives) b = toWirePrecision(b);
  }
}

// MODELS as the learner holds them after `header`'s frame.
ModelFrame modelFrameOf(const learning::MultiTaskLearner& learner, const FrameHeader& header) {
  ModelFrame out;
  out.header = header;
  out.models.category = learner.categoryModels();
  out.models.targets = learner.targetModels();
  for (std::size_t c = 0; c < out.models.category.size(); ++c) {
    out.category_counts.push_back(learner.categoryCount(static_cast<int>(c)));
  }
  return out;
}

// Each proposal's own score as the SORT baseline's detection probability.
std::vector<tracking::CategoryScore> asCategoryScores(const std::vector<double>& scores,
                                                      const std::vector<int>& components) {
  std::vector<tracking::CategoryScore> out;
  out.reserve(scores.size());
  for (std::size_t j = 0; j < scores.size(); ++j) out.push_back({scores[j], std::max(components[j], 0)});
  return out;
}

}  // namespace

detector::CategoryModel loadGenericDetector(const DetectorParams& params, const features::FeaturePooler& pooler) {
  detector::CategoryModel model;
  if (params.model == "heads") {
    const features::CnnPooler* cnn = cnnPoolerOf(pooler);
    if (cnn == nullptr) {
      throw InputError("detector.model: 'heads' needs the cnn features, the profile's are '" + pooler.kind() + "'");
    }
    model = detector::importYoloHeads(cnn->model(), cnn->paramsHash(), params.category, params.heads);
  } else if (endsWith(params.model, ".xml")) {
    model = detector::importDpmModel(params.model, params.category).model;
    const std::size_t pairs = params.calibration.size() / 2;
    if (pairs != 1 && pairs != model.components.size()) {
      throw InputError(params.model, 0,
                       "detector.calibration has " + std::to_string(pairs) + " pairs, the model " +
                           std::to_string(model.components.size()) + " components");
    }
    for (std::size_t c = 0; c < model.components.size(); ++c) {
      const std::size_t k = pairs == 1 ? 0 : c;
      model.components[c].calibration = detector::Calibration{params.calibration[2 * k], params.calibration[2 * k + 1]};
    }
  } else {
    model = detector::loadModelFile(params.model);
  }
  try {
    model.validate(pooler);
  } catch (const std::invalid_argument& e) {
    throw InputError(params.model, 0, e.what());
  }
  return model;
}

std::shared_ptr<const features::FeatureExtractor> createExtractor(const FeatureStageParams& params) {
  if (params.extractor == "minifv") return std::make_shared<features::MiniFvExtractor>(params.minifv);
  if (params.extractor == "cnn") return std::make_shared<features::CnnExtractor>(params.cnn);
  return std::make_shared<features::FhogExtractor>(params.fhog);
}

std::shared_ptr<const features::FeaturePooler> createPooler(const FeatureStageParams& params) {
  if (params.extractor == "cnn") return std::make_shared<features::CnnPooler>(params.cnn);
  return createExtractor(params);
}

FeatureStage::FeatureStage(const PipelineParams& params, std::shared_ptr<const features::FeatureExtractor> extractor)
    : extractor_(std::move(extractor)) {
  proposals::CategoryProposalModel category;
  const std::string& method = params.features.proposals.method;
  if (method == "dense_windows") {
    category.filters = detector::gridFilters(loadGenericDetector(params.detector, *extractor_));
  } else if (method == "yolo_heads") {
    const features::CnnPooler* cnn = cnnPoolerOf(*extractor_);
    if (cnn == nullptr) throw InputError("proposals.method: yolo_heads needs the cnn features");
    category.heads = cnn->model().heads;
    category.class_index = cnn->model().classIndex(params.detector.heads.coco_class);
  }
  proposer_ = proposals::createProposalGenerator(params.features.proposals, std::move(category));
}

FeatureFrame FeatureStage::process(const FrameHeader& header, const cv::Mat& image) const {
  FeatureFrame out;
  out.header = header;
  out.image_width = image.cols;
  out.image_height = image.rows;
  const features::FeatureMap raw = extractor_->computeMap(image);
  // The proposals, and the map's int16 round trip, both only read `raw`:
  // with two or more OpenCV threads they run side by side, each computed
  // exactly as alone, so the frame is the same for any thread count.
  std::exception_ptr failure[2];
  cv::parallel_for_(
      cv::Range(0, 2),
      [&](const cv::Range& parts) {
        for (int part = parts.start; part < parts.end; ++part) {
          try {
            if (part == 0) {
              out.proposals = proposer_->propose({image, &raw, static_cast<uint64_t>(header.frame)});
            } else {
              out.quantized = features::quantize(raw);
              out.decode();
            }
          } catch (...) {
            failure[part] = std::current_exception();
          }
        }
      },
      2);
  for (const std::exception_ptr& f : failure) {
    if (f) std::rethrow_exception(f);
  }
  for (proposals::Proposal& p : out.proposals) {
    p.box = toWirePrecision(p.box);
    p.objectness = toWirePrecision(p.objectness);
  }
  return out;
}

FlowStage::FlowStage(const flow::FlowParams& params) : flow_(params) {}

FlowFrame FlowStage::process(const FrameHeader& header, const cv::Mat& image) {
  FlowFrame out;
  out.header = header;
  if (!previous_.empty() && previous_frame_ == header.frame - 1) {
    out.previous_frame = previous_frame_;
    out.quantized = flow::quantize(flow_.compute(previous_, image), flow_.params().message_step,
                                   static_cast<float>(flow_.params().message_scale));
  }
  out.decode();
  previous_ = image.clone();
  previous_frame_ = header.frame;
  return out;
}

TrackerStage::TrackerStage(const PipelineParams& params, std::shared_ptr<const features::FeaturePooler> pooler)
    : mode_(params.mode),
      params_(params.tracker),
      pooler_(std::move(pooler)),
      tracker_(params.tracker.odamot),
      sort_(params.tracker.sort) {
  const features::CnnPooler* cnn = cnnPoolerOf(*pooler_);
  if (params.detector.model == "heads" && cnn != nullptr) heads_ = &cnn->model().heads;
}

TrackFrame TrackerStage::process(const FeatureFrame& features, const FlowFrame& flow, const ModelFrame& models) {
  TrackFrame out;
  out.header = features.header;
  const tracking::LinearAppearanceScorer scorer(*pooler_, features.map, models.models, heads_);
  const std::vector<Box> boxes = features.proposalBoxes();
  const std::vector<int> components = features.proposalComponents();
  if (mode_ == Mode::kSort) {
    const std::vector<tracking::Detection> detections = tracking::detectionsAbove(
        boxes,
        params_.sort_detection_score == "proposal" ? asCategoryScores(features.proposalScores(), components)
                                                   : scorer.scoreCategory(boxes, components),
        params_.sort_detection_threshold, params_.sort_detection_nms_iou);
    out.tracks = sort_.update(detections);
    roundToWirePrecision(out);
    return out;
  }
  const tracking::FrameInput input{features.header.frame,
                                   features.image_width,
                                   features.image_height,
                                   boxes,
                                   flow.previous_frame >= 0 ? &flow.field : nullptr,
                                   components,
                                   features.proposalScores()};
  tracking::FrameOutput result = tracker_.update(input, scorer);
  out.tracks = std::move(result.tracks);
  out.samples = std::move(result.samples);
  roundToWirePrecision(out);
  return out;
}

void TrackerStage::saveState(CheckpointWriter& out) const {
  tracker_.saveState(out);
  sort_.saveState(out);
}

void TrackerStage::restoreState(CheckpointReader& in) {
  tracker_.restoreState(in);
  sort_.restoreState(in);
}

std::vector<double> negativeProposalScores(const std::vector<proposals::Proposal>& proposals,
                                           const std::vector<Box>& negatives) {
  std::map<std::array<double, 4>, double> score_of;
  for (const proposals::Proposal& p : proposals) {
    const std::array<double, 4> box{p.box.x, p.box.y, p.box.w, p.box.h};
    const auto [at, inserted] = score_of.emplace(box, p.objectness);
    if (!inserted) at->second = std::max(at->second, p.objectness);
  }
  std::vector<double> scores;
  scores.reserve(negatives.size());
  for (const Box& b : negatives) {
    const auto at = score_of.find({b.x, b.y, b.w, b.h});
    scores.push_back(at == score_of.end() ? std::numeric_limits<double>::quiet_NaN() : at->second);
  }
  return scores;
}

LearnerStage::LearnerStage(const PipelineParams& params, std::shared_ptr<const features::FeaturePooler> pooler)
    : pooler_(std::move(pooler)), learner_(params.learner, loadGenericDetector(params.detector, *pooler_).components) {}

ModelFrame initialModels(const PipelineParams& params, const features::FeaturePooler& pooler,
                         const std::string& sequence) {
  // The learner's constructor is where an imported calibration is folded.
  const learning::MultiTaskLearner learner(params.learner, loadGenericDetector(params.detector, pooler).components);
  return modelFrameOf(learner, {0, sequence, -1});
}

ModelFrame LearnerStage::currentModels(const FrameHeader& header) const { return modelFrameOf(learner_, header); }

ModelFrame LearnerStage::process(const FeatureFrame& features, const TrackFrame& tracks) {
  std::vector<learning::TargetSamples> samples;
  for (const tracking::SampleBoxes& s : tracks.samples) {
    if (s.component < 0 || s.component >= static_cast<int>(learner_.categoryModels().size())) {
      throw std::invalid_argument("LearnerStage: target " + std::to_string(s.target_id) + " has component " +
                                  std::to_string(s.component));
    }
    const features::TemplateGeometry& g = learner_.categoryModels()[s.component].geometry;
    learning::TargetSamples t;
    t.target_id = s.target_id;
    t.is_new = s.is_new;
    t.has_ended = s.has_ended;
    t.component = s.component;
    t.positives = poolOrEmpty(*pooler_, features.map, s.positives, g);
    t.negatives = poolOrEmpty(*pooler_, features.map, s.negatives, g);
    if (learner_.params().category_share_detection_threshold > 0) {
      t.negative_proposal_scores = negativeProposalScores(features.proposals, s.negatives);
    }
    samples.push_back(std::move(t));
  }
  learner_.update(samples);
  return currentModels(features.header);
}

}  // namespace odamot::pipeline
