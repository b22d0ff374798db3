#pragma once

// KITTI tracking files as the devkit (evaluate_tracking.py) loads them, see
// ../shared/design/KITTI_EVAL.md "Loading", and its seqmap files.

#include <string>
#include <vector>

#include "odamot/eval/sequence.hpp"

namespace odamot::eval {

// The two classes the KITTI tracking benchmark evaluates.
enum class KittiClass { Car, Pedestrian };

// "car" or "pedestrian", case-insensitive; std::invalid_argument otherwise.
KittiClass kittiClassFromName(const std::string& name);
std::string kittiClassName(KittiClass cls);
// The class the devkit ignores instead of counting ("van", "person_sitting").
std::string kittiNeighbourType(KittiClass cls);

// True for the rows the devkit keeps for `cls`: a case-insensitive substring
// test of the class, its neighbour class and "dontcare" on the row's type.
bool devkitKeepsType(const std::string& type, KittiClass cls);

enum class FileRole { GroundTruth, Results };

// Loads one KITTI label or result file for the frames of `range`. Rows with
// id -1 are dropped unless they are DontCare. Result files keep only the rows
// devkitKeepsType() accepts, and each (frame, id) must be unique among them;
// ground truth keeps every row, because TrackEval's HOTA preprocessing also
// needs rows the devkit skips (its pedestrian distractor "person"). Types are
// lower-cased. An inverted result box is kept, as the devkit keeps it, and
// noted in `warnings`; an inverted ground truth box is an error. Throws
// InputError naming file:line.
SequenceBoxes loadKittiFile(const std::string& path, const SequenceRange& range, KittiClass cls, FileRole role);

// The frame range of a label file when no seqmap is given: frame 0 to the last
// labelled frame. Throws InputError for an empty label file.
SequenceRange kittiRangeFromLabels(const std::string& path, const std::string& name);

// Reads a devkit seqmap ("0000 empty 000000 000154" per line: name, a
// placeholder, first frame, end frame). The devkit takes end - first as the
// frame count, so the fourth field is one past the last frame. Throws
// InputError naming file:line for a malformed line or a repeated sequence.
std::vector<SequenceRange> readSeqmap(const std::string& path);

}  // namespace odamot::eval
