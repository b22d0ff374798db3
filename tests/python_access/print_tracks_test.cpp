// scripts/examples/print_tracks.py against a live process set: odamot-launch
// runs the real nodes in lockstep on a synthetic sequence over real udpm while
// the script, started first with the same URL and prefix, prints every
// track_list_t it receives; what it printed must be what lcm-logger recorded.

#include <chrono>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "odamot/nodes/track_log.hpp"
#include "odamot/process/child_process.hpp"
#include "odamot_test/pipeline_runs.hpp"

namespace odamot::testing {
namespace {

struct PrintedTrack {
  int id = 0;
  double x = 0, y = 0, w = 0, h = 0, score = 0;
};

// "<sequence> frame <f>: <n> tracks" then "  id <id> box <x> <y> <w> <h> score <s>".
std::map<int, std::vector<PrintedTrack>> parsePrinted(const std::vector<std::string>& lines, int& headers) {
  std::map<int, std::vector<PrintedTrack>> frames;
  int frame = -1;
  for (const std::string& line : lines) {
    std::istringstream in(line);
    std::string word;
    in >> word;
    if (word == "id") {
      PrintedTrack t;
      std::string box, score;
      in >> t.id >> box >> t.x >> t.y >> t.w >> t.h >> score >> t.score;
      EXPECT_TRUE(in && box == "box" && score == "score") << "malformed line: " << line;
      EXPECT_GE(frame, 0) << "a track before any frame line: " << line;
      frames[frame].push_back(t);
    } else {
      std::string frame_word;
      in >> frame_word >> frame;
      EXPECT_TRUE(in && frame_word == "frame") << "malformed line: " << line;
      frames[frame].clear();  // a re-published frame is printed again, identical
      ++headers;
    }
  }
  return frames;
}

TEST(PythonAccess, PrintTracksPrintsWhatTheTrackerPublished) {
  const SyntheticInputs& inputs = syntheticInputs();
  const std::string prefix = uniqueChannelPrefix() + "py_";
  process::SpawnOptions options;
  options.capture_output = true;
  options.env = {"PYTHONPATH=" + (fs::path(ODAMOT_BINARY_DIR) / "lcmtypes" / "python").string()};
  process::ChildProcess printer(
      {venvTool("python"), (fs::path(ODAMOT_SOURCE_DIR) / "scripts" / "examples" / "print_tracks.py").string(), "--url",
       uniqueTestUrl(), "--prefix", prefix, "--frames", "10", "--timeout", "120"},
      options);
  std::vector<std::string> out, err;
  auto collect = [&] {
    printer.output()->drain([&](const std::string& l) { out.push_back(l); });
    printer.errors()->drain([&](const std::string& l) { err.push_back(l); });
  };
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (err.empty() && printer.running() && std::chrono::steady_clock::now() < deadline) {
    collect();
    printer.poll();
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ASSERT_FALSE(err.empty()) << "print_tracks.py did not start listening";
  ASSERT_NE(err[0].find("listening on " + prefix + "TRACKS"), std::string::npos) << err[0];

  // launch() gives each run the prefix <test prefix><run name>_.
  const std::string run_name = "py";
  ASSERT_EQ(prefix, uniqueChannelPrefix() + run_name + "_");
  const LaunchRun run = launch("lockstep", run_name, {{"source", inputs.sequence_dir}, {"config", inputs.profile}});
  ASSERT_EQ(run.exit_code, 0) << run.summary();

  while (printer.running()) {
    collect();
    printer.waitExit(std::chrono::milliseconds(50));
  }
  while (printer.output()->open() || printer.errors()->open()) collect();
  std::string stderr_text;
  for (const auto& l : err) stderr_text += l + "\n";
  ASSERT_TRUE(printer.status()->succeeded()) << printer.status()->describe() << "\n" << stderr_text;

  int headers = 0;
  const auto printed = parsePrinted(out, headers);
  const nodes::TrackLog log = nodes::readTrackLog(run.log(), prefix + "TRACKS");
  ASSERT_EQ(log.sequences.size(), 1u);
  const auto& recorded = log.sequences.begin()->second;
  ASSERT_EQ(recorded.size(), 10u);
  EXPECT_GE(headers, 10);
  std::size_t boxes = 0;
  for (const auto& [frame, list] : recorded) {
    const auto it = printed.find(frame);
    ASSERT_NE(it, printed.end()) << "frame " << frame << " was not printed";
    std::vector<const track_t*> tracked;
    for (const track_t& t : list.message.tracks) {
      if (t.state == track_t::STATE_TRACKED) tracked.push_back(&t);
    }
    ASSERT_EQ(it->second.size(), tracked.size()) << "frame " << frame;
    for (std::size_t k = 0; k < tracked.size(); ++k) {
      const PrintedTrack& p = it->second[k];
      EXPECT_EQ(p.id, tracked[k]->id);
      EXPECT_NEAR(p.x, tracked[k]->box[0], 0.006);
      EXPECT_NEAR(p.y, tracked[k]->box[1], 0.006);
      EXPECT_NEAR(p.w, tracked[k]->box[2], 0.006);
      EXPECT_NEAR(p.h, tracked[k]->box[3], 0.006);
      EXPECT_NEAR(p.score, tracked[k]->score, 6e-5);
    }
    boxes += tracked.size();
  }
  EXPECT_GT(boxes, 0u) << "the tracker output no box: the test checks nothing";
  std::cout << "print_tracks.py printed " << headers << " track lists, " << boxes << " boxes over " << recorded.size()
            << " frames, as recorded\n";
}

}  // namespace
}  // namespace odamot::testing
