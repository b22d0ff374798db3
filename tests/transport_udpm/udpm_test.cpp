// The node base across processes over real udpm multicast: delivery of
// KITTI-sized images, garbage from another process, and SIGTERM/SIGINT.
// Each test process uses its own port and channel prefix.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <map>
#include <numeric>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "odamot/features_t.hpp"
#include "odamot/image_t.hpp"
#include "odamot/process/child_process.hpp"
#include "odamot/transport.hpp"
#include "odamot_test/messages.hpp"
#include "odamot_test/unique_bus.hpp"

namespace odamot::transport {
namespace {

using odamot::process::ChildProcess;
using std::chrono::milliseconds;
using ::testing::HasSubstr;

constexpr char kSequence[] = "udpm";

// This process's end of the bus: publishes images, collects ACKs and statuses.
class Bus {
 public:
  explicit Bus(std::vector<std::string> dedicated_channels = {}) : node_("test", params(dedicated_channels)) {
    node_.subscribe<module_status_t>(channels::kStatus, [this](const module_status_t& s) {
      if (s.module == "echo") {
        echo_status_ = s;
        ++echo_statuses_;
      }
    });
    node_.onAck([this](const control_t& c) {
      if (c.sender == "echo") {
        acks_[c.header.frame] = monotonicMicros();
      }
    });
  }

  static TransportParams params(std::vector<std::string> dedicated_channels) {
    TransportParams p;
    p.dedicated_channels = std::move(dedicated_channels);
    p.url = odamot::testing::uniqueTestUrl();
    p.channel_prefix = odamot::testing::uniqueChannelPrefix();
    p.handle_signals = false;
    p.sequence = kSequence;
    return p;
  }

  std::vector<std::string> echoCommand(std::vector<std::string> extra = {}) const {
    std::string dedicated;
    for (const std::string& c : node_.params().dedicated_channels) dedicated += (dedicated.empty() ? "" : ",") + c;
    std::vector<std::string> argv{
        ODAMOT_ECHO_NODE_EXE,   "--url",  node_.url(), "--prefix", node_.params().channel_prefix,
        "--dedicated-channels", dedicated};
    argv.insert(argv.end(), extra.begin(), extra.end());
    return argv;
  }

  // Spins until `done()` or `timeout`; returns done().
  template <class Done>
  bool waitFor(Done done, milliseconds timeout) {
    const int64_t deadline = monotonicMicros() + timeout.count() * 1000;
    while (!done() && monotonicMicros() < deadline) {
      node_.spinOnce(10);
    }
    return done();
  }

  // A node counts as started when its heartbeat is seen (not after a sleep).
  bool waitForEcho() {
    return waitFor([this] { return echo_statuses_ > 0; }, milliseconds(5000));
  }

  Node& node() { return node_; }
  const std::map<int, int64_t>& acks() const { return acks_; }
  const module_status_t& echoStatus() const { return echo_status_; }

 private:
  Node node_;
  std::map<int, int64_t> acks_;
  module_status_t echo_status_{};
  int echo_statuses_ = 0;
};

header_t frameHeader(int frame) { return odamot::testing::frameHeader(kSequence, frame); }

// A raw BGR KITTI-sized frame: 1242 x 375 x 3 = 1.4 MB, the size that the
// default kernel receive buffer loses (ARCHITECTURE §5).
image_t kittiSizedImage(int frame) {
  return odamot::testing::rawImage(frameHeader(frame), 1242, 375, static_cast<uint8_t>(frame), true);
}

TEST(TransportUdpm, LockstepImagesAreAckedAndTheNodeFinishesAtTheEnd) {
  Bus bus;
  ChildProcess echo(bus.echoCommand());
  ASSERT_TRUE(bus.waitForEcho()) << "no heartbeat from the echo node on " << bus.node().url();
  constexpr int kFrames = 20;
  std::vector<double> round_trip_ms;
  for (int t = 0; t < kFrames; ++t) {
    const int64_t sent = monotonicMicros();
    bus.node().publish(channels::kImage, kittiSizedImage(t));
    ASSERT_TRUE(bus.waitFor([&] { return bus.acks().count(t) > 0; }, milliseconds(3000))) << "no ACK of frame " << t;
    round_trip_ms.push_back((bus.acks().at(t) - sent) / 1e3);
  }
  bus.node().sendEndOfSequence(frameHeader(kFrames - 1));
  ASSERT_TRUE(
      bus.waitFor([&] { return bus.echoStatus().state == module_status_t::STATE_FINISHED; }, milliseconds(3000)));
  EXPECT_EQ(echo.waitExit(milliseconds(3000)), 0);
  EXPECT_EQ(bus.echoStatus().frames_processed, kFrames);
  EXPECT_EQ(bus.echoStatus().errors, 0);
  std::sort(round_trip_ms.begin(), round_trip_ms.end());
  std::printf("1.4 MB image -> ACK round trip over %s: median %.2f ms, max %.2f ms (%d frames)\n",
              bus.node().url().c_str(), round_trip_ms[kFrames / 2], round_trip_ms.back(), kFrames);
}

TEST(TransportUdpm, RealRateImagesAllArrive) {
  Bus bus;
  ChildProcess echo(bus.echoCommand({"--delivery", "newest"}));
  ASSERT_TRUE(bus.waitForEcho());
  constexpr int kFrames = 30;
  const int64_t start = monotonicMicros();
  for (int t = 0; t < kFrames; ++t) {
    // Publish on the 10 Hz clock; the ACKs are collected meanwhile.
    bus.waitFor([&] { return monotonicMicros() >= start + t * 100000; }, milliseconds(200));
    bus.node().publish(channels::kImage, kittiSizedImage(t));
  }
  bus.waitFor([&] { return bus.acks().count(kFrames - 1) > 0; }, milliseconds(2000));
  bus.node().sendEndOfSequence(frameHeader(kFrames - 1));
  EXPECT_EQ(echo.waitExit(milliseconds(3000)), 0);
  std::printf("real rate, 10 Hz, 1.4 MB images over %s: %zu of %d acked\n", bus.node().url().c_str(), bus.acks().size(),
              kFrames);
  EXPECT_EQ(bus.acks().size(), static_cast<std::size_t>(kFrames));
}

// What a process that subscribes to everything on one URL receives, by channel.
class Listener {
 public:
  explicit Listener(const std::string& url) : lcm_(url) { lcm_.subscribeFunction(".*", &Listener::onMessage, this); }
  void drain() {
    while (lcm_.handleTimeout(0) > 0) {
    }
  }
  // Handles messages until `channel` has `n` or `timeout` passed: LCM's
  // receive thread may still be reassembling the last image when the
  // sender is done.
  void drainUntil(const std::string& channel, int n, milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (count(channel) < n && std::chrono::steady_clock::now() < deadline) lcm_.handleTimeout(20);
    drain();
  }
  int count(const std::string& channel) const {
    const auto it = received_.find(channel);
    return it == received_.end() ? 0 : it->second;
  }

 private:
  static void onMessage(const lcm::ReceiveBuffer*, const std::string& channel, Listener* self) {
    ++self->received_[channel];
  }
  lcm::LCM lcm_;
  std::map<std::string, int> received_;
};

TEST(TransportUdpm, ADedicatedChannelReachesItsSubscriberAndNotTheRunsBus) {
  Bus bus({std::string(channels::kImage)});
  const TransportParams& params = bus.node().params();
  Listener run_bus(params.resolvedUrl());
  Listener image_bus(params.channelUrl(channels::kImage));
  ChildProcess echo(bus.echoCommand({"--delivery", "newest"}));
  ASSERT_TRUE(bus.waitForEcho()) << "no heartbeat from the echo node on " << bus.node().url();
  constexpr int kFrames = 5;
  for (int t = 0; t < kFrames; ++t) {
    bus.node().publish(channels::kImage, kittiSizedImage(t));
    ASSERT_TRUE(bus.waitFor([&] { return bus.acks().count(t) > 0; }, milliseconds(3000))) << "no ACK of frame " << t;
    run_bus.drain();
    image_bus.drain();
  }
  bus.node().sendEndOfSequence(frameHeader(kFrames - 1));
  EXPECT_EQ(echo.waitExit(milliseconds(3000)), 0);
  const std::string image = bus.node().channel(channels::kImage);
  run_bus.drain();
  image_bus.drainUntil(image, kFrames, milliseconds(3000));
  EXPECT_EQ(image_bus.count(image), kFrames);
  EXPECT_EQ(run_bus.count(image), 0) << "the images went out on the run's bus too";
  EXPECT_GT(run_bus.count(bus.node().channel(channels::kStatus)), 0) << "the heartbeats stay on the run's bus";
  EXPECT_GT(run_bus.count(bus.node().channel(channels::kControl)), 0) << "the ACKs stay on the run's bus";
  EXPECT_EQ(image_bus.count(bus.node().channel(channels::kStatus)), 0);
}

// A dedicated channel's port held by a socket that does not share it, as any
// UDP socket's ephemeral port is: subscribing says so, naming the URL, where
// LCM's wrapper alone would hand back a subscription that crashes. The port
// held is one the kernel gives out (bind to port 0), so no other test's bus
// (all below 32768) is in the way.
TEST(TransportUdpm, APortHeldByAnotherSocketIsReportedNotACrash) {
  const int held = ::socket(AF_INET, SOCK_DGRAM, 0);
  ASSERT_GE(held, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_ANY);
  ASSERT_EQ(::bind(held, reinterpret_cast<const sockaddr*>(&address), sizeof address), 0);
  socklen_t length = sizeof address;
  ASSERT_EQ(::getsockname(held, reinterpret_cast<sockaddr*>(&address), &length), 0);
  const int image_port = ntohs(address.sin_port);
  TransportParams params = Bus::params({std::string(channels::kImage)});
  params.url = "udpm://239.255.76.67:" + std::to_string(image_port - dedicatedPortOffset(channels::kImage)) +
               "?ttl=0&recv_buf_size=8388608";
  const std::string image_url = params.channelUrl(channels::kImage);
  ASSERT_NE(image_url.find(":" + std::to_string(image_port) + "?"), std::string::npos) << image_url;
  Node node("held", params);
  EXPECT_THAT([&] { node.subscribe<image_t>(channels::kImage, [](const image_t&) {}); },
              ::testing::ThrowsMessage<TransportError>(::testing::AllOf(
                  HasSubstr("cannot receive '" + node.channel(channels::kImage) + "' on URL '" + image_url + "'"),
                  HasSubstr("held by another program"))));
  ::close(held);
  // Once the port is free the same node subscribes.
  EXPECT_NO_THROW(node.subscribe<image_t>(channels::kImage, [](const image_t&) {}));
}

TEST(TransportUdpm, GarbageFromAnotherProcessIsCountedAndTheNodeGoesOn) {
  Bus bus;
  ChildProcess echo(bus.echoCommand());
  ASSERT_TRUE(bus.waitForEcho());
  Node& node = bus.node();
  node.publish(channels::kImage, kittiSizedImage(0));
  ASSERT_TRUE(bus.waitFor([&] { return bus.acks().count(0) > 0; }, milliseconds(3000)));

  const std::vector<uint8_t> garbage{'n', 'o', 't', ' ', 'l', 'c', 'm', '!', 1, 2, 3};
  node.publishRaw(channels::kImage, garbage.data(), garbage.size());
  features_t features;
  features.header = frameHeader(1);
  features.image_width = 10;
  features.image_height = 10;
  features.num_proposals = 0;
  features.feature_kind = "fhog";
  features.num_levels = 0;
  node.publish(channels::kImage, features);
  const std::vector<uint8_t> image = encodeMessage(kittiSizedImage(1));
  node.publishRaw(channels::kImage, image.data(), image.size() - 1000);
  image_t bad_size = kittiSizedImage(1);
  bad_size.width = 1000;
  const std::vector<uint8_t> bad_size_bytes = encodeMessage(bad_size);
  node.publishRaw(channels::kImage, bad_size_bytes.data(), bad_size_bytes.size());
  image_t other = kittiSizedImage(1);
  other.header.sequence = "another";
  const std::vector<uint8_t> other_bytes = encodeMessage(other);
  node.publishRaw(channels::kImage, other_bytes.data(), other_bytes.size());

  node.publish(channels::kImage, kittiSizedImage(1));
  ASSERT_TRUE(bus.waitFor([&] { return bus.acks().count(1) > 0; }, milliseconds(3000))) << "the node stopped answering";
  ASSERT_TRUE(bus.waitFor([&] { return bus.echoStatus().errors == 5; }, milliseconds(2000)))
      << "errors reported: " << bus.echoStatus().errors << ", last: " << bus.echoStatus().last_error;
  EXPECT_THAT(bus.echoStatus().last_error, HasSubstr("sequence 'another', but this node serves sequence 'udpm'"));
  node.sendEndOfSequence(frameHeader(1));
  ASSERT_TRUE(
      bus.waitFor([&] { return bus.echoStatus().state == module_status_t::STATE_FINISHED; }, milliseconds(3000)));
  EXPECT_EQ(echo.waitExit(milliseconds(3000)), 0);
  EXPECT_EQ(bus.echoStatus().frames_processed, 2);
  EXPECT_EQ(bus.echoStatus().errors, 5);
}

class TransportUdpmSignal : public ::testing::TestWithParam<int> {};

TEST_P(TransportUdpmSignal, StopsAnIdleNodeCleanly) {
  Bus bus;
  ChildProcess echo(bus.echoCommand());
  ASSERT_TRUE(bus.waitForEcho());
  // The node now waits in poll() for messages that never come.
  const int64_t sent = monotonicMicros();
  echo.signal(GetParam());
  EXPECT_EQ(echo.waitExit(milliseconds(2000)), 0) << "signal " << GetParam() << " did not stop the node cleanly";
  EXPECT_LT(monotonicMicros() - sent, 1000000);
}

INSTANTIATE_TEST_SUITE_P(SigtermAndSigint, TransportUdpmSignal, ::testing::Values(SIGTERM, SIGINT));

}  // namespace
}  // namespace odamot::transport
