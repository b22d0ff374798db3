#pragma once

// MOTChallenge ground truth and result files for the evaluator, with the
// MOT15 conventions of TrackEval's MotChallenge2DBox: no class preprocessing,
// ground truth rows with conf 0 are not evaluated.

#include <string>

#include "odamot/eval/kitti.hpp"
#include "odamot/eval/sequence.hpp"

namespace odamot::eval {

// Loads a gt.txt or result file. MOTChallenge frames are 1-based: file frame
// f is evaluator frame f - 1, so `range` covers 0 .. seqLength - 1. Result
// files must have unique (frame, id). Throws InputError naming file:line.
SequenceBoxes loadMotFile(const std::string& path, const SequenceRange& range, FileRole role);

// The frame range of a MOTChallenge sequence: seqLength from `seqinfo_path`
// when that file exists, else up to the last frame of the ground truth.
SequenceRange motRange(const std::string& gt_path, const std::string& seqinfo_path, const std::string& name);

}  // namespace odamot::eval
