#pragma once

// What the four pipeline nodes share around their stage: the command line,
// the profile, the transport, OpenCV's thread count, and the exit code.
//
//   odamot-<node> --config <profile.yaml> [--url URL] [--prefix P]
//                 [--delivery in_order|newest] [--mode M] [--set key=value ...]
//
// The profile is the same file odamot-run reads (pipeline::PipelineParams);
// it may also hold the optional sections `transport` (TransportParams),
// `inputs` (FrameBufferParams), which the options override, and `recording`
// (RecordingParams).

#include <functional>
#include <string>
#include <vector>

#include "odamot/common/command_line.hpp"
#include "odamot/pipeline/params.hpp"
#include "odamot/transport/frame_schedule.hpp"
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
};

// The options of node odamot-<name>; `what` says what it consumes and produces.
CommandLineSpec nodeCommandLine(const std::string& name, const std::string& what);

// Loads the profile with the options of nodeCommandLine. Throws UsageError
// for a bad option, ConfigError for a bad profile (with the file, line and key).
NodeSetup loadNodeSetup(const CommandLine& options);

// main() of a node: loads the setup, fixes OpenCV's threads, creates the
// transport::Node named `name`, and runs `body` (which builds its stage and
// returns node.run()). Exit codes: 2 for bad options or profile, 1 for a node
// that failed or could not start, else `body`'s. Errors go to stderr, prefixed.
int runNode(int argc, char** argv, const std::string& name, const std::string& what,
            const std::function<int(transport::Node&, const NodeSetup&)>& body);

}  // namespace odamot::nodes
