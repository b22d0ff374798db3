// odamot-learner: FEATURES(t), SAMPLES(t) -> MODELS(t), the multi-task update
// of the target models and the category adapter (pipeline::LearnerStage).
// MODELS(t) is also the lockstep pacing signal: the player sends frame t+1
// once it has arrived. Every recording.model_snapshot_every frames MODELS(t)
// also goes out on MODEL_SNAPSHOTS, the low-rate copy that logs record.
//
// With --state-dir the learner checkpoints its state after each frame, before
// it publishes MODELS(t); a restarted learner (odamot-launch, restart:
// on-failure) publishes MODELS(t) again from it and goes on at t + 1 exactly
// as if it had not died.
#include <optional>

#include "odamot/nodes/compatibility.hpp"
#include "odamot/nodes/conversions.hpp"
#include "odamot/nodes/node_main.hpp"
#include "odamot/pipeline/stages.hpp"
#include "odamot/transport/frame_stage.hpp"

int main(int argc, char** argv) {
  using namespace odamot;
  namespace channels = transport::channels;
  return nodes::runNode(argc, argv, "learner", "FEATURES(t), SAMPLES(t) -> MODELS(t): multi-task learner",
                        [](transport::Node& node, const nodes::NodeSetup& setup) {
                          pipeline::PipelineParams params = setup.pipeline;
                          // At real rate the learner may have skipped the frame in which a target appeared.
                          params.learner.adopt_unannounced_targets =
                              setup.inputs.delivery == transport::Delivery::kNewest;
                          pipeline::LearnerStage stage(params, pipeline::createPooler(params.features));
                          std::optional<model_set_t> last;
                          using Stage = transport::FrameStage<features_t, sample_set_t>;
                          Stage frames(node, {{{channels::kFeatures, 0, {}}, {channels::kSamples, 0, {}}}},
                                       setup.inputs, [&](const Stage::Frame& frame) {
                                         const auto& [features, samples] = frame.inputs;
                                         const pipeline::FeatureFrame f = nodes::toFeatureFrame(*features);
                                         nodes::requireCompatible(f, stage.pooler());
                                         last = nodes::toMessage(stage.process(f, nodes::toTrackFrame(*samples)));
                                         frames.saveCheckpoint(features->header);
                                         node.publish(channels::kModels, *last);
                                         const int every = setup.recording.model_snapshot_every;
                                         if (every > 0 && frame.frame % every == 0) {
                                           node.publish(channels::kModelSnapshots, *last);
                                         }
                                       });
                          frames.onRepeat([&](int frame) {
                            if (last && last->header.frame == frame) node.publish(channels::kModels, *last);
                          });
                          // The state is the learner's; MODELS(t) follows from it and the frame's header.
                          frames.keepState(nodes::stageCheckpoint(
                              setup, "learner", [&](CheckpointWriter& out) { stage.saveState(out); },
                              [&](CheckpointReader& in, const header_t& frame) {
                                stage.restoreState(in);
                                last = nodes::toMessage(stage.currentModels(nodes::toFrameHeader(frame)));
                              }));
                          nodes::resumeIfRestarted(frames, setup, "learner");
                          return node.run();
                        });
}
