// odamot-fuzz-seeds OUT PROFILE VIDEO: writes seed inputs made from real data
// for the fuzz targets whose inputs are not plain files: the messages of two
// real frames (VIDEO's first frames, scaled down) through the real stages of
// PROFILE, their PNG and JPEG images, the INRIA model of PROFILE in our model
// file format, a checkpoint, and the tracker's, the learner's and a frame
// schedule's states in checkpoints. scripts/fuzz.sh adds the plain files
// (profiles, labels, MOT files, DPM models) itself.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "odamot/common/checkpoint.hpp"
#include "odamot/common/command_line.hpp"
#include "odamot/control_t.hpp"
#include "odamot/detector/dpm_import.hpp"
#include "odamot/detector/model_file.hpp"
#include "odamot/image_t.hpp"
#include "odamot/module_status_t.hpp"
#include "odamot/nodes/conversions.hpp"
#include "odamot/pipeline/params.hpp"
#include "odamot/pipeline/stages.hpp"
#include "odamot/transport/frame_schedule.hpp"
#include "odamot/transport/message_codec.hpp"

namespace fs = std::filesystem;
using namespace odamot;

namespace {

void write(const fs::path& file, const std::vector<uint8_t>& bytes) {
  fs::create_directories(file.parent_path());
  std::ofstream(file, std::ios::binary)
      .write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
}

// A message seed of lcm_messages_fuzzer: the type's selector byte, then the payload.
template <class Msg>
void message(const fs::path& dir, const std::string& name, uint8_t selector, const Msg& msg) {
  std::vector<uint8_t> bytes{selector};
  const std::vector<uint8_t> payload = transport::encodeMessage(msg);
  bytes.insert(bytes.end(), payload.begin(), payload.end());
  write(dir / "lcm_messages" / name, bytes);
}

std::string fileText(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// darknet_model_fuzzer's input: the cfg, the names, the weights in one.
void darknetSeed(const fs::path& out, const std::string& name, const std::string& cfg, const std::string& names,
                 const std::string& weights) {
  const std::string bytes = cfg + "\n#names\n" + names + "\n#weights\n" + weights;
  write(out / "darknet_model" / name, std::vector<uint8_t>(bytes.begin(), bytes.end()));
}

// Small seeds (libFuzzer mutates whole inputs, so Yolo-Fastest's 1.4 MB of
// weights would make every execution slow): Yolo-Fastest 1.1's cfg and names
// with only the weights file's header (the layer walk and the size check), and
// a two-layer model with one head whose weights fit exactly (the head reader).
void darknetSeeds(const fs::path& out, const fs::path& yolo) {
  const std::string cfg = fileText(yolo / "yolo-fastest-1.1.cfg");
  const std::string names = fileText(yolo / "coco.names");
  const std::string weights_header = fileText(yolo / "yolo-fastest-1.1.weights").substr(0, 20);
  if (cfg.empty() || weights_header.size() < 20) {
    std::fprintf(stderr, "odamot-fuzz-seeds: no %s: no Yolo-Fastest seed\n", yolo.c_str());
  } else {
    darknetSeed(out, "yolo-fastest-1.1-header-only", cfg, names, weights_header);
  }
  const std::string tiny =
      "[net]\nwidth=64\nheight=64\nchannels=3\n\n"
      "[convolutional]\nfilters=4\nsize=3\nstride=2\nbatch_normalize=1\nactivation=leaky\n\n"
      "[convolutional]\nfilters=18\nsize=1\nstride=1\nactivation=linear\n\n"
      "[yolo]\nmask=0,1,2\nanchors=10,14, 23,27, 37,58\nclasses=1\nnum=3\n";
  // Header (major 0, minor 2, revision 5, a 64-bit "seen"), then the floats:
  // 4 x (bias, scale, mean, variance) + 4 x 3 x 3 x 3, then 18 biases + 18 x 4.
  const int32_t version[3] = {0, 2, 5};
  const uint64_t seen = 0;
  std::string tiny_weights(reinterpret_cast<const char*>(version), sizeof version);
  tiny_weights.append(reinterpret_cast<const char*>(&seen), sizeof seen);
  for (int k = 0; k < 4 * 4 + 4 * 27 + 18 + 18 * 4; ++k) {
    const float v = 0.01f * static_cast<float>(k % 17) - 0.05f;
    tiny_weights.append(reinterpret_cast<const char*>(&v), sizeof v);
  }
  darknetSeed(out, "tiny-one-head", tiny, "person\n", tiny_weights);
}

struct SeedOptions {
  fs::path out;
  std::string profile;
  std::string video;
};

// The first `count` frames of `video_file`, scaled down to 160 x 120 so that
// the seeds stay small.
std::vector<cv::Mat> smallFrames(const std::string& video_file, int count) {
  cv::VideoCapture video(video_file);
  std::vector<cv::Mat> frames(static_cast<std::size_t>(count));
  for (cv::Mat& f : frames) {
    cv::Mat full;
    if (!video.read(full))
      throw std::runtime_error("cannot read " + std::to_string(count) + " frames of " + video_file);
    cv::resize(full, f, cv::Size(160, 120), 0, 0, cv::INTER_AREA);
  }
  return frames;
}

// Frame t's image as PNG and JPEG: image_payload seeds and IMAGE messages.
void writeImageSeeds(const fs::path& out, const FrameHeader& header, const cv::Mat& frame) {
  const std::string t = std::to_string(header.frame);
  image_t image;
  image.header = nodes::toMessage(header);
  image.width = frame.cols;
  image.height = frame.rows;
  for (const auto& [ext, encoding] : {std::pair{".png", image_t::ENCODING_PNG}, {".jpg", image_t::ENCODING_JPEG}}) {
    std::vector<uint8_t> bytes;
    cv::imencode(ext, frame, bytes);
    write(out / "image_payload" / ("frame" + t + ext), bytes);
    image.encoding = encoding;
    image.data = bytes;
    image.size = static_cast<int32_t>(bytes.size());
    message(out, "image" + t + ext, 0, image);
  }
}

// A checkpoint seed: `save`'s payload in a checkpoint of `kind`.
template <class Save>
void writeCheckpointSeed(const fs::path& out, const std::string& name, const std::string& kind, const Save& save) {
  CheckpointWriter w;
  save(w);
  write(out / "checkpoint" / name, encodeCheckpoint({kind, 0x5eed, "vtest", 1}, w.payload()));
}

// Every stage's message of each frame, computed by the real stages of
// `params`, then the tracker's and the learner's states after the frames, as
// the nodes checkpoint them.
void writeStageSeeds(const fs::path& out, const pipeline::PipelineParams& params, const std::vector<cv::Mat>& frames) {
  const auto extractor = pipeline::createExtractor(params.features);
  pipeline::FeatureStage features(params, extractor);
  pipeline::FlowStage flow(params.flow);
  pipeline::TrackerStage tracker(params, extractor);
  pipeline::LearnerStage learner(params, extractor);
  pipeline::ModelFrame models = pipeline::initialModels(params, *extractor, "vtest");
  for (int t = 0; t < static_cast<int>(frames.size()); ++t) {
    const FrameHeader header{t * 100000, "vtest", t};
    writeImageSeeds(out, header, frames[t]);
    const pipeline::FeatureFrame f = features.process(header, frames[t]);
    const pipeline::FlowFrame fl = flow.process(header, frames[t]);
    const pipeline::TrackFrame tracks = tracker.process(f, fl, models);
    models = learner.process(f, tracks);
    const std::string n = std::to_string(t);
    message(out, "features" + n, 1, nodes::toMessage(f));
    message(out, "flow" + n, 2, nodes::toMessage(fl, frames[t].size()));
    message(out, "tracks" + n, 3, nodes::toTrackList(tracks));
    message(out, "samples" + n, 4, nodes::toSampleSet(tracks));
    message(out, "models" + n, 5, nodes::toMessage(models));
  }
  writeCheckpointSeed(out, "tracker-state.ckpt", "tracker", [&](CheckpointWriter& w) { tracker.saveState(w); });
  writeCheckpointSeed(out, "learner-state.ckpt", "learner", [&](CheckpointWriter& w) { learner.saveState(w); });
}

// STATUS, CONTROL and a bare header: the messages no stage computes.
void writeControlSeeds(const fs::path& out) {
  // Zero-initialised: the fields not set below (times, counts) would be
  // whatever the stack held, and the seed different bytes each run.
  module_status_t status{};
  status.header = nodes::toMessage(FrameHeader{100000, "vtest", 1});
  status.module = "tracker";
  status.state = module_status_t::STATE_RUNNING;
  status.last_error = "frame 1: IMAGE truncated: no EOI marker in the 5000 bytes";
  message(out, "status", 6, status);
  control_t control;
  control.header = status.header;
  control.kind = control_t::KIND_ACK;
  control.sender = "learner";
  message(out, "control", 7, control);
  message(out, "header", 8, status.header);
}

// The profile's DPM model in our model file format; a checkpoint of every
// field type, and a frame schedule with a skipped frame.
void writeModelAndCheckpointSeeds(const fs::path& out, const pipeline::PipelineParams& params) {
  const detector::CategoryModel model = detector::importDpmModel(params.detector.model, params.detector.category).model;
  const fs::path model_file = out / "model_file" / "inria.yaml";
  fs::create_directories(model_file.parent_path());
  detector::saveModelFile(model_file.string(), model);

  writeCheckpointSeed(out, "state.ckpt", "tracker", [&](CheckpointWriter& w) {
    w.f64s(model.components.front().weights.data(), 64);
    w.str(model.category);
    w.i32(3);
    w.bytes({1, 2, 3, 4});
    w.u64(42);
  });
  transport::FrameSchedule schedule({{"FEATURES", 0}, {"FLOW", 0}, {"MODELS", -1}}, {});
  schedule.skip(3, "IMAGE corrupt");
  writeCheckpointSeed(out, "schedule-state.ckpt", "tracker", [&](CheckpointWriter& w) { schedule.saveState(w); });
}

const CommandLineSpec& commandLineSpec() {
  static const CommandLineSpec spec = [] {
    CommandLineSpec s("odamot-fuzz-seeds", "odamot-fuzz-seeds OUT PROFILE VIDEO",
                      "Writes the seed inputs of the fuzz targets whose inputs are not plain files into "
                      "OUT/<target>/, from the first two frames of VIDEO through the stages of PROFILE.");
    s.positionals("OUT PROFILE VIDEO", "the seed folder, a pipeline profile, a video");
    return s;
  }();
  return spec;
}

SeedOptions readOptions(const CommandLine& cl) {
  const std::vector<std::string>& args = cl.positional();
  if (args.size() != 3) {
    throw UsageError("expected OUT PROFILE VIDEO, got " + std::to_string(args.size()) + " arguments");
  }
  return {args[0], args[1], args[2]};
}

int writeSeeds(const SeedOptions& o) {
  const pipeline::PipelineParams params = pipeline::PipelineParams::load(o.profile);
  const std::vector<cv::Mat> frames = smallFrames(o.video, 2);
  writeStageSeeds(o.out, params, frames);
  writeControlSeeds(o.out);
  // A JPEG cut short, as a camera or a full disk leaves it.
  std::vector<uint8_t> jpeg;
  cv::imencode(".jpg", frames[0], jpeg);
  jpeg.resize(jpeg.size() / 2);
  write(o.out / "image_payload" / "truncated.jpg", jpeg);
  writeModelAndCheckpointSeeds(o.out, params);
  darknetSeeds(o.out, fs::path(o.profile).parent_path() / "models" / "yolo-fastest-1.1");
  std::printf("odamot-fuzz-seeds: seeds in %s\n", o.out.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return runTool(commandLineSpec(), argc, argv, readOptions, writeSeeds); }
