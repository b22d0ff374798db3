#pragma once

// Finding the sequences of a ground truth set on disk and the result file of
// each: KITTI label_02 folders and MOTChallenge folders, or single files.

#include <optional>
#include <string>
#include <vector>

#include "odamot/eval/evaluation.hpp"
#include "odamot/eval/kitti.hpp"
#include "odamot/eval/sequence.hpp"

namespace odamot::eval {

enum class FileFormat { Kitti, Mot };

// MOTChallenge when `gt_path` is a folder holding <seq>/gt/gt.txt or a file
// whose first non-blank line has a comma; KITTI otherwise.
FileFormat detectFormat(const std::string& gt_path);

struct GroundTruthSequence {
  SequenceRange range;
  std::string file;
};

struct GroundTruthSet {
  FileFormat format = FileFormat::Kitti;
  Convention convention = Convention::Kitti;   // the rules every sequence of the set is scored by
  std::string convention_from;                 // how the convention was chosen, for the user
  std::vector<GroundTruthSequence> sequences;  // sorted by name
  std::string frame_counts_from;               // where the frame ranges came from, for the user
};

// The sequences of `gt_path`:
//   KITTI: a folder of <seq>.txt label files, or one label file (named by its stem);
//   MOT:   a folder of <seq>/gt/gt.txt, or one gt.txt (named by the folder holding gt/, else its folder).
// Frame ranges come from `seqmap` when it is not empty (KITTI; it also lists
// the sequences), else from each sequence's seqinfo.ini (MOT) or its last
// labelled frame. `only`, when not empty, restricts the sequences; naming one
// that does not exist is an error. The convention is `forced` when given (it
// must belong to the format: kitti for KITTI, a MOT one for MOT), else Kitti
// for KITTI and, for MOT, detectMotConvention() of each sequence (its
// seqinfo.ini name, else its folder name), which must agree over the set.
// Throws InputError, and std::invalid_argument for a forced convention of the
// other format.
GroundTruthSet findGroundTruth(const std::string& gt_path, FileFormat format, const std::string& seqmap,
                               const std::vector<std::string>& only, std::optional<Convention> forced = {});

// The result file of `sequence`: <results>/<sequence>.txt for a folder, or
// `results` itself when it is a file and the set has one sequence. Throws
// InputError when it does not exist (an empty file is a valid result).
std::string resultFileFor(const std::string& results, const std::string& sequence, std::size_t num_sequences);

SequenceBoxes loadGroundTruth(const GroundTruthSet& set, const GroundTruthSequence& seq, KittiClass cls);
SequenceBoxes loadResults(const GroundTruthSet& set, const GroundTruthSequence& seq, const std::string& file,
                          KittiClass cls);

}  // namespace odamot::eval
