#pragma once

#include <vector>

#include "odamot/common/config.hpp"
#include "odamot/features/darknet.hpp"
#include "odamot/proposals/proposal.hpp"

namespace odamot::proposals {

// The CNN profiles' proposals: the boxes the network's detection heads decode
// from a cnn map, as YOLO decodes them. Every cell x anchor of every level
// gives one box (its centre in the cell by sigmoid(tx), sigmoid(ty), its size
// the anchor scaled by exp(tw), exp(th), clipped to the image); boxes scoring
// at least `min_score` survive greedy NMS and the best `top_k` are kept. As
// dense windows are for fhog, they are the generic detector's own best
// windows: the score is sigmoid(objectness) * sigmoid(class logit) of the
// detector's class (YOLO's own score), or sigmoid(objectness) alone without a
// class. The heads are evaluated from the map (they are 1x1 convolutions), so
// the network stops at the maps (features::CnnExtractor).
struct HeadProposalParams {
  // Number of boxes kept after NMS, best first.
  int top_k = 1000;
  // A box overlapping a better kept one by more than this IoU is suppressed.
  double nms_iou = 0.7;
  // Boxes scoring below this are dropped before NMS.
  double min_score = 0.0;

  static HeadProposalParams fromConfig(const ConfigSection& section);
};

class HeadProposals : public ProposalGenerator {
 public:
  // `heads` as features::loadDarknetModel reads them, finest first;
  // `class_index` the class whose logit joins the score (-1: objectness
  // alone). Throws std::invalid_argument for no heads or a class they lack.
  HeadProposals(const HeadProposalParams& params, std::vector<features::YoloHead> heads, int class_index);

  std::string method() const override { return "yolo_heads"; }
  // Needs input.feature_map, a cnn map with one level per head
  // (std::invalid_argument otherwise); the image is not read.
  // Proposal::objectness is the score; Proposal::component is the box's
  // (level, anchor) as level-major index: sum of the finer levels' anchors + anchor.
  std::vector<Proposal> propose(const ProposalInput& input) const override;

  const HeadProposalParams& params() const { return params_; }

 private:
  HeadProposalParams params_;
  std::vector<features::YoloHead> heads_;
  int class_index_;
};

}  // namespace odamot::proposals
