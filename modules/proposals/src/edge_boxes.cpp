#include "odamot/proposals/edge_boxes.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include <opencv2/imgproc.hpp>
#include <opencv2/ximgproc.hpp>

#include "odamot/common/error.hpp"

namespace odamot::proposals {

EdgeBoxesParams EdgeBoxesParams::fromConfig(const ConfigSection& s) {
  EdgeBoxesParams p;
  s.read("count", p.count, Range<int>{1, 100000});
  s.read("alpha", p.alpha, Range<double>{0.05, 0.99});
  s.read("beta", p.beta, Range<double>{0.05, 1.0});
  s.read("eta", p.eta, Range<double>{0.5, 1.0});
  s.read("min_score", p.min_score, Range<double>{0.0, 1e6});
  s.read("edge_min_magnitude", p.edge_min_magnitude, Range<double>{0.0, 1.0});
  s.read("edge_merge_threshold", p.edge_merge_threshold, Range<double>{0.0, 10.0});
  s.read("cluster_min_magnitude", p.cluster_min_magnitude, Range<double>{0.0, 1e6});
  s.read("max_aspect_ratio", p.max_aspect_ratio, Range<double>{1.0, 100.0});
  s.read("min_box_area", p.min_box_area, Range<double>{1.0, 1e8});
  s.read("gamma", p.gamma, Range<double>{0.0, 100.0});
  s.read("kappa", p.kappa, Range<double>{0.0, 10.0});
  s.read("image_scale", p.image_scale, Range<double>{0.05, 4.0});
  s.read("sed_model", p.sed_model);
  p.sed_model = s.resolvePath(p.sed_model);
  p.edges = GradientEdgeParams::fromConfig(s.section("edges", true));
  s.finish();
  return p;
}

void EdgeBoxesParams::validate() const {
  auto require = [](bool ok, const std::string& what) {
    if (!ok) throw ConfigError("edge boxes: " + what);
  };
  require(count >= 1, "count must be >= 1, got " + std::to_string(count));
  require(alpha > 0 && alpha < 1, "alpha must be in (0, 1), got " + std::to_string(alpha));
  require(beta > 0 && beta <= 1, "beta must be in (0, 1], got " + std::to_string(beta));
  require(eta > 0 && eta <= 1, "eta must be in (0, 1], got " + std::to_string(eta));
  require(max_aspect_ratio >= 1, "max_aspect_ratio must be >= 1, got " + std::to_string(max_aspect_ratio));
  require(min_box_area >= 1, "min_box_area must be >= 1, got " + std::to_string(min_box_area));
  require(image_scale > 0 && std::isfinite(image_scale), "image_scale must be > 0");
  edges.validate();
}

namespace {

// OpenCV reads the forest without checks and divides by its options, so a
// wrong file would crash (SIGFPE) instead of throwing: check the fields first.
void checkStructuredEdgeModel(const std::string& path) {
  cv::FileStorage file;
  try {
    file.open(path, cv::FileStorage::READ);
  } catch (const cv::Exception& e) {
    throw InputError(path, 0, std::string("not a structured-edge model (unparsable): ") + e.what());
  }
  if (!file.isOpened()) throw InputError(path, 0, "not a structured-edge model (unparsable)");
  const cv::FileNode options = file["options"];
  if (!options.isMap()) throw InputError(path, 0, "not a structured-edge model: no 'options' mapping");
  for (const char* key : {"stride", "shrinkNumber", "patchSize", "patchInnerSize", "numberOfTrees",
                          "numberOfTreesToEvaluate", "numberOfOutputChannels"}) {
    const cv::FileNode n = options[key];
    if (!n.isInt() || static_cast<int>(n) <= 0) {
      throw InputError(path, 0,
                       std::string("not a structured-edge model: options.") + key + " must be a positive integer");
    }
  }
  for (const char* key : {"childs", "featureIds", "thresholds", "edgeBoundaries", "edgeBins"}) {
    if (file[key].empty()) {
      throw InputError(path, 0, std::string("not a structured-edge model: '") + key + "' is missing or empty");
    }
  }
}

}  // namespace

EdgeBoxesProposals::EdgeBoxesProposals(const EdgeBoxesParams& params) : params_(params) {
  params_.validate();
  if (params_.sed_model.empty()) return;
  if (!std::filesystem::is_regular_file(params_.sed_model) || !std::ifstream(params_.sed_model)) {
    throw InputError(params_.sed_model, 0,
                     "structured-edge model not found or unreadable (edge_boxes.sed_model; leave it empty to "
                     "use gradient edges)");
  }
  checkStructuredEdgeModel(params_.sed_model);
  try {
    sed_ = cv::ximgproc::createStructuredEdgeDetection(params_.sed_model);
  } catch (const cv::Exception& e) {
    throw InputError(params_.sed_model, 0, std::string("not a structured-edge forest model: ") + e.what());
  }
}

EdgeBoxesProposals::~EdgeBoxesProposals() = default;

EdgeMap EdgeBoxesProposals::edges(const cv::Mat& image) const {
  if (image.empty()) throw std::invalid_argument("edge boxes: empty image");
  cv::Mat scaled = image;
  if (params_.image_scale != 1.0) {
    cv::resize(image, scaled, cv::Size(), params_.image_scale, params_.image_scale, cv::INTER_AREA);
  }
  if (!sed_) return computeGradientEdges(scaled, params_.edges);

  // Structured edges as in Zitnick & Dollar's demo: RGB in [0, 1], then
  // orientation and NMS with radius 2.
  if (scaled.depth() != CV_8U || (scaled.channels() != 1 && scaled.channels() != 3)) {
    throw std::invalid_argument("edge boxes: expected an 8-bit grey or BGR image");
  }
  cv::Mat rgb;
  cv::cvtColor(scaled, rgb, scaled.channels() == 1 ? cv::COLOR_GRAY2RGB : cv::COLOR_BGR2RGB);
  rgb.convertTo(rgb, CV_32FC3, 1.0 / 255);
  cv::Mat magnitude, orientation, thin;
  sed_->detectEdges(rgb, magnitude);
  sed_->computeOrientation(magnitude, orientation);
  sed_->edgesNms(magnitude, orientation, thin, 2, 0, 1, false);
  return {thin, orientation};
}

std::vector<Proposal> EdgeBoxesProposals::propose(const ProposalInput& input) const {
  const EdgeMap map = edges(input.image);
  const double s = params_.image_scale;
  auto boxes = cv::ximgproc::createEdgeBoxes(
      static_cast<float>(params_.alpha), static_cast<float>(params_.beta), static_cast<float>(params_.eta),
      static_cast<float>(params_.min_score), params_.count, static_cast<float>(params_.edge_min_magnitude),
      static_cast<float>(params_.edge_merge_threshold), static_cast<float>(params_.cluster_min_magnitude),
      static_cast<float>(params_.max_aspect_ratio), static_cast<float>(params_.min_box_area * s * s),
      static_cast<float>(params_.gamma), static_cast<float>(params_.kappa));
  std::vector<cv::Rect> rects;
  std::vector<float> scores;
  boxes->getBoundingBoxes(map.magnitude, map.orientation, rects, scores);
  std::vector<Proposal> out;
  out.reserve(rects.size());
  for (size_t i = 0; i < rects.size(); ++i) {
    const cv::Rect& r = rects[i];
    Proposal p;
    p.box = Box{r.x / s, r.y / s, r.width / s, r.height / s};
    p.objectness = i < scores.size() ? scores[i] : 0.0;
    out.push_back(p);
  }
  return out;
}

}  // namespace odamot::proposals
