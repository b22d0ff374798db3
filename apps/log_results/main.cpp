// odamot-log-results: the KITTI result file of a recorded run. Reads the
// track_list_t messages that lcm-logger recorded on TRACKS and writes
// <out>/<sequence>.txt exactly as odamot-run writes its result file, so a
// multi-process run and a single-process run compare byte for byte.
//
//   odamot-log-results --log FILE [--out DIR] [--channel TRACKS] [--prefix P]
//                      [--class pedestrian|car]
//   odamot-log-results --log FILE --timing [--prefix P] [--plot DIR] [--json FILE]   (latency and drops)
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>

#include "odamot/common/command_line.hpp"
#include "odamot/io/kitti_labels.hpp"
#include "odamot/nodes/stage_timing.hpp"
#include "odamot/nodes/track_log.hpp"
#include "odamot/pipeline/results.hpp"
#include "odamot/tools/plot_script.hpp"
#include "odamot/transport/channels.hpp"

namespace {

const odamot::CommandLineSpec& commandLineSpec() {
  static const odamot::CommandLineSpec spec = [] {
    odamot::CommandLineSpec s(
        "odamot-log-results",
        "odamot-log-results --log FILE [--out DIR] [--channel TRACKS] [--prefix P] [--class pedestrian|car]\n"
        "       odamot-log-results --log FILE --timing [--prefix P] [--plot DIR] [--json FILE]",
        "Writes DIR/<sequence>.txt (KITTI tracking results: the TRACKED boxes of every frame) from the "
        "track_list_t messages of an LCM log. With --timing, prints the per-stage latency and each module's last "
        "status (drops, errors) instead. Per-stage figures need every channel in the log (IMAGE, FEATURES, FLOW, "
        "TRACKS, SAMPLES, MODELS, STATUS); image-to-tracks needs only TRACKS and STATUS (the player's status of each "
        "frame says when its image went out).");
    s.required("log", "FILE", "the lcm-logger log")
        .option("out", "DIR", "where <sequence>.txt goes", "", "the log's folder")
        .option("channel", "NAME", "the track channel", std::string(odamot::transport::channels::kTracks))
        .option("prefix", "P", "channel name prefix")
        .option("class", "C",
                "the type column, pedestrian or car, as the profile's detector.category does for "
                "odamot-run",
                "pedestrian")
        .flag("timing", "print the per-stage latency and the modules' last status")
        .option("plot", "DIR",
                "with --timing: also write DIR/latency.json (every frame's latency per stage) and "
                "DIR/latency.png (a histogram per stage, scripts/plot_results.py)")
        .option("json", "FILE", "with --timing: also write the figures as JSON");
    return s;
  }();
  return spec;
}

// {"stages": {"features": [ms, ...], ...}}: what scripts/plot_results.py latency reads.
void writeLatencyJson(const std::string& path, const odamot::nodes::RunTiming& run) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << "{\n  \"stages\": {";
  for (std::size_t i = 0; i < run.stages.size(); ++i) {
    const auto& stage = run.stages[i];
    out << (i ? ",\n" : "\n") << "    \"" << stage.stage << "\": [";
    for (std::size_t k = 0; k < stage.samples_ms.size(); ++k) {
      char value[32];
      std::snprintf(value, sizeof value, "%.3f", stage.samples_ms[k]);
      out << (k ? ", " : "") << value;
    }
    out << "]";
  }
  out << "\n  }\n}\n";
  out.close();
  if (!out) throw std::runtime_error("cannot write " + path);
}

}  // namespace

int main(int argc, char** argv) {
  std::string log, out, channel, prefix, cls, plot, json;
  bool timing = false;
  try {
    const odamot::CommandLine cl(commandLineSpec(), argc, argv);
    if (cl.help()) {
      std::cout << commandLineSpec().usage();
      return 0;
    }
    log = cl.required("log");
    out = cl.get("out");
    channel = cl.get("channel");
    prefix = cl.get("prefix");
    cls = cl.choice("class", {"pedestrian", "car"});
    timing = cl.flag("timing");
    plot = cl.get("plot");
    if (!plot.empty() && !timing) throw odamot::UsageError("--plot needs --timing");
    json = cl.get("json");
    if (!json.empty() && !timing) throw odamot::UsageError("--json needs --timing");
  } catch (const odamot::UsageError& e) {
    return odamot::reportUsageError(commandLineSpec(), e);
  }
  try {
    if (timing) {
      const odamot::nodes::RunTiming run = odamot::nodes::measureRunTiming(log, prefix);
      std::cout << odamot::nodes::formatRunTiming(run);
      if (!json.empty()) {
        std::ofstream file(json);
        file << odamot::nodes::runTimingJson(run);
        if (!file.flush()) throw std::runtime_error("cannot write " + json);
      }
      if (!plot.empty()) {
        std::filesystem::create_directories(plot);
        const std::string latency_json = (std::filesystem::path(plot) / "latency.json").string();
        writeLatencyJson(latency_json, run);
        odamot::tools::runPlotScript({"latency", "--out", plot, "--title",
                                      "per-stage latency, " + std::filesystem::path(log).filename().string(),
                                      latency_json});
      }
      return 0;
    }
    const auto recorded = odamot::nodes::readRecordedTracks(log, odamot::transport::prefixedChannel(prefix, channel));
    if (out.empty()) out = std::filesystem::path(log).parent_path().string();
    if (out.empty()) out = ".";
    std::filesystem::create_directories(out);
    const std::string file = (std::filesystem::path(out) / (recorded.sequence + ".txt")).string();
    odamot::io::writeKittiResults(
        file, odamot::nodes::kittiResultRows(recorded.frames, odamot::pipeline::kittiTypeName(cls)));
    std::cout << "odamot-log-results: " << recorded.frames.size() << " frames of " << recorded.sequence << " ("
              << recorded.repeats << " re-sent copies skipped) -> " << file << "\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "odamot-log-results: " << e.what() << "\n";
    return 1;
  }
}
