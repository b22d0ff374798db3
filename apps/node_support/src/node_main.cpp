#include "odamot/nodes/node_main.hpp"

#include <iostream>

#include <opencv2/core.hpp>

#include "odamot/common/config.hpp"

namespace odamot::nodes {

RecordingParams RecordingParams::fromConfig(const ConfigSection& section) {
  RecordingParams p;
  section.read("model_snapshot_every", p.model_snapshot_every, Range<int>{0, 1000000000});
  section.finish();
  return p;
}

std::string nodeUsage(const std::string& exe, const std::string& what) {
  return "usage: " + exe +
         " --config PROFILE.yaml [--lcm-url URL] [--prefix P] [--delivery in_order|newest] [--mode M]\n"
         "        [--set key=value]...\n"
         "  " +
         what +
         "\n"
         "  --config FILE     the pipeline profile (config/fast.yaml, config/paper.yaml); optional sections\n"
         "                    `transport`, `inputs` and `recording` configure the node's bus, input buffer and\n"
         "                    what it publishes for logs\n"
         "  --lcm-url URL     LCM URL (default: transport.url, else $LCM_DEFAULT_URL, else the ODAMOT default)\n"
         "  --prefix P        channel name prefix (transport.channel_prefix)\n"
         "  --delivery D      in_order (lockstep, windowed: every frame) or newest (real rate: skip to the\n"
         "                    newest complete frame) (inputs.delivery)\n"
         "  --mode M          tracker variant odamot, cit, cft or sort (as odamot-run --mode); empty: the profile's\n"
         "  --set key=value   override one profile key, e.g. --set tracker.odamot.seed=2\n";
}

NodeSetup loadNodeSetup(const std::vector<std::string>& args) {
  NodeSetup setup;
  std::vector<std::string> overrides;
  std::string url, prefix, delivery, mode;
  bool have_url = false, have_prefix = false;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& flag = args[i];
    if (i + 1 >= args.size()) throw ConfigError("option " + flag + " needs a value");
    const std::string& value = args[++i];
    if (flag == "--config") {
      setup.config_file = value;
    } else if (flag == "--lcm-url" || flag == "--url") {
      url = value;
      have_url = true;
    } else if (flag == "--prefix") {
      prefix = value;
      have_prefix = true;
    } else if (flag == "--delivery") {
      if (value != "in_order" && value != "newest") {
        throw ConfigError("option --delivery: expected in_order or newest, got '" + value + "'");
      }
      delivery = value;
    } else if (flag == "--mode") {
      mode = value;
    } else if (flag == "--set") {
      overrides.push_back(value);
    } else {
      throw ConfigError("unknown option " + flag);
    }
  }
  if (setup.config_file.empty()) throw ConfigError("--config PROFILE.yaml is required");
  const ConfigSection root = ConfigSection::loadFile(setup.config_file, overrides);
  // The node's own sections first: they count as read when the pipeline's
  // loader checks the file for unknown keys.
  setup.transport = transport::TransportParams::fromConfig(root.section("transport", true));
  setup.inputs = transport::FrameBufferParams::fromConfig(root.section("inputs", true));
  setup.recording = RecordingParams::fromConfig(root.section("recording", true));
  setup.pipeline = pipeline::PipelineParams::fromConfig(root);
  if (!mode.empty()) {
    try {
      setup.pipeline.setMode(pipeline::parseMode(mode));
    } catch (const std::invalid_argument& e) {
      throw ConfigError(std::string("option --mode: ") + e.what());
    }
  }
  if (have_url) setup.transport.url = url;
  if (have_prefix) {
    // Re-check the prefix as the config loader would.
    const std::string yaml = "channel_prefix: '" + prefix + "'\n";
    setup.transport.channel_prefix =
        transport::TransportParams::fromConfig(ConfigSection::loadString(yaml, "--prefix")).channel_prefix;
  }
  if (!delivery.empty()) {
    setup.inputs.delivery = delivery == "newest" ? transport::Delivery::kNewest : transport::Delivery::kInOrder;
  }
  return setup;
}

int runNode(int argc, char** argv, const std::string& name, const std::string& what,
            const std::function<int(transport::Node&, const NodeSetup&)>& body) {
  const std::string exe = "odamot-" + name;
  const std::vector<std::string> args(argv + 1, argv + argc);
  for (const std::string& a : args) {
    if (a == "-h" || a == "--help") {
      std::cout << nodeUsage(exe, what);
      return 0;
    }
  }
  NodeSetup setup;
  try {
    setup = loadNodeSetup(args);
  } catch (const std::exception& e) {
    std::cerr << exe << ": " << e.what() << "\n\n" << nodeUsage(exe, what);
    return 2;
  }
  try {
    cv::setNumThreads(setup.pipeline.runtime.opencv_threads);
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
    std::cerr << exe << ": " << e.what() << "\n";
    return 1;
  }
}

}  // namespace odamot::nodes
