#pragma once

// Labelled images for training, calibration and AP: UIUC cars, KITTI-format
// and MOTChallenge-format sequences.

#include <string>
#include <vector>

#include "odamot/common/box.hpp"

namespace odamot::pretrain {

struct LabeledImage {
  std::string path;
  std::vector<Box> objects;  // counted ground truth
  std::vector<Box> ignored;  // neither true nor false positives (DontCare, too small, occluded)
};

// Which ground-truth boxes count: KITTI's "moderate" difficulty limits.
struct GroundTruthRules {
  double min_height = 25;       // pixels
  int max_occlusion = 1;        // KITTI occluded field
  double max_truncation = 0.3;  // KITTI truncated field
};

// A source spec, one of:
//   uiuc-test:<uiuc dir>         TestImages + trueLocations.txt (100x40 windows)
//   uiuc-scale:<uiuc dir>        TestImages_Scale + trueLocations_Scale.txt
//   kitti:<label file>:<image dir>:<type>   the frames present in the image dir;
//                                 rows of <type> count, DontCare and the
//                                 neighbouring class (Van for Car,
//                                 Person_sitting for Pedestrian) are ignored
//   mot:<sequence dir>            gt/gt.txt and img1/ (rows with conf 0 ignored)
// `every` keeps one image in `every` (1 = all).
std::vector<LabeledImage> loadLabeledImages(const std::string& spec, const GroundTruthRules& rules, int every = 1);

// UIUC training crops: the 100x40 pos-*.pgm (or neg-*.pgm) of TrainImages.
std::vector<std::string> uiucTrainImages(const std::string& uiuc_dir, bool positives);

}  // namespace odamot::pretrain
