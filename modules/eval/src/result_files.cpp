#include "odamot/eval/result_files.hpp"

namespace odamot::eval {

SequenceBoxes firstFrames(SequenceBoxes boxes, int max_frames) {
  if (max_frames < 0 || max_frames >= boxes.range.numFrames()) return boxes;
  boxes.range.end_frame = boxes.range.first_frame + max_frames;
  boxes.frames.resize(static_cast<std::size_t>(max_frames));
  return boxes;
}

MethodScores scoreResultFiles(const GroundTruthSet& set, const std::string& results, const ResultFilesScoring& how,
                              std::vector<std::string>& warnings) {
  MethodScores scores;
  scores.method = how.method;
  scores.options.convention = set.convention;
  scores.options.kitti_class = how.kitti_class;
  for (const GroundTruthSequence& seq : set.sequences) {
    const std::string file = resultFileFor(results, seq.range.name, set.sequences.size());
    const SequenceBoxes gt = firstFrames(loadGroundTruth(set, seq, how.kitti_class), how.max_frames);
    SequenceBoxes found = firstFrames(loadResults(set, seq, file, how.kitti_class), how.max_frames);
    warnings.insert(warnings.end(), found.warnings.begin(), found.warnings.end());
    scores.sequences.push_back(evaluateSequence(gt, found, scores.options));
  }
  scores.combined = combineScores(scores.sequences, "combined");
  return scores;
}

}  // namespace odamot::eval
