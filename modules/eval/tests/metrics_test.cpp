// HOTA and IDF1 on cases small enough to compute by hand, the published
// TUD-Campus reference, and the JSON / table output.

#include <cmath>

#include <gtest/gtest.h>

#include "builders.hpp"
#include "odamot/common/error.hpp"
#include "odamot_test/shared_data.hpp"

namespace odamot::eval {
namespace {

using testing::put;
using testing::sequence;

Figures motFigures(const SequenceBoxes& gt, const SequenceBoxes& results) {
  EvaluationOptions options;
  options.convention = Convention::Mot15;
  return computeFigures(evaluateSequence(gt, results, options));
}

TEST(Hota, PerfectTrackingScoresOne) {
  auto gt = sequence(3), results = sequence(3);
  for (int f = 0; f < 3; ++f) {
    put(gt, f, 1, "", 0, 0, 100, 100);
    put(results, f, 7, "", 0, 0, 100, 100);
  }
  const Figures f = motFigures(gt, results);
  EXPECT_DOUBLE_EQ(f.hota.mean_hota, 1.0);
  EXPECT_DOUBLE_EQ(f.hota.mean_loc_a, 1.0);
  EXPECT_DOUBLE_EQ(f.identity.idf1, 1.0);
}

TEST(Hota, IouOfOneHalfPassesTheAlphasUpToOneHalf) {
  auto gt = sequence(2), results = sequence(2);
  for (int f = 0; f < 2; ++f) {
    put(gt, f, 1, "", 0, 0, 100, 100);
    put(results, f, 7, "", 0, 0, 100, 50);  // IoU exactly 0.5
  }
  const Figures f = motFigures(gt, results);
  // alpha 0.05 .. 0.50 (10 values) match with DetA = AssA = 1, the 9 above do not.
  EXPECT_NEAR(f.hota.mean_hota, 10.0 / 19, 1e-15);
  EXPECT_NEAR(f.hota.mean_det_a, 10.0 / 19, 1e-15);
  // LocA is 0.5 where there are matches and 1 (TrackEval's convention) where there are none.
  EXPECT_NEAR(f.hota.mean_loc_a, (10 * 0.5 + 9 * 1.0) / 19, 1e-15);
  EXPECT_DOUBLE_EQ(f.identity.idf1, 1.0);  // IoU >= 0.5 is an identity match
}

TEST(Hota, IdSplitHalvesAssociation) {
  auto gt = sequence(4), results = sequence(4);
  for (int f = 0; f < 4; ++f) {
    put(gt, f, 1, "", 0, 0, 100, 100);
    put(results, f, f < 2 ? 7 : 8, "", 0, 0, 100, 100);
  }
  const Figures f = motFigures(gt, results);
  // Each id pair: 2 matches, |gt| = 4, |tracker| = 2: Jaccard 2 / 4; AssA = (2 * 0.5 + 2 * 0.5) / 4.
  EXPECT_DOUBLE_EQ(f.hota.mean_ass_a, 0.5);
  EXPECT_DOUBLE_EQ(f.hota.mean_det_a, 1.0);
  EXPECT_DOUBLE_EQ(f.hota.mean_hota, std::sqrt(0.5));
  // IDF1: the best id pair covers 2 of 4 frames: IDTP 2, IDFN 2, IDFP 2.
  EXPECT_DOUBLE_EQ(f.identity.idf1, 0.5);
  EXPECT_DOUBLE_EQ(f.identity.idp, 0.5);
  EXPECT_DOUBLE_EQ(f.identity.idr, 0.5);
}

TEST(Hota, AlphasAreNumpysArange) {
  const auto a = hotaAlphas();
  EXPECT_DOUBLE_EQ(a.front(), 0.05);
  EXPECT_NEAR(a.back(), 0.95, 1e-15);
  EXPECT_EQ(a.size(), 19u);
}

TEST(Identity, GlobalAssignmentIsOneToOne) {
  // Two ground truth objects both followed by tracker id 7 in turn: only one can own it.
  auto gt = sequence(4), results = sequence(4);
  for (int f = 0; f < 4; ++f) {
    put(gt, f, 1, "", 0, 0, 100, 100);
    put(gt, f, 2, "", 300, 0, 400, 100);
    put(results, f, 7, "", f < 3 ? 0 : 300, 0, f < 3 ? 100 : 400, 100);
  }
  const IdentityCounts c = identityCounts(motChallengeFrames(gt, results, Convention::Mot15));
  EXPECT_EQ(c.idtp, 3);
  EXPECT_EQ(c.idfn, 5);
  EXPECT_EQ(c.idfp, 1);
}

TEST(Combine, CountsAreSummedBeforeTheFigures) {
  auto gt = sequence(1), hit = sequence(1), miss = sequence(1);
  put(gt, 0, 1, "car", 0, 0, 100, 100);
  put(hit, 0, 5, "car", 0, 0, 100, 100);
  const EvaluationOptions kitti;
  const auto a = evaluateSequence(gt, hit, kitti), b = evaluateSequence(gt, miss, kitti);
  const SequenceScores sum = combineScores({a, b}, "combined");
  EXPECT_EQ(sum.clear.tp, 1);
  EXPECT_EQ(sum.clear.fn, 1);
  EXPECT_EQ(sum.clear.frames, 2);
  EXPECT_DOUBLE_EQ(computeFigures(sum).clear.mota, 0.5);
  EXPECT_DOUBLE_EQ(computeFigures(sum).hota.mean_det_a, 0.5);
}

TEST(Report, JsonIsDeterministicAndReadsBack) {
  auto gt = sequence(2), results = sequence(2);
  put(gt, 0, 1, "car", 0, 0, 100, 100);
  put(gt, 1, 1, "car", 0, 0, 100, 100);
  put(results, 0, 5, "car", 0, 0, 100, 90);
  auto scored = [&] {
    MethodScores m;
    m.method = "toy";
    m.sequences = {evaluateSequence(gt, results, m.options)};
    m.combined = combineScores(m.sequences, "combined");
    return m;
  };
  const MethodScores m = scored();
  // Two evaluations of the same boxes give the same bytes.
  EXPECT_EQ(toJson(m), toJson(scored()));
  const auto file = (testing::freshDir() / "toy.json").string();
  writeJson(file, m);
  const SummaryRow read = readSummaryRow(file), direct = summaryRow("toy", m.combined);
  EXPECT_EQ(read.label, "toy");
  for (const auto& key : tableColumnKeys()) EXPECT_DOUBLE_EQ(read.values.at(key), direct.values.at(key)) << key;
  // One match at IoU 0.9 in frame 0, a miss in frame 1, no false positive.
  EXPECT_DOUBLE_EQ(read.values.at("mota"), 0.5);
  EXPECT_NEAR(read.values.at("motp"), 0.9, 1e-12);
  EXPECT_DOUBLE_EQ(read.values.at("recall"), 0.5);
  EXPECT_DOUBLE_EQ(read.values.at("precision"), 1.0);
  EXPECT_DOUBLE_EQ(read.values.at("ids"), 0);
  const std::string table = formatTable({read}, TableStyle::Markdown);
  EXPECT_NE(table.find("| Method | MOTA %"), std::string::npos) << table;
  EXPECT_NE(table.find("| toy    |"), std::string::npos) << table;
}

TEST(Report, WriteJsonCreatesItsFolderOrSaysWhyNot) {
  MethodScores m;
  m.method = "toy";
  m.combined = combineScores(m.sequences, "combined");
  const auto dir = testing::freshDir();
  const auto nested = (dir / "new" / "deeper" / "toy.json").string();
  writeJson(nested, m);
  EXPECT_EQ(readSummaryRow(nested).label, "toy");
  const auto blocked = testing::writeText(dir / "a_file", "x");
  try {
    writeJson((std::filesystem::path(blocked) / "toy.json").string(), m);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot create the folder"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("a_file"), std::string::npos) << e.what();
  }
}

TEST(Report, MissingKeyIsAnErrorNamingIt) {
  const auto file = testing::writeText(testing::freshDir() / "bad.json", "{\"method\": \"x\", \"combined\": {}}");
  try {
    readSummaryRow(file);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("missing key 'combined.figures'"), std::string::npos) << e.what();
  }
}

// py-motmetrics 1.4.0's test_motchallenge_files expectations (../shared/reference/README.md).
TEST(TudCampusReference, MotChallengeModeReproducesPyMotmetrics) {
  ODAMOT_REQUIRE_SHARED("reference/motmetrics_tud_campus");
  const auto dir = odamot::testing::sharedDir() / "reference" / "motmetrics_tud_campus";
  const std::string gt_file = (dir / "gt.txt").string();
  const SequenceRange range = motRange(gt_file, (dir / "seqinfo.ini").string(), "TUD-Campus");
  const SequenceBoxes gt = loadMotFile(gt_file, range, FileRole::GroundTruth, Convention::Mot15);
  const SequenceBoxes results = loadMotFile((dir / "test.txt").string(), range, FileRole::Results, Convention::Mot15);
  EvaluationOptions options;
  options.convention = Convention::Mot15;
  const SequenceScores s = evaluateSequence(gt, results, options);
  const Figures f = computeFigures(s);
  EXPECT_NEAR(f.identity.idf1, 0.557659, 1e-6);
  EXPECT_NEAR(f.identity.idp, 0.729730, 1e-6);
  EXPECT_NEAR(f.identity.idr, 0.451253, 1e-6);
  EXPECT_NEAR(f.clear.recall, 0.582173, 1e-6);
  EXPECT_NEAR(f.clear.precision, 0.941441, 1e-6);
  EXPECT_EQ(s.clear.mostly_tracked + s.clear.partly_tracked + s.clear.mostly_lost, 8);
  EXPECT_EQ(s.clear.mostly_tracked, 1);
  EXPECT_EQ(s.clear.partly_tracked, 6);
  EXPECT_EQ(s.clear.mostly_lost, 1);
  EXPECT_EQ(s.clear.fp, 13);
  EXPECT_EQ(s.clear.fn, 150);
  EXPECT_EQ(s.clear.id_switches, 7);
  EXPECT_EQ(s.clear.fragmentations, 7);
  EXPECT_NEAR(f.clear.mota, 0.526462, 1e-6);
  EXPECT_NEAR(1 - f.clear.motp, 0.277201, 1e-6);
}

}  // namespace
}  // namespace odamot::eval

namespace odamot::eval {
namespace {

// One car tracked by id 7, then by id 8 from frame 2; a false positive in frame 3.
void idChangeCase(SequenceBoxes& gt, SequenceBoxes& results) {
  for (int f = 0; f < 4; ++f) {
    testing::put(gt, f, 1, "car", 0, 0, 100, 100);
    testing::put(results, f, f < 2 ? 7 : 8, "car", 2, 0, 100, 100);
  }
  testing::put(results, 3, 9, "car", 300, 0, 400, 100);
}

TEST(PerFrame, CountsPlaceTheSwitchInItsFrameInBothConventions) {
  for (const Convention c : {Convention::Kitti, Convention::Mot15}) {
    auto gt = testing::sequence(4), results = testing::sequence(4);
    idChangeCase(gt, results);
    EvaluationOptions options;
    options.convention = c;
    const SequenceScores s = evaluateSequence(gt, results, options);
    ASSERT_EQ(s.per_frame.size(), 4u) << conventionName(c);
    for (int f = 0; f < 4; ++f) {
      EXPECT_EQ(s.per_frame[f].tp, 1) << conventionName(c) << " frame " << f;
      EXPECT_EQ(s.per_frame[f].fn, 0);
      EXPECT_EQ(s.per_frame[f].fp, f == 3 ? 1 : 0);
      EXPECT_EQ(s.per_frame[f].id_switches, f == 2 ? 1 : 0);
    }
    EXPECT_EQ(s.clear.id_switches, 1);
    const std::string json = toJson({"m", options, {s}, combineScores({s}, "combined")});
    EXPECT_NE(json.find("\"per_frame\": {\n"), std::string::npos) << json;
    EXPECT_NE(json.find("\"ids\": [0, 0, 1, 0]"), std::string::npos) << json;
  }
}

}  // namespace
}  // namespace odamot::eval
