#include "odamot/eval/evaluation.hpp"

#include <stdexcept>

#include "odamot/eval/match_frames.hpp"

namespace odamot::eval {

SequenceScores evaluateSequence(const SequenceBoxes& gt, const SequenceBoxes& results,
                                const EvaluationOptions& options) {
  if (gt.range.first_frame != results.range.first_frame || gt.range.end_frame != results.range.end_frame) {
    throw std::invalid_argument("sequence " + gt.range.name + ": ground truth (" + gt.source + ") and results (" +
                                results.source + ") cover different frames");
  }
  SequenceScores s;
  s.name = gt.range.name;
  s.first_frame = gt.range.first_frame;
  MatchSequence matching;
  if (options.convention == Convention::Kitti) {
    s.clear = kittiClearMot(gt, results, options.kitti_class, &s.per_frame);
    matching = trackEvalKittiFrames(gt, results, options.kitti_class);
  } else {
    matching = motChallengeFrames(gt, results, options.convention);
    s.clear = motChallengeClearMot(matching, &s.per_frame);
  }
  s.hota = hotaCounts(matching);
  s.identity = identityCounts(matching);
  return s;
}

SequenceScores combineScores(const std::vector<SequenceScores>& sequences, const std::string& name) {
  SequenceScores sum;
  sum.name = name;
  for (const SequenceScores& s : sequences) {
    sum.clear += s.clear;
    sum.hota += s.hota;
    sum.identity += s.identity;
  }
  return sum;
}

Figures computeFigures(const SequenceScores& scores) {
  return {clearMotFigures(scores.clear), hotaFigures(scores.hota), identityFigures(scores.identity)};
}

}  // namespace odamot::eval
