#pragma once

#include <string>

#include "odamot/common/config.hpp"
#include "odamot/proposals/proposal.hpp"

namespace odamot::proposals {

// BING objectness (Cheng et al., CVPR 2014) via cv::saliency::ObjectnessBING,
// with the models trained on PASCAL VOC 2007 that Debian's opencv-doc ships.
struct BingParams {
  // Folder holding ObjNessB2W8{MAXBGR,HSV,I}.{wS1,wS2,idx}.yml.gz.
  std::string model_dir = "/usr/share/doc/opencv-doc/examples/saliency/ObjectnessTrainedModel";
  // Maximum number of proposals returned (the best by objectness).
  int count = 4000;

  // A relative model_dir is resolved against the config file's folder.
  static BingParams fromConfig(const ConfigSection& section);
  void validate() const;
};

class BingProposals : public ProposalGenerator {
 public:
  // Throws InputError naming the folder and the first missing model file.
  explicit BingProposals(const BingParams& params);

  std::string method() const override { return "bing"; }
  std::vector<Proposal> propose(const ProposalInput& input) const override;
  const BingParams& params() const { return params_; }

 private:
  BingParams params_;
};

}  // namespace odamot::proposals
