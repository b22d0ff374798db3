// The process set on two hosts: network namespaces "camera" (player,
// features) and "tracking" (flow, tracker, learner, lcm-logger) joined by a
// veth pair on a /24 of the benchmarking range 198.18.0.0/15, with a
// multicast route on each side, talking over udpm with ttl=1. Every packet
// between the two sets crosses the veth link; nothing leaves the namespaces.
// The lockstep result must equal a single-host run's byte for byte.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>

#include "odamot/model_set_t.hpp"
#include "odamot/nodes/track_log.hpp"
#include "odamot/track_list_t.hpp"
#include "odamot_test/pipeline_runs.hpp"

namespace odamot::testing {
namespace {

using std::chrono::seconds;

// Runs a command to its end; its exit code.
int run(const std::vector<std::string>& argv, std::chrono::seconds timeout = seconds(30)) {
  process::ChildProcess p(argv);
  return p.waitExit(timeout).value_or(-1);
}

std::string ipTool() { return fs::exists("/usr/sbin/ip") ? "/usr/sbin/ip" : "/sbin/ip"; }

// Two namespaces and their link; removed (with the link) on destruction.
class TwoHosts {
 public:
  TwoHosts() {
    const std::string id = std::to_string(::getpid() % 100000);
    camera_ = "odamot-cam-" + id;
    tracking_ = "odamot-trk-" + id;
    const std::string veth_camera = "odc" + id, veth_tracking = "odt" + id;
    const std::vector<std::vector<std::string>> steps = {
        {"netns", "add", camera_},
        {"netns", "add", tracking_},
        {"link", "add", veth_camera, "type", "veth", "peer", "name", veth_tracking},
        {"link", "set", veth_camera, "netns", camera_},
        {"link", "set", veth_tracking, "netns", tracking_},
        {"-n", camera_, "addr", "add", "198.18.0.1/24", "dev", veth_camera},
        {"-n", tracking_, "addr", "add", "198.18.0.2/24", "dev", veth_tracking},
        {"-n", camera_, "link", "set", "lo", "up"},
        {"-n", tracking_, "link", "set", "lo", "up"},
        {"-n", camera_, "link", "set", veth_camera, "up"},
        {"-n", tracking_, "link", "set", veth_tracking, "up"},
        // udpm sends to the group through the interface of the multicast route.
        {"-n", camera_, "route", "add", "224.0.0.0/4", "dev", veth_camera},
        {"-n", tracking_, "route", "add", "224.0.0.0/4", "dev", veth_tracking},
    };
    for (const auto& step : steps) {
      std::vector<std::string> argv{ipTool()};
      argv.insert(argv.end(), step.begin(), step.end());
      std::string line;
      for (const std::string& a : argv) line += a + " ";
      if (run(argv) != 0) {
        error_ = "failed: " + line;
        return;
      }
    }
    veth_camera_ = veth_camera;
  }
  ~TwoHosts() {
    for (const std::string& ns : {camera_, tracking_}) run({ipTool(), "netns", "delete", ns});
  }
  const std::string& error() const { return error_; }
  // `argv` run inside a namespace.
  std::vector<std::string> in(const std::string& ns, std::vector<std::string> argv) const {
    argv.insert(argv.begin(), {ipTool(), "netns", "exec", ns});
    return argv;
  }
  const std::string& camera() const { return camera_; }
  const std::string& tracking() const { return tracking_; }
  // Bytes the camera host sent over the link.
  long long cameraTxBytes() const {
    process::ChildProcess p({"/bin/sh", "-c",
                             ipTool() + " netns exec " + camera_ + " cat /sys/class/net/" + veth_camera_ +
                                 "/statistics/tx_bytes > " + (scratchDir() / "tx_bytes").string()});
    p.waitExit(seconds(10));
    std::ifstream file(scratchDir() / "tx_bytes");
    long long bytes = -1;
    file >> bytes;
    return bytes;
  }

 private:
  std::string camera_, tracking_, veth_camera_, error_;
};

std::string resultsOf(const fs::path& run_dir, const std::string& prefix) {
  const fs::path out = run_dir / "results";
  const std::string log = (run_dir / "outputs.lcmlog").string();
  process::ChildProcess tool(
      {binPath("odamot-log-results"), "--log", log, "--prefix", prefix, "--out", out.string(), "--class", "car"});
  EXPECT_EQ(tool.waitExit(seconds(60)), 0);
  const auto recorded = nodes::readRecordedTracks(log, prefix + "TRACKS");
  EXPECT_EQ(static_cast<int>(recorded.frames.size()), 10);
  return readFile(out / (recorded.sequence + ".txt"));
}

TEST(MultiHost, TwoNamespacesOverTtl1GiveTheSingleHostResultByteForByte) {
  if (::geteuid() != 0) GTEST_SKIP() << "needs root to create network namespaces (CI runs as root)";
  const TwoHosts hosts;
  if (!hosts.error().empty()) GTEST_SKIP() << "cannot build the two network namespaces: " << hosts.error();

  const SyntheticInputs& in = syntheticInputs();
  constexpr int kFrames = 10;
  const std::string prefix = uniqueChannelPrefix() + "mh_";
  const std::string url = "udpm://239.255.76.67:" + std::to_string(uniqueTestPort()) + "?ttl=1&recv_buf_size=8388608";
  auto launcher = [&](const std::string& profile, const std::string& ns, const std::string& run_id,
                      std::vector<std::string> variables, const std::vector<std::string>& extra = {}) {
    std::vector<std::string> argv{binPath("odamot-launch"),
                                  profile,
                                  "--logs",
                                  scratchDir().string(),
                                  "--run-id",
                                  run_id,
                                  "--url",
                                  url,
                                  "--prefix",
                                  prefix,
                                  "--no-status"};
    variables.push_back("config=" + in.profile);
    for (const std::string& v : variables) {
      argv.push_back("--set");
      argv.push_back(v);
    }
    argv.insert(argv.end(), extra.begin(), extra.end());
    return hosts.in(ns, argv);
  };
  const long long tx_before = hosts.cameraTxBytes();
  // MODELS of every frame are compared, so both runs record them.
  const std::vector<std::string> record_models{"--log-channels", "TRACKS,MODELS,STATUS"};
  process::ChildProcess tracking(launcher("host-tracking", hosts.tracking(), "tracking", {}, record_models));
  process::ChildProcess camera(launcher("host-camera", hosts.camera(), "camera",
                                        {"source=" + in.sequence_dir, "max_frames=" + std::to_string(kFrames)}));
  const std::optional<int> camera_code = camera.waitExit(seconds(180));
  const std::optional<int> tracking_code = tracking.waitExit(seconds(60));
  const fs::path tracking_dir = scratchDir() / "tracking";
  ASSERT_EQ(camera_code, 0) << readFile(scratchDir() / "camera" / "summary.txt");
  ASSERT_EQ(tracking_code, 0) << readFile(tracking_dir / "summary.txt");
  // Every image crossed the link: at least one IMAGE (PNG, 480 x 160) a frame.
  const long long sent = hosts.cameraTxBytes() - tx_before;
  EXPECT_GT(sent, kFrames * 20000) << "the camera host sent " << sent << " bytes over the veth link";
  ::testing::Test::RecordProperty("camera_tx_bytes", std::to_string(sent));

  const LaunchRun single = launch(
      "lockstep", "single",
      {{"config", in.profile}, {"source", in.sequence_dir}, {"max_frames", std::to_string(kFrames)}}, record_models);
  ASSERT_EQ(single.exit_code, 0) << single.summary();
  const std::string two_hosts = resultsOf(tracking_dir, prefix);
  EXPECT_FALSE(two_hosts.empty()) << "nothing tracked: the comparison would be vacuous";
  EXPECT_EQ(two_hosts, resultsOf(single.run_dir, single.prefix));
  EXPECT_EQ(digestsPerFrame<model_set_t>((tracking_dir / "outputs.lcmlog").string(), prefix + "MODELS"),
            digestsPerFrame<model_set_t>(single.log(), single.prefix + "MODELS"));
}

}  // namespace
}  // namespace odamot::testing
