#pragma once

// HOTA (Luiten et al., IJCV 2020) and the identity metrics IDF1 / IDP / IDR
// (Ristani et al., ECCV 2016 workshops), computed as TrackEval 1.3 does.

#include <array>

#include "odamot/eval/match_frames.hpp"

namespace odamot::eval {

constexpr int kNumHotaAlphas = 19;
// The localisation thresholds 0.05, 0.10, ..., 0.95, as numpy.arange(0.05, 0.99, 0.05) gives them.
std::array<double, kNumHotaAlphas> hotaAlphas();

// Per-alpha sums of one or more sequences. The association sums are weighted
// by the true positives, so that summing them combines sequences the way
// TrackEval's combine_sequences does.
struct HotaCounts {
  using PerAlpha = std::array<double, kNumHotaAlphas>;
  PerAlpha tp{}, fn{}, fp{};
  PerAlpha localisation_sum{};  // IoU over the true positives
  PerAlpha association_sum{};   // sum over matched (gt, tracker) id pairs of matches * Jaccard(ids)
  PerAlpha association_recall_sum{};
  PerAlpha association_precision_sum{};

  HotaCounts& operator+=(const HotaCounts& o);
};

struct HotaFigures {
  HotaCounts::PerAlpha hota{}, det_a{}, ass_a{}, det_re{}, det_pr{}, ass_re{}, ass_pr{}, loc_a{};
  // Means over the alphas, the figures TrackEval reports.
  double mean_hota = 0, mean_det_a = 0, mean_ass_a = 0, mean_det_re = 0, mean_det_pr = 0;
  double mean_ass_re = 0, mean_ass_pr = 0, mean_loc_a = 0;
};

HotaCounts hotaCounts(const MatchSequence& seq);
HotaFigures hotaFigures(const HotaCounts& c);

struct IdentityCounts {
  long idtp = 0, idfn = 0, idfp = 0;

  IdentityCounts& operator+=(const IdentityCounts& o);
};

struct IdentityFigures {
  double idf1 = 0, idp = 0, idr = 0;
};

// The global one-to-one assignment of ground truth to tracker ids that
// maximises the frames where the pair overlaps with IoU >= 0.5.
IdentityCounts identityCounts(const MatchSequence& seq);
IdentityFigures identityFigures(const IdentityCounts& c);

}  // namespace odamot::eval
