// odamot-tracker: FEATURES(t), FLOW(t), MODELS(t-1) -> TRACKS(t), SAMPLES(t)
// (pipeline::TrackerStage).
//
// MODELS(-1), the models of the first frame, are the generic detector's: the
// tracker computes them from its profile exactly as the learner starts
// (pipeline::initialModels), so nothing has to be sent before the
// first frame and a restarted learner cannot change them.
//
// In lockstep and windowed runs (inputs in_order) frame t waits for MODELS(t-1).
// At real rate (inputs newest) the tracker takes the newest frame whose
// FEATURES and FLOW are there. It cannot wait for exactly MODELS(t-1): a frame
// it skipped has none. It waits for the MODELS of the last frame it tracked
// (which are MODELS(t-1) when it keeps up, so the output equals lockstep's),
// then uses the newest models before t.
//
// With --state-dir the tracker checkpoints its state after each frame, before
// it publishes the frame's outputs: the stage's (targets, particles, ...), the
// schedule's position, and TRACKS(t) and SAMPLES(t) themselves, so that a
// restarted tracker (odamot-launch, restart: on-failure) publishes them again
// and goes on at t + 1 exactly as if it had not died.
#include <map>
#include <optional>

#include "odamot/nodes/compatibility.hpp"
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
      : node_(node),
        stage_(setup.pipeline, pipeline::createPooler(setup.pipeline.features)),
        initial_(pipeline::initialModels(setup.pipeline, stage_.pooler())) {}

  // Tracks FEATURES(t) with FLOW(t) and the models of t-1 (null: the initial
  // models); the outputs are published by republish(t).
  void track(const features_t& features, const flow_t& flow, const model_set_t* models) {
    const pipeline::FeatureFrame f = nodes::toFeatureFrame(features);
    nodes::requireCompatible(f, stage_.pooler());
    std::optional<pipeline::ModelFrame> received;
    if (models != nullptr) {
      received = nodes::toModelFrame(*models);
      nodes::requireCompatible(*received, stage_.pooler());
    }
    const pipeline::TrackFrame out = stage_.process(f, nodes::toFlowFrame(flow), received ? *received : initial_);
    last_ = {nodes::toTrackList(out), nodes::toSampleSet(out)};
  }

  void republish(int frame) {
    if (!last_ || last_->first.header.frame != frame) return;
    node_.publish(channels::kTracks, last_->first);
    node_.publish(channels::kSamples, last_->second);
  }

  // The state after the last frame: the stage's, and that frame's outputs.
  void saveState(CheckpointWriter& out) const {
    stage_.saveState(out);
    out.bytes(transport::encodeMessage(last_->first));
    out.bytes(transport::encodeMessage(last_->second));
  }
  void restoreState(CheckpointReader& in, const header_t& frame) {
    stage_.restoreState(in);
    track_list_t tracks = decodeOutput<track_list_t>(in, "TRACKS of the frame", frame);
    sample_set_t samples = decodeOutput<sample_set_t>(in, "SAMPLES of the frame", frame);
    last_ = {std::move(tracks), std::move(samples)};
  }

 private:
  template <class Msg>
  static Msg decodeOutput(CheckpointReader& in, const char* field, const header_t& frame) {
    const std::vector<uint8_t> bytes = in.bytes(field);
    Msg msg;
    try {
      msg = transport::decodeMessage<Msg>(bytes.data(), bytes.size());
      transport::validate(msg);
    } catch (const std::exception& e) {
      in.fail(field, e.what());
    }
    if (msg.header.frame != frame.frame || msg.header.sequence != frame.sequence) {
      in.fail(field,
              "of frame " + std::to_string(msg.header.frame) + ", the checkpoint's is " + std::to_string(frame.frame));
    }
    return msg;
  }

  transport::Node& node_;
  pipeline::TrackerStage stage_;
  pipeline::ModelFrame initial_;
  std::optional<std::pair<track_list_t, sample_set_t>> last_;
};

// Checkpoints after each frame (with --state-dir) and, after a restart,
// resumes from the checkpoint; returns the frame resumed after, if any.
template <class Stage>
std::optional<int> keepState(Stage& frames, TrackerNode& tracker, const nodes::NodeSetup& setup) {
  frames.keepState(nodes::stageCheckpoint(
      setup, "tracker", [&](CheckpointWriter& out) { tracker.saveState(out); },
      [&](CheckpointReader& in, const header_t& frame) { tracker.restoreState(in, frame); }));
  return nodes::resumeIfRestarted(frames, setup, "tracker");
}

int runInOrder(transport::Node& node, const nodes::NodeSetup& setup) {
  TrackerNode tracker(node, setup);
  // The models of the frames before: after a frame the player skipped (a
  // corrupt image), MODELS(t-1) never comes, and frame t uses the newest
  // models before it, as odamot-run does.
  std::map<int, model_set_t> earlier;
  using Stage = transport::FrameStage<features_t, flow_t, model_set_t>;
  Stage frames(node, {{{channels::kFeatures, 0, {}}, {channels::kFlow, 0, {}}, {channels::kModels, -1, {}}}},
               setup.inputs, [&](const Stage::Frame& frame) {
                 const auto& [features, flow, models] = frame.inputs;
                 const model_set_t* used = models ? &*models : nullptr;
                 if (!used && frame.frame > setup.inputs.first_frame) {
                   const auto before = earlier.lower_bound(frame.frame);
                   if (before != earlier.begin()) used = &std::prev(before)->second;
                 }
                 tracker.track(*features, *flow, used);
                 frames.saveCheckpoint(features->header);
                 tracker.republish(frame.frame);
               });
  frames.tapInput<2>([&](const model_set_t& m) {
    earlier[m.header.frame] = m;
    while (earlier.size() > 4) earlier.erase(earlier.begin());
  });
  frames.onRepeat([&](int frame) { tracker.republish(frame); });
  keepState(frames, tracker, setup);
  return node.run();
}

// At real rate the MODELS the tracker waits for are those of the last frame it
// tracked (it published that frame's SAMPLES, so the learner will answer),
// for at most this long; then it goes on with the newest it holds.
constexpr int kModelsWaitMs = 1000;

int runNewest(transport::Node& node, const nodes::NodeSetup& setup) {
  TrackerNode tracker(node, setup);
  // The newest models by frame; only those before the frame being tracked are used.
  std::map<int, model_set_t> models;
  node.subscribe<model_set_t>(channels::kModels, [&](model_set_t m) {
    const int frame = m.header.frame;
    models[frame] = std::move(m);
    while (models.size() > 4) models.erase(models.begin());
  });
  std::optional<int> last_tracked;
  using Stage = transport::FrameStage<features_t, flow_t>;
  Stage frames(node, {{{channels::kFeatures, 0, {}}, {channels::kFlow, 0, {}}}}, setup.inputs,
               [&](const Stage::Frame& frame) {
                 // Waiting here only handles LCM messages (no idle hooks): they
                 // are buffered, and the stage then takes the newest complete frame.
                 const int64_t deadline = transport::monotonicMicros() + int64_t{kModelsWaitMs} * 1000;
                 while (last_tracked && models.count(*last_tracked) == 0 && !node.stopping() &&
                        transport::monotonicMicros() < deadline) {
                   node.lcm().handleTimeout(10);
                 }
                 const auto before = models.lower_bound(frame.frame);
                 const auto& [features, flow] = frame.inputs;
                 tracker.track(*features, *flow, before == models.begin() ? nullptr : &std::prev(before)->second);
                 last_tracked = frame.frame;
                 frames.saveCheckpoint(features->header);
                 tracker.republish(frame.frame);
               });
  frames.onRepeat([&](int frame) { tracker.republish(frame); });
  if (const std::optional<int> resumed = keepState(frames, tracker, setup);
      resumed && *resumed >= setup.inputs.first_frame) {
    last_tracked = *resumed;
  }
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
