#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "odamot/common/box.hpp"
#include "odamot/features/feature_map.hpp"

namespace odamot::proposals {

// A candidate object window (paper §3.1: proposals that the category model
// and every target model then score).
struct Proposal {
  Box box;                // image pixels
  double objectness = 0;  // the method's own score; higher is more object-like
  // The category component that scores this box: head proposals are decoded
  // for one (level, anchor), whose head alone was trained for such boxes.
  // -1 (the other methods): every component scores it and the best counts.
  int component = -1;
  int filter = -1;       // dense windows: index of the filter that scored it (a diagnostic)
  bool sampled = false;  // dense windows: drawn at random for negatives, not for its score
};

// What a generator may look at for one frame.
struct ProposalInput {
  cv::Mat image;                                      // 8-bit BGR or grey
  const features::FeatureMap* feature_map = nullptr;  // required by dense windows only
  uint64_t frame = 0;                                 // seeds per-frame sampling (dense windows)
};

// One proposal method. propose() is const and keeps no per-frame state, so the
// same input always gives the same proposals.
class ProposalGenerator {
 public:
  virtual ~ProposalGenerator() = default;
  // "edge_boxes", "bing", "dense_windows" or "yolo_heads".
  virtual std::string method() const = 0;
  // Proposals in the method's rank order, best first (dense windows: the top
  // windows best first, then the sampled ones).
  virtual std::vector<Proposal> propose(const ProposalInput& input) const = 0;
};

}  // namespace odamot::proposals
