#pragma once

// The odamot-pretrain commands that work on a whole profile (its features,
// proposals and generic detector as the pipeline builds them):
//
//   odamot-pretrain ap --config <profile.yaml> [--set key=value ...]
//       --source <spec> [--source ...] [--every N]
//     The generic detector as the tracker sees it at its first frame: the
//     profile's proposals scored by the category model (pipeline stages,
//     tracking::LinearAppearanceScorer on the int16-decoded map), NMS at IoU
//     0.5, VOC AP at IoU 0.5 and 0.7. A second row ranks the same proposals by
//     their own score (head proposals: YOLO's sigmoid(obj) * sigmoid(cls)).
//   odamot-pretrain distill --config <profile.yaml> [--set key=value ...]
//       --source <video:FILE | spec> [--every N] [--max-frames M]
//     Fits the cnn detector's score [a, b, c] to YOLO's own score on unlabelled
//     frames (detector::HeadScoreFit), for detector.heads.score.
//
// Source specs as datasets.hpp; distill also takes video:<file> and uses no labels.

#include "odamot/common/command_line.hpp"

namespace odamot::pretrain {

int commandProfileAp(const CommandLine& options);
int commandDistill(const CommandLine& options);

}  // namespace odamot::pretrain
