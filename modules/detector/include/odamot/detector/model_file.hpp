#pragma once

// Our model file: a CategoryModel as YAML, for models that odamot-pretrain
// trains or calibrates. Layout (every key required unless noted):
//
//   format: odamot-linear-model-1
//   category: car
//   feature_kind: fhog
//   feature_params_hash: 0          # 0: any parameters of the kind
//   source: "pretrain uiuc_cars"    # free text, optional
//   components:
//     - rows: 4                     # template cells (0, 0 without a grid)
//       cols: 11
//       level: 0                    # optional: the map level (cnn); absent: -1
//       bias: -4.22
//       calibration: [1.3, 2.1]     # optional Platt (a, b)
//       weights: [0.01, ...]        # rows*cols*channels values
//
// Numbers are written with 17 significant digits, so a save/load round trip
// is exact.

#include <string>

#include "odamot/detector/linear_model.hpp"

namespace odamot::detector {

void saveModelFile(const std::string& path, const CategoryModel& model);

// Throws InputError with file:line and the key for a missing file, YAML
// syntax errors, a missing, unknown or mistyped key, or a non-finite number.
// Weight counts are checked against the extractor by CategoryModel::validate.
CategoryModel loadModelFile(const std::string& path);

}  // namespace odamot::detector
