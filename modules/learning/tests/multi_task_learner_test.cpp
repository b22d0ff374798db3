#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "odamot/common/random.hpp"
#include "odamot/learning/multi_task_learner.hpp"

namespace odamot::learning {
namespace {

constexpr int kDim = 6;

features::DescriptorMatrix randomRows(Rng& rng, int rows, float offset) {
  features::DescriptorMatrix m(rows, kDim);
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < kDim; ++c) m(r, c) = static_cast<float>(rng.normal() * 0.5 + (c < 2 ? offset : 0));
  }
  return m;
}

TargetSamples samplesFor(int id, Rng& rng, bool is_new = false, int component = 0) {
  TargetSamples s;
  s.target_id = id;
  s.is_new = is_new;
  s.component = component;
  s.positives = randomRows(rng, 1, 1.0f);
  s.negatives = randomRows(rng, 8, -1.0f);
  return s;
}

LinearModel categoryModel() {
  LinearModel w;
  w.weights = Eigen::VectorXd::LinSpaced(kDim, 0.5, -0.5);
  w.bias = -0.25;
  return w;
}

LearnerParams fastParams() {
  LearnerParams p;
  p.learning_rate = 0.05;
  p.lambda = 0.1;
  p.epochs = 3;
  return p;
}

TEST(MultiTaskLearner, GradientMatchesFiniteDifferences) {
  Rng rng(3);
  MultiTaskLearner learner(fastParams(), {categoryModel()});
  const TargetSamples s = samplesFor(1, rng);
  LinearModel model = categoryModel();
  model.weights += Eigen::VectorXd::Constant(kDim, 0.3);
  model.bias = 0.4;
  LinearModel anchor = categoryModel();
  const LinearModel g = learner.targetGradient(model, s, anchor);
  const double h = 1e-6;
  for (int i = 0; i < kDim; ++i) {
    LinearModel plus = model, minus = model;
    plus.weights[i] += h;
    minus.weights[i] -= h;
    const double numeric =
        (learner.targetObjective(plus, s, anchor) - learner.targetObjective(minus, s, anchor)) / (2 * h);
    EXPECT_NEAR(g.weights[i], numeric, 1e-6) << "weight " << i;
  }
  LinearModel plus = model, minus = model;
  plus.bias += h;
  minus.bias -= h;
  EXPECT_NEAR(g.bias, (learner.targetObjective(plus, s, anchor) - learner.targetObjective(minus, s, anchor)) / (2 * h),
              1e-6);
}

TEST(MultiTaskLearner, OneSgdStepOnOneSampleFollowsTheBatchGradient) {
  // One sample, one epoch: the SGD loop takes exactly one step along the
  // sample gradient, which is then the batch gradient of the target's term.
  Rng rng(12);
  LearnerParams p = fastParams();
  p.epochs = 1;
  TargetSamples s;
  s.target_id = 1;
  s.is_new = true;
  s.positives = randomRows(rng, 1, 1.0f);
  s.negatives = features::DescriptorMatrix(0, kDim);
  MultiTaskLearner learner(p, {categoryModel()});
  const LinearModel g = learner.targetGradient(categoryModel(), s, categoryModel());
  learner.update({s});
  const LinearModel& stepped = learner.targetModels().at(1);
  ASSERT_GT(g.weights.norm(), 1e-3);
  EXPECT_LT((stepped.weights - (categoryModel().weights - p.learning_rate * g.weights)).norm(), 1e-15);
  EXPECT_NEAR(stepped.bias, categoryModel().bias - p.learning_rate * g.bias, 1e-15);
}

TEST(MultiTaskLearner, SgdConvergesWhereTheBatchGradientVanishes) {
  // SGD and targetGradient describe one objective: many small steps of the
  // loop end near a stationary point of the batch gradient.
  Rng rng(13);
  LearnerParams p = fastParams();
  p.learning_rate = 0.01;
  p.epochs = 3000;
  const TargetSamples s = samplesFor(1, rng, true);
  MultiTaskLearner learner(p, {categoryModel()});
  const double before = learner.targetGradient(categoryModel(), s, categoryModel()).weights.norm();
  learner.update({s});
  const double after = learner.targetGradient(learner.targetModels().at(1), s, categoryModel()).weights.norm();
  EXPECT_GT(before, 0.1);
  EXPECT_LT(after, 0.02 * before);
}

TEST(MultiTaskLearner, SgdLowersTheTargetObjective) {
  Rng rng(4);
  LearnerParams p = fastParams();
  p.epochs = 20;
  MultiTaskLearner learner(p, {categoryModel()});
  const TargetSamples s = samplesFor(1, rng, true);
  const double before = learner.targetObjective(categoryModel(), s, categoryModel());
  learner.update({s});
  const double after = learner.targetObjective(learner.targetModels().at(1), s, categoryModel());
  EXPECT_LT(after, before);
}

// w_bar(t-1) = ((1, -2), 0.5) and two target models, ((4, 0), 2) and ((-2, 6), -3).
struct CategoryAndTwoTargets {
  LinearModel previous, a, b;
};

CategoryAndTwoTargets categoryAndTwoTargets() {
  CategoryAndTwoTargets m;
  m.previous.weights = Eigen::Vector2d(1, -2);
  m.previous.bias = 0.5;
  m.a.weights = Eigen::Vector2d(4, 0);
  m.a.bias = 2;
  m.b.weights = Eigen::Vector2d(-2, 6);
  m.b.bias = -3;
  return m;
}

TEST(UpdateCategoryMean, IsEquation3) {
  const auto [previous, a, b] = categoryAndTwoTargets();
  // (N_bar(t-1) w_bar(t-1) + w_a + w_b) / (N_bar(t-1) + 2) with N_bar(t-1) = 2.
  const LinearModel mean = updateCategoryMean(previous, 2, {&a, &b});
  EXPECT_EQ(mean.weights, Eigen::Vector2d(1, 0.5));
  EXPECT_EQ(mean.bias, 0.0);
  // N_bar(t-1) = 0 (the paper's start): the mean of the instances alone.
  EXPECT_EQ(updateCategoryMean(previous, 0, {&a, &b}).weights, Eigen::Vector2d(1, 3));
  EXPECT_EQ(updateCategoryMean(previous, 0, {}).weights, previous.weights);
}

TEST(UpdateCategoryBoundedStep, BoundsTheRunningMeansStep) {
  const auto [previous, a, b] = categoryAndTwoTargets();
  // The mean of a and b is (1, 3), bias -0.5; with N_bar(t-1) = 2 the running
  // mean's step is 2 / 4 = 0.5.
  const LinearModel within = updateCategoryBoundedStep(previous, 2, {&a, &b}, 0.5);
  const LinearModel mean = updateCategoryMean(previous, 2, {&a, &b});
  EXPECT_EQ(within.weights, mean.weights);
  EXPECT_EQ(within.bias, mean.bias);
  EXPECT_EQ(within.weights, Eigen::Vector2d(1, 0.5));
  // At most a quarter of the way: (1, -2) + 0.25 ((1, 3) - (1, -2)), bias 0.5 + 0.25 (-0.5 - 0.5).
  const LinearModel bounded = updateCategoryBoundedStep(previous, 2, {&a, &b}, 0.25);
  EXPECT_EQ(bounded.weights, Eigen::Vector2d(1, -0.75));
  EXPECT_EQ(bounded.bias, 0.25);
  // A large N_bar(t-1): the running mean's small step, unbounded.
  EXPECT_EQ(updateCategoryBoundedStep(previous, 1e6, {&a, &b}, 0.25).weights,
            updateCategoryMean(previous, 1e6, {&a, &b}).weights);
  EXPECT_EQ(updateCategoryBoundedStep(previous, 2, {}, 0.25).weights, previous.weights);
}

TEST(MultiTaskLearner, CategoryMovesByTheBoundedStep) {
  // With category_max_step, w_bar follows w_bar(t-1) + s (mean_i w_i(t) -
  // w_bar(t-1)), s = min(N_t / (N_bar(t-1) + N_t), 0.1), recomputed here from
  // the target models; N_bar counts every model.
  LearnerParams p = fastParams();
  p.category_max_step = 0.1;
  MultiTaskLearner bounded(p, {categoryModel()});
  MultiTaskLearner plain(fastParams(), {categoryModel()});
  Rng rng(5);
  LinearModel expected = categoryModel();
  double count = 0;
  for (int frame = 0; frame < 8; ++frame) {
    std::vector<TargetSamples> samples = {samplesFor(1, rng, frame == 0)};
    if (frame >= 2) samples.push_back(samplesFor(2, rng, frame == 2));
    bounded.update(samples);
    plain.update(samples);
    Eigen::VectorXd mean = Eigen::VectorXd::Zero(kDim);
    double bias = 0;
    for (const auto& [id, model] : bounded.targetModels()) {
      mean += model.weights / static_cast<double>(samples.size());
      bias += model.bias / static_cast<double>(samples.size());
    }
    const double n = static_cast<double>(samples.size());
    const double step = std::min(n / (count + n), 0.1);
    expected.weights += step * (mean - expected.weights);
    expected.bias += step * (bias - expected.bias);
    count += n;
    EXPECT_LT((bounded.categoryModels()[0].weights - expected.weights).norm(), 1e-12) << frame;
    EXPECT_NEAR(bounded.categoryModels()[0].bias, expected.bias, 1e-12) << frame;
    EXPECT_DOUBLE_EQ(bounded.categoryCount(0), count);
  }
  // The plain running mean (prior count 0) took the first target model whole.
  EXPECT_GT((plain.categoryModels()[0].weights - bounded.categoryModels()[0].weights).norm(), 1e-6);
}

TEST(MultiTaskLearner, CategoryIsTheRunningMeanOfAllTargetModels) {
  // Eq. (3) against a direct mean over the recorded history of every w_i(t).
  Rng rng(5);
  MultiTaskLearner learner(fastParams(), {categoryModel()});
  Eigen::VectorXd history_sum = Eigen::VectorXd::Zero(kDim);
  double bias_sum = 0;
  int history_count = 0;
  for (int frame = 0; frame < 6; ++frame) {
    std::vector<TargetSamples> samples;
    if (frame == 0) samples = {samplesFor(1, rng, true), samplesFor(2, rng, true)};
    if (frame == 1 || frame == 2) samples = {samplesFor(1, rng), samplesFor(2, rng)};
    if (frame == 2) samples.push_back(samplesFor(3, rng, true));
    if (frame == 3) {
      // Target 2 ends without samples; target 1 is lost (no samples either).
      TargetSamples ended;
      ended.target_id = 2;
      ended.has_ended = true;
      samples = {ended, samplesFor(3, rng)};
    }
    if (frame >= 4) samples = {samplesFor(1, rng), samplesFor(3, rng)};
    learner.update(samples);
    for (const auto& s : samples) {
      if (s.positives.rows() + s.negatives.rows() == 0) continue;
      history_sum += learner.targetModels().at(s.target_id).weights;
      bias_sum += learner.targetModels().at(s.target_id).bias;
      ++history_count;
    }
    EXPECT_LT((learner.categoryModels()[0].weights - history_sum / history_count).norm(), 1e-12) << frame;
    EXPECT_NEAR(learner.categoryModels()[0].bias, bias_sum / history_count, 1e-12);
    EXPECT_DOUBLE_EQ(learner.categoryCount(0), history_count);
  }
  // The ended target is gone, its contributions stay in the mean above.
  EXPECT_EQ(learner.targetModels().count(2), 0u);
  EXPECT_EQ(learner.targetModels().size(), 2u);
}

// Negatives the category model accepts (people other than the target) among
// ones it rejects.
TargetSamples samplesAmongPeople(int id, Rng& rng, bool is_new = false) {
  TargetSamples s = samplesFor(id, rng, is_new);
  const features::DescriptorMatrix people = randomRows(rng, 3, 1.5f);
  features::DescriptorMatrix negatives(s.negatives.rows() + people.rows(), kDim);
  negatives << people.topRows(2), s.negatives, people.bottomRows(1);
  s.negatives = negatives;
  return s;
}

TEST(CategoryShareSamples, KeepThePositivesAndTheNegativesTheGenericModelRejects) {
  Rng rng(11);
  const TargetSamples s = samplesAmongPeople(4, rng, true);
  const LinearModel generic = categoryModel();
  const TargetSamples share = categoryShareSamples(s, generic);
  EXPECT_EQ(share.target_id, 4);
  EXPECT_TRUE(share.is_new);
  EXPECT_EQ(share.positives, s.positives);
  int kept = 0;
  for (Eigen::Index r = 0; r < s.negatives.rows(); ++r) {
    if (generic.probability(generic.score(s.negatives.row(r))) >= 0.5) continue;
    ASSERT_LT(kept, share.negatives.rows());
    EXPECT_EQ(share.negatives.row(kept), s.negatives.row(r)) << r;
    ++kept;
  }
  EXPECT_EQ(kept, share.negatives.rows());
  // The three people are left out, and at least the eight background windows' mean is kept.
  EXPECT_LE(share.negatives.rows(), s.negatives.rows() - 3);
  EXPECT_GE(share.negatives.rows(), 4);
}

// Learner `shared` (params `with_shares`) averages category shares; learner
// `plain` (the paper's Eq. (3)) is fed only what the shares learn from
// (`shareOf` each target's samples): its target models and category are then
// the shares and the category of `shared`, exactly, since both start from and
// are pulled towards the same w_bar.
template <typename MakeSamples, typename ShareOf>
void expectTheCategoryIsTheSharesRunningMean(const LearnerParams& with_shares, MakeSamples makeSamples,
                                             ShareOf shareOf) {
  MultiTaskLearner shared(with_shares, {categoryModel()});
  MultiTaskLearner plain(fastParams(), {categoryModel()});
  MultiTaskLearner unshared(fastParams(), {categoryModel()});
  Rng rng(9);
  for (int frame = 0; frame < 5; ++frame) {
    std::vector<TargetSamples> samples = {makeSamples(1, rng, frame == 0)};
    if (frame >= 1) samples.push_back(makeSamples(2, rng, frame == 1));
    std::vector<TargetSamples> share_samples;
    for (const auto& s : samples) share_samples.push_back(shareOf(s));
    shared.update(samples);
    plain.update(share_samples);
    unshared.update(samples);
    ASSERT_EQ(shared.categoryShares().size(), samples.size());
    for (const auto& [id, model] : plain.targetModels()) {
      EXPECT_EQ(shared.categoryShares().at(id).weights, model.weights) << frame;
      EXPECT_EQ(shared.categoryShares().at(id).bias, model.bias) << frame;
    }
    EXPECT_EQ(shared.categoryModels()[0].weights, plain.categoryModels()[0].weights) << frame;
    if (frame == 0) {
      // The target model itself learns from every negative, as without shares.
      EXPECT_EQ(shared.targetModels().at(1).weights, unshared.targetModels().at(1).weights);
    }
  }
  // The people the shares do not learn against: the shares' mean accepts them more.
  const features::DescriptorMatrix person = randomRows(rng, 1, 1.5f);
  EXPECT_GT(shared.categoryModels()[0].score(person.row(0)), unshared.categoryModels()[0].score(person.row(0)));
  EXPECT_TRUE(unshared.categoryShares().empty());
}

TEST(MultiTaskLearner, WithCategorySharesTheCategoryIsTheirRunningMean) {
  LearnerParams with_shares = fastParams();
  with_shares.category_background_negatives_only = true;
  expectTheCategoryIsTheSharesRunningMean(
      with_shares, [](int id, Rng& rng, bool is_new) { return samplesAmongPeople(id, rng, is_new); },
      [](const TargetSamples& s) { return categoryShareSamples(s, categoryModel()); });
}

// samplesAmongPeople's negatives with proposal scores: the people are
// proposals the detector accepts (0.9, 0.6, 0.95), the first background
// window a proposal it doubts (0.3), the others not proposals (NaN).
TargetSamples scoredSamplesAmongPeople(int id, Rng& rng, bool is_new = false) {
  TargetSamples s = samplesAmongPeople(id, rng, is_new);
  s.negative_proposal_scores.assign(static_cast<std::size_t>(s.negatives.rows()),
                                    std::numeric_limits<double>::quiet_NaN());
  s.negative_proposal_scores[0] = 0.9;
  s.negative_proposal_scores[1] = 0.6;
  s.negative_proposal_scores[2] = 0.3;
  s.negative_proposal_scores.back() = 0.95;
  return s;
}

TEST(WithoutDetectedNegatives, LeavesOutTheProposalsScoredAtOrAboveTheThreshold) {
  Rng rng(13);
  const TargetSamples s = scoredSamplesAmongPeople(4, rng, true);
  const TargetSamples share = withoutDetectedNegatives(s, 0.6);
  EXPECT_EQ(share.target_id, 4);
  EXPECT_TRUE(share.is_new);
  EXPECT_EQ(share.positives, s.positives);
  ASSERT_EQ(share.negatives.rows(), s.negatives.rows() - 3);
  ASSERT_EQ(share.negative_proposal_scores.size(), static_cast<std::size_t>(share.negatives.rows()));
  // Rows 2 .. n-2 of the original, in order, with their scores.
  for (Eigen::Index r = 0; r < share.negatives.rows(); ++r) {
    EXPECT_EQ(share.negatives.row(r), s.negatives.row(r + 2)) << r;
  }
  EXPECT_EQ(share.negative_proposal_scores[0], 0.3);
  EXPECT_TRUE(std::isnan(share.negative_proposal_scores[1]));
  // Above 0.9 only the last person goes; without scores nothing does.
  EXPECT_EQ(withoutDetectedNegatives(s, 0.91).negatives.rows(), s.negatives.rows() - 1);
  TargetSamples unscored = s;
  unscored.negative_proposal_scores.clear();
  EXPECT_EQ(withoutDetectedNegatives(unscored, 0.6).negatives, s.negatives);
  unscored.negative_proposal_scores = {0.5};
  EXPECT_THAT([&] { withoutDetectedNegatives(unscored, 0.6); },
              ::testing::ThrowsMessage<std::invalid_argument>(::testing::HasSubstr("1 proposal scores for 11")));
}

TEST(MultiTaskLearner, WithoutDetectedNegativesTheCategoryIsTheSharesRunningMean) {
  // The shares that learn without the negatives the detector accepts.
  LearnerParams without_detections = fastParams();
  without_detections.category_share_detection_threshold = 0.6;
  expectTheCategoryIsTheSharesRunningMean(
      without_detections, [](int id, Rng& rng, bool is_new) { return scoredSamplesAmongPeople(id, rng, is_new); },
      [](const TargetSamples& s) { return withoutDetectedNegatives(s, 0.6); });
}

TEST(MultiTaskLearner, InitialTargetModelIsTheWarmStartOrZero) {
  LinearModel other = categoryModel();
  other.bias = 3;
  const MultiTaskLearner warm(fastParams(), {categoryModel(), other});
  EXPECT_EQ(warm.initialTargetModel(1).weights, other.weights);
  EXPECT_EQ(warm.initialTargetModel(1).bias, 3);
  LearnerParams cold = fastParams();
  cold.warm_start = false;
  const MultiTaskLearner cft(cold, {categoryModel(), other});
  EXPECT_TRUE(cft.initialTargetModel(1).weights.isZero());
  EXPECT_EQ(cft.initialTargetModel(1).weights.size(), kDim);
  EXPECT_EQ(cft.initialTargetModel(1).bias, 0);
}

TEST(MultiTaskLearner, WarmStartCopiesTheComponentThatDetectedTheTarget) {
  LearnerParams p = fastParams();
  p.learning_rate = 0;  // look at the initialisation alone
  LinearModel other = categoryModel();
  other.weights *= -2;
  other.bias = 3;
  MultiTaskLearner learner(p, {categoryModel(), other});
  TargetSamples s;
  s.target_id = 9;
  s.is_new = true;
  s.component = 1;
  learner.update({s});
  EXPECT_EQ(learner.targetModels().at(9).weights, other.weights);
  EXPECT_EQ(learner.targetModels().at(9).bias, 3);
  EXPECT_EQ(learner.targetComponent(9), 1);
}

TEST(MultiTaskLearner, CftStartsFromZeroAndKeepsTheCategoryFixed) {
  Rng rng(6);
  LearnerParams p = fastParams();
  p.warm_start = false;
  p.multi_task = false;
  p.adapt_category = false;
  LearnerParams no_sgd = p;
  no_sgd.learning_rate = 0;
  MultiTaskLearner init_only(no_sgd, {categoryModel()});
  init_only.update({samplesFor(1, rng, true)});
  EXPECT_TRUE(init_only.targetModels().at(1).weights.isZero());
  EXPECT_EQ(init_only.targetModels().at(1).bias, 0);

  MultiTaskLearner learner(p, {categoryModel()});
  learner.update({samplesFor(1, rng, true)});
  learner.update({samplesFor(1, rng)});
  EXPECT_EQ(learner.categoryModels()[0].weights, categoryModel().weights);
  EXPECT_DOUBLE_EQ(learner.categoryCount(0), 0);
  EXPECT_FALSE(learner.targetModels().at(1).weights.isZero());
}

TEST(MultiTaskLearner, CitWarmStartsWithoutTheMultiTaskTerm) {
  Rng rng(7);
  LearnerParams cit = fastParams();
  cit.multi_task = false;
  cit.adapt_category = false;
  LearnerParams odamot = fastParams();
  const TargetSamples s = samplesFor(1, rng, true);
  MultiTaskLearner a(cit, {categoryModel()}), b(odamot, {categoryModel()});
  a.update({s});
  b.update({s});
  // Same data, same order: only the multi-task term differs...
  EXPECT_GT((a.targetModels().at(1).weights - b.targetModels().at(1).weights).norm(), 1e-6);
  // ... and without it the objective is the loss alone.
  LinearModel far = categoryModel();
  far.weights *= 5;
  EXPECT_NEAR(a.targetObjective(far, s, categoryModel()), a.targetObjective(far, s, far), 1e-12);
  EXPECT_EQ(a.categoryModels()[0].weights, categoryModel().weights);
  EXPECT_NE(b.categoryModels()[0].weights, categoryModel().weights);
}

TEST(MultiTaskLearner, SameSeedSameModelsDifferentSeedDifferentOrder) {
  auto run = [](uint64_t seed) {
    Rng rng(8);
    LearnerParams p = fastParams();
    p.seed = seed;
    MultiTaskLearner learner(p, {categoryModel()});
    learner.update({samplesFor(1, rng, true), samplesFor(2, rng, true)});
    learner.update({samplesFor(1, rng), samplesFor(2, rng)});
    return learner.categoryModels()[0].weights;
  };
  EXPECT_EQ(run(1), run(1));
  EXPECT_NE(run(1), run(2));
}

TEST(MultiTaskLearner, RejectsInconsistentInput) {
  Rng rng(9);
  MultiTaskLearner learner(fastParams(), {categoryModel()});
  EXPECT_THAT([&] { learner.update({samplesFor(4, rng)}); },
              ::testing::ThrowsMessage<std::invalid_argument>(::testing::HasSubstr("never announced as new")));
  TargetSamples bad = samplesFor(5, rng, true);
  bad.negatives(0, 2) = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THAT([&] { learner.update({bad}); }, ::testing::ThrowsMessage<std::invalid_argument>(
                                                  ::testing::HasSubstr("target 5: negatives contain non-finite")));
  TargetSamples wide = samplesFor(6, rng, true);
  wide.positives = features::DescriptorMatrix::Zero(1, kDim + 1);
  EXPECT_THROW(learner.update({wide}), std::invalid_argument);
  TargetSamples comp = samplesFor(7, rng, true, 3);
  EXPECT_THROW(learner.update({comp}), std::invalid_argument);
}

TEST(MultiTaskLearner, ComponentsMayHaveDifferentDimensions) {
  Rng rng(10);
  LinearModel wide;
  wide.weights = Eigen::VectorXd::Ones(kDim + 2);
  MultiTaskLearner learner(fastParams(), {categoryModel(), wide});
  TargetSamples a = samplesFor(1, rng, true, 0);
  TargetSamples b;
  b.target_id = 2;
  b.is_new = true;
  b.component = 1;
  b.positives = features::DescriptorMatrix::Ones(1, kDim + 2);
  b.negatives = -features::DescriptorMatrix::Ones(3, kDim + 2);
  learner.update({a, b});
  EXPECT_EQ(learner.categoryModels()[1].weights.size(), kDim + 2);
  EXPECT_DOUBLE_EQ(learner.categoryCount(0), 1);
  EXPECT_DOUBLE_EQ(learner.categoryCount(1), 1);
  TargetSamples moved = samplesFor(2, rng, false, 0);
  EXPECT_THAT([&] { learner.update({moved}); },
              ::testing::ThrowsMessage<std::invalid_argument>(::testing::HasSubstr("changed component")));
}

TEST(MultiTaskLearner, FoldsTheCalibrationOfImportedModels) {
  LinearModel calibrated = categoryModel();
  calibrated.calibration = detector::Calibration{2.0, -1.0};
  MultiTaskLearner learner(fastParams(), {calibrated});
  const LinearModel& folded = learner.categoryModels()[0];
  EXPECT_FALSE(folded.calibration.has_value());
  Rng rng(11);
  const auto x = randomRows(rng, 1, 0.5f);
  const double s = calibrated.score(x.row(0));
  EXPECT_NEAR(folded.probability(folded.score(x.row(0))), calibrated.probability(s), 1e-12);
}

// Frame f of a two-component script: targets appear, learn and end.
std::vector<TargetSamples> scriptFrame(int f) {
  Rng rng = Rng::forStream(21, static_cast<uint64_t>(f));
  std::vector<TargetSamples> frame;
  for (int id = 1; id <= 4; ++id) {
    const int first = 2 * (id - 1), last = first + 5;
    if (f < first || f > last) continue;
    TargetSamples s = samplesFor(id, rng, f == first, id % 2);
    s.has_ended = f == last;
    for (Eigen::Index r = 0; r < s.negatives.rows(); ++r) s.negative_proposal_scores.push_back(rng.uniform());
    frame.push_back(std::move(s));
  }
  return frame;
}

// The learner options a restart must carry through: none, the two kinds of
// category shares (their models are part of the state), the bounded step.
enum class RestoredOption { kNone, kBackgroundShares, kSharesWithoutDetections, kBoundedStep };

class RestoredLearner : public ::testing::TestWithParam<RestoredOption> {};

TEST_P(RestoredLearner, AfterAnyFrameGoesOnExactlyAsTheUninterruptedOne) {
  LearnerParams params = fastParams();
  params.category_background_negatives_only = GetParam() == RestoredOption::kBackgroundShares;
  if (GetParam() == RestoredOption::kSharesWithoutDetections) params.category_share_detection_threshold = 0.5;
  if (GetParam() == RestoredOption::kBoundedStep) params.category_max_step = 0.3;
  LinearModel second = categoryModel();
  second.weights.reverseInPlace();
  auto run = [&](int restart_after) {
    MultiTaskLearner learner(params, {categoryModel(), second});
    std::vector<std::pair<std::vector<LinearModel>, std::map<int, LinearModel>>> out;
    for (int f = 0; f < 12; ++f) {
      learner.update(scriptFrame(f));
      out.emplace_back(learner.categoryModels(), learner.targetModels());
      if (f == restart_after) {
        CheckpointWriter saved;
        learner.saveState(saved);
        MultiTaskLearner restored(params, {categoryModel(), second});
        CheckpointReader in(saved.payload(), "learner state");
        restored.restoreState(in);
        in.finish();
        EXPECT_EQ(restored.categoryCount(1), learner.categoryCount(1));
        learner = restored;
      }
    }
    return out;
  };
  const auto uninterrupted = run(-1);
  for (int after = 0; after < 11; ++after) {
    const auto resumed = run(after);
    for (int f = 0; f < 12; ++f) {
      for (int c = 0; c < 2; ++c) {
        EXPECT_EQ(resumed[f].first[c].weights, uninterrupted[f].first[c].weights) << "after " << after << " f " << f;
        EXPECT_EQ(resumed[f].first[c].bias, uninterrupted[f].first[c].bias) << "after " << after << " f " << f;
      }
      ASSERT_EQ(resumed[f].second.size(), uninterrupted[f].second.size()) << "after " << after << " f " << f;
      for (const auto& [id, model] : uninterrupted[f].second) {
        EXPECT_EQ(resumed[f].second.at(id).weights, model.weights) << "target " << id << " after " << after;
        EXPECT_EQ(resumed[f].second.at(id).bias, model.bias) << "target " << id << " after " << after;
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(LearnerOptions, RestoredLearner,
                         ::testing::Values(RestoredOption::kNone, RestoredOption::kBackgroundShares,
                                           RestoredOption::kSharesWithoutDetections, RestoredOption::kBoundedStep));

TEST(MultiTaskLearner, AStateThatDoesNotFitTheProfileIsACheckpointError) {
  // scriptFrame's targets use components 0 and 1.
  MultiTaskLearner learner(fastParams(), {categoryModel(), categoryModel()});
  for (int f = 0; f < 3; ++f) learner.update(scriptFrame(f));
  CheckpointWriter saved;
  learner.saveState(saved);
  LinearModel wider = categoryModel();
  wider.weights = Eigen::VectorXd::Ones(kDim + 1);
  MultiTaskLearner other(fastParams(), {wider, wider});
  CheckpointReader in(saved.payload(), "learner.ckpt");
  EXPECT_THAT([&] { other.restoreState(in); }, ::testing::ThrowsMessage<CheckpointError>(::testing::AllOf(
                                                   ::testing::HasSubstr("learner.ckpt"),
                                                   ::testing::HasSubstr("6 weights, the profile's models have 7"))));
  for (std::size_t size = 0; size < saved.payload().size(); size += 5) {
    CheckpointReader cut(std::vector<uint8_t>(saved.payload().begin(), saved.payload().begin() + size), "cut");
    MultiTaskLearner target(fastParams(), {categoryModel(), categoryModel()});
    EXPECT_THROW(target.restoreState(cut), CheckpointError) << size << " bytes";
  }
}

TEST(MultiTaskLearner, AtRealRateAnUnannouncedTargetIsTakenUpAsIfNew) {
  LearnerParams p = fastParams();
  Rng rng(5);
  MultiTaskLearner strict(p, {categoryModel()});
  EXPECT_THROW(strict.update({samplesFor(7, rng)}), std::invalid_argument);
  p.adopt_unannounced_targets = true;
  MultiTaskLearner adopting(p, {categoryModel()});
  MultiTaskLearner announced(p, {categoryModel()});
  Rng a(5), b(5);
  adopting.update({samplesFor(7, a)});
  announced.update({samplesFor(7, b, true)});
  EXPECT_EQ(adopting.targetModels().at(7).weights, announced.targetModels().at(7).weights);
}

TEST(LearnerParams, ReadsItsSection) {
  const auto p =
      LearnerParams::fromConfig(ConfigSection::loadString("learner:\n  lambda: 0.5\n  epochs: 2\n").section("learner"));
  EXPECT_EQ(p.lambda, 0.5);
  EXPECT_EQ(p.epochs, 2);
  EXPECT_FALSE(p.category_background_negatives_only);
  EXPECT_EQ(p.category_share_detection_threshold, 0);
  EXPECT_EQ(p.category_max_step, 1);
  EXPECT_TRUE(p.warm_start && p.multi_task && p.adapt_category);
  EXPECT_THROW(LearnerParams::fromConfig(ConfigSection::loadString("l:\n  lamda: 1\n").section("l")), ConfigError);
  const auto q = LearnerParams::fromConfig(
      ConfigSection::loadString("learner:\n  category_share_detection_threshold: 0.6\n  category_max_step: 0.05\n")
          .section("learner"));
  EXPECT_EQ(q.category_share_detection_threshold, 0.6);
  EXPECT_EQ(q.category_max_step, 0.05);
  EXPECT_THROW(LearnerParams::fromConfig(
                   ConfigSection::loadString("learner:\n  category_max_step: 1.5\n").section("learner")),
               ConfigError);
}

TEST(LearnerParams, VariantSwitchesAreNotKeys) {
  for (const std::string key : {"warm_start", "multi_task", "adapt_category"}) {
    EXPECT_THAT(
        [&] {
          LearnerParams::fromConfig(
              ConfigSection::loadString("learner:\n  lambda: 0.5\n  " + key + ": false\n", "p.yaml")
                  .section("learner"));
        },
        ::testing::ThrowsMessage<ConfigError>(
            ::testing::AllOf(::testing::HasSubstr("p.yaml:3"), ::testing::HasSubstr("learner." + key),
                             ::testing::HasSubstr("chosen by `mode` (odamot|cit|cft|sort)"))))
        << key;
  }
}

}  // namespace
}  // namespace odamot::learning
