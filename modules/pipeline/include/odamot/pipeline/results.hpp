#pragma once

#include <string>
#include <vector>

#include "odamot/io/kitti_labels.hpp"
#include "odamot/io/mot_format.hpp"
#include "odamot/pipeline/frames.hpp"

namespace odamot::pipeline {

// Result-file rows of the tracked (output) boxes of one frame: KITTI rows of
// `type` ("Car", "Pedestrian"), or MOTChallenge rows with 1-based frames.
void appendKittiResults(const TrackFrame& frame, const std::string& type, std::vector<io::KittiObject>& rows);
void appendMotResults(const TrackFrame& frame, std::vector<io::MotObject>& rows);

// The KITTI type name of a detector category ("car" -> "Car").
std::string kittiTypeName(const std::string& category);

}  // namespace odamot::pipeline
