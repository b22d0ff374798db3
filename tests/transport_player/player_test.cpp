// odamot-player as a real process, paced by a real ACK-ing node over udpm.
// This test process listens on the same bus and checks what went out.
#include <signal.h>

#include <chrono>
#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <lcm/lcm-cpp.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "odamot/image_t.hpp"
#include "odamot/process/child_process.hpp"
#include "odamot/transport.hpp"
#include "odamot_test/unique_bus.hpp"

namespace odamot::transport {
namespace {

using odamot::process::ChildProcess;
using std::chrono::milliseconds;
namespace fs = std::filesystem;

constexpr int kFrames = 8;

// A KITTI-layout sequence of kFrames small noise images: <dir>/image_02/0042/00000t.png.
fs::path writeKittiSequence(std::vector<cv::Mat>* frames) {
  const fs::path dir = fs::path(::testing::TempDir()) / ("player_" + std::to_string(::getpid())) / "image_02" / "0042";
  fs::create_directories(dir);
  for (int t = 0; t < kFrames; ++t) {
    cv::Mat image(48, 64, CV_8UC3);
    cv::randu(image, cv::Scalar::all(0), cv::Scalar::all(255));
    char name[16];
    std::snprintf(name, sizeof name, "%06d.png", t);
    cv::imwrite((dir / name).string(), image);
    frames->push_back(image);
  }
  return dir;
}

// The bus as seen from this process: every IMAGE, and the echo node's status.
class Listener {
 public:
  Listener() : node_("listener", params()) {
    node_.subscribe<image_t>(channels::kImage, [this](image_t m) { images_.push_back(std::move(m)); });
    node_.subscribe<module_status_t>(channels::kStatus, [this](const module_status_t& s) {
      if (s.module == "echo") {
        echo_ = s;
      }
      if (s.module == "player") player_.push_back(s);
    });
  }
  static TransportParams params() {
    TransportParams p;
    p.url = odamot::testing::uniqueTestUrl();
    p.channel_prefix = odamot::testing::uniqueChannelPrefix();
    p.handle_signals = false;
    return p;
  }
  // Spins while `process` runs; returns its exit code.
  std::optional<int> spinUntilExit(ChildProcess& process, milliseconds timeout) {
    const int64_t deadline = monotonicMicros() + timeout.count() * 1000;
    std::optional<int> code;
    while (!(code = process.waitExit(milliseconds(0))) && monotonicMicros() < deadline) {
      node_.spinOnce(10);
    }
    for (int i = 0; i < 10; ++i) {
      node_.spinOnce(10);
    }
    return code;
  }
  std::vector<std::string> nodeArgs() const {
    return {"--url", node_.url(), "--prefix", node_.params().channel_prefix};
  }
  const std::vector<image_t>& images() const { return images_; }
  const module_status_t& echo() const { return echo_; }
  // Every STATUS of the player, in arrival order.
  const std::vector<module_status_t>& player() const { return player_; }
  // Spins for `duration`, or until `done` holds.
  void spinFor(
      milliseconds duration, const std::function<bool()>& done = [] { return false; }) {
    const int64_t deadline = monotonicMicros() + duration.count() * 1000;
    while (!done() && monotonicMicros() < deadline) node_.spinOnce(10);
  }

 private:
  Node node_;
  std::vector<image_t> images_;
  module_status_t echo_{};
  std::vector<module_status_t> player_;
};

std::vector<std::string> concat(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

TEST(Player, LockstepReSendsAFrameWhoseAckWasLost) {
  std::vector<cv::Mat> frames;
  const fs::path sequence = writeKittiSequence(&frames);
  Listener bus;
  ChildProcess echo(concat({ODAMOT_ECHO_NODE_EXE, "--drop-ack", "3"}, bus.nodeArgs()));
  ChildProcess player(concat({ODAMOT_PLAYER_EXE, "--source", sequence.string(), "--mode", "lockstep", "--ack-from",
                              "echo", "--ack-timeout-ms", "300", "--wait-for", "echo", "--quiet"},
                             bus.nodeArgs()));
  EXPECT_EQ(bus.spinUntilExit(player, milliseconds(20000)), 0);
  EXPECT_EQ(echo.waitExit(milliseconds(3000)), 0) << "the echo node did not finish at the end of the sequence";

  // Every frame once, in order, except frame 3 which went out twice, byte-identical.
  std::vector<int> order;
  for (const image_t& m : bus.images()) {
    order.push_back(m.header.frame);
  }
  EXPECT_THAT(order, ::testing::ElementsAre(0, 1, 2, 3, 3, 4, 5, 6, 7));
  EXPECT_EQ(encodeMessage(bus.images()[3]), encodeMessage(bus.images()[4]));
  for (const image_t& m : bus.images()) {
    EXPECT_EQ(m.header.sequence, "0042");
    // The source's clock (KITTI: 10 Hz), never the wall clock.
    EXPECT_EQ(m.header.utime, m.header.frame * 100000);
    ASSERT_EQ(m.encoding, int8_t{image_t::ENCODING_PNG});
    const cv::Mat decoded = cv::imdecode(m.data, cv::IMREAD_COLOR);
    EXPECT_EQ(cv::norm(decoded, frames[m.header.frame], cv::NORM_INF), 0) << "PNG is lossless";
  }
  EXPECT_EQ(bus.echo().state, int8_t{module_status_t::STATE_FINISHED});
  EXPECT_EQ(bus.echo().frames_processed, kFrames);
}

TEST(Player, ANodeThatAsksForReSendsForeverCannotKeepItFromGivingUp) {
  std::vector<cv::Mat> frames;
  const fs::path sequence = writeKittiSequence(&frames);
  Listener bus;
  // A "restarted node" that beats as echo, never acknowledges and asks for a
  // re-send every 100 ms: each request restarted the ack wait, for ever.
  TransportParams params = Listener::params();
  const std::vector<std::string> args = bus.nodeArgs();
  params.url = args[1];
  params.channel_prefix = args[3];
  Node asker("echo", params);
  ChildProcess player(concat({ODAMOT_PLAYER_EXE, "--source", sequence.string(), "--mode", "lockstep", "--ack-from",
                              "echo", "--ack-timeout-ms", "200", "--max-resends", "2", "--wait-for", "echo", "--quiet"},
                             args));
  header_t from;
  from.sequence = "0042";
  from.frame = 0;
  from.utime = 0;
  std::optional<int> code;
  const int64_t deadline = monotonicMicros() + 30000000;
  while (!(code = player.waitExit(milliseconds(0))) && monotonicMicros() < deadline) {
    asker.publishStatus();
    asker.sendResend(from);
    asker.spinOnce(100);
  }
  EXPECT_EQ(code, 1) << "the player never gave up on frame 0";
}

TEST(Player, WindowAndRealtimeModesPlayEveryFrameInOrder) {
  std::vector<cv::Mat> frames;
  const fs::path sequence = writeKittiSequence(&frames);
  for (const std::vector<std::string>& mode : {std::vector<std::string>{"--mode", "window=3"},
                                               std::vector<std::string>{"--mode", "realtime", "--speed", "5"}}) {
    Listener bus;
    ChildProcess echo(concat({ODAMOT_ECHO_NODE_EXE}, bus.nodeArgs()));
    ChildProcess player(concat(concat({ODAMOT_PLAYER_EXE, "--source", sequence.string(), "--ack-from", "echo",
                                       "--wait-for", "echo", "--quiet", "--encoding", "raw"},
                                      mode),
                               bus.nodeArgs()));
    const int64_t start = monotonicMicros();
    EXPECT_EQ(bus.spinUntilExit(player, milliseconds(20000)), 0) << mode[1];
    EXPECT_EQ(echo.waitExit(milliseconds(3000)), 0);
    std::vector<int> order;
    for (const image_t& m : bus.images()) {
      order.push_back(m.header.frame);
      EXPECT_EQ(m.encoding, int8_t{image_t::ENCODING_BGR});
    }
    EXPECT_THAT(order, ::testing::ElementsAre(0, 1, 2, 3, 4, 5, 6, 7)) << mode[1];
    EXPECT_EQ(bus.echo().frames_processed, kFrames) << mode[1];
    if (mode[1] == "realtime") {
      // 8 frames at 10 Hz x 5: the last goes out 0.14 s after the first.
      EXPECT_GE(monotonicMicros() - start, 140000);
    }
  }
}

// A player behind its source's clock (every frame due at once: 1000 frames/s
// at 1000 x speed, played without end) publishes one frame per turn and spins
// between them: its STATUS goes on naming the frames it published (the
// launcher's status line and summary.txt showed frame -1 and 0 frames for a
// player that had fallen behind real rate), and it stops on SIGINT.
TEST(Player, BehindItsSourceClockItStillReportsStatusAndStops) {
  std::vector<cv::Mat> frames;
  const fs::path sequence = writeKittiSequence(&frames);
  Listener bus;
  ChildProcess echo(concat({ODAMOT_ECHO_NODE_EXE}, bus.nodeArgs()));
  ChildProcess player(concat({ODAMOT_PLAYER_EXE, "--source", sequence.string(), "--mode", "realtime", "--fps", "1000",
                              "--speed", "1000", "--loop", "0", "--wait-for", "echo", "--quiet"},
                             bus.nodeArgs()));
  auto lastFrame = [&] { return bus.player().empty() ? -1 : bus.player().back().header.frame; };
  bus.spinFor(milliseconds(15000), [&] { return lastFrame() >= 0; });
  ASSERT_GE(lastFrame(), 0) << "no STATUS of the player names a published frame";
  const module_status_t first = bus.player().back();
  EXPECT_EQ(first.state, int8_t{module_status_t::STATE_RUNNING});
  EXPECT_GT(first.frames_processed, 0);
  // The next heartbeat (1 s) names a later frame.
  bus.spinFor(milliseconds(5000), [&] { return lastFrame() > first.header.frame; });
  EXPECT_GT(lastFrame(), first.header.frame) << "the player's STATUS stopped at frame " << first.header.frame;
  EXPECT_GT(bus.player().back().frames_processed, first.frames_processed);
  player.signal(SIGINT);
  EXPECT_EQ(player.waitExit(milliseconds(5000)), 0) << "the player did not stop on SIGINT";
}

TEST(Player, ReplaysTheImagesOfAnLcmLog) {
  const fs::path log_path = fs::path(::testing::TempDir()) / ("player_" + std::to_string(::getpid()) + ".lcmlog");
  std::vector<std::vector<uint8_t>> recorded;
  {
    lcm::LogFile log(log_path.string(), "w");
    ASSERT_TRUE(log.good());
    // A recorded lockstep run: frame 1 was re-sent, and other channels are interleaved.
    for (int t : {0, 1, 1, 2}) {
      image_t m;
      m.header.sequence = "camera";
      m.header.frame = t;
      m.header.utime = 1000000 + t * 33333;
      m.width = 4;
      m.height = 2;
      m.encoding = image_t::ENCODING_GRAY;
      m.size = 8;
      m.data.assign(8, static_cast<uint8_t>(t));
      std::vector<uint8_t> bytes = encodeMessage(m);
      for (const char* channel : {"IMAGE", "OTHER"}) {
        lcm::LogEvent event{};
        event.timestamp = m.header.utime;
        event.channel = channel;
        event.datalen = static_cast<int32_t>(bytes.size());
        event.data = bytes.data();
        log.writeEvent(&event);
      }
      if (recorded.empty() || recorded.size() < static_cast<std::size_t>(t + 1)) {
        recorded.push_back(bytes);
      }
    }
  }
  Listener bus;
  ChildProcess echo(concat({ODAMOT_ECHO_NODE_EXE}, bus.nodeArgs()));
  ChildProcess player(
      concat({ODAMOT_PLAYER_EXE, "--source", log_path.string(), "--ack-from", "echo", "--wait-for", "echo", "--quiet"},
             bus.nodeArgs()));
  EXPECT_EQ(bus.spinUntilExit(player, milliseconds(20000)), 0);
  EXPECT_EQ(echo.waitExit(milliseconds(3000)), 0);
  ASSERT_EQ(bus.images().size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(encodeMessage(bus.images()[i]), recorded[i]) << "frame " << i << " is replayed as recorded";
  }
}

TEST(Player, BadSourceIsAClearError) {
  // 30 s: under load average 15 the player took 7 s (0.3 s of CPU) to start and exit.
  ChildProcess player({ODAMOT_PLAYER_EXE, "--source", "/nonexistent/image_02/0001", "--quiet"});
  EXPECT_EQ(player.waitExit(milliseconds(30000)), 1);
  ChildProcess bad_mode({ODAMOT_PLAYER_EXE, "--source", "x", "--mode", "fast"});
  EXPECT_EQ(bad_mode.waitExit(milliseconds(30000)), 2);
}

}  // namespace
}  // namespace odamot::transport
