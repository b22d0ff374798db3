// odamot-test-echo-node: the smallest real pipeline stage, for multi-process
// tests. It takes IMAGE(t) through the node base's FrameStage and answers each
// frame with an ACK on CONTROL, re-ACKing a frame whose image is re-sent.
//
// --drop-ack withholds the first ACK of a frame (a lost message), so the
// player's re-send path is exercised; odamot-test-echo-node --help lists the options.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>
#include <thread>

#include "odamot/common/command_line.hpp"
#include "odamot/image_t.hpp"
#include "odamot/transport.hpp"

namespace {

using odamot::transport::FrameStage;

odamot::CommandLineSpec commandLineSpec() {
  odamot::CommandLineSpec s("odamot-test-echo-node", "odamot-test-echo-node --url URL [options]",
                            "A test stage: answers each IMAGE(t) with an ACK on CONTROL.");
  s.required("url", "URL", "LCM URL")
      .option("prefix", "P", "channel name prefix")
      .option("dedicated-channels", "LIST", "channels on a bus of their own, comma-separated")
      .option("name", "N", "the node's name", "echo")
      .option("delivery", "D", "in_order or newest", "in_order")
      .option("drop-ack", "FRAME", "withhold the first ACK of FRAME (a lost message)", "-1")
      .option("work-ms", "MS", "pretend each frame takes MS milliseconds of work", "0");
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  odamot::transport::TransportParams transport;
  odamot::transport::FrameBufferParams inputs;
  std::string name = "echo";
  int drop_ack = -1;
  int work_ms = 0;
  const odamot::CommandLineSpec spec = commandLineSpec();
  try {
    const odamot::CommandLine cl(spec, argc, argv);
    if (cl.help()) {
      std::cout << spec.usage();
      return 0;
    }
    transport.url = cl.required("url");
    transport.channel_prefix = cl.get("prefix");
    transport.dedicated_channels =
        odamot::transport::TransportParams::channelList(cl.get("dedicated-channels"), "--dedicated-channels");
    name = cl.get("name");
    inputs.delivery = cl.choice("delivery", {"in_order", "newest"}) == "newest" ? odamot::transport::Delivery::kNewest
                                                                                : odamot::transport::Delivery::kInOrder;
    drop_ack = cl.integer("drop-ack");
    work_ms = cl.integerAtLeast("work-ms", 0);
  } catch (const odamot::UsageError& e) {
    return odamot::reportUsageError(spec, e);
  }
  try {
    odamot::transport::Node node(name, transport);
    using Stage = FrameStage<odamot::image_t>;
    // Headers of processed frames, to re-ACK a re-sent one.
    odamot::header_t last;
    Stage stage(node, {{{odamot::transport::channels::kImage, 0, {}}}}, inputs, [&](const Stage::Frame& frame) {
      last = std::get<0>(frame.inputs)->header;
      if (work_ms > 0) {
        std::this_thread::sleep_for(std::chrono::milliseconds(work_ms));
      }
      if (frame.frame == drop_ack) {
        return;
      }
      node.sendAck(last);
    });
    stage.onRepeat([&](int frame) {
      if (frame == last.frame) {
        node.sendAck(last);
      }
    });
    const int code = node.run();
    std::printf("%s: %lld frames, %lld dropped, %lld errors\n", name.c_str(),
                static_cast<long long>(node.counters().frames_processed),
                static_cast<long long>(node.counters().frames_dropped), static_cast<long long>(node.counters().errors));
    return code;
  } catch (const std::exception& e) {
    std::cerr << name << ": " << e.what() << "\n";
    return 1;
  }
}
