// odamot-run: the whole process graph in one process, in memory (debugging,
// experiments, and the equivalence test against the multi-process run).
//
//   odamot-run [--config config/pedestrian-coco.yaml] --source <KITTI seq dir | MOT seq dir | video>
//              [--mode odamot|cit|cft|sort] [--out DIR] [--max-frames N] [--set key=value ...]

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <string>

#include <opencv2/core.hpp>

#include "odamot/common/command_line.hpp"
#include "odamot/common/error.hpp"
#include "odamot/common/memory.hpp"
#include "odamot/io/kitti_labels.hpp"
#include "odamot/io/mot_format.hpp"
#include "odamot/io/sequence_source.hpp"
#include "odamot/pipeline/in_memory_pipeline.hpp"
#include "odamot/pipeline/results.hpp"
#include "run_evaluation.hpp"

namespace {

struct Options {
  std::string config = "config/pedestrian-coco.yaml";
  std::string source;
  std::string mode;
  std::string out = "logs/run";
  int max_frames = -1;
  std::string corrupt_frames = "decode";
  std::vector<std::string> overrides;
};

const odamot::CommandLineSpec& commandLineSpec() {
  static const odamot::CommandLineSpec spec = [] {
    const Options defaults;
    odamot::CommandLineSpec s(
        "odamot-run", "odamot-run --source <KITTI image_02/SSSS dir | MOT sequence dir | video> [options]",
        "Runs features, flow, tracker and learner in memory; writes <out>/<sequence>.txt (KITTI result format, or "
        "MOTChallenge format for MOT sources) and, when ground truth is found next to the source, "
        "<out>/<sequence>.json with the evaluation (the same as odamot-eval's on these files, with its --max-frames "
        "when given here), printed as a table.");
    s.required("source", "PATH", "KITTI image_02/SSSS folder, MOT sequence folder or video")
        .option("config", "FILE", "the pipeline profile", defaults.config)
        .option("mode", "M", "tracker variant odamot, cit, cft or sort", "", "the profile's")
        .option("out", "DIR", "where the result files go", defaults.out)
        .option("max-frames", "N", "stop after N frames (-1: all)", std::to_string(defaults.max_frames))
        .option("corrupt-frames", "P",
                "a truncated or corrupt image file is processed as decoded (decode) or "
                "skipped (skip); either way a warning names it",
                defaults.corrupt_frames)
        .repeated("set", "KEY=VALUE", "override one config key, e.g. --set tracker.odamot.seed=2");
    return s;
  }();
  return spec;
}

Options parse(const odamot::CommandLine& cl) {
  Options o;
  o.config = cl.get("config");
  o.source = cl.required("source");
  o.mode = cl.get("mode");
  if (!o.mode.empty()) {
    try {
      odamot::pipeline::parseMode(o.mode);
    } catch (const std::invalid_argument& e) {
      throw odamot::UsageError(std::string("--mode: ") + e.what());
    }
  }
  o.out = cl.get("out");
  o.max_frames = cl.integerAtLeast("max-frames", -1);
  o.corrupt_frames = cl.choice("corrupt-frames", {"decode", "skip"});
  o.overrides = cl.all("set");
  return o;
}

// A progress line: rewritten in place on a terminal, one line every 10 frames otherwise.
class Progress {
 public:
  explicit Progress(int total) : total_(total), tty_(isatty(STDERR_FILENO)), start_(Clock::now()) {}
  void update(int done, int live) {
    const double seconds = std::chrono::duration<double>(Clock::now() - start_).count();
    const double fps = seconds > 0 ? done / seconds : 0;
    const double eta = fps > 0 && total_ > 0 ? (total_ - done) / fps : 0;
    if (!tty_ && done % 10 != 0 && done != total_) return;
    std::fprintf(stderr, "%sframe %d/%d  %.2f frames/s  ETA %.0f s  live targets %d%s", tty_ ? "\r" : "", done, total_,
                 fps, eta, live, tty_ ? "   " : "\n");
  }
  void finish() {
    if (tty_) std::fprintf(stderr, "\n");
  }
  double fps(int done) const {
    const double s = std::chrono::duration<double>(Clock::now() - start_).count();
    return s > 0 ? done / s : 0;
  }

 private:
  using Clock = std::chrono::steady_clock;
  int total_;
  bool tty_;
  Clock::time_point start_;
};

// Warns on stderr about every damaged frame of the source it wraps.
class DamageReporter : public odamot::io::SequenceSource {
 public:
  explicit DamageReporter(std::unique_ptr<odamot::io::SequenceSource> source) : source_(std::move(source)) {}
  const std::string& name() const override { return source_->name(); }
  double fps() const override { return source_->fps(); }
  cv::Size size() const override { return source_->size(); }
  int frameCount() const override { return source_->frameCount(); }
  bool next(odamot::io::Frame& frame) override {
    if (!source_->next(frame)) return false;
    for (const auto& [index, what] : frame.skipped_before) {
      std::fprintf(stderr, "odamot-run: warning: frame %d: %s; skipped\n", index, what.c_str());
    }
    if (!frame.damage.empty()) {
      std::fprintf(stderr, "odamot-run: warning: frame %d: %s; processed as decoded\n", frame.index,
                   frame.damage.c_str());
    }
    return true;
  }

 private:
  std::unique_ptr<odamot::io::SequenceSource> source_;
};

// Runs the pipeline on the source, writes the result file and scores it.
int runSequence(const Options& opt) {
  using namespace odamot;
  pipeline::PipelineParams params = pipeline::PipelineParams::load(opt.config, opt.overrides);
  if (!opt.mode.empty()) params.setMode(pipeline::parseMode(opt.mode));
  cv::setNumThreads(params.runtime.opencv_threads);
  keepFreedMemoryForReuse();

  io::SequenceSourceParams source_params;
  source_params.max_frames = opt.max_frames;
  source_params.corrupt_frames = opt.corrupt_frames;
  const io::SourceKind kind = io::detectSourceKind(opt.source);
  auto source = std::make_unique<DamageReporter>(io::openSequence(opt.source, source_params));
  std::filesystem::create_directories(opt.out);
  const std::string result_file = (std::filesystem::path(opt.out) / (source->name() + ".txt")).string();

  pipeline::InMemoryPipeline pipe(params);
  Progress progress(source->frameCount());
  std::vector<io::KittiObject> kitti_rows;
  std::vector<io::MotObject> mot_rows;
  const std::string type = pipeline::kittiTypeName(params.detector.category);
  int done = 0;
  pipe.run(*source,
           [&](const pipeline::FeatureFrame&, const pipeline::TrackFrame& tracks, const pipeline::ModelFrame& models) {
             if (kind == io::SourceKind::kMot) {
               pipeline::appendMotResults(tracks, mot_rows);
             } else {
               pipeline::appendKittiResults(tracks, type, kitti_rows);
             }
             progress.update(++done, static_cast<int>(models.models.targets.size()));
           });
  progress.finish();
  if (kind == io::SourceKind::kMot) {
    io::writeMotResults(result_file, mot_rows);
  } else {
    io::writeKittiResults(result_file, kitti_rows);
  }
  std::cout << "odamot-run: " << pipeline::modeName(params.mode) << " on " << source->name() << ", " << done
            << " frames at " << progress.fps(done) << " frames/s; results in " << result_file << "\n";
  // What bounds the frame rate, in CPU time and so independent of the load:
  // with two stage threads the slower of the two sets the pace.
  const pipeline::InMemoryPipeline::StageCpu& cpu = pipe.lastRunCpu();
  const double per_frame = done > 0 ? 1.0 / done : 0.0;
  std::cout << std::fixed << std::setprecision(4) << "odamot-run: CPU s per frame: features stage "
            << cpu.features_s * per_frame << ", the other stages and the source " << cpu.others_s * per_frame
            << " (runtime.pipeline_threads " << params.runtime.pipeline_threads << ")\n";
  return tools::evaluateRun(opt.source, kind, result_file, source->name(), params, opt.max_frames, opt.out);
}

}  // namespace

int main(int argc, char** argv) { return odamot::runTool(commandLineSpec(), argc, argv, parse, runSequence); }
