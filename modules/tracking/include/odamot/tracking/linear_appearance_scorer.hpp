#pragma once

#include <map>
#include <vector>

#include "odamot/detector/linear_model.hpp"
#include "odamot/features/darknet.hpp"
#include "odamot/features/extractor.hpp"
#include "odamot/tracking/appearance_scorer.hpp"

namespace odamot::tracking {

// The appearance models of frame t-1, as the learner publishes them (MODELS).
// Probabilities are sigma(score) or the model's calibration.
struct AppearanceModels {
  std::vector<detector::LinearModel> category;   // w_bar(t-1), one per component
  std::map<int, detector::LinearModel> targets;  // w_i(t-1), by target id
};

// AppearanceScorer over one frame's feature map: windows are pooled once per
// component geometry, and each geometry's windows are scored under its
// category component and all requested target models in one matrix product
// (detector::ModelStack). A box given its own component (a head proposal) is
// scored by that component alone; the others by the best component.
//
// With the detection heads the category components were imported from
// (detector::importYoloHeads: component = the heads' anchors in order, finest
// level first), decodedBoxes() decodes each box's centre cell as YOLO does.
class LinearAppearanceScorer : public AppearanceScorer {
 public:
  // Keeps references: the pooler, map, models and heads must outlive the
  // scorer. `heads` may be null: no box is decoded.
  LinearAppearanceScorer(const features::FeaturePooler& pooler, const features::FeatureMap& map,
                         const AppearanceModels& models, const std::vector<features::YoloHead>* heads = nullptr);

  // Throws std::invalid_argument for a component list of another length or
  // a component the category model does not have.
  std::vector<CategoryScore> scoreCategory(const std::vector<Box>& boxes,
                                           const std::vector<int>& components) const override;
  std::vector<TargetScores> scoreTargets(const std::vector<ScoringRequest>& requests) const override;
  // Throws std::invalid_argument for a component the heads do not have, or
  // a map whose levels are not the heads'.
  std::vector<Box> decodedBoxes(const std::vector<Box>& boxes, int component) const override;

 private:
  const features::FeaturePooler& pooler_;
  const features::FeatureMap& map_;
  const AppearanceModels& models_;
  const std::vector<features::YoloHead>* heads_;
};

// The box `head` decodes for `anchor` at the cell of `level` that contains
// the image point (x, y) (features::decodeYoloBox, as proposals::HeadProposals
// decodes every cell). An invalid Box{} when the point lies outside the
// level's grid.
Box headBoxAt(const features::YoloHead& head, const features::FeatureLevel& level, int anchor, double x, double y);

}  // namespace odamot::tracking
