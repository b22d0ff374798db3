#pragma once

// The evaluator's input: the boxes of one sequence, frame by frame, for the
// ground truth or for one tracker, whatever file format or log they came from.

#include <string>
#include <vector>

#include "odamot/common/box.hpp"

namespace odamot::eval {

// One box in one frame.
struct TrackBox {
  int id = -1;
  Box box;
  std::string type;          // lower-case KITTI type ("car", "van", "dontcare", ...); empty for formats without one
  int truncation = 0;        // KITTI truncation level as the devkit reads it, int(float(x)); 0 elsewhere
  int occlusion = 0;         // KITTI occlusion level; 0 elsewhere
  int mot_class = -1;        // MOTChallenge 16+ class (8th column, 1 = pedestrian); -1 when the file has none
  bool zero_marked = false;  // MOTChallenge ground truth whose conf ("consider") column is 0: not evaluated
  int record = 0;            // 1-based line in `SequenceBoxes::source` (event number for an LCM log), for errors
};

// The frames first_frame .. end_frame - 1 of a sequence, as a seqmap gives them.
struct SequenceRange {
  std::string name;
  int first_frame = 0;
  int end_frame = 0;

  int numFrames() const { return end_frame - first_frame; }
};

// The boxes of one sequence; frames[i] holds frame range.first_frame + i.
struct SequenceBoxes {
  SequenceRange range;
  std::string source;  // the file or log the boxes came from, for errors
  std::vector<std::vector<TrackBox>> frames;
  std::vector<std::string> warnings;  // input accepted as the reference tool accepts it, but worth telling

  // No frames' boxes yet. Throws std::invalid_argument for an empty or inverted range.
  SequenceBoxes(SequenceRange sequence_range, std::string source_name);

  // Places `box` in `frame`. Frames before the range are outside the
  // evaluation and skipped; a frame at or past its end is an InputError naming
  // source:record, and so is a non-finite box. (Inverted boxes are the
  // readers' concern: the KITTI devkit scores them as empty boxes.)
  void add(int frame, TrackBox box);

  // Throws InputError naming source:record when an id appears twice in a frame
  // (a result file with a duplicate (frame, id) is invalid).
  void requireUniqueIds() const;
};

}  // namespace odamot::eval
