#include "odamot/nodes/node_main.hpp"

#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>

#include <opencv2/core.hpp>

#include "odamot/common/config.hpp"
#include "odamot/common/fingerprint.hpp"
#include "odamot/common/memory.hpp"

namespace odamot::nodes {
namespace {

uint64_t profileFingerprint(const std::string& file, const std::vector<std::string>& overrides,
                            const std::string& mode) {
  std::ifstream in(file, std::ios::binary);
  const std::string bytes(std::istreambuf_iterator<char>(in), {});
  Fingerprint f;
  auto add = [&f](const std::string& part) {
    f.add(part.size());
    f.add(part.data(), part.size());
  };
  add(bytes);
  add(mode);
  for (const std::string& o : overrides) add(o);
  return f.value();
}

}  // namespace

transport::StageCheckpoint stageCheckpoint(const NodeSetup& setup, const std::string& name,
                                           std::function<void(CheckpointWriter&)> save,
                                           std::function<void(CheckpointReader&, const header_t&)> restore) {
  transport::StageCheckpoint c;
  if (!setup.state_dir.empty()) c.path = (std::filesystem::path(setup.state_dir) / (name + ".ckpt")).string();
  c.kind = name;
  c.profile_fingerprint = setup.profile_fingerprint;
  c.save = std::move(save);
  c.restore = std::move(restore);
  return c;
}

RecordingParams RecordingParams::fromConfig(const ConfigSection& section) {
  RecordingParams p;
  section.read("model_snapshot_every", p.model_snapshot_every, Range<int>{0, 1000000000});
  section.finish();
  return p;
}

CommandLineSpec nodeCommandLine(const std::string& name, const std::string& what) {
  CommandLineSpec spec("odamot-" + name, "odamot-" + name + " --config PROFILE.yaml [options]", what);
  spec.required("config", "FILE",
                "the pipeline profile (config/fast.yaml, config/paper.yaml); optional sections `transport`, `inputs` "
                "and `recording` configure the node's bus, input buffer and what it publishes for logs")
      .option("url", "URL", "LCM URL", "", "transport.url, else $LCM_DEFAULT_URL, else the ODAMOT default")
      .alias("lcm-url", "url")
      .option("prefix", "P", "channel name prefix", "", "transport.channel_prefix")
      .option("dedicated-channels", "LIST",
              "channels on a bus of their own, comma-separated (e.g. IMAGE,FEATURES,FLOW; \"\" for none): every "
              "process of the run needs the same list",
              "", "transport.dedicated_channels")
      .option("delivery", "D",
              "in_order (lockstep, windowed: every frame) or newest (real rate: skip to the newest complete frame)", "",
              "inputs.delivery")
      .option("mode", "M", "tracker variant odamot, cit, cft or sort (as odamot-run --mode)", "", "the profile's")
      .option("state-dir", "DIR",
              "write the node's state after each frame to DIR/<node>.ckpt (tracker, learner), and resume from it when "
              "restarted (ODAMOT_RESTART=<n>, set by odamot-launch)",
              "", "no checkpoint")
      .repeated("set", "KEY=VALUE", "override one profile key, e.g. --set tracker.odamot.seed=2");
  return spec;
}

NodeSetup loadNodeSetup(const CommandLine& options) {
  NodeSetup setup;
  setup.config_file = options.required("config");
  const std::vector<std::string> overrides = options.all("set");
  const std::string mode = options.get("mode");
  const std::string delivery = options.has("delivery") ? options.choice("delivery", {"in_order", "newest"}) : "";
  if (!mode.empty()) {
    try {
      pipeline::parseMode(mode);
    } catch (const std::invalid_argument& e) {
      throw UsageError(std::string("--mode: ") + e.what());
    }
  }
  setup.state_dir = options.get("state-dir");
  setup.profile_fingerprint = profileFingerprint(setup.config_file, overrides, mode);
  const ConfigSection root = ConfigSection::loadFile(setup.config_file, overrides);
  // The node's own sections first: they count as read when the pipeline's
  // loader checks the file for unknown keys.
  setup.transport = transport::TransportParams::fromConfig(root.section("transport", true));
  setup.inputs = transport::FrameBufferParams::fromConfig(root.section("inputs", true));
  setup.recording = RecordingParams::fromConfig(root.section("recording", true));
  setup.pipeline = pipeline::PipelineParams::fromConfig(root);
  if (!mode.empty()) setup.pipeline.setMode(pipeline::parseMode(mode));
  if (options.has("url")) setup.transport.url = options.get("url");
  if (options.has("prefix")) {
    // Re-check the prefix as the config loader would.
    const std::string yaml = "channel_prefix: '" + options.get("prefix") + "'\n";
    setup.transport.channel_prefix =
        transport::TransportParams::fromConfig(ConfigSection::loadString(yaml, "--prefix")).channel_prefix;
  }
  if (options.has("dedicated-channels")) {
    setup.transport.dedicated_channels =
        transport::TransportParams::channelList(options.get("dedicated-channels"), "--dedicated-channels");
  }
  if (!delivery.empty()) {
    setup.inputs.delivery = delivery == "newest" ? transport::Delivery::kNewest : transport::Delivery::kInOrder;
  }
  return setup;
}

int runNode(int argc, char** argv, const std::string& name, const std::string& what,
            const std::function<int(transport::Node&, const NodeSetup&)>& body) {
  const CommandLineSpec spec = nodeCommandLine(name, what);
  NodeSetup setup;
  try {
    const CommandLine options(spec, argc, argv);
    if (options.help()) {
      std::cout << spec.usage();
      return 0;
    }
    setup = loadNodeSetup(options);
  } catch (const UsageError& e) {
    return reportUsageError(spec, e);
  } catch (const std::exception& e) {
    std::cerr << spec.tool() << ": " << e.what() << "\n";
    return 2;
  }
  try {
    cv::setNumThreads(setup.pipeline.runtime.opencv_threads);
    keepFreedMemoryForReuse();
    transport::Node node(name, setup.transport);
    std::cerr << name << ": " << pipeline::modeName(setup.pipeline.mode) << " profile " << setup.config_file << " on "
              << node.url() << (setup.transport.channel_prefix.empty() ? "" : " prefix ")
              << setup.transport.channel_prefix << ", inputs "
              << (setup.inputs.delivery == transport::Delivery::kNewest ? "newest" : "in_order") << "\n";
    const int code = body(node, setup);
    const transport::NodeCounters& c = node.counters();
    std::cerr << name << ": " << c.frames_processed << " frames, " << c.frames_dropped << " dropped, " << c.errors
              << " errors" << (c.last_error.empty() ? "" : "; last: " + c.last_error) << "\n";
    return code;
  } catch (const std::exception& e) {
    std::cerr << spec.tool() << ": " << e.what() << "\n";
    return 1;
  }
}

}  // namespace odamot::nodes
