#include <cmath>
#include <filesystem>
#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>

#include "odamot/detector/model_file.hpp"
#include "odamot/features/fhog.hpp"
#include "odamot/io/kitti_labels.hpp"
#include "odamot/io/synthetic.hpp"
#include "odamot/pipeline/in_memory_pipeline.hpp"
#include "odamot/pipeline/stages.hpp"
#include "odamot_test/yolo_model.hpp"

namespace odamot::pipeline {
namespace {

std::string writeConfig(const std::string& name, const std::string& body) {
  const std::string path = ::testing::TempDir() + "/" + name;
  std::ofstream(path) << body;
  return path;
}

io::SyntheticSequenceOutput syntheticSequence() {
  static const io::SyntheticSequenceOutput out = [] {
    io::SyntheticSceneParams p;
    p.width = 480;
    p.height = 160;
    p.frames = 8;
    p.seed = 3;
    return io::generateSyntheticSequence(p, ::testing::TempDir() + "/pipeline_synth");
  }();
  return out;
}

// A one-component car detector: the fhog template of the first labelled car
// of frame 0, so that it fires on the synthetic cars (the point here is the
// plumbing of the stages, not accuracy).
std::string templateModel() {
  static const std::string path = [] {
    const auto seq = syntheticSequence();
    const features::FhogExtractor fhog;
    const auto map = fhog.computeMap(cv::imread(seq.image_dir + "/000000.png"));
    const auto labels = io::readKittiFile(seq.label_file);
    const auto car = std::find_if(labels.begin(), labels.end(), [](const io::KittiObject& o) {
      return o.frame == 0 && o.truncated == 0 && o.box.h > 30;
    });
    EXPECT_NE(car, labels.end());
    detector::LinearModel m;
    m.feature_kind = "fhog";
    m.geometry = {4, 10};
    m.weights = fhog.pool(map, {car->box}, m.geometry).row(0).transpose().cast<double>();
    m.weights.array() -= m.weights.mean();
    const double self = m.weights.dot(fhog.pool(map, {car->box}, m.geometry).row(0).transpose().cast<double>());
    m.bias = -0.5 * self;
    detector::CategoryModel model;
    model.category = "car";
    model.feature_kind = "fhog";
    model.source = "pipeline_test template";
    model.components = {m};
    const std::string file = ::testing::TempDir() + "/template_car.yaml";
    detector::saveModelFile(file, model);
    return file;
  }();
  return path;
}

std::string fastProfile() {
  return writeConfig("fast.yaml", "detector:\n  model: " + templateModel() +
                                      "\n  category: car\n"
                                      "features:\n  fhog:\n    levels_per_octave: 3\n"
                                      "  proposals:\n    method: dense_windows\n    dense_windows:\n      top_k: 100\n"
                                      "flow:\n  method: dis\n  dis_preset: ultrafast\n");
}

struct Recorded {
  std::vector<std::vector<tracking::TrackedObject>> tracks;
  std::vector<Eigen::VectorXd> category;
  std::vector<std::vector<Eigen::VectorXd>> targets;
  int frames = 0;
};

Recorded runOnce(Mode mode, const std::vector<std::string>& overrides = {}) {
  PipelineParams params = PipelineParams::load(fastProfile(), overrides);
  params.setMode(mode);
  InMemoryPipeline pipe(params);
  auto source = io::openSequence(syntheticSequence().image_dir);
  Recorded r;
  r.frames = pipe.run(*source, [&](const FeatureFrame& f, const TrackFrame& t, const ModelFrame& m) {
    EXPECT_EQ(t.header.frame, f.header.frame);
    EXPECT_EQ(m.header.frame, f.header.frame);
    r.tracks.push_back(t.tracks);
    r.category.push_back(m.models.category[0].weights);
    r.targets.emplace_back();
    for (const auto& [id, target] : m.models.targets) r.targets.back().push_back(target.weights);
  });
  return r;
}

TEST(InMemoryPipeline, RunsEveryStageAndIsDeterministic) {
  const Recorded a = runOnce(Mode::kOdamot), b = runOnce(Mode::kOdamot);
  ASSERT_EQ(a.frames, 8);
  EXPECT_EQ(a.tracks, b.tracks);
  EXPECT_EQ(a.category, b.category);
  std::size_t tracked = 0;
  for (const auto& f : a.tracks) tracked += f.size();
  EXPECT_GT(tracked, 0u) << "the detector never fired; the test no longer exercises the tracker";
  // ODAMOT adapts the category model; CFT keeps the generic one.
  EXPECT_NE(a.category.front(), a.category.back());
  const Recorded cft = runOnce(Mode::kCft);
  EXPECT_EQ(cft.category.front(), cft.category.back());
}

TEST(NegativeProposalScores, AreTheScoresOfTheProposalsWithTheSameBox) {
  std::vector<proposals::Proposal> props(3);
  props[0].box = {10, 20, 30, 40};
  props[0].objectness = 0.7;
  props[1].box = {50, 20, 30, 40};
  props[1].objectness = 0.2;
  props[2].box = {10, 20, 30, 40};  // the same box decoded twice: the higher score
  props[2].objectness = 0.9;
  const std::vector<double> scores =
      negativeProposalScores(props, {{50, 20, 30, 40}, {10, 20, 30, 40}, {10, 20, 30, 41}});
  ASSERT_EQ(scores.size(), 3u);
  EXPECT_EQ(scores[0], 0.2);
  EXPECT_EQ(scores[1], 0.9);
  EXPECT_TRUE(std::isnan(scores[2]));
}

TEST(LearnerStage, TheCategorySharesWithoutDetectionsSeeTheProposalsScores) {
  // A threshold no proposal reaches: the shares learn what the target models
  // do, and the category is the plain one bit for bit. A threshold some
  // reach: the stage has told the learner which negatives are proposals the
  // detector accepts, and the category differs.
  const Recorded plain = runOnce(Mode::kOdamot);
  const Recorded unreached = runOnce(Mode::kOdamot, {"learner.category_share_detection_threshold=1e9"});
  const Recorded reached = runOnce(Mode::kOdamot, {"learner.category_share_detection_threshold=1e-9"});
  EXPECT_EQ(unreached.category, plain.category);
  EXPECT_EQ(reached.tracks.front(), plain.tracks.front());
  EXPECT_NE(reached.category.back(), plain.category.back());
}

// The parallel schedule (the default) computes what the sequential one does:
// every frame's tracks, target models and category model, bit for bit, in
// every variant; and an exception of the features stage, on the worker
// thread, reaches the caller.
TEST(InMemoryPipeline, OverlappedStagesEqualSequentialOnesByteForByte) {
  for (const Mode mode : {Mode::kOdamot, Mode::kSort}) {
    const Recorded sequential = runOnce(mode, {"runtime.pipeline_threads=1"});
    const Recorded overlapped = runOnce(mode, {"runtime.pipeline_threads=2"});
    ASSERT_EQ(sequential.frames, 8);
    EXPECT_EQ(overlapped.frames, sequential.frames);
    EXPECT_EQ(overlapped.tracks, sequential.tracks) << modeName(mode);
    EXPECT_EQ(overlapped.category, sequential.category) << modeName(mode);
    EXPECT_EQ(overlapped.targets, sequential.targets) << modeName(mode);
    std::size_t tracked = 0;
    for (const auto& f : sequential.tracks) tracked += f.size();
    EXPECT_GT(tracked, 0u) << modeName(mode) << ": nothing tracked, the comparison would be vacuous";
  }
  EXPECT_THAT([] { PipelineParams::load(fastProfile(), {"runtime.pipeline_threads=3"}); },
              ::testing::ThrowsMessage<ConfigError>(::testing::HasSubstr("pipeline_threads")));
}

// A source whose third image is empty, after a gap in the frame numbers (as
// after a skipped file): the flow stage has no previous frame to compare it
// with and lets it pass, the features stage throws, with pipeline_threads 2 on
// the worker thread.
class ShrinkingSource : public io::SequenceSource {
 public:
  explicit ShrinkingSource(std::unique_ptr<io::SequenceSource> inner) : inner_(std::move(inner)) {}
  const std::string& name() const override { return inner_->name(); }
  double fps() const override { return inner_->fps(); }
  cv::Size size() const override { return inner_->size(); }
  int frameCount() const override { return inner_->frameCount(); }
  bool next(io::Frame& frame) override {
    if (!inner_->next(frame)) return false;
    if (frame.index == 2) {
      frame.index = 3;
      frame.image = cv::Mat();
    }
    return true;
  }

 private:
  std::unique_ptr<io::SequenceSource> inner_;
};

TEST(InMemoryPipeline, AnExceptionOfTheFeaturesWorkerReachesTheCaller) {
  for (const char* threads : {"runtime.pipeline_threads=1", "runtime.pipeline_threads=2"}) {
    InMemoryPipeline pipe(PipelineParams::load(fastProfile(), {threads}));
    ShrinkingSource source(io::openSequence(syntheticSequence().image_dir));
    int frames = 0;
    EXPECT_THAT([&] { pipe.run(source, [&](const FeatureFrame&, const TrackFrame&, const ModelFrame&) { ++frames; }); },
                ::testing::ThrowsMessage<std::invalid_argument>(::testing::HasSubstr("empty image")))
        << threads;
    EXPECT_EQ(frames, 2) << threads;
  }
}

std::size_t boxesTracked(const Recorded& r) {
  std::size_t n = 0;
  for (const auto& f : r.tracks) n += f.size();
  return n;
}

TEST(InMemoryPipeline, TheSortBaselineThresholdsTheScoreItIsTold) {
  // At threshold 0 every proposal passes by its category P (a probability),
  // but only those whose own score (a dense window's raw filter response) is
  // positive pass by their proposal score.
  const std::vector<std::string> fast_sort{"tracker.sort.min_hits=1", "tracker.sort_detection_threshold=0.0"};
  std::vector<std::string> by_proposal = fast_sort;
  by_proposal.push_back("tracker.sort_detection_score=proposal");
  const Recorded category = runOnce(Mode::kSort, fast_sort);
  const Recorded proposal = runOnce(Mode::kSort, by_proposal);
  EXPECT_GT(boxesTracked(proposal), 0u);
  EXPECT_GT(boxesTracked(category), boxesTracked(proposal));
  EXPECT_THAT([] { PipelineParams::load(fastProfile(), {"tracker.sort_detection_score=yolo"}); },
              ::testing::ThrowsMessage<ConfigError>(::testing::HasSubstr("sort_detection_score")));
}

// With two or more OpenCV threads the features stage computes the proposals
// and the map's int16 round trip side by side: the CNN profile's frame is
// the same, byte for byte, as on one thread.
TEST(FeatureStage, TheCnnFrameDoesNotDependOnTheThreadCount) {
  const cv::Mat image = testing::vtestFrame(10);
  ASSERT_FALSE(image.empty()) << testing::kVtestVideo;
  const PipelineParams params = PipelineParams::load(std::string(ODAMOT_SOURCE_DIR) + "/config/pedestrian-coco.yaml");
  const FeatureStage stage(params, createExtractor(params.features));
  const int before = cv::getNumThreads();
  std::vector<FeatureFrame> frames;
  for (const int threads : {1, 2, 1}) {
    cv::setNumThreads(threads);
    frames.push_back(stage.process({0, "vtest", 10}, image));
  }
  cv::setNumThreads(before);
  const FeatureFrame& one = frames[0];
  ASSERT_GT(one.proposals.size(), 100u);
  ASSERT_EQ(one.quantized.levels.size(), 2u);
  for (std::size_t f = 1; f < frames.size(); ++f) {
    const FeatureFrame& other = frames[f];
    ASSERT_EQ(other.proposals.size(), one.proposals.size()) << "run " << f;
    for (std::size_t i = 0; i < one.proposals.size(); ++i) {
      const proposals::Proposal &a = one.proposals[i], &b = other.proposals[i];
      EXPECT_TRUE(a.box.x == b.box.x && a.box.y == b.box.y && a.box.w == b.box.w && a.box.h == b.box.h &&
                  a.objectness == b.objectness && a.component == b.component)
          << "run " << f << ", proposal " << i;
    }
    ASSERT_EQ(other.quantized.levels.size(), one.quantized.levels.size());
    for (std::size_t l = 0; l < one.quantized.levels.size(); ++l) {
      EXPECT_EQ(other.quantized.levels[l].channel_scale, one.quantized.levels[l].channel_scale) << "level " << l;
      EXPECT_EQ(other.quantized.levels[l].data, one.quantized.levels[l].data) << "level " << l;
      EXPECT_EQ(other.map.levels[l].data, one.map.levels[l].data) << "level " << l;
    }
  }
}

TEST(PipelineParams, ModesSetTheLearnerSwitches) {
  PipelineParams p;
  p.setMode(Mode::kCit);
  EXPECT_TRUE(p.learner.warm_start);
  EXPECT_FALSE(p.learner.multi_task);
  EXPECT_FALSE(p.learner.adapt_category);
  p.setMode(Mode::kOdamot);
  EXPECT_TRUE(p.learner.multi_task && p.learner.adapt_category && p.learner.warm_start);
  EXPECT_THROW(parseMode("fast"), std::invalid_argument);
}

TEST(PipelineParams, ModeAloneChoosesTheVariant) {
  const std::string fast = std::string(ODAMOT_SOURCE_DIR) + "/config/fast.yaml";
  EXPECT_FALSE(PipelineParams::load(fast, {"mode=cft"}).learner.multi_task);
  EXPECT_FALSE(PipelineParams::load(fast, {"mode=cft"}).learner.warm_start);
  // --set learner.multi_task=false used to be accepted and then overwritten by the mode.
  EXPECT_THAT([&] { PipelineParams::load(fast, {"learner.multi_task=false"}); },
              ::testing::ThrowsMessage<ConfigError>(::testing::AllOf(::testing::HasSubstr("learner.multi_task"),
                                                                     ::testing::HasSubstr("chosen by `mode`"))));
}

TEST(PipelineParams, ProfilesInConfigLoad) {
  // Every profile parses; loading its models is the runs' business (car-voc2007
  // needs ../shared, car-uiuc a model trained first).
  for (const char* profile : {"fast.yaml", "paper.yaml", "pedestrian-inria.yaml", "car-voc2007.yaml", "car-uiuc.yaml",
                              "demo-vtest.yaml", "pedestrian-coco.yaml", "car-coco.yaml"}) {
    const std::string path = std::string(ODAMOT_SOURCE_DIR) + "/config/" + profile;
    EXPECT_NO_THROW(PipelineParams::load(path)) << path;
  }
}

TEST(PipelineParams, UnknownKeysAnywhereAreErrors) {
  EXPECT_THAT([] { PipelineParams::load(writeConfig("bad1.yaml", "tracker:\n  odamot:\n    particels: 3\n")); },
              ::testing::ThrowsMessage<ConfigError>(::testing::HasSubstr("unknown key 'tracker.odamot.particels'")));
  EXPECT_THAT([] { PipelineParams::load(writeConfig("bad2.yaml", "trackr: {}\n")); },
              ::testing::ThrowsMessage<ConfigError>(::testing::HasSubstr("unknown key 'trackr'")));
  EXPECT_THAT([] { PipelineParams::load(writeConfig("bad3.yaml", "detector:\n  calibration: [1]\n")); },
              ::testing::ThrowsMessage<ConfigError>(::testing::HasSubstr("expected pairs of numbers")));
}

}  // namespace
}  // namespace odamot::pipeline
