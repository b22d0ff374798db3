// The real process set (odamot-launch: features, flow, tracker, learner,
// player, lcm-logger) over real udpm: lockstep replay is deterministic, equals
// odamot-run byte for byte, replays through LCM's own lcm-logplayer, and at
// real rate reports drops and per-stage latency.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "odamot/model_set_t.hpp"
#include "odamot/nodes/stage_timing.hpp"
#include "odamot/nodes/track_log.hpp"
#include "odamot/track_list_t.hpp"
#include "odamot_test/pipeline_runs.hpp"
#include "odamot_test/shared_data.hpp"

namespace odamot::testing {
namespace {

using process::ChildProcess;

using std::chrono::seconds;

const char* const kInria = "/usr/share/doc/opencv-doc/examples/dpm/data/inriaperson.xml";

std::map<int, uint64_t> trackDigests(const LaunchRun& run) {
  return digestsPerFrame<track_list_t>(run.log(), run.prefix + "TRACKS");
}
std::map<int, uint64_t> modelDigests(const LaunchRun& run) {
  return digestsPerFrame<model_set_t>(run.log(), run.prefix + "MODELS");
}

// What these tests compare, every frame: TRACKS and MODELS (the launch
// profiles record only MODEL_SNAPSHOTS of the models by default).
const std::vector<std::string> kRecordTracksAndModels{"--log-channels", "TRACKS,MODELS,STATUS"};

// config/launch/lockstep.yaml; `pacing` is the player's mode (lockstep or
// window=K); `extra` options replace kRecordTracksAndModels.
LaunchRun lockstep(const std::string& name, const std::string& profile, const std::string& source, int frames,
                   const std::vector<std::string>& extra = kRecordTracksAndModels,
                   const std::string& pacing = "lockstep") {
  LaunchRun run = launch(
      "lockstep", name,
      {{"config", profile}, {"source", source}, {"max_frames", std::to_string(frames)}, {"pacing", pacing}}, extra);
  EXPECT_EQ(run.exit_code, 0) << run.summary();
  return run;
}

// odamot-run on the same input: its KITTI result file.
std::string singleProcessResults(const std::string& name, const std::string& profile, const std::string& source,
                                 int frames) {
  const fs::path out = scratchDir() / name;
  ChildProcess run({binPath("odamot-run"), "--config", profile, "--source", source, "--out", out.string(),
                    "--max-frames", std::to_string(frames)});
  EXPECT_EQ(run.waitExit(std::chrono::minutes(5)), 0);
  const fs::path file = out / (fs::path(source).stem().string() + ".txt");
  EXPECT_TRUE(fs::exists(file)) << file;
  return readFile(file);
}

// The KITTI result file of a recorded lockstep run, by odamot-log-results.
std::string multiProcessResults(const LaunchRun& run, const std::string& category) {
  const fs::path out = run.run_dir / "results";
  ChildProcess tool({binPath("odamot-log-results"), "--log", run.log(), "--prefix", run.prefix, "--out", out.string(),
                     "--class", category});
  EXPECT_EQ(tool.waitExit(seconds(30)), 0);
  const auto recorded = nodes::readRecordedTracks(run.log(), run.prefix + "TRACKS");
  return readFile(out / (recorded.sequence + ".txt"));
}

void expectDeterministic(const LaunchRun& a, const LaunchRun& b, int frames) {
  const auto tracks_a = trackDigests(a), tracks_b = trackDigests(b);
  const auto models_a = modelDigests(a), models_b = modelDigests(b);
  EXPECT_EQ(static_cast<int>(tracks_a.size()), frames);
  EXPECT_EQ(static_cast<int>(models_a.size()), frames);
  EXPECT_EQ(tracks_a, tracks_b);
  EXPECT_EQ(models_a, models_b);
}

TEST(Replay, SyntheticLockstepAndWindowedRunsGiveIdenticalTracksAndModels) {
  const SyntheticInputs& in = syntheticInputs();
  const LaunchRun a = lockstep("det_a", in.profile, in.sequence_dir, 10);
  // Three frames in flight: features and flow work ahead, the outputs must not change.
  const LaunchRun b = lockstep("det_b", in.profile, in.sequence_dir, 10, kRecordTracksAndModels, "window=3");
  expectDeterministic(a, b, 10);
  // The run really tracked: the detector fired and the models moved.
  const auto recorded = nodes::readRecordedTracks(a.log(), a.prefix + "TRACKS");
  EXPECT_FALSE(nodes::kittiResultRows(recorded.frames, "Car").empty());
  const auto models = modelDigests(a);
  EXPECT_NE(models.begin()->second, models.rbegin()->second);
}

TEST(Replay, SyntheticLockstepEqualsSingleProcessByteForByte) {
  const SyntheticInputs& in = syntheticInputs();
  const LaunchRun run = lockstep("eq", in.profile, in.sequence_dir, 10);
  const std::string multi = multiProcessResults(run, "car");
  const std::string single = singleProcessResults("eq_single", in.profile, in.sequence_dir, 10);
  EXPECT_FALSE(single.empty()) << "odamot-run tracked nothing; the comparison would be vacuous";
  EXPECT_EQ(multi, single);
}

// The INRIA person profile (config/pedestrian-inria.yaml's stages) with the
// Platt calibration fitted on KITTI 0017 and detection threshold 0.3 of
// docs/results.md ("oracle" row): the detector fires from frame 25 on, so the
// first 32 frames compare real tracks, not empty files.
std::string kittiFiringProfile() {
  const std::string path = (scratchDir() / "kitti_inria.yaml").string();
  std::ofstream(path) << "runtime:\n  opencv_threads: 1\n"
                      << "detector:\n  model: " << kInria << "\n  category: pedestrian\n"
                      << "  calibration: [1.7837, 5.5544, 4.1694, 19.3443]\n"
                      << "features:\n  fhog:\n    levels_per_octave: 5\n    upsampled_octave: false\n"
                      << "  proposals:\n    method: dense_windows\n"
                      << "flow:\n  method: dis\n  dis_preset: fast\n"
                      << "tracker:\n  odamot:\n    detection_threshold: 0.3\n";
  return path;
}

TEST(Replay, KittiLockstepIsDeterministicAndEqualsSingleProcess) {
  ODAMOT_REQUIRE_SHARED("data/kitti_tracking/training/image_02/0017");
  const std::string source = (sharedDir() / "data/kitti_tracking/training/image_02/0017").string();
  ASSERT_TRUE(fs::exists(kInria));
  const std::string profile = kittiFiringProfile();
  constexpr int kFrames = 32;
  const LaunchRun a = lockstep("kitti_a", profile, source, kFrames);
  const LaunchRun b = lockstep("kitti_b", profile, source, kFrames);
  expectDeterministic(a, b, kFrames);
  const std::string single = singleProcessResults("kitti_single", profile, source, kFrames);
  EXPECT_FALSE(single.empty()) << "odamot-run tracked nothing in " << kFrames << " frames of 0017";
  EXPECT_EQ(multiProcessResults(a, "pedestrian"), single);
}

// The CNN profile as shipped (config/pedestrian-coco.yaml: the Yolo-Fastest
// of config/models, head proposals, DIS) on opencv-doc's pedestrian video:
// FEATURES carry the int16 cnn map and every proposal's component, MODELS the
// template levels; the tracker and the learner pool from the decoded map what
// odamot-run (its stages overlapped, the profile's pipeline_threads 2) pools in
// memory, in lockstep and with three frames in flight.
TEST(Replay, CnnProfileLockstepEqualsSingleProcessByteForByte) {
  const std::string video = "/usr/share/doc/opencv-doc/examples/data/vtest.avi";
  ASSERT_TRUE(fs::exists(video)) << video << " (Debian package opencv-doc)";
  const std::string profile = std::string(ODAMOT_SOURCE_DIR) + "/config/pedestrian-coco.yaml";
  constexpr int kFrames = 6;
  const LaunchRun run = lockstep("cnn", profile, video, kFrames);
  const auto models = modelDigests(run);
  EXPECT_EQ(static_cast<int>(models.size()), kFrames);
  EXPECT_NE(models.begin()->second, models.rbegin()->second) << "the learner never changed the models";
  const std::string single = singleProcessResults("cnn_single", profile, video, kFrames);
  EXPECT_FALSE(single.empty()) << "odamot-run tracked nobody in " << kFrames << " frames of vtest.avi";
  EXPECT_EQ(multiProcessResults(run, "pedestrian"), single);
  // Paced as ./odamot bench-set paces it: three frames in flight, the same models and tracks.
  const LaunchRun windowed = lockstep("cnn_window", profile, video, kFrames, kRecordTracksAndModels, "window=3");
  EXPECT_EQ(modelDigests(windowed), models);
  EXPECT_EQ(multiProcessResults(windowed, "pedestrian"), single);
}

TEST(Replay, LcmLogplayerReplaysARecordedRunIntoTheNodes) {
  const SyntheticInputs& in = syntheticInputs();
  const LaunchRun recorded =
      lockstep("rec", in.profile, in.sequence_dir, 10, {"--log-channels", "IMAGE,CONTROL,TRACKS,MODELS,STATUS"});
  // The four nodes on the recorded run's prefix, fed by lcm-logplayer with the
  // log's IMAGE and CONTROL (the player's end of sequence): no odamot-player.
  const fs::path launch_file = scratchDir() / "logplayer.yaml";
  std::ofstream(launch_file) << "variables:\n  names: [config, log]\n  config: ''\n  log: ''\n"
                             << "start_order: [features, flow, tracker, learner, logplayer]\nprocesses:\n";
  for (const char* node : {"features", "flow", "tracker", "learner"}) {
    std::ofstream(launch_file, std::ios::app)
        << "  " << node << ":\n    command: [odamot-" << node
        << ", --config, '${config}', --lcm-url, '${url}', --prefix, '${prefix}']\n    heartbeat: " << node << "\n";
  }
  std::ofstream(launch_file, std::ios::app)
      << "  logplayer:\n    command: [" << venvTool("lcm-logplayer") << ", -l, '${url}', -e, '" << recorded.prefix
      << "(IMAGE|CONTROL)', '${log}']\n";
  // The same prefix: lcm-logplayer cannot rename channels. The second run's
  // logger records into its own folder.
  LaunchRun replay = launch(launch_file.string(), "replay", {{"config", in.profile}, {"log", recorded.log()}},
                            {"--prefix", recorded.prefix, "--log-channels", "TRACKS,MODELS,STATUS"});
  replay.prefix = recorded.prefix;
  ASSERT_EQ(replay.exit_code, 0) << replay.summary();
  EXPECT_EQ(trackDigests(replay), trackDigests(recorded));
  EXPECT_EQ(modelDigests(replay), modelDigests(recorded));
}

// Events per channel (full names) of a log.
std::map<std::string, int> channelCounts(const std::string& log) {
  std::map<std::string, int> counts;
  lcm::LogFile file(log, "r");
  while (const lcm::LogEvent* e = file.readNextEvent()) ++counts[e->channel];
  return counts;
}

TEST(Recording, ModelSnapshotsAreTheModelsOfEveryNthFrame) {
  const SyntheticInputs& in = syntheticInputs();
  const LaunchRun run =
      launch("lockstep", "snap",
             {{"config", in.profile}, {"source", in.sequence_dir}, {"max_frames", "10"}, {"model_snapshot_every", "3"}},
             {"--log-channels", "TRACKS,MODELS,MODEL_SNAPSHOTS,STATUS"});
  ASSERT_EQ(run.exit_code, 0) << run.summary();
  const auto models = modelDigests(run);
  const auto snapshots = digestsPerFrame<model_set_t>(run.log(), run.prefix + "MODEL_SNAPSHOTS");
  ASSERT_EQ(models.size(), 10u);
  std::map<int, uint64_t> expected;
  for (int frame : {0, 3, 6, 9}) expected[frame] = models.at(frame);
  EXPECT_EQ(snapshots, expected);
}

TEST(Recording, ByDefaultTheLogHoldsTracksStatusAndSnapshotsButNoModels) {
  const SyntheticInputs& in = syntheticInputs();
  const LaunchRun run =
      launch("lockstep", "default_rec", {{"config", in.profile}, {"source", in.sequence_dir}, {"max_frames", "10"}});
  ASSERT_EQ(run.exit_code, 0) << run.summary();
  const auto counts = channelCounts(run.log());
  EXPECT_EQ(counts.count(run.prefix + "MODELS"), 0u);
  EXPECT_EQ(counts.count(run.prefix + "IMAGE"), 0u);
  EXPECT_EQ(trackDigests(run).size(), 10u);
  // One snapshot in 10 frames at the default of every 100: frame 0.
  EXPECT_EQ(digestsPerFrame<model_set_t>(run.log(), run.prefix + "MODEL_SNAPSHOTS").size(), 1u);
  // The player's per-frame statuses time the images: image-to-tracks for every frame.
  const nodes::RunTiming timing = nodes::measureRunTiming(run.log(), run.prefix);
  const auto stage = std::find_if(timing.stages.begin(), timing.stages.end(),
                                  [](const nodes::StageLatency& s) { return s.stage == "image-to-tracks"; });
  ASSERT_NE(stage, timing.stages.end());
  EXPECT_EQ(stage->frames, 10);
  EXPECT_GT(stage->p50_ms, 0);
  EXPECT_LE(stage->p50_ms, stage->p95_ms);
  EXPECT_LE(stage->p95_ms, stage->max_ms);
}

TEST(RealRate, FastProfileAt10HzReportsDropsAndLatencyAndEqualsLockstepWhenItKeepsUp) {
  const SyntheticInputs& in = syntheticInputs();
  const LaunchRun realtime =
      launch("realtime", "rt", {{"config", in.profile}, {"source", in.sequence_dir}, {"max_frames", "10"}},
             {"--log-channels", "IMAGE,FEATURES,FLOW,TRACKS,SAMPLES,MODELS,STATUS"});
  ASSERT_EQ(realtime.exit_code, 0) << realtime.summary();
  const nodes::RunTiming timing = nodes::measureRunTiming(realtime.log(), realtime.prefix);
  std::cout << nodes::formatRunTiming(timing);
  long long dropped = 0;
  for (const char* module : {"features", "flow", "tracker", "learner"}) {
    ASSERT_EQ(timing.modules.count(module), 1u) << module << " sent no STATUS";
    const nodes::ModuleCounts& c = timing.modules.at(module);
    EXPECT_EQ(c.errors, 0) << module << ": " << c.last_error;
    // Every frame is either processed or counted as dropped.
    if (std::string(module) == "features" || std::string(module) == "flow") {
      EXPECT_EQ(c.frames_processed + c.frames_dropped, 10) << module;
    }
    dropped += c.frames_dropped;
    ::testing::Test::RecordProperty(std::string(module) + "_dropped", std::to_string(c.frames_dropped));
  }
  for (const nodes::StageLatency& s : timing.stages) {
    ::testing::Test::RecordProperty(s.stage + "_mean_ms", std::to_string(s.mean_ms));
    ::testing::Test::RecordProperty(s.stage + "_max_ms", std::to_string(s.max_ms));
  }
  if (dropped == 0) {
    const LaunchRun lock = lockstep("rt_lockstep", in.profile, in.sequence_dir, 10);
    EXPECT_EQ(trackDigests(realtime), trackDigests(lock));
    EXPECT_EQ(modelDigests(realtime), modelDigests(lock));
  } else {
    std::cout << "real rate dropped " << dropped << " frames: not compared with lockstep\n";
  }
}

}  // namespace
}  // namespace odamot::testing
