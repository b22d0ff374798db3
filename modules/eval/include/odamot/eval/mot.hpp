#pragma once

// MOTChallenge ground truth and result files for the evaluator, read as
// TrackEval's MotChallenge2DBox reads them for each benchmark's rules.

#include <string>

#include "odamot/eval/convention.hpp"
#include "odamot/eval/kitti.hpp"
#include "odamot/eval/sequence.hpp"

namespace odamot::eval {

// Loads a gt.txt or result file for `convention` (Mot15, Mot16 or Mot20).
// MOTChallenge frames are 1-based: file frame f is evaluator frame f - 1, so
// `range` covers 0 .. seqLength - 1. Ground truth keeps every row: a row whose
// conf column truncates to 0 (TrackEval's int()) is zero_marked, and under
// Mot16 / Mot20 each row needs its class (the 8th column, 1 .. 13), because
// distractors of any mark take part in the matching. Result files must have
// unique (frame, id); under Mot16 / Mot20 an 8th column above 1 is an error,
// as TrackEval refuses results of other classes than pedestrians. Throws
// InputError naming file:line.
SequenceBoxes loadMotFile(const std::string& path, const SequenceRange& range, FileRole role, Convention convention);

// The frame range of a MOTChallenge sequence: seqLength from `seqinfo_path`
// when that file exists, else up to the last frame of the ground truth.
SequenceRange motRange(const std::string& gt_path, const std::string& seqinfo_path, const std::string& name);

// The benchmark rules of a MOTChallenge ground truth file, from its columns:
// 9 fields per row (class and visibility after conf) are MOT16 / MOT17 / MOT20,
// anything else (MOT15's 10 with world coordinates, or 7) is MOT15. Among the
// 9-field files, a sequence whose `sequence_name` (seqinfo.ini's name, else its
// folder) starts with "MOT20" follows Mot20, the others Mot16. An empty file is
// judged by its name alone (MOT16-, MOT17-: Mot16; MOT20-: Mot20; else Mot15).
// Throws InputError naming file:line when its rows mix 9 fields with others.
Convention detectMotConvention(const std::string& gt_path, const std::string& sequence_name);

}  // namespace odamot::eval
