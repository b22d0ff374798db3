#include "odamot/transport/validate.hpp"

#include <cmath>
#include <cstdint>
#include <set>
#include <string>
#include <vector>

#include "odamot/control_t.hpp"
#include "odamot/features_t.hpp"
#include "odamot/flow_t.hpp"
#include "odamot/header_t.hpp"
#include "odamot/image_t.hpp"
#include "odamot/model_set_t.hpp"
#include "odamot/module_status_t.hpp"
#include "odamot/sample_set_t.hpp"
#include "odamot/track_list_t.hpp"
#include "odamot/transport/message_codec.hpp"

namespace odamot::transport {
namespace {

[[noreturn]] void fail(const std::string& field, const std::string& what) {
  throw MessageError("field " + field + ": " + what);
}

std::string indexed(const std::string& field, std::size_t i) { return field + "[" + std::to_string(i) + "]"; }

void requireCount(const std::string& field, std::size_t actual, int64_t count, const std::string& count_field) {
  if (count < 0 || actual != static_cast<std::size_t>(count)) {
    fail(field, "has " + std::to_string(actual) + " elements but " + count_field + " is " + std::to_string(count));
  }
}

void requireFinite(const std::string& field, double value) {
  if (!std::isfinite(value)) {
    fail(field, "expected a finite number, got " + std::to_string(value));
  }
}

void requirePositive(const std::string& field, double value) {
  requireFinite(field, value);
  if (!(value > 0)) {
    fail(field, "expected > 0, got " + std::to_string(value));
  }
}

void requireNonNegative(const std::string& field, int64_t value) {
  if (value < 0) {
    fail(field, "expected >= 0, got " + std::to_string(value));
  }
}

// The per-element checks below name an element only once it fails: building
// "weights[i]" for every element cost about 1 us each, 30 ms for one ConvNet
// MODELS message, which every receiver and the publisher validate.
template <class Values>
void requireAllFinite(const std::string& field, const Values& values) {
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (!std::isfinite(values[i])) requireFinite(indexed(field, i), values[i]);
  }
}

template <class Box>
bool isValidBox(const Box& box, std::size_t length) {
  if (length != 4) return false;
  for (std::size_t k = 0; k < 4; ++k) {
    if (!std::isfinite(box[k])) return false;
  }
  return box[2] >= 0 && box[3] >= 0;
}

// x, y, w, h: finite, with a non-negative size.
template <class Box>
void requireBox(const std::string& field, const Box& box, std::size_t length) {
  if (length != 4) {
    fail(field, "expected 4 values (x, y, w, h), got " + std::to_string(length));
  }
  for (std::size_t k = 0; k < 4; ++k) {
    requireFinite(indexed(field, k), box[k]);
  }
  if (box[2] < 0 || box[3] < 0) {
    fail(field, "negative size " + std::to_string(box[2]) + " x " + std::to_string(box[3]));
  }
}

void requireBoxes(const std::string& field, const std::vector<std::vector<float>>& boxes, int32_t count,
                  const std::string& count_field) {
  requireCount(field, boxes.size(), count, count_field);
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    if (!isValidBox(boxes[i], boxes[i].size())) requireBox(indexed(field, i), boxes[i], boxes[i].size());
  }
}

// rows * cols * per_cell, checked for overflow against `size`.
void requireGridSize(const std::string& field, int64_t rows, int64_t cols, int64_t per_cell, int64_t size) {
  if (rows < 0 || cols < 0 || per_cell < 0 || rows * cols * per_cell != size) {
    fail(field, "is " + std::to_string(size) + " but rows x cols x " + std::to_string(per_cell) + " = " +
                    std::to_string(rows) + " x " + std::to_string(cols) + " x " + std::to_string(per_cell) + " = " +
                    std::to_string(rows * cols * per_cell));
  }
}

void validateLevel(const std::string& field, const feature_level_t& level) {
  requirePositive(field + ".cell_size", level.cell_size);
  requirePositive(field + ".scale", level.scale);
  if (level.rows <= 0 || level.cols <= 0 || level.channels <= 0) {
    fail(field, "expected a non-empty grid, got " + std::to_string(level.rows) + " x " + std::to_string(level.cols) +
                    " x " + std::to_string(level.channels));
  }
  requireCount(field + ".channel_scale", level.channel_scale.size(), level.channels, "channels");
  // A channel that is zero everywhere (e.g. fhog's truncation channel inside
  // the image) quantises with scale 0.
  for (std::size_t c = 0; c < level.channel_scale.size(); ++c) {
    if (std::isfinite(level.channel_scale[c]) && level.channel_scale[c] >= 0) continue;
    const std::string name = indexed(field + ".channel_scale", c);
    requireFinite(name, level.channel_scale[c]);
    fail(name, "expected >= 0, got " + std::to_string(level.channel_scale[c]));
  }
  requireGridSize(field + ".size", level.rows, level.cols, level.channels, level.size);
  requireCount(field + ".data", level.data.size(), level.size, "size");
}

void validateModel(const std::string& field, const linear_model_t& model) {
  if (model.dim <= 0) {
    fail(field + ".dim", "expected > 0, got " + std::to_string(model.dim));
  }
  requireCount(field + ".weights", model.weights.size(), model.dim, "dim");
  requireAllFinite(field + ".weights", model.weights);
  requireFinite(field + ".bias", model.bias);
  requireNonNegative(field + ".template_rows", model.template_rows);
  requireNonNegative(field + ".template_cols", model.template_cols);
  if (model.template_level < -1) {
    fail(field + ".template_level", "expected >= -1, got " + std::to_string(model.template_level));
  }
  const int64_t cells = int64_t{model.template_rows} * model.template_cols;
  if (cells > 0 && model.dim % cells != 0) {
    fail(field + ".dim", std::to_string(model.dim) + " is not a multiple of the template's " +
                             std::to_string(model.template_rows) + " x " + std::to_string(model.template_cols) +
                             " cells");
  }
}

void requireImageSize(int32_t width, int32_t height) {
  if (width <= 0 || height <= 0) {
    fail("image size", "expected positive, got " + std::to_string(width) + " x " + std::to_string(height));
  }
}

bool startsWith(const std::vector<uint8_t>& data, std::initializer_list<uint8_t> magic) {
  if (data.size() < magic.size()) {
    return false;
  }
  std::size_t i = 0;
  for (uint8_t b : magic) {
    if (data[i++] != b) {
      return false;
    }
  }
  return true;
}

}  // namespace

void validate(const header_t& header) {
  if (header.sequence.empty()) {
    fail("header.sequence", "is empty");
  }
  requireNonNegative("header.frame", header.frame);
  requireNonNegative("header.utime", header.utime);
}

void validate(const image_t& msg) {
  validate(msg.header);
  requireImageSize(msg.width, msg.height);
  requireCount("data", msg.data.size(), msg.size, "size");
  switch (msg.encoding) {
    case image_t::ENCODING_GRAY:
      requireGridSize("size", msg.height, msg.width, 1, msg.size);
      break;
    case image_t::ENCODING_BGR:
      requireGridSize("size", msg.height, msg.width, 3, msg.size);
      break;
    case image_t::ENCODING_PNG:
      if (!startsWith(msg.data, {0x89, 'P', 'N', 'G'})) {
        fail("data", "encoding is PNG but the bytes do not start with the PNG signature");
      }
      break;
    case image_t::ENCODING_JPEG:
      if (!startsWith(msg.data, {0xFF, 0xD8})) {
        fail("data", "encoding is JPEG but the bytes do not start with a JPEG SOI marker");
      }
      break;
    default:
      fail("encoding", "expected 0 (grey), 1 (BGR), 2 (PNG) or 3 (JPEG), got " + std::to_string(msg.encoding));
  }
}

void validate(const features_t& msg) {
  validate(msg.header);
  requireImageSize(msg.image_width, msg.image_height);
  requireBoxes("boxes", msg.boxes, msg.num_proposals, "num_proposals");
  requireCount("objectness", msg.objectness.size(), msg.num_proposals, "num_proposals");
  requireAllFinite("objectness", msg.objectness);
  requireCount("component", msg.component.size(), msg.num_proposals, "num_proposals");
  for (std::size_t i = 0; i < msg.component.size(); ++i) {
    if (msg.component[i] < -1) fail(indexed("component", i), "expected >= -1, got " + std::to_string(msg.component[i]));
  }
  if (msg.feature_kind.empty()) {
    fail("feature_kind", "is empty");
  }
  requireCount("levels", msg.levels.size(), msg.num_levels, "num_levels");
  for (std::size_t i = 0; i < msg.levels.size(); ++i) {
    validateLevel(indexed("levels", i), msg.levels[i]);
  }
}

void validate(const flow_t& msg) {
  validate(msg.header);
  if (msg.previous_frame != msg.header.frame - 1 && msg.previous_frame != -1) {
    fail("previous_frame", "expected " + std::to_string(msg.header.frame - 1) + " or -1 (first frame), got " +
                               std::to_string(msg.previous_frame));
  }
  requireImageSize(msg.image_width, msg.image_height);
  if (msg.step <= 0) {
    fail("step", "expected > 0, got " + std::to_string(msg.step));
  }
  requirePositive("scale", msg.scale);
  requireGridSize("size", msg.rows, msg.cols, 2, msg.size);
  requireCount("data", msg.data.size(), msg.size, "size");
}

void validate(const track_list_t& msg) {
  validate(msg.header);
  requireCount("tracks", msg.tracks.size(), msg.num_tracks, "num_tracks");
  std::set<int32_t> ids;
  for (std::size_t i = 0; i < msg.tracks.size(); ++i) {
    const track_t& t = msg.tracks[i];
    const std::string field = indexed("tracks", i);
    requireNonNegative(field + ".id", t.id);
    if (!ids.insert(t.id).second) {
      fail(field + ".id", "id " + std::to_string(t.id) + " appears twice in one frame");
    }
    if (t.state != track_t::STATE_TRACKED && t.state != track_t::STATE_LOST && t.state != track_t::STATE_ENDED) {
      fail(field + ".state", "expected 0 (tracked), 1 (lost) or 2 (ended), got " + std::to_string(t.state));
    }
    // The box of a lost target is meaningless (track_t.lcm), so only output boxes are checked.
    if (t.state != track_t::STATE_LOST) {
      requireBox(field + ".box", t.box, 4);
    }
    requireFinite(field + ".score", t.score);
    if (t.score < 0 || t.score > 1) {
      fail(field + ".score", "expected a probability in [0, 1], got " + std::to_string(t.score));
    }
  }
}

void validate(const sample_set_t& msg) {
  validate(msg.header);
  requireCount("targets", msg.targets.size(), msg.num_targets, "num_targets");
  for (std::size_t i = 0; i < msg.targets.size(); ++i) {
    const target_samples_t& t = msg.targets[i];
    const std::string field = indexed("targets", i);
    requireNonNegative(field + ".target_id", t.target_id);
    requireBoxes(field + ".positives", t.positives, t.num_positives, "num_positives");
    requireBoxes(field + ".negatives", t.negatives, t.num_negatives, "num_negatives");
  }
}

void validate(const model_set_t& msg) {
  validate(msg.header);
  if (msg.feature_kind.empty()) {
    fail("feature_kind", "is empty");
  }
  requireCount("category", msg.category.size(), msg.num_components, "num_components");
  requireNonNegative("category_count", msg.category_count);
  for (std::size_t i = 0; i < msg.category.size(); ++i) {
    validateModel(indexed("category", i), msg.category[i]);
  }
  requireCount("targets", msg.targets.size(), msg.num_targets, "num_targets");
  for (std::size_t i = 0; i < msg.targets.size(); ++i) {
    validateModel(indexed("targets", i), msg.targets[i]);
  }
}

void validate(const module_status_t& msg) {
  if (msg.module.empty()) {
    fail("module", "is empty");
  }
  if (msg.state < module_status_t::STATE_STARTING || msg.state > module_status_t::STATE_FAILED) {
    fail("state", "expected 0..3, got " + std::to_string(msg.state));
  }
  requireFinite("processing_ms", msg.processing_ms);
  requireFinite("input_lag_ms", msg.input_lag_ms);
  requireNonNegative("frames_processed", msg.frames_processed);
  requireNonNegative("frames_dropped", msg.frames_dropped);
  requireNonNegative("errors", msg.errors);
  requireNonNegative("corrupt_frames", msg.corrupt_frames);
}

void validate(const control_t& msg) {
  validate(msg.header);
  if (msg.kind < control_t::KIND_END_OF_SEQUENCE || msg.kind > control_t::KIND_RESEND) {
    fail("kind",
         "expected 1 (end of sequence), 2 (ACK), 3 (frame skipped) or 4 (re-send), got " + std::to_string(msg.kind));
  }
  if (msg.sender.empty()) {
    fail("sender", "is empty");
  }
}

}  // namespace odamot::transport
