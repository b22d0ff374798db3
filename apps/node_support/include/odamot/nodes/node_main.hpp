#pragma once

// What the four pipeline nodes share around their stage: the command line,
// the profile, the transport, OpenCV's thread count, and the exit code.
//
//   odamot-<node> --config <profile.yaml> [--url URL] [--prefix P]
//                 [--delivery in_order|newest] [--mode M] [--state-dir DIR]
//                 [--set key=value ...]
//
// The profile is the same file odamot-run reads (pipeline::PipelineParams);
// it may also hold the optional sections `transport` (TransportParams),
// `inputs` (FrameBufferParams), which the options override, and `recording`
// (RecordingParams).

#include <functional>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "odamot/common/command_line.hpp"
#include "odamot/pipeline/params.hpp"
#include "odamot/transport/frame_schedule.hpp"
#include "odamot/transport/frame_stage.hpp"
#include "odamot/transport/node.hpp"

namespace odamot::nodes {

// YAML section `recording`: what the nodes publish for logs only.
struct RecordingParams {
  // The learner also publishes MODELS(t) on MODEL_SNAPSHOTS for every frame t
  // that is a multiple of this (0: never). lcm-logger records that channel,
  // not MODELS, by default: a fhog MODELS message is about 19 kB per live
  // target, every frame, which would be nearly all of a log
  // (docs/operations.md, "Recording").
  int model_snapshot_every = 100;

  static RecordingParams fromConfig(const ConfigSection& section);
};

struct NodeSetup {
  std::string config_file;
  pipeline::PipelineParams pipeline;
  transport::TransportParams transport;
  transport::FrameBufferParams inputs;
  RecordingParams recording;
  // Where a node with state (tracker, learner) writes its checkpoint after
  // each frame, <state_dir>/<node>.ckpt; empty: no checkpoint.
  std::string state_dir;
  // Of the profile's bytes, the --set overrides and --mode: a checkpoint
  // written under another profile is refused.
  uint64_t profile_fingerprint = 0;
};

// The options of node odamot-<name>; `what` says what it consumes and produces.
CommandLineSpec nodeCommandLine(const std::string& name, const std::string& what);

// Loads the profile with the options of nodeCommandLine. Throws UsageError
// for a bad option, ConfigError for a bad profile (with the file, line and key).
NodeSetup loadNodeSetup(const CommandLine& options);

// The checkpoint of node `name` after each frame, with the setup's file and
// fingerprint; `save` and `restore` are the stage's. Its path is empty (no
// checkpoint) without --state-dir.
transport::StageCheckpoint stageCheckpoint(const NodeSetup& setup, const std::string& name,
                                           std::function<void(CheckpointWriter&)> save,
                                           std::function<void(CheckpointReader&, const header_t&)> restore);

// After a restart (ODAMOT_RESTART), a stage with state takes up its
// checkpoint (FrameStage::resumeFromCheckpoint, which throws CheckpointError
// for a corrupt one) and returns the frame it resumes after; without
// --state-dir it can only resume without its state (a warning says so).
// Nothing to do, and nullopt, on a first start.
template <class Stage>
std::optional<int> resumeIfRestarted(Stage& frames, const NodeSetup& setup, const std::string& name) {
  if (transport::Node::restartCount() == 0) return std::nullopt;
  if (setup.state_dir.empty()) {
    std::cerr << name << ": warning: restarted without --state-dir: resuming without the state of the frames "
              << "before, so the outputs will differ from an uninterrupted run's\n";
    frames.resumeWithoutState();
    return std::nullopt;
  }
  const int frame = frames.resumeFromCheckpoint();
  std::cerr << name << ": restarted; resuming after frame " << frame
            << (frame < setup.inputs.first_frame ? " (no checkpoint yet)" : " (" + setup.state_dir + ")") << "\n";
  return frame;
}

// main() of a node: loads the setup, fixes OpenCV's threads, creates the
// transport::Node named `name`, and runs `body` (which builds its stage and
// returns node.run()). Exit codes: 2 for bad options or profile, 1 for a node
// that failed or could not start, else `body`'s. Errors go to stderr, prefixed.
int runNode(int argc, char** argv, const std::string& name, const std::string& what,
            const std::function<int(transport::Node&, const NodeSetup&)>& body);

}  // namespace odamot::nodes
