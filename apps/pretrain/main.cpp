// odamot-pretrain: the offline side of the detector.
//
//   odamot-pretrain train --uiuc <dir> --out <model.yaml> [--rows 5 --cols 12]
//       [--rounds 3] [--lambda 1] [--features fhog|minifv] [--eval]
//       [--minifv-model <minifv.yaml> --minifv-step 4]
//     Logistic regression with hard-negative mining (paper §5.2) on the UIUC
//     car crops (pos/neg TrainImages), or with --source <spec> on labelled
//     sequences (positives: ground-truth boxes; negatives: windows away from
//     them). --eval reports held-out AP on the UIUC test sets.
//     fhog: a rows x cols template, negatives mined over windows of its shape.
//     minifv (from odamot-minifv-train; no grid, geometry 0x0): negatives and
//     detections are multi-scale windows of the positives' median aspect,
//     which the model file keeps in its source text ("window aspect 2.5").
//   odamot-pretrain calibrate --model <dpm.xml|model.yaml> --category <name>
//       --source <spec> [--source ...] --out <model.yaml>
//     Fits Platt scaling per component on source-domain detections and saves
//     our model file (DPM root filters + bias + calibration).
//   odamot-pretrain ap --model <dpm.xml|model.yaml> --category <name>
//       --source <spec> [--source ...] [--every N] [--outside 0]
//     Sliding-window AP (VOC, IoU 0.5 and 0.7) of a model on labelled images;
//     --outside is how far (share of the filter) windows may hang outside.
//     minifv models (calibrate, ap) need --minifv-model; --window-aspect
//     overrides the aspect from the model's source text.
//   odamot-pretrain ap --config <profile.yaml> ... and distill --config ...:
//     a whole profile's detector (the cnn profiles'); see profile_commands.hpp.
//
// Source specs: see datasets.hpp (uiuc-test:, uiuc-scale:, kitti:, mot:).
// Deterministic: the only randomness is odamot::Rng with a fixed seed (training.cpp).

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "datasets.hpp"
#include "odamot/common/command_line.hpp"
#include "odamot/detector.hpp"
#include "odamot/features.hpp"
#include "profile_commands.hpp"
#include "training.hpp"

namespace odamot::pretrain {
namespace {

using detector::CategoryModel;
using detector::Detection;
using features::FeatureExtractor;
using features::FeatureMap;

using Options = CommandLine;

const CommandLineSpec& commandLineSpec() {
  static const CommandLineSpec spec = [] {
    CommandLineSpec s(
        "odamot-pretrain", "odamot-pretrain train|calibrate|ap|distill [options]",
        "train: logistic regression with hard-negative mining (paper section 5.2) on the UIUC car "
        "crops (--uiuc) or labelled sequences (--source). calibrate: Platt scaling per component "
        "of a model (--model) on source-domain detections. ap: sliding-window AP (VOC, IoU 0.5 and "
        "0.7) of a model on labelled images, or with --config of a whole profile's detector. distill: fits the cnn "
        "detector's score to YOLO's own on unlabelled frames (--config, --source video:FILE or a spec). "
        "Source specs: uiuc-test:DIR, uiuc-scale:DIR, "
        "kitti:..., mot:... (apps/pretrain/datasets.hpp).");
    s.option("uiuc", "DIR", "UIUC car data (TrainImages, TestImages) for train and its --eval")
        .option("out", "FILE", "the model file written by train and calibrate")
        .option("rows", "N", "train, fhog: template rows", "5")
        .option("cols", "N", "train, fhog: template columns", "12")
        .option("rounds", "N", "train: hard-negative mining rounds", std::to_string(TrainingParams{}.rounds))
        .option("lambda", "L", "train: the regulariser of equation (1)", numberText(TrainingParams{}.regression.lambda))
        .option("features", "KIND", "train: fhog or minifv", "fhog")
        .option("model", "FILE", "calibrate, ap: a DPM .xml or our model .yaml")
        .option("category", "NAME", "the model's category", "", "car for train, object for ap; calibrate needs it")
        .repeated("source", "SPEC", "labelled images")
        .option("every", "N", "use every N-th image of a source", "1")
        .option("levels-per-octave", "N", "fhog pyramid levels per octave",
                std::to_string(features::FhogParams{}.levels_per_octave))
        .option("outside", "SHARE", "ap, calibrate: how far windows may hang outside the image (share of the filter)",
                "0")
        .option("minifv-model", "FILE", "the PCA + Gaussian from odamot-minifv-train (minifv features)")
        .option("minifv-step", "N", "minifv sampling step", std::to_string(features::MiniFvParams{}.step))
        .option("window-aspect", "A", "minifv window width / height", "", "the model's source text")
        .flag("eval", "train: also report held-out AP on the UIUC test sets")
        .option("config", "FILE", "ap, distill: a pipeline profile whose detector is evaluated or fitted")
        .repeated("set", "KEY=VALUE", "ap, distill: override one profile key")
        .option("max-frames", "N", "distill: frames used of each source (-1: all)", "-1");
    return s;
  }();
  return spec;
}

Options parse(int argc, char** argv) {
  if (argc < 2) throw UsageError("expected a command: train, calibrate, ap or distill");
  if (std::string(argv[1]).rfind("-", 0) == 0) return CommandLine(commandLineSpec(), argc, argv, 1);
  return CommandLine(commandLineSpec(), argc, argv, 2);
}

features::FhogParams fhogParams(const Options& o) {
  features::FhogParams p;
  p.levels_per_octave = o.integerAtLeast("levels-per-octave", 1);
  return p;
}

std::unique_ptr<FeatureExtractor> makeExtractor(const std::string& kind, const Options& o) {
  if (kind == "fhog") return std::make_unique<features::FhogExtractor>(fhogParams(o));
  if (kind == "minifv") {
    if (!o.has("minifv-model")) {
      throw UsageError(
          "minifv features need --minifv-model <file> (the PCA + Gaussian written by "
          "odamot-minifv-train)");
    }
    features::MiniFvParams p;
    p.model = o.get("minifv-model");
    p.step = o.integerAtLeast("minifv-step", 1);
    return std::make_unique<features::MiniFvExtractor>(p);
  }
  throw UsageError("--features '" + kind + "': expected 'fhog' or 'minifv'");
}

CategoryModel loadModel(const std::string& path, const std::string& category) {
  if (std::filesystem::path(path).extension() == ".xml") {
    const detector::DpmImport dpm = detector::importDpmModel(path, category);
    int parts = 0;
    for (const int p : dpm.parts_ignored) parts += p;
    std::cerr << path << ": " << dpm.model.components.size() << " root filters imported, " << parts
              << " part filters ignored\n";
    return dpm.model;
  }
  return detector::loadModelFile(path);
}

struct Evaluated {
  std::vector<detector::ImageGroundTruth> truth;
  std::vector<detector::ScoredBox> detections;
  std::vector<int> components;  // of each detection
  std::vector<double> raw_scores;
  double seconds = 0;
};

// The candidate windows of a model: minifv scores them; fhog slides over its
// pyramid instead (detect() ignores them).
WindowShape detectionWindows(const CategoryModel& model, const Options& o) {
  if (model.feature_kind == "fhog") return fhogWindows(model.components.front().geometry);
  return minifvWindows(
      windowAspect(model, o.has("window-aspect") ? std::optional<double>(o.real("window-aspect")) : std::nullopt));
}

Evaluated runDetector(const FeatureExtractor& extractor, const CategoryModel& model,
                      const std::vector<LabeledImage>& images, const Options& o) {
  const WindowShape windows = detectionWindows(model, o);
  Evaluated e;
  const auto start = std::chrono::steady_clock::now();
  for (size_t i = 0; i < images.size(); ++i) {
    const FeatureMap map = extractor.computeMap(readImage(images[i].path));
    e.truth.push_back({images[i].objects, images[i].ignored});
    for (const Detection& d : detect(extractor, map, model, windows, o.real("outside"))) {
      e.detections.push_back({static_cast<int>(i), d.box, d.log_odds});
      e.raw_scores.push_back(d.score);
      e.components.push_back(d.component);
    }
  }
  e.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return e;
}

void printAp(const std::string& name, const Evaluated& e, size_t images) {
  const detector::PrecisionRecall ap5 = detector::averagePrecision(e.truth, e.detections, 0.5);
  const detector::PrecisionRecall ap7 = detector::averagePrecision(e.truth, e.detections, 0.7);
  std::printf("| %s | %zu | %d | %.3f | %.3f | %.3f | %.2f |\n", name.c_str(), images, ap5.ground_truth,
              ap5.average_precision, ap7.average_precision, ap5.max_recall, e.seconds / std::max<size_t>(1, images));
}

std::vector<LabeledImage> sources(const Options& o) {
  std::vector<LabeledImage> all;
  for (const std::string& spec : o.all("source")) {
    const std::vector<LabeledImage> part = loadLabeledImages(spec, GroundTruthRules{}, o.integerAtLeast("every", 1));
    all.insert(all.end(), part.begin(), part.end());
  }
  if (all.empty()) throw std::invalid_argument("no images: give --source <spec>");
  return all;
}

int commandAp(const Options& o) {
  const CategoryModel model = loadModel(o.required("model"), o.has("category") ? o.get("category") : "object");
  const auto extractor = makeExtractor(model.feature_kind, o);
  model.validate(*extractor);
  std::printf(
      "| source | images | objects | AP@0.5 | AP@0.7 | recall@0.5 | s/image |\n|---|---|---|---|---|---|---|\n");
  for (const std::string& spec : o.all("source")) {
    const std::vector<LabeledImage> images = loadLabeledImages(spec, GroundTruthRules{}, o.integerAtLeast("every", 1));
    printAp(spec, runDetector(*extractor, model, images, o), images.size());
  }
  return 0;
}

// Platt scaling per component, from the component's own detections: a
// detection is positive when it matches a counted object (IoU >= 0.5),
// negative when it overlaps nothing labelled; ambiguous ones are left out.
int commandCalibrate(const Options& o) {
  CategoryModel model = loadModel(o.required("model"), o.required("category"));
  const auto extractor = makeExtractor(model.feature_kind, o);
  model.validate(*extractor);
  const std::vector<LabeledImage> images = sources(o);
  const Evaluated e = runDetector(*extractor, model, images, o);
  const size_t components = model.components.size();
  std::vector<std::vector<double>> scores(components + 1);
  std::vector<std::vector<bool>> labels(components + 1);
  for (size_t d = 0; d < e.detections.size(); ++d) {
    const detector::ScoredBox& det = e.detections[d];
    const detector::ImageGroundTruth& t = e.truth[static_cast<size_t>(det.image)];
    double best = 0, labelled = 0;
    for (const Box& b : t.objects) best = std::max(best, iou(det.box, b));
    for (const Box& b : t.ignored) labelled = std::max(labelled, iou(det.box, b));
    labelled = std::max(labelled, best);
    if (best < 0.5 && labelled >= 0.3) continue;
    for (const size_t slot : {static_cast<size_t>(e.components[d]), components}) {
      scores[slot].push_back(e.raw_scores[d]);
      labels[slot].push_back(best >= 0.5);
    }
  }
  const auto count = [](const std::vector<bool>& l) { return std::count(l.begin(), l.end(), true); };
  const detector::Calibration pooled = detector::fitPlatt(scores[components], labels[components]);
  for (size_t c = 0; c < components; ++c) {
    const long positives = count(labels[c]);
    const long negatives = static_cast<long>(labels[c].size()) - positives;
    const bool own = positives >= 10 && negatives >= 10;
    model.components[c].calibration = own ? detector::fitPlatt(scores[c], labels[c]) : pooled;
    std::printf("component %zu (%dx%d): %ld positives, %ld negatives, a = %.4f, b = %.4f%s\n", c,
                model.components[c].geometry.rows, model.components[c].geometry.cols, positives, negatives,
                model.components[c].calibration->a, model.components[c].calibration->b,
                own ? "" : " (too few samples: fitted on all components)");
  }
  model.source += "; Platt calibration on";
  for (const std::string& spec : o.all("source")) model.source += " " + spec;
  saveModelFile(o.required("out"), model);
  std::printf("wrote %s\n", o.required("out").c_str());
  return 0;
}

std::vector<TrainingImage> trainingImages(const Options& o) {
  std::vector<TrainingImage> out;
  if (o.has("uiuc")) {
    // Positives are the whole 100x40 crops and their mirror images.
    for (const std::string& path : uiucTrainImages(o.required("uiuc"), true)) {
      for (const bool flip : {false, true}) out.push_back({path, flip, {Box{0, 0, 100, 40}}, {}});
    }
    for (const std::string& path : uiucTrainImages(o.required("uiuc"), false)) out.push_back({path, false, {}, {}});
  }
  for (const LabeledImage& image : o.has("source") ? sources(o) : std::vector<LabeledImage>{}) {
    TrainingImage t{image.path, false, image.objects, image.objects};
    t.avoid.insert(t.avoid.end(), image.ignored.begin(), image.ignored.end());
    out.push_back(t);
  }
  if (out.empty()) throw std::invalid_argument("train: give --uiuc <dir> and/or --source <spec>");
  return out;
}

// The median width / height of the positive boxes.
double medianAspect(const std::vector<TrainingImage>& images) {
  std::vector<double> aspects;
  for (const TrainingImage& t : images) {
    for (const Box& b : t.positives) aspects.push_back(b.w / b.h);
  }
  if (aspects.empty()) throw std::invalid_argument("train: the training images have no positive boxes");
  std::nth_element(aspects.begin(), aspects.begin() + aspects.size() / 2, aspects.end());
  return aspects[aspects.size() / 2];
}

int commandTrain(const Options& o) {
  const std::string kind = o.get("features");
  const auto extractor = makeExtractor(kind, o);
  const std::vector<TrainingImage> images = trainingImages(o);
  TrainingParams params;
  params.rounds = o.integerAtLeast("rounds", 0);
  params.regression.lambda = o.real("lambda");
  double aspect = 0;
  if (kind == "fhog") {
    params.geometry = {o.integerAtLeast("rows", 1), o.integerAtLeast("cols", 1)};
    params.windows = fhogWindows(params.geometry);
  } else {
    aspect = medianAspect(images);
    params.windows = minifvWindows(aspect);
  }
  const detector::LinearModel model = trainLinearModel(*extractor, images, params);

  CategoryModel category;
  category.category = o.has("category") ? o.get("category") : "car";
  category.feature_kind = kind;
  category.feature_params_hash = kind == "fhog" ? 0 : extractor->paramsHash();
  category.source = "odamot-pretrain logistic regression, lambda " + std::to_string(params.regression.lambda) + ", " +
                    std::to_string(params.rounds) + " mining rounds";
  if (kind != "fhog") category.source += ", " + windowAspectText(aspect);
  category.components.push_back(model);
  saveModelFile(o.required("out"), category);
  std::printf("wrote %s\n", o.required("out").c_str());
  if (o.flag("eval") && o.has("uiuc")) {
    std::printf(
        "| source | images | objects | AP@0.5 | AP@0.7 | recall@0.5 | s/image |\n|---|---|---|---|---|---|---|\n");
    for (const std::string& spec : {"uiuc-test:" + o.required("uiuc"), "uiuc-scale:" + o.required("uiuc")}) {
      const std::vector<LabeledImage> test = loadLabeledImages(spec, GroundTruthRules{}, 1);
      printAp(spec, runDetector(*extractor, category, test, o), test.size());
    }
  }
  return 0;
}

}  // namespace
}  // namespace odamot::pretrain

int main(int argc, char** argv) {
  using namespace odamot::pretrain;
  std::optional<Options> o;
  try {
    o.emplace(parse(argc, argv));
    if (o->help()) {
      std::cout << commandLineSpec().usage();
      return 0;
    }
  } catch (const odamot::UsageError& e) {
    return odamot::reportUsageError(commandLineSpec(), e);
  }
  try {
    cv::setNumThreads(1);
    const std::string command = argv[1];
    if (command == "train") return commandTrain(*o);
    if (command == "calibrate") return commandCalibrate(*o);
    if (command == "ap") return o->has("config") ? commandProfileAp(*o) : commandAp(*o);
    if (command == "distill") return commandDistill(*o);
    throw odamot::UsageError("unknown command '" + command + "': expected train, calibrate, ap or distill");
  } catch (const odamot::UsageError& e) {
    return odamot::reportUsageError(commandLineSpec(), e);
  } catch (const std::exception& e) {
    std::cerr << "odamot-pretrain: " << e.what() << "\n";
    return 1;
  }
}
