// odamot-benchmark (./odamot benchmark): every tracker mode on every real
// sequence, for one or more profiles, each run scored by the evaluator.
//
//   odamot-benchmark [--config FILE]... [--sequences DIR]... [--modes odamot,cit,cft,sort]
//                    [--out DIR] [--max-frames N] [--set key=value]...

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "benchmark.hpp"
#include "odamot/common/command_line.hpp"
#include "odamot/common/error.hpp"
#include "odamot/eval/evaluation.hpp"
#include "odamot/eval/report.hpp"
#include "odamot/io/kitti_labels.hpp"
#include "odamot/io/mot_format.hpp"
#include "odamot/pipeline/in_memory_pipeline.hpp"
#include "odamot/pipeline/results.hpp"
#include "odamot/tools/plot_script.hpp"
#include "odamot/tools/repository.hpp"
#include "run_evaluation.hpp"

namespace {

namespace fs = std::filesystem;
using namespace odamot;

struct Options {
  std::vector<std::string> configs;
  std::vector<std::string> sequences;
  std::vector<pipeline::Mode> modes;
  std::string out = "logs/benchmark";
  int max_frames = -1;
  std::vector<std::string> overrides;
  std::string plot;  // empty: no figures
};

const CommandLineSpec& commandLineSpec() {
  static const CommandLineSpec spec = [] {
    const Options defaults;
    CommandLineSpec s(
        "odamot-benchmark", "odamot-benchmark [--config FILE]... [--sequences DIR]... [options]",
        "Runs every mode of --modes of every profile on every sequence, scores each run with the evaluator (KITTI "
        "devkit rules for KITTI sequences, MOTChallenge rules for MOT sequences, as odamot-run and odamot-eval do), "
        "and writes <out>/benchmark.json (one record per profile, sequence and mode with the evaluator's JSON), "
        "<out>/benchmark.md (the table: MOTA, MOTP, IDF1, HOTA, recall, precision, IDS, FRG, frames/s, also "
        "printed) and <out>/<profile>/<mode>/<sequence>.txt and .json (each run's results and evaluation).");
    s.repeated("config", "FILE", "a profile (default: config/fast.yaml)")
        .repeated("sequences", "DIR",
                  "a KITTI image_02/SSSS folder (with label_02/SSSS.txt), a KITTI split folder (every sequence with "
                  "images and labels), a MOTChallenge sequence folder (img1/, gt/gt.txt) or a folder of them "
                  "(default: the real sequences under ../shared ($ODAMOT_SHARED): KITTI tracking training (0017) and "
                  "MOT15 (TUD-Campus))")
        .option("modes", "L", "comma-separated tracker modes", "odamot,cit,cft,sort")
        .option("out", "DIR", "where the records, the table and the runs go", defaults.out)
        .option("max-frames", "N", "run and score the first N frames of each sequence (-1: all)",
                std::to_string(defaults.max_frames))
        .repeated("set", "KEY=VALUE", "override a config key of every profile (as odamot-run --set)")
        .option("plot", "DIR",
                "also write odamot-eval --plot's figures there, one run per profile, mode and rules with its "
                "sequences side by side (empty: none)",
                defaults.plot);
    return s;
  }();
  return spec;
}

std::vector<pipeline::Mode> parseModes(const std::string& list) {
  std::vector<pipeline::Mode> modes;
  std::stringstream in(list);
  std::string name;
  while (std::getline(in, name, ',')) {
    try {
      modes.push_back(pipeline::parseMode(name));
    } catch (const std::exception&) {
      throw UsageError("--modes: unknown mode '" + name + "' (expected odamot, cit, cft or sort)");
    }
  }
  if (modes.empty()) throw UsageError("--modes: no mode given");
  return modes;
}

Options parse(const CommandLine& cl) {
  Options o;
  o.configs = cl.all("config");
  if (o.configs.empty()) o.configs = {(tools::repositoryRoot() / "config" / "fast.yaml").string()};
  for (std::size_t i = 0; i < o.configs.size(); ++i) {
    for (std::size_t k = 0; k < i; ++k) {
      if (fs::path(o.configs[i]).stem() == fs::path(o.configs[k]).stem()) {
        throw UsageError("--config: " + o.configs[k] + " and " + o.configs[i] +
                         " have the same name; a profile is named by its file's stem");
      }
    }
  }
  o.sequences = cl.all("sequences");
  o.modes = parseModes(cl.get("modes"));
  o.out = cl.get("out");
  o.max_frames = cl.integerAtLeast("max-frames", -1);
  if (o.max_frames == 0) throw UsageError("--max-frames: expected a positive number of frames, got 0");
  o.overrides = cl.all("set");
  o.plot = cl.get("plot");
  return o;
}

// The figures of odamot-eval --plot, drawn by the same script: the records of
// one profile, mode and rules are one run, its sequences side by side (counts
// under different rules are never summed).
void drawFigures(const std::string& dir, const std::vector<tools::BenchmarkRecord>& records) {
  std::vector<std::string> keys;
  std::vector<eval::MethodScores> runs;
  for (const auto& r : records) {
    const std::string key = r.profile + " " + r.mode + " " + eval::conventionName(r.scores.options.convention);
    auto it = std::find(keys.begin(), keys.end(), key);
    if (it == keys.end()) {
      keys.push_back(key);
      runs.emplace_back();
      runs.back().method = key;
      runs.back().options = r.scores.options;
      it = keys.end() - 1;
    }
    auto& run = runs[static_cast<std::size_t>(it - keys.begin())];
    run.sequences.insert(run.sequences.end(), r.scores.sequences.begin(), r.scores.sequences.end());
  }
  fs::create_directories(dir);
  std::vector<std::string> args = {"eval", "--out", dir};
  for (std::size_t i = 0; i < runs.size(); ++i) {
    runs[i].combined = eval::combineScores(runs[i].sequences, "combined");
    std::string name = keys[i];
    std::replace(name.begin(), name.end(), ' ', '-');
    args.push_back((fs::path(dir) / (name + ".json")).string());
    eval::writeJson(args.back(), runs[i]);
  }
  tools::runPlotScript(args);
}

std::string sharedFolder() {
  if (const char* env = std::getenv("ODAMOT_SHARED")) return env;
  return (tools::repositoryRoot().parent_path() / "shared").string();
}

std::string utcNow() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

std::string loadAverage() {
  std::ifstream in("/proc/loadavg");
  std::string a, b, c;
  in >> a >> b >> c;
  return in ? a + " " + b + " " + c : std::string("unknown");
}

// One progress line per run, rewritten in place on a terminal (every 10
// frames otherwise), on stderr so that stdout stays the table.
class Progress {
 public:
  Progress(std::string what, int total) : what_(std::move(what)), total_(total), tty_(isatty(STDERR_FILENO)) {}
  void frame(int done, double seconds) const {
    if (!tty_ && done % 10 != 0 && done != total_) return;
    std::fprintf(stderr, "%s%s: frame %d/%d  %.2f frames/s%s", tty_ ? "\r" : "", what_.c_str(), done, total_,
                 seconds > 0 ? done / seconds : 0.0, tty_ ? "   " : "\n");
  }
  void done(double mota) const {
    std::fprintf(stderr, "%s%s: MOTA %.2f %%\n", tty_ ? "\r" : "", what_.c_str(), 100 * mota);
  }

 private:
  std::string what_;
  int total_;
  bool tty_;
};

tools::BenchmarkRecord runOne(const std::string& config, const pipeline::PipelineParams& profile, pipeline::Mode mode,
                              const tools::BenchmarkSequence& sequence, const Options& o, const std::string& label) {
  pipeline::PipelineParams params = profile;
  params.setMode(mode);
  cv::setNumThreads(params.runtime.opencv_threads);
  tools::BenchmarkRecord r;
  r.profile = fs::path(config).stem().string();
  r.config = config;
  r.sequence = sequence;
  r.mode = pipeline::modeName(mode);

  io::SequenceSourceParams source_params;
  source_params.max_frames = o.max_frames;
  const auto source = io::openSequence(sequence.source, source_params);
  const fs::path dir = fs::path(o.out) / r.profile / r.mode;
  fs::create_directories(dir);
  r.results = (dir / (source->name() + ".txt")).string();

  pipeline::InMemoryPipeline pipe(params);
  const Progress progress(label, source->frameCount());
  std::vector<io::KittiObject> kitti_rows;
  std::vector<io::MotObject> mot_rows;
  const std::string type = pipeline::kittiTypeName(params.detector.category);
  const auto start = std::chrono::steady_clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
  pipe.run(*source,
           [&](const pipeline::FeatureFrame&, const pipeline::TrackFrame& tracks, const pipeline::ModelFrame&) {
             if (sequence.kind == io::SourceKind::kMot) {
               pipeline::appendMotResults(tracks, mot_rows);
             } else {
               pipeline::appendKittiResults(tracks, type, kitti_rows);
             }
             progress.frame(++r.frames, elapsed());
           });
  r.seconds = elapsed();
  if (sequence.kind == io::SourceKind::kMot) {
    io::writeMotResults(r.results, mot_rows);
  } else {
    io::writeKittiResults(r.results, kitti_rows);
  }
  const auto scored = tools::scoreRun(sequence.source, sequence.kind, r.results, params, o.max_frames);
  if (!scored) throw InputError(sequence.source, 0, "its ground truth disappeared during the run");
  for (const auto& w : scored->warnings) std::cerr << "odamot-benchmark: warning: " << w << "\n";
  r.scores = scored->scores;
  eval::writeJson((dir / (source->name() + ".json")).string(), r.scores);
  progress.done(computeFigures(r.scores.combined).clear.mota);
  return r;
}

int run(const Options& o) {
  std::vector<tools::BenchmarkSequence> sequences;
  if (o.sequences.empty()) {
    sequences = tools::findSharedSequences(sharedFolder());
  } else {
    for (const auto& path : o.sequences) {
      const auto found = tools::findSequences(path);
      sequences.insert(sequences.end(), found.begin(), found.end());
    }
  }
  // Every profile is read before the first run, so that a bad one fails at once.
  std::vector<pipeline::PipelineParams> profiles;
  for (const auto& config : o.configs) profiles.push_back(pipeline::PipelineParams::load(config, o.overrides));

  tools::BenchmarkRun bench;
  bench.date = utcNow();
  bench.load_average = loadAverage();
  bench.max_frames = o.max_frames;
  bench.overrides = o.overrides;
  const std::size_t total = o.configs.size() * sequences.size() * o.modes.size();
  std::cerr << "odamot-benchmark: " << total << " runs (" << o.configs.size() << " profile(s), " << sequences.size()
            << " sequence(s), " << o.modes.size() << " mode(s)), load average " << bench.load_average << "\n";
  for (std::size_t p = 0; p < o.configs.size(); ++p) {
    for (const auto& sequence : sequences) {
      for (const pipeline::Mode mode : o.modes) {
        const std::string label = "[" + std::to_string(bench.records.size() + 1) + "/" + std::to_string(total) + "] " +
                                  fs::path(o.configs[p]).stem().string() + " " + sequence.name + " " +
                                  pipeline::modeName(mode);
        try {
          bench.records.push_back(runOne(o.configs[p], profiles[p], mode, sequence, o, label));
        } catch (const std::exception& e) {
          throw std::runtime_error(label + ": " + e.what());
        }
      }
    }
  }
  fs::create_directories(o.out);
  const std::string json = (fs::path(o.out) / "benchmark.json").string();
  const std::string markdown = (fs::path(o.out) / "benchmark.md").string();
  const std::string table = tools::benchmarkTable(bench.records);
  for (const auto& [path, text] : {std::pair{json, tools::benchmarkJson(bench)}, std::pair{markdown, table}}) {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out << text;
    out.close();
    if (!out) throw InputError(path, 0, "cannot write the file");
  }
  std::cout << table;
  std::cerr << "odamot-benchmark: records in " << json << ", table in " << markdown << "\n";
  if (!o.plot.empty()) drawFigures(o.plot, bench.records);
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return runTool(commandLineSpec(), argc, argv, parse, run); }
