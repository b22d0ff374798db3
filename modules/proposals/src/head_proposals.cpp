#include "odamot/proposals/head_proposals.hpp"

#include <stdexcept>
#include <string>

#include <Eigen/Core>

#include "odamot/common/box.hpp"

namespace odamot::proposals {

HeadProposalParams HeadProposalParams::fromConfig(const ConfigSection& s) {
  HeadProposalParams p;
  s.read("top_k", p.top_k, Range<int>{1, 1000000});
  s.read("nms_iou", p.nms_iou, Range<double>{0.0, 1.0});
  s.read("min_score", p.min_score, Range<double>{0.0, 1.0});
  s.finish();
  return p;
}

HeadProposals::HeadProposals(const HeadProposalParams& params, std::vector<features::YoloHead> heads, int class_index)
    : params_(params), heads_(std::move(heads)), class_index_(class_index) {
  if (heads_.empty()) throw std::invalid_argument("head proposals: no detection heads");
  for (const features::YoloHead& h : heads_) {
    if (class_index_ >= h.classes) {
      throw std::invalid_argument("head proposals: class " + std::to_string(class_index_) + " of a head with " +
                                  std::to_string(h.classes) + " classes");
    }
  }
}

std::vector<Proposal> HeadProposals::propose(const ProposalInput& input) const {
  const features::FeatureMap* map = input.feature_map;
  if (map == nullptr || map->kind != "cnn" || map->levels.size() != heads_.size()) {
    throw std::invalid_argument("head proposals: need a cnn feature map with " + std::to_string(heads_.size()) +
                                " levels");
  }
  size_t candidates = 0;
  for (size_t l = 0; l < heads_.size(); ++l) {
    candidates += static_cast<size_t>(map->levels[l].rows) * map->levels[l].cols * heads_[l].anchors.size();
  }
  std::vector<Box> boxes;
  std::vector<double> scores;
  std::vector<int> components;
  boxes.reserve(candidates);
  scores.reserve(candidates);
  components.reserve(candidates);
  int first_component = 0;
  for (size_t l = 0; l < heads_.size(); ++l) {
    const features::YoloHead& head = heads_[l];
    const features::FeatureLevel& level = map->levels[l];
    if (level.channels != head.channels ||
        level.data.size() != static_cast<size_t>(level.rows) * level.cols * level.channels) {
      throw std::invalid_argument("head proposals: level " + std::to_string(l) + " has " +
                                  std::to_string(level.channels) + " channels, its head reads " +
                                  std::to_string(head.channels));
    }
    // The rows of the head this needs: box, objectness and the class, per anchor.
    const int anchors = static_cast<int>(head.anchors.size());
    const int entries = class_index_ >= 0 ? 6 : 5;
    Eigen::MatrixXf w(head.channels, anchors * entries);
    Eigen::RowVectorXf b(anchors * entries);
    for (int a = 0; a < anchors; ++a) {
      for (int e = 0; e < entries; ++e) {
        const int row = head.row(a, e < 5 ? e : features::kYoloFirstClass + class_index_);
        w.col(a * entries + e) = head.weights.row(row).transpose();
        b(a * entries + e) = head.bias(row);
      }
    }
    using Cells = Eigen::Map<const Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>;
    const Cells cells(level.data.data(), static_cast<Eigen::Index>(level.rows) * level.cols, level.channels);
    // Row-major: the entries of one cell and anchor are contiguous.
    Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> out = cells * w;
    out.rowwise() += b;
    for (int r = 0; r < level.rows; ++r) {
      for (int c = 0; c < level.cols; ++c) {
        const Eigen::Index cell = static_cast<Eigen::Index>(r) * level.cols + c;
        for (int a = 0; a < anchors; ++a) {
          const float* t = &out(cell, a * entries);
          double score = features::sigmoid(t[features::kYoloObjectness]);
          if (class_index_ >= 0) score *= features::sigmoid(t[5]);
          if (score < params_.min_score) continue;
          const Box box = clip(features::decodeYoloBox(head, level, a, r, c, t[features::kYoloTx], t[features::kYoloTy],
                                                       t[features::kYoloTw], t[features::kYoloTh]),
                               map->image_width, map->image_height);
          if (!box.isValid()) continue;
          boxes.push_back(box);
          scores.push_back(score);
          components.push_back(first_component + a);
        }
      }
    }
    first_component += anchors;
  }
  std::vector<Proposal> proposals;
  for (const int i : nonMaximumSuppression(boxes, scores, params_.nms_iou, params_.top_k)) {
    proposals.push_back({boxes[i], scores[i], components[i], -1, false});
  }
  return proposals;
}

}  // namespace odamot::proposals
