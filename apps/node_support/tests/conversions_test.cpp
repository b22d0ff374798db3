// Every conversion between a pipeline value and its LCM message round-trips
// exactly (value -> message -> encoded bytes -> message -> value), on values
// the real stages computed.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "node_test_frames.hpp"
#include "odamot/features/fhog.hpp"
#include "odamot/nodes/compatibility.hpp"
#include "odamot/nodes/conversions.hpp"
#include "odamot/pipeline/stages.hpp"
#include "odamot/transport/message_codec.hpp"

namespace odamot::nodes {
namespace {

using ::testing::HasSubstr;

void expectSameMap(const features::FeatureMap& a, const features::FeatureMap& b) {
  EXPECT_EQ(a.kind, b.kind);
  EXPECT_EQ(a.params_hash, b.params_hash);
  EXPECT_EQ(a.image_width, b.image_width);
  EXPECT_EQ(a.image_height, b.image_height);
  ASSERT_EQ(a.levels.size(), b.levels.size());
  for (std::size_t i = 0; i < a.levels.size(); ++i) {
    EXPECT_EQ(a.levels[i].scale, b.levels[i].scale);
    EXPECT_EQ(a.levels[i].cell_size, b.levels[i].cell_size);
    EXPECT_EQ(a.levels[i].rows, b.levels[i].rows);
    EXPECT_EQ(a.levels[i].cols, b.levels[i].cols);
    EXPECT_EQ(a.levels[i].channels, b.levels[i].channels);
    EXPECT_EQ(a.levels[i].data, b.levels[i].data) << "level " << i;
  }
}

TEST(Conversions, HeaderRoundTrips) { EXPECT_EQ(toFrameHeader(overTheWire(toMessage(kHeader))), kHeader); }

TEST(Conversions, FeatureFrameOfTheRealStageRoundTrips) {
  pipeline::PipelineParams params;
  params.features.proposals.method = "edge_boxes";
  const pipeline::FeatureStage stage(params, pipeline::createExtractor(params.features));
  const pipeline::FeatureFrame frame = stage.process(kHeader, texturedImage(0));
  ASSERT_FALSE(frame.proposals.empty());
  ASSERT_FALSE(frame.quantized.levels.empty());

  const pipeline::FeatureFrame back = toFeatureFrame(overTheWire(toMessage(frame)));
  EXPECT_EQ(back.header, frame.header);
  EXPECT_EQ(back.image_width, frame.image_width);
  EXPECT_EQ(back.image_height, frame.image_height);
  EXPECT_EQ(back.proposalBoxes(), frame.proposalBoxes());
  ASSERT_EQ(back.proposals.size(), frame.proposals.size());
  for (std::size_t i = 0; i < frame.proposals.size(); ++i) {
    EXPECT_EQ(back.proposals[i].objectness, frame.proposals[i].objectness) << i;
  }
  ASSERT_EQ(back.quantized.levels.size(), frame.quantized.levels.size());
  for (std::size_t i = 0; i < frame.quantized.levels.size(); ++i) {
    EXPECT_EQ(back.quantized.levels[i].data, frame.quantized.levels[i].data);
    EXPECT_EQ(back.quantized.levels[i].channel_scale, frame.quantized.levels[i].channel_scale);
  }
  // What the tracker and the learner pool from is bit for bit the in-memory map.
  expectSameMap(back.map, frame.map);

  // The features node's moving conversion gives the same bytes on the wire.
  pipeline::FeatureFrame spent = frame;
  const features_t moved = toMessage(std::move(spent));
  EXPECT_EQ(transport::encodeMessage(moved), transport::encodeMessage(toMessage(frame)));
  EXPECT_TRUE(spent.quantized.levels.front().data.empty());
}

// The CNN profile's stage on a real frame: the decoded FEATURES give the
// tracker's and the learner's pooler (the model files, no network) the
// descriptors and the proposals' components that odamot-run has in memory.
TEST(Conversions, CnnFeaturesPoolFromTheDecodedMessageAsFromTheInMemoryMap) {
  const std::string profile = std::string(ODAMOT_SOURCE_DIR) + "/config/pedestrian-coco.yaml";
  const pipeline::PipelineParams params = pipeline::PipelineParams::load(profile);
  cv::VideoCapture video("/usr/share/doc/opencv-doc/examples/data/vtest.avi");
  cv::Mat image;
  ASSERT_TRUE(video.read(image)) << "vtest.avi of the Debian package opencv-doc";
  const auto extractor = pipeline::createExtractor(params.features);
  const pipeline::FeatureStage stage(params, extractor);
  const pipeline::FeatureFrame frame = stage.process(kHeader, image);
  ASSERT_GE(frame.proposals.size(), 10u);
  ASSERT_EQ(frame.map.kind, "cnn");

  const pipeline::FeatureFrame back = toFeatureFrame(overTheWire(toMessage(frame)));
  expectSameMap(back.map, frame.map);
  EXPECT_EQ(back.proposalBoxes(), frame.proposalBoxes());
  EXPECT_EQ(back.proposalComponents(), frame.proposalComponents());
  const auto components = frame.proposalComponents();
  EXPECT_TRUE(std::all_of(components.begin(), components.end(), [](int c) { return c >= 0 && c < 6; }));

  const auto pooler = pipeline::createPooler(params.features);
  requireCompatible(back, *pooler);
  const pipeline::ModelFrame models = pipeline::initialModels(params, *pooler, "vtest");
  const std::vector<Box> boxes = frame.proposalBoxes();
  for (const detector::LinearModel& m : models.models.category) {
    const features::DescriptorMatrix memory = extractor->pool(frame.map, boxes, m.geometry);
    const features::DescriptorMatrix received = pooler->pool(back.map, boxes, m.geometry);
    ASSERT_EQ(memory.rows(), received.rows());
    ASSERT_EQ(memory.cols(), received.cols());
    EXPECT_TRUE(memory == received) << "level " << m.geometry.level;
  }
}

TEST(Conversions, FlowFramesRoundTripIncludingTheFirst) {
  flow::FlowParams params;
  params.method = "dis";
  pipeline::FlowStage stage(params);
  const pipeline::FlowFrame first = stage.process({0, "0042", 0}, texturedImage(0));
  const pipeline::FlowFrame second = stage.process({100'000, "0042", 1}, texturedImage(3));
  ASSERT_EQ(first.previous_frame, -1);
  ASSERT_EQ(second.previous_frame, 0);
  const cv::Size size(128, 96);

  const pipeline::FlowFrame first_back = toFlowFrame(overTheWire(toMessage(first, size)));
  EXPECT_EQ(first_back.header, first.header);
  EXPECT_EQ(first_back.previous_frame, -1);
  EXPECT_TRUE(first_back.field.vectors.empty());

  const pipeline::FlowFrame back = toFlowFrame(overTheWire(toMessage(second, size)));
  EXPECT_EQ(back.header, second.header);
  EXPECT_EQ(back.previous_frame, 0);
  EXPECT_EQ(back.quantized.data, second.quantized.data);
  EXPECT_EQ(back.quantized.step, second.quantized.step);
  EXPECT_EQ(back.quantized.scale, second.quantized.scale);
  EXPECT_EQ(back.field.step, second.field.step);
  ASSERT_EQ(back.field.vectors.size(), second.field.vectors.size());
  EXPECT_EQ(cv::norm(back.field.vectors, second.field.vectors, cv::NORM_INF), 0.0);
  // The flow really moved: the test is not comparing two empty fields.
  EXPECT_GT(cv::norm(second.field.vectors, cv::NORM_INF), 1.0);

  EXPECT_THROW(toMessage(second, cv::Size(64, 48)), std::invalid_argument);
}

pipeline::TrackFrame sampleTrackFrame() {
  pipeline::TrackFrame f;
  f.header = kHeader;
  using tracking::TrackState;
  f.tracks = {{3, pipeline::toWirePrecision(Box{10.1, 20.2, 30.3, 60.6}), pipeline::toWirePrecision(0.81),
               TrackState::kTracked},
              {5, Box{}, pipeline::toWirePrecision(0.2), TrackState::kLost},
              {7, pipeline::toWirePrecision(Box{1.0 / 3, 2, 3, 4}), 0.5, TrackState::kEnded}};
  tracking::SampleBoxes a;
  a.target_id = 3;
  a.is_new = true;
  a.component = 1;
  a.positives = {pipeline::toWirePrecision(Box{10.1, 20.2, 30.3, 60.6})};
  a.negatives = {pipeline::toWirePrecision(Box{50.7, 20.2, 30.3, 60.6}), Box{0, 0, 8, 16}};
  tracking::SampleBoxes b;
  b.target_id = 7;
  b.has_ended = true;
  b.component = 0;
  f.samples = {a, b};
  return f;
}

TEST(Conversions, TrackFrameRoundTripsThroughTracksAndSamples) {
  const pipeline::TrackFrame f = sampleTrackFrame();
  const pipeline::TrackFrame back = toTrackFrame(overTheWire(toTrackList(f)), overTheWire(toSampleSet(f)));
  EXPECT_EQ(back.header, f.header);
  EXPECT_EQ(back.tracks, f.tracks);
  ASSERT_EQ(back.samples.size(), f.samples.size());
  for (std::size_t i = 0; i < f.samples.size(); ++i) {
    EXPECT_EQ(back.samples[i].target_id, f.samples[i].target_id);
    EXPECT_EQ(back.samples[i].is_new, f.samples[i].is_new);
    EXPECT_EQ(back.samples[i].has_ended, f.samples[i].has_ended);
    EXPECT_EQ(back.samples[i].component, f.samples[i].component);
    EXPECT_EQ(back.samples[i].positives, f.samples[i].positives);
    EXPECT_EQ(back.samples[i].negatives, f.samples[i].negatives);
  }
}

TEST(Conversions, MismatchedTracksAndSamplesAreRefused) {
  const pipeline::TrackFrame f = sampleTrackFrame();
  sample_set_t other = toSampleSet(f);
  other.header.frame += 1;
  EXPECT_THAT([&] { toTrackFrame(toTrackList(f), other); },
              ::testing::ThrowsMessage<transport::MessageError>(HasSubstr("different headers")));
  sample_set_t twice = toSampleSet(f);
  twice.targets[1].target_id = twice.targets[0].target_id;
  EXPECT_THAT([&] { toTrackFrame(twice); },
              ::testing::ThrowsMessage<transport::MessageError>(HasSubstr("appears twice")));
}

TEST(Conversions, ModelFrameOfTheRealLearnerRoundTrips) {
  pipeline::PipelineParams params;  // the INRIA person model of opencv-doc
  pipeline::ModelFrame frame = pipeline::initialModels(params, *pipeline::createPooler(params.features), "0042");
  ASSERT_GE(frame.models.category.size(), 2u);
  // Two target models, as after a few frames, with weights no float could hold.
  for (int id : {4, 9}) {
    detector::LinearModel m = frame.models.category[1];
    m.weights = m.weights * (1.0 / 3.0) + Eigen::VectorXd::Constant(m.weights.size(), 1e-13 * id);
    m.bias = -1.0 / id;
    frame.models.targets[id] = m;
  }
  frame.header = kHeader;

  const model_set_t msg = overTheWire(toMessage(frame));
  const pipeline::ModelFrame back = toModelFrame(msg);
  EXPECT_EQ(back.header, frame.header);
  ASSERT_EQ(back.models.category.size(), frame.models.category.size());
  for (std::size_t c = 0; c < frame.models.category.size(); ++c) {
    EXPECT_EQ(back.models.category[c].feature_kind, frame.models.category[c].feature_kind);
    EXPECT_EQ(back.models.category[c].geometry, frame.models.category[c].geometry);
    EXPECT_EQ(back.models.category[c].weights, frame.models.category[c].weights);
    EXPECT_EQ(back.models.category[c].bias, frame.models.category[c].bias);
    EXPECT_FALSE(back.models.category[c].calibration);
  }
  ASSERT_EQ(back.models.targets.size(), 2u);
  for (const auto& [id, m] : frame.models.targets) {
    EXPECT_EQ(back.models.targets.at(id).weights, m.weights) << id;
    EXPECT_EQ(back.models.targets.at(id).bias, m.bias) << id;
    EXPECT_EQ(back.models.targets.at(id).geometry, m.geometry) << id;
  }
  double total = 0;
  for (double n : frame.category_counts) total += n;
  EXPECT_EQ(msg.category_count, std::llround(total));
}

TEST(Conversions, ModelsThatCannotTravelAreRefused) {
  const pipeline::PipelineParams defaults;
  const auto pooler = pipeline::createPooler(defaults.features);
  pipeline::ModelFrame frame = pipeline::initialModels(defaults, *pooler, "0042");
  frame.header = kHeader;
  frame.models.category[0].calibration = detector::Calibration{2, 1};
  EXPECT_THAT([&] { toMessage(frame); }, ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("calibration")));
  model_set_t msg = toMessage(pipeline::initialModels(defaults, *pooler, "0042"));
  msg.category[0].id = 1;
  EXPECT_THAT([&] { toModelFrame(msg); },
              ::testing::ThrowsMessage<transport::MessageError>(HasSubstr("expected the component index 0")));
}

}  // namespace
}  // namespace odamot::nodes
