#pragma once

// What the multi-process tests share: a small synthetic sequence with a
// detector that fires on it, a profile using them, odamot-launch runs of the
// real process set over real udpm, and per-frame digests of recorded logs.

#include <dirent.h>
#include <sys/types.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <lcm/lcm-cpp.hpp>
#include <opencv2/imgcodecs.hpp>

#include "odamot/detector/model_file.hpp"
#include "odamot/features/fhog.hpp"
#include "odamot/io/kitti_labels.hpp"
#include "odamot/io/synthetic.hpp"
#include "odamot/process/child_process.hpp"
#include "odamot/transport/message_codec.hpp"
#include "odamot_test/unique_bus.hpp"

namespace odamot::testing {

namespace fs = std::filesystem;

// This test process's scratch folder.
inline fs::path scratchDir() {
  const fs::path dir = fs::path(::testing::TempDir()) / ("odamot_nodes_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir;
}

struct SyntheticInputs {
  std::string sequence_dir;  // .../image_02/0000
  std::string profile;       // a fast profile whose detector fires on the sequence
};

// A 480 x 160, 10-frame synthetic KITTI sequence and a one-component car
// detector: the fhog template of the first fully visible car of frame 0 (the
// point is the plumbing, not accuracy), in a fast profile.
inline const SyntheticInputs& syntheticInputs() {
  static const SyntheticInputs inputs = [] {
    io::SyntheticSceneParams p;
    p.width = 480;
    p.height = 160;
    p.frames = 10;
    p.seed = 3;
    const fs::path dir = scratchDir();
    const io::SyntheticSequenceOutput seq = io::generateSyntheticSequence(p, (dir / "synth").string());
    const features::FhogExtractor fhog;
    const features::FeatureMap map = fhog.computeMap(cv::imread(seq.image_dir + "/000000.png"));
    const auto labels = io::readKittiFile(seq.label_file);
    const auto car = std::find_if(labels.begin(), labels.end(), [](const io::KittiObject& o) {
      return o.frame == 0 && o.truncated == 0 && o.box.h > 30;
    });
    if (car == labels.end()) throw std::runtime_error("no fully visible car in frame 0 of " + seq.label_file);
    detector::LinearModel m;
    m.feature_kind = "fhog";
    m.geometry = {4, 10};
    const Eigen::VectorXd x = fhog.pool(map, {car->box}, m.geometry).row(0).transpose().cast<double>();
    m.weights = x.array() - x.mean();
    m.bias = -0.5 * m.weights.dot(x);
    detector::CategoryModel model;
    model.category = "car";
    model.feature_kind = "fhog";
    model.source = "tests/replay template of a synthetic car";
    model.components = {m};
    const std::string model_file = (dir / "template_car.yaml").string();
    detector::saveModelFile(model_file, model);
    const std::string profile = (dir / "synthetic_fast.yaml").string();
    std::ofstream(profile) << "runtime:\n  opencv_threads: 1\n"
                           << "detector:\n  model: " << model_file << "\n  category: car\n"
                           << "features:\n  fhog:\n    levels_per_octave: 3\n"
                           << "  proposals:\n    method: dense_windows\n    dense_windows:\n      top_k: 100\n"
                           << "flow:\n  method: dis\n  dis_preset: ultrafast\n";
    return SyntheticInputs{seq.image_dir, profile};
  }();
  return inputs;
}

inline std::string binPath(const std::string& exe) { return (fs::path(ODAMOT_BIN_DIR) / exe).string(); }
inline std::string venvTool(const std::string& tool) {
  return (fs::path(ODAMOT_SOURCE_DIR) / ".venv" / "bin" / tool).string();
}

// One run of odamot-launch: its folder holds outputs.lcmlog, <name>.log, summary.txt.
struct LaunchRun {
  std::optional<int> exit_code;
  fs::path run_dir;
  std::string prefix;
  std::string summary() const {
    std::ifstream in(run_dir / "summary.txt");
    return std::string(std::istreambuf_iterator<char>(in), {});
  }
  std::string log() const { return (run_dir / "outputs.lcmlog").string(); }
};

// Runs `profile` (a config/launch name or a file) with `variables` on this
// test's own port, with the prefix `run_name`_ (every run of a test its own).
inline LaunchRun launch(const std::string& profile, const std::string& run_name,
                        const std::map<std::string, std::string>& variables, const std::vector<std::string>& extra = {},
                        std::chrono::seconds timeout = std::chrono::seconds(120)) {
  LaunchRun run;
  run.run_dir = scratchDir() / run_name;
  run.prefix = uniqueChannelPrefix() + run_name + "_";
  std::vector<std::string> args{
      binPath("odamot-launch"), profile,    "--logs",   scratchDir().string(), "--run-id", run_name, "--url",
      uniqueTestUrl(),          "--prefix", run.prefix, "--no-status"};
  for (const auto& [k, v] : variables) {
    args.push_back("--set");
    args.push_back(k + "=" + v);
  }
  args.insert(args.end(), extra.begin(), extra.end());
  process::ChildProcess launcher(args);
  run.exit_code = launcher.waitExit(timeout);
  return run;
}

// FNV-1a, 64 bits: a digest of one message payload.
inline uint64_t digest(const uint8_t* data, std::size_t size) {
  uint64_t h = 1469598103934665603ull;
  for (std::size_t i = 0; i < size; ++i) h = (h ^ data[i]) * 1099511628211ull;
  return h;
}

// frame -> digest of its Msg on `channel` (the full name). Every copy of one
// frame (lockstep re-sends) must be identical; a differing copy fails.
template <class Msg>
std::map<int, uint64_t> digestsPerFrame(const std::string& log, const std::string& channel) {
  std::map<int, uint64_t> out;
  lcm::LogFile file(log, "r");
  EXPECT_TRUE(file.good()) << log;
  while (const lcm::LogEvent* e = file.readNextEvent()) {
    if (e->channel != channel) continue;
    const auto* bytes = static_cast<const uint8_t*>(e->data);
    const auto size = static_cast<std::size_t>(e->datalen);
    const int frame = transport::decodeMessage<Msg>(bytes, size).header.frame;
    const uint64_t d = digest(bytes, size);
    const auto [it, first] = out.emplace(frame, d);
    EXPECT_TRUE(first || it->second == d) << channel << ": two different messages for frame " << frame;
  }
  return out;
}

// The pid of this test's odamot-<exe> run with `prefix` on its command line
// (a grandchild, started by odamot-launch), found in /proc.
inline std::optional<pid_t> findProcess(const std::string& exe, const std::string& prefix) {
  DIR* proc = ::opendir("/proc");
  std::optional<pid_t> found;
  while (dirent* entry = proc ? ::readdir(proc) : nullptr) {
    const std::string name = entry->d_name;
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::string cmdline;
    try {
      std::ifstream in("/proc/" + name + "/cmdline");
      cmdline.assign(std::istreambuf_iterator<char>(in), {});
    } catch (const std::ios_base::failure&) {
      continue;  // it exited meanwhile: libstdc++ throws ESRCH from the read, whatever the stream's mask
    }
    std::replace(cmdline.begin(), cmdline.end(), '\0', ' ');
    if (cmdline.find("/" + exe + " ") != std::string::npos && cmdline.find(prefix) != std::string::npos) {
      found = static_cast<pid_t>(std::stoi(name));
    }
  }
  if (proc) ::closedir(proc);
  return found;
}

inline std::string readFile(const fs::path& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in.good()) << path;
  return std::string(std::istreambuf_iterator<char>(in), {});
}

}  // namespace odamot::testing
