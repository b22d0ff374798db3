// A node refuses FEATURES and MODELS computed with another profile, naming
// what differs.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "node_test_frames.hpp"
#include "odamot/common/fingerprint.hpp"
#include "odamot/features/fhog.hpp"
#include "odamot/nodes/compatibility.hpp"
#include "odamot/pipeline/stages.hpp"

namespace odamot::nodes {
namespace {

using ::testing::HasSubstr;

TEST(Compatibility, FeaturesOfAnotherExtractorAreRefusedNamingBothHashes) {
  pipeline::FeatureFrame frame;
  frame.header = kHeader;
  const features::FhogExtractor ours;
  frame.map = ours.computeMap(texturedImage(0));
  requireCompatible(frame, ours);
  features::FhogParams other_params;
  other_params.levels_per_octave = 3;
  const features::FhogExtractor other(other_params);
  EXPECT_THAT([&] { requireCompatible(frame, other); },
              ::testing::ThrowsMessage<transport::MessageError>(
                  HasSubstr("FEATURES of frame 12 hold a 'fhog' map with parameters " + hashText(ours.paramsHash()) +
                            ", but this node's profile pools 'fhog' with " + hashText(other.paramsHash()))));
}

TEST(Compatibility, ModelsThatDoNotFitTheTemplatesAreRefused) {
  const features::FhogExtractor extractor;
  pipeline::ModelFrame frame = pipeline::initialModels(pipeline::PipelineParams{}, extractor, "0042");
  frame.header = kHeader;
  requireCompatible(frame, extractor);
  pipeline::ModelFrame other_kind = frame;
  other_kind.models.category[0].feature_kind = "minifv";
  EXPECT_THAT([&] { requireCompatible(other_kind, extractor); },
              ::testing::ThrowsMessage<transport::MessageError>(
                  HasSubstr("component 0 is a 'minifv' model, this node pools 'fhog'")));
  pipeline::ModelFrame short_target = frame;
  detector::LinearModel target = frame.models.category[1];
  target.weights.conservativeResize(target.weights.size() - 1);
  short_target.models.targets[4] = target;
  EXPECT_THAT([&] { requireCompatible(short_target, extractor); },
              ::testing::ThrowsMessage<transport::MessageError>(HasSubstr("target 4 has")));
}

}  // namespace
}  // namespace odamot::nodes
