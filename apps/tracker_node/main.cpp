// odamot-tracker: FEATURES(t), FLOW(t), MODELS(t-1) -> TRACKS(t), SAMPLES(t)
// (pipeline::TrackerStage).
//
// MODELS(-1), the models of the first frame, are the generic detector's: the
// tracker computes them from its profile exactly as the learner does
// (pipeline::LearnerStage::initialModels), so nothing has to be sent before the
// first frame and a restarted learner cannot change them.
//
// In lockstep and windowed runs (inputs in_order) frame t waits for MODELS(t-1).
// At real rate (inputs newest) the tracker takes the newest frame whose
// FEATURES and FLOW are there, with the newest MODELS it holds: frames it
// skipped have no MODELS, so it cannot wait for exactly t-1.
#include <map>
#include <optional>

#include "odamot/nodes/conversions.hpp"
#include "odamot/nodes/node_main.hpp"
#include "odamot/pipeline/stages.hpp"
#include "odamot/transport/frame_stage.hpp"

namespace {

using namespace odamot;
namespace channels = transport::channels;

class TrackerNode {
 public:
  TrackerNode(transport::Node& node, const nodes::NodeSetup& setup)
      : node_(node), stage_(setup.pipeline), extractor_(pipeline::createExtractor(setup.pipeline.features)),
        initial_(pipeline::LearnerStage(setup.pipeline).initialModels("")) {}

  // FEATURES(t), FLOW(t) and the models of t-1 (null: the initial models).
  void process(const features_t& features, const flow_t& flow, const model_set_t* models) {
    const pipeline::FeatureFrame f = nodes::toFeatureFrame(features);
    nodes::requireCompatible(f, *extractor_);
    std::optional<pipeline::ModelFrame> received;
    if (models != nullptr) {
      received = nodes::toModelFrame(*models);
      nodes::requireCompatible(*received, *extractor_);
    }
    const pipeline::TrackFrame out = stage_.process(f, nodes::toFlowFrame(flow), received ? *received : initial_);
    last_ = {nodes::toTrackList(out), nodes::toSampleSet(out)};
    republish(out.header.frame);
  }

  void republish(int frame) {
    if (!last_ || last_->first.header.frame != frame) return;
    node_.publish(channels::kTracks, last_->first);
    node_.publish(channels::kSamples, last_->second);
  }

 private:
  transport::Node& node_;
  pipeline::TrackerStage stage_;
  std::unique_ptr<features::FeatureExtractor> extractor_;
  pipeline::ModelFrame initial_;
  std::optional<std::pair<track_list_t, sample_set_t>> last_;
};

int runInOrder(transport::Node& node, const nodes::NodeSetup& setup) {
  TrackerNode tracker(node, setup);
  using Stage = transport::FrameStage<features_t, flow_t, model_set_t>;
  Stage frames(node, {{{channels::kFeatures, 0, {}}, {channels::kFlow, 0, {}}, {channels::kModels, -1, {}}}},
               setup.inputs, [&](const Stage::Frame& frame) {
                 const auto& [features, flow, models] = frame.inputs;
                 tracker.process(*features, *flow, models ? &*models : nullptr);
               });
  frames.onRepeat([&](int frame) { tracker.republish(frame); });
  return node.run();
}

int runNewest(transport::Node& node, const nodes::NodeSetup& setup) {
  TrackerNode tracker(node, setup);
  // The newest models by frame; only those before the frame being tracked are used.
  std::map<int, model_set_t> models;
  node.subscribe<model_set_t>(channels::kModels, [&](model_set_t m) {
    const int frame = m.header.frame;
    models[frame] = std::move(m);
    while (models.size() > 2) models.erase(models.begin());
  });
  using Stage = transport::FrameStage<features_t, flow_t>;
  Stage frames(node, {{{channels::kFeatures, 0, {}}, {channels::kFlow, 0, {}}}}, setup.inputs,
               [&](const Stage::Frame& frame) {
                 const auto& [features, flow] = frame.inputs;
                 const auto before = models.lower_bound(frame.frame);
                 tracker.process(*features, *flow, before == models.begin() ? nullptr : &std::prev(before)->second);
               });
  frames.onRepeat([&](int frame) { tracker.republish(frame); });
  return node.run();
}

}  // namespace

int main(int argc, char** argv) {
  return nodes::runNode(argc, argv, "tracker",
                        "FEATURES(t), FLOW(t), MODELS(t-1) -> TRACKS(t), SAMPLES(t): the particle-filter tracker",
                        [](transport::Node& node, const nodes::NodeSetup& setup) {
                          return setup.inputs.delivery == transport::Delivery::kInOrder ? runInOrder(node, setup)
                                                                                        : runNewest(node, setup);
                        });
}
