#pragma once

#include <memory>
#include <string>

#include "odamot/common/config.hpp"
#include "odamot/proposals/gradient_edges.hpp"
#include "odamot/proposals/proposal.hpp"

namespace cv::ximgproc {
class StructuredEdgeDetection;
}

namespace odamot::proposals {

// Edge Boxes (Zitnick & Dollar, ECCV 2014), the paper's proposals (§3.1), via
// cv::ximgproc::EdgeBoxes. Defaults are the authors' (alpha 0.65, beta 0.75),
// with the paper's ~4000 boxes per frame.
struct EdgeBoxesParams {
  // Maximum number of proposals returned.
  int count = 4000;
  // Step of the sliding-window search: IoU between neighbouring windows.
  double alpha = 0.65;
  // NMS threshold (IoU) between returned proposals.
  double beta = 0.75;
  // Adaptation rate of the NMS threshold (1: fixed).
  double eta = 1.0;
  // Windows scoring below this are dropped before refinement.
  double min_score = 0.01;
  // Edge pixels weaker than this are ignored.
  double edge_min_magnitude = 0.1;
  // Orientation change (fraction of pi) at which an edge group is closed.
  double edge_merge_threshold = 0.5;
  // Edge groups whose summed magnitude is below this are merged into neighbours.
  double cluster_min_magnitude = 0.5;
  // Largest width/height (and height/width) of a proposal.
  double max_aspect_ratio = 3.0;
  // Smallest proposal area, in pixels of the input image.
  double min_box_area = 1000;
  // Affinity sensitivity between edge groups.
  double gamma = 2.0;
  // Box-size normalisation exponent of the score.
  double kappa = 1.5;
  // The image is resized by this factor before edges and boxes (boxes are
  // mapped back); below 1 trades small-object recall for speed.
  double image_scale = 1.0;
  // Structured-edge forest model (OpenCV's model.yml.gz); empty: gradient edges.
  std::string sed_model;
  // Gradient edges, used when sed_model is empty.
  GradientEdgeParams edges;

  // Relative sed_model paths are resolved against the config file's folder.
  static EdgeBoxesParams fromConfig(const ConfigSection& section);
  void validate() const;
};

class EdgeBoxesProposals : public ProposalGenerator {
 public:
  // Throws InputError when sed_model is set but the file is missing or
  // unreadable, ConfigError for invalid params.
  explicit EdgeBoxesProposals(const EdgeBoxesParams& params);
  ~EdgeBoxesProposals() override;

  std::string method() const override { return "edge_boxes"; }
  std::vector<Proposal> propose(const ProposalInput& input) const override;

  // The edge map the proposals are computed from (of the resized image when
  // image_scale != 1).
  EdgeMap edges(const cv::Mat& image) const;
  const EdgeBoxesParams& params() const { return params_; }

 private:
  EdgeBoxesParams params_;
  cv::Ptr<cv::ximgproc::StructuredEdgeDetection> sed_;
};

}  // namespace odamot::proposals
