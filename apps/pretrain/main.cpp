// odamot-pretrain: the offline side of the detector.
//
//   odamot-pretrain train --uiuc <dir> --out <model.yaml> [--rows 5 --cols 12]
//       [--rounds 3] [--lambda 1] [--features fhog] [--eval]
//     Logistic regression with hard-negative mining (paper §5.2) on the UIUC
//     car crops (pos/neg TrainImages), or with --source <spec> on labelled
//     sequences (positives: ground-truth boxes; negatives: windows away from
//     them). --eval reports held-out AP on the UIUC test sets.
//   odamot-pretrain calibrate --model <dpm.xml|model.yaml> --category <name>
//       --source <spec> [--source ...] --out <model.yaml>
//     Fits Platt scaling per component on source-domain detections and saves
//     our model file (DPM root filters + bias + calibration).
//   odamot-pretrain ap --model <dpm.xml|model.yaml> --category <name>
//       --source <spec> [--source ...] [--every N] [--outside 0]
//     Sliding-window AP (VOC, IoU 0.5 and 0.7) of a model on labelled images;
//     --outside is how far (share of the filter) windows may hang outside.
//
// Source specs: see datasets.hpp (uiuc-test:, uiuc-scale:, kitti:, mot:).
// Deterministic: the only randomness is odamot::Rng with a fixed seed.

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <set>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "datasets.hpp"
#include "odamot/common/error.hpp"
#include "odamot/common/random.hpp"
#include "odamot/detector.hpp"
#include "odamot/features.hpp"

namespace odamot::pretrain {
namespace {

using detector::CategoryModel;
using detector::Detection;
using features::DescriptorMatrix;
using features::FeatureExtractor;
using features::FeatureMap;
using features::TemplateGeometry;

struct Options {
  std::string command;
  std::map<std::string, std::vector<std::string>> values;
  std::set<std::string> flags;

  std::string get(const std::string& key, const std::string& fallback = "") const {
    const auto it = values.find(key);
    return it == values.end() ? fallback : it->second.back();
  }
  std::string required(const std::string& key) const {
    const auto it = values.find(key);
    if (it == values.end()) throw std::invalid_argument("missing --" + key);
    return it->second.back();
  }
  std::vector<std::string> all(const std::string& key) const {
    const auto it = values.find(key);
    return it == values.end() ? std::vector<std::string>{} : it->second;
  }
  int integer(const std::string& key, int fallback) const {
    return values.count(key) ? std::stoi(get(key)) : fallback;
  }
  double real(const std::string& key, double fallback) const {
    return values.count(key) ? std::stod(get(key)) : fallback;
  }
};

Options parse(int argc, char** argv) {
  static const std::set<std::string> kFlags{"eval"};
  static const std::set<std::string> kKeys{"uiuc", "out", "rows", "cols", "rounds", "lambda", "features", "model",
                                           "category", "source", "every", "levels-per-octave",
                                           "outside"};
  Options o;
  if (argc < 2) throw std::invalid_argument("expected a command: train, calibrate or ap");
  o.command = argv[1];
  for (int i = 2; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg.rfind("--", 0) != 0) throw std::invalid_argument("unexpected argument '" + arg + "'");
    const std::string key = arg.substr(2);
    if (kFlags.count(key)) {
      o.flags.insert(key);
    } else if (kKeys.count(key)) {
      if (i + 1 >= argc) throw std::invalid_argument("--" + key + " needs a value");
      o.values[key].push_back(argv[++i]);
    } else {
      throw std::invalid_argument("unknown option '" + arg + "'");
    }
  }
  return o;
}

cv::Mat readImage(const std::string& path) {
  cv::Mat image = cv::imread(path, cv::IMREAD_COLOR);
  if (image.empty()) throw InputError(path, 0, "cannot read the image");
  return image;
}

features::FhogParams fhogParams(const Options& o) {
  features::FhogParams p;
  p.levels_per_octave = o.integer("levels-per-octave", p.levels_per_octave);
  return p;
}

std::unique_ptr<FeatureExtractor> makeExtractor(const std::string& kind, const Options& o) {
  if (kind == "fhog") return std::make_unique<features::FhogExtractor>(fhogParams(o));
  throw std::invalid_argument("--features '" + kind + "': this build has 'fhog'");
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

// Windows of the template's shape on a grid: cell sizes from `min_cell` up
// to the image, `per_octave` per octave, stride one cell. Used to mine
// negatives and to detect with features that have no dense scoring.
std::vector<Box> windowGrid(int width, int height, const TemplateGeometry& g, double min_cell, int per_octave) {
  std::vector<Box> boxes;
  for (double cell = min_cell;; cell *= std::pow(2.0, 1.0 / per_octave)) {
    const double w = g.cols * cell, h = g.rows * cell;
    if (w > width + cell || h > height + cell) break;
    for (double y = std::min(0.0, (height - h) / 2); y + h <= height + cell / 2; y += cell) {
      for (double x = std::min(0.0, (width - w) / 2); x + w <= width + cell / 2; x += cell) {
        boxes.push_back({x, y, w, h});
      }
    }
  }
  return boxes;
}

// Detections of a category model on one image.
std::vector<Detection> detect(const FeatureExtractor& extractor, const FeatureMap& map, const CategoryModel& model,
                              double max_outside_fraction) {
  detector::SlidingWindowParams params;
  params.max_outside_fraction = max_outside_fraction;
  params.score_threshold = -1e9;  // AP needs the whole ranking
  params.max_detections = 300;
  if (model.feature_kind == "fhog") return detector::detectSlidingWindow(map, model, params);
  std::vector<Box> boxes;
  std::vector<double> scores, log_odds;
  std::vector<int> components;
  for (size_t c = 0; c < model.components.size(); ++c) {
    const detector::LinearModel& m = model.components[c];
    const std::vector<Box> grid = windowGrid(map.image_width, map.image_height, m.geometry, 4, 5);
    const detector::ScoreMatrix s = detector::scoreWindows(extractor, map, grid, {&m});
    for (size_t i = 0; i < grid.size(); ++i) {
      boxes.push_back(clip(grid[i], map.image_width, map.image_height));
      scores.push_back(s(static_cast<Eigen::Index>(i), 0));
      log_odds.push_back(m.calibration ? m.calibration->a * scores.back() + m.calibration->b : scores.back());
      components.push_back(static_cast<int>(c));
    }
  }
  std::vector<Detection> out;
  for (const int k : nonMaximumSuppression(boxes, log_odds, params.nms_iou, params.max_detections)) {
    out.push_back({boxes[k], scores[k], log_odds[k], components[k]});
  }
  return out;
}

struct Evaluated {
  std::vector<detector::ImageGroundTruth> truth;
  std::vector<detector::ScoredBox> detections;
  std::vector<int> components;  // of each detection
  std::vector<double> raw_scores;
  double seconds = 0;
};

Evaluated runDetector(const FeatureExtractor& extractor, const CategoryModel& model,
                      const std::vector<LabeledImage>& images, const Options& o) {
  Evaluated e;
  const auto start = std::chrono::steady_clock::now();
  for (size_t i = 0; i < images.size(); ++i) {
    const FeatureMap map = extractor.computeMap(readImage(images[i].path));
    e.truth.push_back({images[i].objects, images[i].ignored});
    for (const Detection& d : detect(extractor, map, model, o.real("outside", 0.0))) {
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
    const std::vector<LabeledImage> part = loadLabeledImages(spec, GroundTruthRules{}, o.integer("every", 1));
    all.insert(all.end(), part.begin(), part.end());
  }
  if (all.empty()) throw std::invalid_argument("no images: give --source <spec>");
  return all;
}

int commandAp(const Options& o) {
  const CategoryModel model = loadModel(o.required("model"), o.get("category", "object"));
  const auto extractor = makeExtractor(model.feature_kind, o);
  model.validate(*extractor);
  std::printf("| source | images | objects | AP@0.5 | AP@0.7 | recall@0.5 | s/image |\n|---|---|---|---|---|---|---|\n");
  for (const std::string& spec : o.all("source")) {
    const std::vector<LabeledImage> images = loadLabeledImages(spec, GroundTruthRules{}, o.integer("every", 1));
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

// One training sample source image with its positive boxes and the boxes
// negatives must stay away from.
struct TrainingImage {
  std::string path;
  bool flip = false;
  std::vector<Box> positives;
  std::vector<Box> avoid;
};

std::vector<TrainingImage> trainingImages(const Options& o) {
  std::vector<TrainingImage> out;
  if (o.values.count("uiuc")) {
    // Positives are the whole 100x40 crops and their mirror images.
    for (const std::string& path : uiucTrainImages(o.required("uiuc"), true)) {
      for (const bool flip : {false, true}) out.push_back({path, flip, {Box{0, 0, 100, 40}}, {}});
    }
    for (const std::string& path : uiucTrainImages(o.required("uiuc"), false)) out.push_back({path, false, {}, {}});
  }
  for (const LabeledImage& image : o.values.count("source") ? sources(o) : std::vector<LabeledImage>{}) {
    TrainingImage t{image.path, false, image.objects, image.objects};
    t.avoid.insert(t.avoid.end(), image.ignored.begin(), image.ignored.end());
    out.push_back(t);
  }
  if (out.empty()) throw std::invalid_argument("train: give --uiuc <dir> and/or --source <spec>");
  return out;
}

int commandTrain(const Options& o) {
  const TemplateGeometry geometry{o.integer("rows", 5), o.integer("cols", 12)};
  const std::string kind = o.get("features", "fhog");
  const auto extractor = makeExtractor(kind, o);
  const int dim = extractor->dimension(geometry);
  const int rounds = o.integer("rounds", 3);
  constexpr int kRandomNegativesPerImage = 10;
  constexpr int kHardNegativesPerImage = 20;
  constexpr double kHardMargin = -1.0;  // windows scoring above are "hard"
  constexpr uint64_t kSeed = 20150907;
  const std::vector<TrainingImage> images = trainingImages(o);

  // Maps and candidate negative windows of every image, computed once.
  std::vector<FeatureMap> maps;
  std::vector<std::vector<Box>> candidates;
  int positives = 0;
  for (const TrainingImage& t : images) {
    cv::Mat image = readImage(t.path);
    if (t.flip) cv::flip(image, image, 1);
    maps.push_back(extractor->computeMap(image));
    // Negatives come from every window away from labelled objects; a UIUC
    // positive crop (positives but nothing to avoid) gives none.
    std::vector<Box> grid;
    if (t.positives.empty() || !t.avoid.empty()) {
      for (const Box& b : windowGrid(image.cols, image.rows, geometry, 4, 5)) {
        bool clear = true;
        for (const Box& a : t.avoid) clear = clear && iou(a, b) < 0.3;
        if (clear) grid.push_back(b);
      }
    }
    candidates.push_back(std::move(grid));
    positives += static_cast<int>(t.positives.size());
  }

  // Samples: positives, then random negatives, then mined ones.
  std::vector<std::pair<int, int>> negatives;  // (image, candidate)
  std::set<std::pair<int, int>> taken;
  for (size_t i = 0; i < images.size(); ++i) {
    Rng rng = Rng::forStream(kSeed, i, 0);
    for (int k = 0; k < kRandomNegativesPerImage && !candidates[i].empty(); ++k) {
      const std::pair<int, int> pick{static_cast<int>(i), static_cast<int>(rng.below(candidates[i].size()))};
      if (taken.insert(pick).second) negatives.push_back(pick);
    }
  }
  DescriptorMatrix positive_descriptors(positives, dim);
  {
    int row = 0;
    for (size_t i = 0; i < images.size(); ++i) {
      if (images[i].positives.empty()) continue;
      const DescriptorMatrix d = extractor->pool(maps[i], images[i].positives, geometry);
      positive_descriptors.middleRows(row, d.rows()) = d;
      row += static_cast<int>(d.rows());
    }
  }
  detector::LogisticRegressionParams lr;
  lr.lambda = o.real("lambda", lr.lambda);
  detector::LinearModel model;
  model.feature_kind = kind;
  model.geometry = geometry;
  for (int round = 0; round <= rounds; ++round) {
    if (round > 0) {
      // Hard-negative mining: the highest-scoring windows of every image
      // that the current model gets wrong by more than the margin.
      size_t added = 0;
      for (size_t i = 0; i < images.size(); ++i) {
        if (candidates[i].empty()) continue;
        const detector::ScoreMatrix s = detector::scoreWindows(*extractor, maps[i], candidates[i], {&model});
        std::vector<std::pair<float, int>> hard;
        for (Eigen::Index k = 0; k < s.rows(); ++k) {
          if (s(k, 0) > kHardMargin && !taken.count({static_cast<int>(i), static_cast<int>(k)})) {
            hard.emplace_back(-s(k, 0), static_cast<int>(k));
          }
        }
        std::sort(hard.begin(), hard.end());
        for (size_t h = 0; h < hard.size() && h < static_cast<size_t>(kHardNegativesPerImage); ++h) {
          taken.insert({static_cast<int>(i), hard[h].second});
          negatives.emplace_back(static_cast<int>(i), hard[h].second);
          ++added;
        }
      }
      std::printf("round %d: %zu hard negatives added\n", round, added);
      if (added == 0) break;
    }
    DescriptorMatrix x(positives + static_cast<int>(negatives.size()), dim);
    x.topRows(positives) = positive_descriptors;
    std::vector<bool> labels(static_cast<size_t>(x.rows()), false);
    std::fill(labels.begin(), labels.begin() + positives, true);
    // Pool negatives image by image.
    std::map<int, std::vector<std::pair<int, int>>> by_image;  // image -> (candidate, row)
    for (size_t n = 0; n < negatives.size(); ++n) {
      by_image[negatives[n].first].emplace_back(negatives[n].second, positives + static_cast<int>(n));
    }
    for (const auto& [image, list] : by_image) {
      std::vector<Box> boxes;
      for (const auto& [candidate, row] : list) boxes.push_back(candidates[static_cast<size_t>(image)][static_cast<size_t>(candidate)]);
      const DescriptorMatrix d = extractor->pool(maps[static_cast<size_t>(image)], boxes, geometry);
      for (size_t k = 0; k < list.size(); ++k) x.row(list[k].second) = d.row(static_cast<Eigen::Index>(k));
    }
    const auto start = std::chrono::steady_clock::now();
    const detector::LogisticRegressionResult r = detector::trainLogisticRegression(
        x, labels, lr, round > 0 ? &model.weights : nullptr, round > 0 ? model.bias : 0.0);
    model.weights = r.weights;
    model.bias = r.bias;
    std::printf("round %d: %d positives, %zu negatives, %d L-BFGS iterations, objective %.3f, %.1f s\n", round,
                positives, negatives.size(), r.iterations, r.objective,
                std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }

  CategoryModel category;
  category.category = o.get("category", "car");
  category.feature_kind = kind;
  category.feature_params_hash = kind == "fhog" ? 0 : extractor->paramsHash();
  category.source = "odamot-pretrain logistic regression, lambda " + std::to_string(lr.lambda) + ", " +
                    std::to_string(rounds) + " mining rounds";
  category.components.push_back(model);
  saveModelFile(o.required("out"), category);
  std::printf("wrote %s\n", o.required("out").c_str());
  if (o.flags.count("eval") && o.values.count("uiuc")) {
    std::printf("| source | images | objects | AP@0.5 | AP@0.7 | recall@0.5 | s/image |\n|---|---|---|---|---|---|---|\n");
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
  try {
    cv::setNumThreads(1);
    const Options o = parse(argc, argv);
    if (o.command == "train") return commandTrain(o);
    if (o.command == "calibrate") return commandCalibrate(o);
    if (o.command == "ap") return commandAp(o);
    throw std::invalid_argument("unknown command '" + o.command + "': expected train, calibrate or ap");
  } catch (const std::exception& e) {
    std::cerr << "odamot-pretrain: " << e.what() << "\n";
    return 1;
  }
}
