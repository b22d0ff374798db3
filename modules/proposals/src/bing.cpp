#include "odamot/proposals/bing.hpp"

#include <algorithm>
#include <filesystem>
#include <stdexcept>

#include <opencv2/saliency.hpp>

#include "odamot/common/error.hpp"

namespace odamot::proposals {

BingParams BingParams::fromConfig(const ConfigSection& s) {
  BingParams p;
  s.read("model_dir", p.model_dir);
  p.model_dir = s.resolvePath(p.model_dir);
  s.read("count", p.count, Range<int>{1, 1000000});
  s.finish();
  return p;
}

void BingParams::validate() const {
  if (count < 1) throw ConfigError("bing: count must be >= 1, got " + std::to_string(count));
  if (model_dir.empty()) throw ConfigError("bing: model_dir is empty");
}

BingProposals::BingProposals(const BingParams& params) : params_(params) {
  params_.validate();
  namespace fs = std::filesystem;
  if (!fs::is_directory(params_.model_dir)) {
    throw InputError(params_.model_dir, 0,
                     "BING model folder not found (bing.model_dir; Debian's opencv-doc package installs "
                     "/usr/share/doc/opencv-doc/examples/saliency/ObjectnessTrainedModel)");
  }
  // ObjectnessBING merges three colour spaces; each needs its two weight
  // stages and the index of its sizes. Missing files would otherwise only
  // show as an empty result.
  for (const char* space : {"MAXBGR", "HSV", "I"}) {
    for (const char* part : {"wS1", "wS2", "idx"}) {
      const fs::path file = fs::path(params_.model_dir) / (std::string("ObjNessB2W8") + space + "." + part + ".yml.gz");
      if (!fs::is_regular_file(file)) {
        throw InputError(file.string(), 0, "BING model file missing from bing.model_dir");
      }
    }
  }
}

std::vector<Proposal> BingProposals::propose(const ProposalInput& input) const {
  const cv::Mat& image = input.image;
  if (image.empty()) throw std::invalid_argument("bing: empty image");
  if (image.type() != CV_8UC3) {
    throw std::invalid_argument("bing: expected an 8-bit BGR image, got type " + std::to_string(image.type()));
  }
  cv::saliency::ObjectnessBING bing;
  bing.setTrainingPath(params_.model_dir);
  // ObjectnessBING writes every result to <results dir>/bb.txt (by default
  // relative to the working directory); a folder that cannot exist disables that.
  bing.setBBResDir("/dev/null/");
  std::vector<cv::Vec4i> corners;
  if (!bing.computeSaliency(image, corners)) {
    throw InputError(params_.model_dir, 0, "ObjectnessBING failed to load its models from this folder");
  }
  const std::vector<float> values = bing.getobjectnessValues();
  if (values.size() != corners.size()) {
    throw std::runtime_error("bing: " + std::to_string(corners.size()) + " boxes but " + std::to_string(values.size()) +
                             " objectness values");
  }
  // The boxes come best first with ascending values: despite the header's
  // wording, a lower value is more object-like (the implementation sorts
  // ascending and says so). Objectness is the negated value, higher better.
  std::vector<Proposal> out;
  const size_t n = std::min<size_t>(corners.size(), static_cast<size_t>(params_.count));
  out.reserve(n);
  for (size_t i = 0; i < n; ++i) {
    const cv::Vec4i& c = corners[i];
    Proposal p;
    // Vec4i holds 1-based inclusive corners (minX, minY, maxX, maxY), as in
    // the authors' Matlab-derived code.
    p.box = clip(Box::fromCorners(c[0] - 1.0, c[1] - 1.0, c[2], c[3]), image.cols, image.rows);
    p.objectness = -values[i];
    out.push_back(p);
  }
  return out;
}

}  // namespace odamot::proposals
