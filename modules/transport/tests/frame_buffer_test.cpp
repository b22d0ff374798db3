#include <algorithm>
#include <string>
#include <utility>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "odamot/common/random.hpp"
#include "odamot/transport/frame_buffer.hpp"

namespace odamot::transport {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

// The tracker's inputs, with strings standing in for the messages:
// FEATURES(t), FLOW(t), MODELS(t-1).
using TrackerBuffer = FrameBuffer<std::string, std::string, std::string>;
const std::array<FrameInput, 3> kTrackerInputs{{{"FEATURES", 0}, {"FLOW", 0}, {"MODELS", -1}}};

struct Message {
  int slot;
  int frame;
};

// What a stage saw: the frame and its inputs joined, e.g. "2:F2|W2|M1".
std::string describe(const TrackerBuffer::Frame& f) {
  const auto& [features, flow, models] = f.inputs;
  return std::to_string(f.frame) + ":" + features.value_or("-") + "|" + flow.value_or("-") + "|" + models.value_or("-");
}

Offer offerMessage(TrackerBuffer& buffer, const Message& m) {
  const std::string payload = std::string(1, "FWM"[m.slot]) + std::to_string(m.frame);
  switch (m.slot) {
    case 0:
      return buffer.offer<0>(m.frame, payload, 0);
    case 1:
      return buffer.offer<1>(m.frame, payload, 0);
    default:
      return buffer.offer<2>(m.frame, payload, 0);
  }
}

// Offers the messages one by one, taking after each (as a node does), and
// returns everything handed over.
std::vector<std::string> feed(TrackerBuffer& buffer, const std::vector<Message>& messages) {
  std::vector<std::string> handed;
  for (const Message& m : messages) {
    offerMessage(buffer, m);
    while (auto f = buffer.take()) {
      handed.push_back(describe(*f));
    }
  }
  return handed;
}

// Every input of frames [0, frames): FEATURES and FLOW of each frame, and the
// MODELS of each frame but the last (the tracker of frame t needs MODELS(t-1)).
std::vector<Message> allInputs(int frames) {
  std::vector<Message> messages;
  for (int t = 0; t < frames; ++t) {
    messages.push_back({0, t});
    messages.push_back({1, t});
    if (t + 1 < frames) {
      messages.push_back({2, t});
    }
  }
  return messages;
}

TEST(FrameBuffer, FirstFrameNeedsNoPreviousModels) {
  TrackerBuffer buffer(kTrackerInputs, {});
  EXPECT_EQ(offerMessage(buffer, {0, 0}), Offer::kAccepted);
  EXPECT_FALSE(buffer.take());
  EXPECT_EQ(buffer.schedule().missingInputs(0), "FLOW");
  offerMessage(buffer, {1, 0});
  const auto f = buffer.take();
  ASSERT_TRUE(f);
  EXPECT_EQ(describe(*f), "0:F0|W0|-");
  // Frame 1 waits for MODELS(0).
  offerMessage(buffer, {0, 1});
  offerMessage(buffer, {1, 1});
  EXPECT_FALSE(buffer.take());
  EXPECT_EQ(buffer.schedule().missingInputs(1), "MODELS");
  offerMessage(buffer, {2, 0});
  EXPECT_EQ(describe(*buffer.take()), "1:F1|W1|M0");
}

TEST(FrameBuffer, HandsOverInFrameOrderWhateverTheArrivalOrder) {
  const std::vector<Message> in_order = allInputs(8);
  TrackerBuffer reference(kTrackerInputs, {});
  const std::vector<std::string> expected = feed(reference, in_order);
  ASSERT_EQ(expected.size(), 8u);
  EXPECT_EQ(expected.front(), "0:F0|W0|-");
  EXPECT_EQ(expected.back(), "7:F7|W7|M6");

  for (uint64_t seed = 1; seed <= 50; ++seed) {
    std::vector<Message> shuffled = in_order;
    Rng rng(seed);
    for (std::size_t i = shuffled.size() - 1; i > 0; --i) {
      std::swap(shuffled[i], shuffled[rng.below(i + 1)]);
    }
    TrackerBuffer buffer(kTrackerInputs, {});
    EXPECT_EQ(feed(buffer, shuffled), expected) << "shuffle seed " << seed;
    EXPECT_EQ(buffer.schedule().dropped(), 0);
  }
}

TEST(FrameBuffer, IgnoresDuplicatesAndStaleFrames) {
  TrackerBuffer buffer(kTrackerInputs, {});
  std::vector<Message> messages = allInputs(3);
  // A lockstep re-send of every message, after the originals.
  const std::vector<Message> again = messages;
  messages.insert(messages.end(), again.begin(), again.end());
  // A re-sent FEATURES(0) before frame 0 is complete is a duplicate.
  messages.insert(messages.begin() + 1, Message{0, 0});
  EXPECT_THAT(feed(buffer, messages), ElementsAre("0:F0|W0|-", "1:F1|W1|M0", "2:F2|W2|M1"));
  EXPECT_EQ(buffer.schedule().duplicates(), 1);
  // All re-sends arrive after their frame was handed over.
  EXPECT_EQ(buffer.schedule().stale(), static_cast<int64_t>(again.size()));
  EXPECT_EQ(offerMessage(buffer, {0, 1}), Offer::kStale);
}

TEST(FrameBuffer, GivesUpAFrameWhenTooManyWaitBehindIt) {
  FrameBufferParams params;
  params.max_pending = 2;
  TrackerBuffer buffer(kTrackerInputs, params);
  std::vector<Message> messages;
  for (const Message& m : allInputs(6)) {
    // FLOW(1) is lost.
    if (!(m.slot == 1 && m.frame == 1)) {
      messages.push_back(m);
    }
  }
  const std::vector<std::string> handed = feed(buffer, messages);
  EXPECT_THAT(handed, ElementsAre("0:F0|W0|-", "2:F2|W2|M1", "3:F3|W3|M2", "4:F4|W4|M3", "5:F5|W5|M4"));
  const std::vector<FrameGap> gaps = buffer.schedule().takeGaps();
  ASSERT_EQ(gaps.size(), 1u);
  EXPECT_EQ(gaps[0].first, 1);
  EXPECT_EQ(gaps[0].last, 1);
  EXPECT_EQ(gaps[0].reason, "missing FLOW");
  EXPECT_EQ(buffer.schedule().dropped(), 1);
}

TEST(FrameBuffer, WaitsForALostMessageWhileTheWindowAllows) {
  TrackerBuffer buffer(kTrackerInputs, {});
  std::vector<Message> messages = allInputs(4);
  messages.erase(
      std::find_if(messages.begin(), messages.end(), [](const Message& m) { return m.slot == 1 && m.frame == 1; }));
  EXPECT_THAT(feed(buffer, messages), ElementsAre("0:F0|W0|-"));
  EXPECT_EQ(buffer.schedule().pendingFrames(), 3);
  // The re-sent FLOW(1) releases the frames that waited behind it, in order.
  EXPECT_THAT(feed(buffer, {{1, 1}}), ElementsAre("1:F1|W1|M0", "2:F2|W2|M1", "3:F3|W3|M2"));
  EXPECT_TRUE(buffer.schedule().takeGaps().empty());
}

TEST(FrameBuffer, AFrameTheSourceSkippedIsGivenUpAtOnceAndItsModelsAreNotAwaited) {
  TrackerBuffer buffer(kTrackerInputs, {});
  // Frame 2 is skipped by the player (announced early, as the player reads
  // ahead): nothing of frame 2 comes, and frame 3 cannot get MODELS(2).
  buffer.skip(2, "skipped by the player (corrupt image)");
  std::vector<Message> messages;
  for (const Message& m : allInputs(5)) {
    if (m.frame != 2) messages.push_back(m);
  }
  EXPECT_THAT(feed(buffer, messages), ElementsAre("0:F0|W0|-", "1:F1|W1|M0", "3:F3|W3|-", "4:F4|W4|M3"));
  const std::vector<FrameGap> gaps = buffer.schedule().takeGaps();
  ASSERT_EQ(gaps.size(), 1u);
  EXPECT_EQ(gaps[0].first, 2);
  EXPECT_EQ(gaps[0].last, 2);
  EXPECT_EQ(gaps[0].reason, "skipped by the player (corrupt image)");
  EXPECT_EQ(buffer.schedule().pendingFrames(), 0);
}

TEST(FrameBuffer, NewestDeliverySkipsToTheNewestCompleteFrameAndCountsDrops) {
  FrameBufferParams params;
  params.delivery = Delivery::kNewest;
  FrameBuffer<std::string> buffer(std::array<FrameInput, 1>{{{"IMAGE", 0}}}, params);
  // The stage was busy while frames 0-4 arrived; frame 3 never came.
  for (int t : {0, 1, 2, 4}) {
    buffer.offer<0>(t, "I" + std::to_string(t), 0);
  }
  const auto f = buffer.take();
  ASSERT_TRUE(f);
  EXPECT_EQ(f->frame, 4);
  EXPECT_FALSE(buffer.take());
  EXPECT_EQ(buffer.schedule().dropped(), 4);
  const std::vector<FrameGap> gaps = buffer.schedule().takeGaps();
  ASSERT_EQ(gaps.size(), 2u);
  EXPECT_EQ(gaps[0].first, 0);
  EXPECT_EQ(gaps[0].last, 2);
  EXPECT_EQ(gaps[0].reason, "superseded by frame 4");
  EXPECT_EQ(gaps[1].first, 3);
  EXPECT_EQ(gaps[1].reason, "no input arrived");
  EXPECT_EQ(buffer.offer<0>(2, "late", 0), Offer::kStale);
  // Keeping up, nothing is dropped.
  buffer.offer<0>(5, "I5", 0);
  EXPECT_EQ(buffer.take()->frame, 5);
  EXPECT_EQ(buffer.schedule().dropped(), 4);
}

TEST(FrameBuffer, NewestDeliveryWithABacklogCatchesUpInOrderUntilTooFarBehind) {
  FrameBufferParams params;
  params.delivery = Delivery::kNewest;
  params.max_backlog = 2;
  FrameBuffer<std::string> buffer(std::array<FrameInput, 1>{{{"IMAGE", 0}}}, params);
  std::vector<int> taken;
  const auto takeAll = [&] {
    while (const auto f = buffer.take()) taken.push_back(f->frame);
  };
  // One slow frame: 0 is being processed while 1 and 2 arrive; both are within the backlog.
  buffer.offer<0>(0, "I0", 0);
  ASSERT_EQ(buffer.take()->frame, 0);
  buffer.offer<0>(1, "I1", 0);
  buffer.offer<0>(2, "I2", 0);
  ASSERT_EQ(buffer.take()->frame, 1);
  // Frame 3 came while 1 was processed: 2 and 3 wait, still within the backlog.
  buffer.offer<0>(3, "I3", 0);
  takeAll();
  EXPECT_THAT(taken, ElementsAre(2, 3));
  EXPECT_EQ(buffer.schedule().dropped(), 0);
  // Four complete frames wait: three behind the oldest, more than the backlog allows, so the newest goes next.
  for (int t : {4, 5, 6, 7}) buffer.offer<0>(t, "I" + std::to_string(t), 0);
  ASSERT_EQ(buffer.take()->frame, 7);
  EXPECT_EQ(buffer.schedule().dropped(), 3);
  const std::vector<FrameGap> gaps = buffer.schedule().takeGaps();
  ASSERT_EQ(gaps.size(), 1u);
  EXPECT_EQ(gaps[0].first, 4);
  EXPECT_EQ(gaps[0].last, 6);
  EXPECT_EQ(gaps[0].reason, "superseded by frame 7");
}

TEST(FrameBuffer, NewestDeliveryWithABacklogStillGivesUpAnIncompleteFrameBeforeTheOneTaken) {
  FrameBufferParams params;
  params.delivery = Delivery::kNewest;
  params.max_backlog = 1;
  TrackerBuffer buffer(kTrackerInputs, params);
  EXPECT_THAT(feed(buffer, {{0, 0}, {1, 0}}), ElementsAre("0:F0|W0|-"));
  // While frame 0 was processed: the features stage dropped frame 1 (no FEATURES(1) will come), 2 and 3 came.
  for (const Message& m : std::vector<Message>{{1, 1}, {2, 0}, {0, 2}, {1, 2}, {2, 1}, {0, 3}, {1, 3}, {2, 2}}) {
    offerMessage(buffer, m);
  }
  std::vector<std::string> handed;
  while (const auto f = buffer.take()) handed.push_back(describe(*f));
  EXPECT_THAT(handed, ElementsAre("2:F2|W2|M1", "3:F3|W3|M2"));
  EXPECT_EQ(buffer.schedule().dropped(), 1);
  const std::vector<FrameGap> gaps = buffer.schedule().takeGaps();
  ASSERT_EQ(gaps.size(), 1u);
  EXPECT_EQ(gaps[0].first, 1);
  EXPECT_EQ(gaps[0].reason, "missing FEATURES");
}

TEST(FrameBuffer, EndOfSequenceFlushesAndFinishes) {
  TrackerBuffer buffer(kTrackerInputs, {});
  // Frame 2's FLOW never comes; the sequence ends at frame 3.
  std::vector<Message> messages = allInputs(4);
  messages.erase(
      std::find_if(messages.begin(), messages.end(), [](const Message& m) { return m.slot == 1 && m.frame == 2; }));
  EXPECT_EQ(feed(buffer, messages).size(), 2u);
  buffer.endAt(3);
  EXPECT_FALSE(buffer.schedule().finished());
  EXPECT_EQ(offerMessage(buffer, {0, 4}), Offer::kAfterEnd);
  EXPECT_FALSE(buffer.take());
  buffer.schedule().flush();
  const auto f = buffer.take();
  ASSERT_TRUE(f);
  EXPECT_EQ(describe(*f), "3:F3|W3|M2");
  EXPECT_TRUE(buffer.schedule().finished());
  const std::vector<FrameGap> gaps = buffer.schedule().takeGaps();
  ASSERT_EQ(gaps.size(), 1u);
  EXPECT_EQ(gaps[0].first, 2);
  EXPECT_EQ(gaps[0].reason, "missing FLOW");
}

TEST(FrameBuffer, StartsAtTheConfiguredFirstFrame) {
  FrameBufferParams params;
  params.first_frame = 10;
  TrackerBuffer buffer(kTrackerInputs, params);
  EXPECT_EQ(offerMessage(buffer, {0, 9}), Offer::kStale);
  EXPECT_EQ(offerMessage(buffer, {2, 9}), Offer::kStale);
  EXPECT_THAT(feed(buffer, {{0, 10}, {1, 10}}), ElementsAre("10:F10|W10|-"));
}

TEST(FrameBuffer, ARestoredScheduleGoesOnAfterItsFrameWithItsSkipsAndCounters) {
  TrackerBuffer before(kTrackerInputs, {});
  feed(before, allInputs(3));
  before.skip(4, "corrupt");
  offerMessage(before, {0, 1});  // a stale duplicate, counted
  CheckpointWriter saved;
  before.schedule().saveState(saved);

  TrackerBuffer after(kTrackerInputs, {});
  CheckpointReader in(saved.payload(), "schedule");
  after.schedule().restoreState(in);
  in.finish();
  EXPECT_EQ(after.schedule().nextFrame(), 3);
  EXPECT_EQ(after.schedule().stale(), before.schedule().stale());
  // Re-sent inputs of the frames before are stale; frame 3 needs MODELS(2),
  // frame 4 is given up, frame 5 does not wait for MODELS(4).
  EXPECT_EQ(offerMessage(after, {0, 2}), Offer::kStale);
  EXPECT_THAT(feed(after, {{0, 3}, {1, 3}, {2, 2}, {0, 5}, {1, 5}}), ElementsAre("3:F3|W3|M2", "5:F5|W5|-"));
  EXPECT_EQ(after.schedule().dropped(), 1);

  // The schedule of a stage with other inputs is refused.
  FrameBuffer<std::string> single({{{"IMAGE", 0}}}, {});
  CheckpointReader again(saved.payload(), "schedule");
  EXPECT_THROW(single.schedule().restoreState(again), CheckpointError);
}

TEST(FrameSchedule, ARestartedStageAdoptsTheFirstFrameItGetsAndAgainAnEarlierOneWhenItAsks) {
  // One input at offset 0, as the flow stage's IMAGE.
  FrameSchedule schedule({{"IMAGE", 0}}, {});
  schedule.adoptFirstFrame();
  int frame = -1;
  // The player's newest image came first: it becomes the next frame.
  EXPECT_EQ(schedule.offer(0, 5, 0, &frame), Offer::kAccepted);
  ASSERT_EQ(schedule.take().value().frame, 5);
  // Once taken, an earlier image is stale...
  EXPECT_EQ(schedule.offer(0, 4, 0, &frame), Offer::kStale);
  // ...unless the stage adopts again (frame 5 only primed it): the re-sent
  // image 4, even after image 6 is held, and then 5 and 6 again.
  EXPECT_EQ(schedule.offer(0, 6, 0, &frame), Offer::kAccepted);
  schedule.adoptFirstFrame();
  EXPECT_EQ(schedule.offer(0, 4, 0, &frame), Offer::kAccepted);
  EXPECT_EQ(frame, 4);
  EXPECT_EQ(schedule.offer(0, 5, 0, &frame), Offer::kAccepted);
  std::vector<int> taken;
  while (auto h = schedule.take()) taken.push_back(h->frame);
  EXPECT_THAT(taken, ElementsAre(4, 5, 6));
  // An adoption no message took is ended by stopAdopting().
  schedule.adoptFirstFrame();
  schedule.stopAdopting();
  EXPECT_EQ(schedule.offer(0, 5, 0, &frame), Offer::kStale);
  EXPECT_EQ(schedule.nextFrame(), 7);
}

TEST(FrameBufferParams, ReadsConfigStrictly) {
  const auto p = FrameBufferParams::fromConfig(
      ConfigSection::loadString("inputs:\n  delivery: newest\n  max_pending: 8\n  max_backlog: 2\n").section("inputs"));
  EXPECT_EQ(p.delivery, Delivery::kNewest);
  EXPECT_EQ(p.max_pending, 8);
  EXPECT_EQ(p.max_backlog, 2);
  EXPECT_EQ(FrameBufferParams{}.max_backlog, 0);
  EXPECT_THROW(
      FrameBufferParams::fromConfig(ConfigSection::loadString("inputs:\n  max_backlog: -1\n").section("inputs")),
      ConfigError);
  EXPECT_THROW(FrameBufferParams::fromConfig(ConfigSection::loadString("inputs:\n  backlog: 1\n").section("inputs")),
               ConfigError);
  EXPECT_EQ(p.first_frame, 0);
  try {
    FrameBufferParams::fromConfig(
        ConfigSection::loadString("inputs:\n  delivery: fastest\n", "n.yaml").section("inputs"));
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("'fastest' is not one of: in_order, newest"));
  }
}

}  // namespace
}  // namespace odamot::transport
