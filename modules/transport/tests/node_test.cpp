#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "odamot/features_t.hpp"
#include "odamot/flow_t.hpp"
#include "odamot/image_t.hpp"
#include "odamot/model_set_t.hpp"
#include "odamot/transport.hpp"
#include "odamot_test/messages.hpp"

namespace odamot::transport {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

// memq:// runs a node in this process, deterministically; it only delivers
// to subscriptions of the same LCM instance, so tests publish through the node.
TransportParams memqParams() {
  TransportParams p;
  p.url = "memq://";
  p.handle_signals = false;
  return p;
}

using odamot::testing::frameHeader;

features_t features(const std::string& sequence, int frame) {
  return odamot::testing::proposalFeatures(frameHeader(sequence, frame));
}

flow_t flow(const std::string& sequence, int frame) { return odamot::testing::smallFlow(frameHeader(sequence, frame)); }

model_set_t models(const std::string& sequence, int frame) {
  model_set_t msg;
  msg.header = frameHeader(sequence, frame);
  msg.feature_kind = "fhog";
  msg.num_components = 0;
  msg.category_count = 0;
  msg.num_targets = 0;
  return msg;
}

// Spins until `done` or a generous bound of iterations.
template <class Done>
void spinUntil(Node& node, Done done) {
  for (int i = 0; i < 200 && !done() && node.spinOnce(5); ++i) {
  }
}

TEST(Node, BadMessagesAreCountedAndReportedAndTheNodeGoesOn) {
  Node node("counter", memqParams());
  std::vector<int> frames;
  std::vector<module_status_t> statuses;
  node.subscribe<features_t>(channels::kFeatures, [&](const features_t& m) { frames.push_back(m.header.frame); });
  node.subscribe<module_status_t>(channels::kStatus, [&](const module_status_t& s) { statuses.push_back(s); });

  node.publish(channels::kFeatures, features("0017", 0));
  const std::vector<uint8_t> garbage{0xde, 0xad, 0xbe, 0xef, 0, 1, 2, 3, 4, 5, 6, 7, 8};
  node.publishRaw(channels::kFeatures, garbage.data(), garbage.size());
  node.publish(channels::kFeatures, odamot::testing::rawImage(frameHeader("0017", 1), 1, 1, 0));
  const std::vector<uint8_t> whole = encodeMessage(features("0017", 1));
  node.publishRaw(channels::kFeatures, whole.data(), whole.size() / 2);
  features_t nan = features("0017", 1);
  nan.boxes[0][2] = std::nanf("");
  const std::vector<uint8_t> nan_bytes = encodeMessage(nan);
  node.publishRaw(channels::kFeatures, nan_bytes.data(), nan_bytes.size());
  node.publish(channels::kFeatures, features("0018", 1));
  node.publish(channels::kFeatures, features("0017", 2));

  spinUntil(node, [&] { return frames.size() == 2; });
  EXPECT_THAT(frames, ElementsAre(0, 2));
  EXPECT_EQ(node.counters().errors, 5);
  EXPECT_EQ(node.sequence(), "0017");

  // Every error went out on STATUS at once, with the channel and what was wrong.
  spinUntil(node, [&] { return statuses.size() >= 6; });
  std::vector<std::string> reported;
  for (const module_status_t& s : statuses) {
    if (!s.last_error.empty() && (reported.empty() || reported.back() != s.last_error)) {
      reported.push_back(s.last_error);
    }
  }
  ASSERT_EQ(reported.size(), 5u);
  EXPECT_THAT(reported[0], HasSubstr("channel 'FEATURES', expected features_t: fingerprint 0xdeadbeef00010203"));
  EXPECT_THAT(reported[1], HasSubstr("is not features_t's"));
  EXPECT_THAT(reported[2], HasSubstr("truncated or corrupt features_t payload"));
  EXPECT_THAT(reported[3], HasSubstr("field boxes[0][2]: expected a finite number, got nan"));
  EXPECT_THAT(reported[4], HasSubstr("frame 1 of sequence '0018', but this node serves sequence '0017'"));
  EXPECT_EQ(statuses.back().errors, 5);
  EXPECT_EQ(statuses.back().module, "counter");
}

TEST(Node, RefusesToPublishInvalidMessages) {
  Node node("sender", memqParams());
  features_t msg = features("0017", 0);
  msg.num_proposals = 2;  // one box only: LCM would read past the vector
  try {
    node.publish(channels::kFeatures, msg);
    FAIL();
  } catch (const MessageError& e) {
    EXPECT_THAT(e.what(), HasSubstr("sender: refusing to publish an invalid features_t on FEATURES"));
    EXPECT_THAT(e.what(), HasSubstr("has 1 elements but num_proposals is 2"));
  }
}

TEST(Node, HandlerExceptionsAreCountedErrors) {
  Node node("thrower", memqParams());
  int calls = 0;
  node.subscribe<features_t>(channels::kFeatures, [&](const features_t& m) {
    ++calls;
    if (m.header.frame == 0) {
      throw InputError("bad frame");
    }
  });
  node.publish(channels::kFeatures, features("s", 0));
  node.publish(channels::kFeatures, features("s", 1));
  spinUntil(node, [&] { return calls == 2; });
  EXPECT_EQ(calls, 2);
  EXPECT_EQ(node.counters().errors, 1);
  EXPECT_THAT(node.counters().last_error, HasSubstr("handling a features_t failed: bad frame"));
}

using TrackerStage = FrameStage<features_t, flow_t, model_set_t>;
const std::array<StageInput, 3> kTrackerInputs{
    {{channels::kFeatures, 0}, {channels::kFlow, 0}, {channels::kModels, -1}}};

TEST(FrameStage, HandsOverCompleteFramesInOrderAndFinishesAtTheEnd) {
  TransportParams params = memqParams();
  params.channel_prefix = "t1_";
  Node node("tracker", params);
  std::vector<std::string> seen;
  TrackerStage stage(node, kTrackerInputs, {}, [&](const TrackerStage::Frame& f) {
    const auto& [feat, fl, mod] = f.inputs;
    seen.push_back(std::to_string(f.frame) + (mod ? "m" + std::to_string(mod->header.frame) : ""));
    EXPECT_EQ(fl->header.frame, f.frame);
  });
  // Out of order, with a duplicate, and the previous frame's models last.
  node.publish(channels::kFlow, flow("s", 1));
  node.publish(channels::kFeatures, features("s", 1));
  node.publish(channels::kFeatures, features("s", 0));
  node.publish(channels::kFlow, flow("s", 0));
  node.publish(channels::kFlow, flow("s", 0));
  node.publish(channels::kModels, models("s", 0));
  node.sendEndOfSequence(frameHeader("s", 1));
  EXPECT_EQ(node.run(), 0);
  EXPECT_THAT(seen, ElementsAre("0", "1m0"));
  EXPECT_EQ(node.state(), int8_t{module_status_t::STATE_FINISHED});
  EXPECT_EQ(node.counters().frames_processed, 2);
  EXPECT_EQ(node.counters().frames_dropped, 0);
  EXPECT_EQ(node.counters().errors, 0);
  EXPECT_EQ(stage.buffer().schedule().duplicates(), 1);
}

TEST(FrameStage, GivesUpIncompleteFramesAfterTheEndTimeout) {
  Node node("tracker", memqParams());
  FrameBufferParams params;
  params.end_timeout_s = 0;
  std::vector<int> seen;
  TrackerStage stage(node, kTrackerInputs, params, [&](const TrackerStage::Frame& f) { seen.push_back(f.frame); });
  node.publish(channels::kFeatures, features("s", 0));
  node.publish(channels::kFlow, flow("s", 0));
  node.publish(channels::kFeatures, features("s", 1));  // FLOW(1) and MODELS(0) never come
  node.sendEndOfSequence(frameHeader("s", 1));
  EXPECT_EQ(node.run(), 0);
  EXPECT_THAT(seen, ElementsAre(0));
  EXPECT_EQ(node.counters().frames_dropped, 1);
  EXPECT_EQ(node.counters().last_error, "frame 1 dropped: missing FLOW, MODELS");
}

TEST(FrameStage, ProcessingErrorsAreCountedPerFrame) {
  Node node("features", memqParams());
  std::vector<int> seen;
  FrameStage<features_t> stage(node, {{{channels::kFeatures, 0}}}, {}, [&](const FrameStage<features_t>::Frame& f) {
    if (f.frame == 1) {
      throw InputError("frame 1 is corrupt");
    }
    seen.push_back(f.frame);
  });
  for (int t = 0; t < 3; ++t) {
    node.publish(channels::kFeatures, features("s", t));
  }
  node.sendEndOfSequence(frameHeader("s", 2));
  EXPECT_EQ(node.run(), 0);
  EXPECT_THAT(seen, ElementsAre(0, 2));
  EXPECT_EQ(node.counters().errors, 1);
  EXPECT_EQ(node.counters().last_error, "frame 1: frame 1 is corrupt");
}

TEST(Node, AcksCarryTheFrameAndTheSender) {
  Node node("learner", memqParams());
  std::vector<std::string> acks;
  node.onAck([&](const control_t& c) { acks.push_back(c.sender + ":" + std::to_string(c.header.frame)); });
  int ends = 0;
  node.onEndOfSequence([&](const header_t& last) { ends += last.frame; });
  node.sendAck(frameHeader("s", 4));
  node.sendEndOfSequence(frameHeader("s", 9));
  spinUntil(node, [&] { return !acks.empty() && ends > 0; });
  EXPECT_THAT(acks, ElementsAre("learner:4"));
  EXPECT_EQ(ends, 9);
}

TEST(FrameStage, AReSentInputOfTheLastFrameAsksForARepeat) {
  Node node("learner", memqParams());
  std::vector<int> processed;
  std::vector<int> repeats;
  FrameStage<features_t> stage(node, {{{channels::kFeatures, 0}}}, {},
                               [&](const FrameStage<features_t>::Frame& f) { processed.push_back(f.frame); });
  stage.onRepeat([&](int frame) { repeats.push_back(frame); });
  node.publish(channels::kFeatures, features("s", 0));
  node.publish(channels::kFeatures, features("s", 1));
  spinUntil(node, [&] { return processed.size() == 2; });
  // A re-send of frame 1 (its output was lost); a stale frame 0 asks for nothing.
  node.publish(channels::kFeatures, features("s", 1));
  node.publish(channels::kFeatures, features("s", 0));
  spinUntil(node, [&] { return !repeats.empty(); });
  node.spinOnce(5);
  EXPECT_THAT(processed, ElementsAre(0, 1));
  EXPECT_THAT(repeats, ElementsAre(1));
}

TEST(Node, SendsHeartbeats) {
  TransportParams params = memqParams();
  params.heartbeat_period_s = 0.02;
  Node node("beat", params);
  int beats = 0;
  node.subscribe<module_status_t>(channels::kStatus, [&](const module_status_t& s) {
    ++beats;
    EXPECT_EQ(s.state, int8_t{module_status_t::STATE_RUNNING});
  });
  const int64_t start = monotonicMicros();
  while (monotonicMicros() - start < 200000) {
    node.spinOnce(-1);
  }
  EXPECT_GE(beats, 3);
}

TEST(TransportParams, ReadsConfigAndResolvesTheUrl) {
  const auto p = TransportParams::fromConfig(
      ConfigSection::loadString("transport:\n  channel_prefix: run7_\n  queue_capacity: 12\n").section("transport"));
  EXPECT_EQ(p.channel_prefix, "run7_");
  EXPECT_EQ(p.queue_capacity, 12);
  EXPECT_THROW(TransportParams::fromConfig(
                   ConfigSection::loadString("transport:\n  channel_prefix: 'a.*'\n").section("transport")),
               ConfigError);
  TransportParams q;
  q.url = "memq://";
  EXPECT_EQ(q.resolvedUrl(), "memq://");
  q.url.clear();
  ::setenv("LCM_DEFAULT_URL", "udpm://239.255.76.67:7999?ttl=0", 1);
  EXPECT_EQ(q.resolvedUrl(), "udpm://239.255.76.67:7999?ttl=0");
  ::unsetenv("LCM_DEFAULT_URL");
  EXPECT_EQ(q.resolvedUrl(), kDefaultLcmUrl);
}

TEST(TransportParams, ADedicatedChannelTravelsOnTheSameGroupAtItsOwnPort) {
  const auto p = TransportParams::fromConfig(
      ConfigSection::loadString("transport:\n  url: 'udpm://239.255.76.67:7667?ttl=0&recv_buf_size=8388608'\n"
                                "  dedicated_channels: [IMAGE, FLOW]\n")
          .section("transport"));
  EXPECT_EQ(p.channelUrl(channels::kImage), "udpm://239.255.76.67:7668?ttl=0&recv_buf_size=8388608");
  EXPECT_EQ(p.channelUrl(channels::kFlow), "udpm://239.255.76.67:7670?ttl=0&recv_buf_size=8388608");
  EXPECT_EQ(p.channelUrl(channels::kFeatures), p.url);
  EXPECT_EQ(p.channelUrl(channels::kStatus), p.url);
  EXPECT_EQ(udpmUrlWithPortOffset("udpm://239.255.76.67:7667", 2), "udpm://239.255.76.67:7669");
  // Every port offset is a distinct one, so no two dedicated channels share a bus.
  std::vector<int> offsets;
  for (std::string_view c : {channels::kImage, channels::kFeatures, channels::kFlow, channels::kTracks,
                             channels::kSamples, channels::kModels, channels::kModelSnapshots}) {
    offsets.push_back(dedicatedPortOffset(c));
  }
  std::sort(offsets.begin(), offsets.end());
  EXPECT_EQ(std::adjacent_find(offsets.begin(), offsets.end()), offsets.end());
  EXPECT_GE(offsets.front(), 1);

  try {
    TransportParams::fromConfig(
        ConfigSection::loadString("transport:\n  dedicated_channels: [IMAGE, STATUS]\n", "n.yaml")
            .section("transport"));
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("n.yaml"));
    EXPECT_THAT(e.what(), HasSubstr("'STATUS' cannot have a bus of its own"));
  }
  EXPECT_THROW(TransportParams::channelList("IMAGE,PICTURES", "--dedicated-channels"), ConfigError);
  EXPECT_THAT(TransportParams::channelList("IMAGE,,FEATURES", "--dedicated-channels"),
              ::testing::ElementsAre("IMAGE", "FEATURES"));
  TransportParams memq = memqParams();
  memq.dedicated_channels = {"IMAGE"};
  EXPECT_THROW(memq.channelUrl(channels::kImage), ConfigError);
  EXPECT_THROW(udpmUrlWithPortOffset("udpm://239.255.76.67:65535", 1), ConfigError);
}

TEST(Node, BadUrlIsAClearError) {
  TransportParams p = memqParams();
  p.url = "nosuchprovider://x";
  try {
    Node node("n", p);
    FAIL();
  } catch (const TransportError& e) {
    EXPECT_THAT(e.what(), HasSubstr("cannot open LCM with URL 'nosuchprovider://x'"));
  }
}

}  // namespace
}  // namespace odamot::transport
