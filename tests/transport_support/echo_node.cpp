// odamot-test-echo-node: the smallest real pipeline stage, for multi-process
// tests. It takes IMAGE(t) through the node base's FrameStage and answers each
// frame with an ACK on CONTROL, re-ACKing a frame whose image is re-sent.
//
// usage: odamot-test-echo-node --url URL [--prefix P] [--name N]
//                              [--delivery in_order|newest] [--drop-ack FRAME]
//                              [--work-ms MS]
//   --drop-ack FRAME  withhold the first ACK of FRAME (a lost message), so the
//                     player's re-send path is exercised
//   --work-ms MS      pretend each frame takes MS milliseconds of work
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>
#include <thread>

#include "odamot/image_t.hpp"
#include "odamot/transport.hpp"

namespace {

using odamot::transport::FrameStage;

int usage(const std::string& problem) {
  std::cerr << "odamot-test-echo-node: " << problem
            << "\nusage: odamot-test-echo-node --url URL [--prefix P] [--name N] [--delivery in_order|newest]"
               " [--drop-ack FRAME] [--work-ms MS]\n";
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  odamot::transport::TransportParams transport;
  odamot::transport::FrameBufferParams inputs;
  std::string name = "echo";
  int drop_ack = -1;
  int work_ms = 0;
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string arg = argv[i];
      if (i + 1 >= argc) {
        return usage("missing value after " + arg);
      }
      const std::string value = argv[++i];
      if (arg == "--url") {
        transport.url = value;
      } else if (arg == "--prefix") {
        transport.channel_prefix = value;
      } else if (arg == "--name") {
        name = value;
      } else if (arg == "--delivery" && (value == "in_order" || value == "newest")) {
        inputs.delivery =
            value == "newest" ? odamot::transport::Delivery::kNewest : odamot::transport::Delivery::kInOrder;
      } else if (arg == "--drop-ack") {
        drop_ack = std::stoi(value);
      } else if (arg == "--work-ms") {
        work_ms = std::stoi(value);
      } else {
        return usage("unknown argument " + arg + " " + value);
      }
    }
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
