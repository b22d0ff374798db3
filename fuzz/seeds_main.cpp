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

}  // namespace

int main(int argc, char** argv) {
  CommandLineSpec spec(
      "odamot-fuzz-seeds", "odamot-fuzz-seeds OUT PROFILE VIDEO",
      "Writes the seed inputs of the fuzz targets whose inputs are not plain files into OUT/<target>/, "
      "from the first two frames of VIDEO through the stages of PROFILE.");
  spec.positionals("OUT PROFILE VIDEO", "the seed folder, a pipeline profile, a video");
  std::vector<std::string> args;
  try {
    const CommandLine cl(spec, argc, argv);
    if (cl.help()) {
      std::cout << spec.usage();
      return 0;
    }
    args = cl.positional();
    if (args.size() != 3)
      throw UsageError("expected OUT PROFILE VIDEO, got " + std::to_string(args.size()) + " arguments");
  } catch (const UsageError& e) {
    return reportUsageError(spec, e);
  }
  try {
    const fs::path out = args[0];
    const pipeline::PipelineParams params = pipeline::PipelineParams::load(args[1]);
    cv::VideoCapture video(args[2]);
    std::vector<cv::Mat> frames(2);
    for (cv::Mat& f : frames) {
      cv::Mat full;
      if (!video.read(full)) throw std::runtime_error("cannot read two frames of " + args[2]);
      cv::resize(full, f, cv::Size(160, 120), 0, 0, cv::INTER_AREA);
    }

    const auto extractor = pipeline::createExtractor(params.features);
    pipeline::FeatureStage features(params, extractor);
    pipeline::FlowStage flow(params.flow);
    pipeline::TrackerStage tracker(params, extractor);
    pipeline::LearnerStage learner(params, extractor);
    pipeline::ModelFrame models = pipeline::initialModels(params, *extractor, "vtest");
    for (int t = 0; t < 2; ++t) {
      const FrameHeader header{t * 100000, "vtest", t};
      image_t image;
      image.header = nodes::toMessage(header);
      image.width = frames[t].cols;
      image.height = frames[t].rows;
      for (const auto& [ext, encoding] : {std::pair{".png", image_t::ENCODING_PNG}, {".jpg", image_t::ENCODING_JPEG}}) {
        std::vector<uint8_t> bytes;
        cv::imencode(ext, frames[t], bytes);
        write(out / "image_payload" / ("frame" + std::to_string(t) + ext), bytes);
        image.encoding = encoding;
        image.data = bytes;
        image.size = static_cast<int32_t>(bytes.size());
        message(out, "image" + std::to_string(t) + ext, 0, image);
      }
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
    module_status_t status;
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

    // A JPEG cut short, as a camera or a full disk leaves it.
    std::vector<uint8_t> jpeg;
    cv::imencode(".jpg", frames[0], jpeg);
    jpeg.resize(jpeg.size() / 2);
    write(out / "image_payload" / "truncated.jpg", jpeg);

    const detector::CategoryModel model =
        detector::importDpmModel(params.detector.model, params.detector.category).model;
    const fs::path model_file = out / "model_file" / "inria.yaml";
    fs::create_directories(model_file.parent_path());
    detector::saveModelFile(model_file.string(), model);

    CheckpointWriter payload;
    payload.f64s(model.components.front().weights.data(), 64);
    payload.str(model.category);
    payload.i32(3);
    payload.bytes({1, 2, 3, 4});
    payload.u64(42);
    write(out / "checkpoint" / "state.ckpt", encodeCheckpoint({"tracker", 0x5eed, "vtest", 1}, payload.payload()));
    // The node states after the two frames, as the tracker and the learner
    // checkpoint them, and a frame schedule with a skipped frame.
    auto state = [&](const std::string& name, const std::string& kind, const auto& save) {
      CheckpointWriter w;
      save(w);
      write(out / "checkpoint" / name, encodeCheckpoint({kind, 0x5eed, "vtest", 1}, w.payload()));
    };
    state("tracker-state.ckpt", "tracker", [&](CheckpointWriter& w) { tracker.saveState(w); });
    state("learner-state.ckpt", "learner", [&](CheckpointWriter& w) { learner.saveState(w); });
    transport::FrameSchedule schedule({{"FEATURES", 0}, {"FLOW", 0}, {"MODELS", -1}}, {});
    schedule.skip(3, "IMAGE corrupt");
    state("schedule-state.ckpt", "tracker", [&](CheckpointWriter& w) { schedule.saveState(w); });
    darknetSeeds(out, fs::path(args[1]).parent_path() / "models" / "yolo-fastest-1.1");
    std::printf("odamot-fuzz-seeds: seeds in %s\n", out.c_str());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "odamot-fuzz-seeds: %s\n", e.what());
    return 1;
  }
}
