#pragma once

// Import of DPM models in OpenCV's cv::dpm XML format (the format of
// opencv-doc's inriaperson.xml and of the VOC 2007 car model), as their root
// filters: linear templates over fhog with the DPM bias. Part filters and
// deformations are not used (the tracker scores windows linearly); the
// report says how many there were.

#include <string>

#include "odamot/detector/linear_model.hpp"

namespace odamot::detector {

struct DpmImport {
  CategoryModel model;
  int interval = 0;                // the model's pyramid levels per octave
  std::vector<int> parts_ignored;  // part count of each component
};

// Throws InputError naming the file and the node for a missing or unparsable
// file, a missing node, a cell size other than 8 px or a feature count other
// than 32, component counts that disagree between nodes, a root filter that
// is not a real matrix with a multiple of 32 columns, or a non-finite value.
DpmImport importDpmModel(const std::string& path, const std::string& category);

}  // namespace odamot::detector
