// The checkpoint container (decodeCheckpoint): magic, version, header,
// payload size, checksum, then payload fields read back with every tag and
// count checked. Each input runs twice: as it is, and with its last 8 bytes
// replaced by the right checksum, so that mutations reach the parsers behind
// the checksum instead of all failing at it. A payload is read in the
// pattern of odamot-fuzz-seeds' generic seed, then restored, from its start,
// as each node state a checkpoint holds: the frame schedule of the tracker's
// inputs, the tracker's state (tracking::Tracker then tracking::SortTracker
// with default parameters, as pipeline::TrackerStage writes them), and the
// learner's (learning::MultiTaskLearner on the components of opencv-doc's
// INRIA person model, when that file is there). odamot-fuzz-seeds writes one
// seed of each from the real stages.
#include <cstring>
#include <filesystem>
#include <functional>
#include <optional>
#include <vector>

#include "fuzz_input.hpp"
#include "odamot/common/checkpoint.hpp"
#include "odamot/common/fingerprint.hpp"
#include "odamot/detector/dpm_import.hpp"
#include "odamot/learning/multi_task_learner.hpp"
#include "odamot/tracking/sort_tracker.hpp"
#include "odamot/tracking/tracker.hpp"
#include "odamot/transport/frame_schedule.hpp"

namespace {

using namespace odamot;

const char* const kInriaModel = "/usr/share/doc/opencv-doc/examples/dpm/data/inriaperson.xml";

// The learner's pre-trained components, read once; none without opencv-doc.
const std::optional<std::vector<detector::LinearModel>>& inriaComponents() {
  static const std::optional<std::vector<detector::LinearModel>> components =
      []() -> std::optional<std::vector<detector::LinearModel>> {
    if (!std::filesystem::exists(kInriaModel)) return std::nullopt;
    return detector::importDpmModel(kInriaModel, "pedestrian").model.components;
  }();
  return components;
}

// One restoration from the payload's start (a copy of the unread reader); a
// CheckpointError is the expected failure.
void restore(CheckpointReader in, const std::function<void(CheckpointReader&)>& body) {
  try {
    body(in);
    in.finish();
  } catch (const CheckpointError&) {
  }
}

void readAll(const uint8_t* data, std::size_t size) {
  std::optional<CheckpointReader> payload;
  try {
    Checkpoint c = decodeCheckpoint(data, size, "fuzz.ckpt");
    payload = c.payload;
    while (!c.payload.atEnd()) {
      c.payload.f64s("values");
      c.payload.str("name");
      c.payload.i32("count", -1, 1 << 20);
      c.payload.bytes("blob");
      c.payload.u64("id");
    }
    c.payload.finish();
  } catch (const CheckpointError&) {
  }
  if (!payload) return;
  restore(*payload, [](CheckpointReader& in) {
    transport::FrameSchedule schedule({{"FEATURES", 0}, {"FLOW", 0}, {"MODELS", -1}}, {});
    schedule.restoreState(in);
  });
  restore(*payload, [](CheckpointReader& in) {
    tracking::Tracker tracker(tracking::TrackerParams{});
    tracker.restoreState(in);
    tracking::SortTracker sort(tracking::SortParams{});
    sort.restoreState(in);
  });
  if (const auto& components = inriaComponents()) {
    restore(*payload, [&](CheckpointReader& in) {
      learning::MultiTaskLearner learner(learning::LearnerParams{}, *components);
      learner.restoreState(in);
    });
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  readAll(data, size);
  if (size >= 16) {
    std::vector<uint8_t> fixed(data, data + size);
    odamot::Fingerprint checksum;
    checksum.add(fixed.data(), size - 8);
    const uint64_t value = checksum.value();
    std::memcpy(fixed.data() + size - 8, &value, 8);
    readAll(fixed.data(), fixed.size());
  }
  return 0;
}
