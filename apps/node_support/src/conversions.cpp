#include "odamot/nodes/conversions.hpp"

#include <cmath>
#include <cstdint>
#include <set>
#include <stdexcept>

#include "odamot/transport/message_codec.hpp"

namespace odamot::nodes {
namespace {

using transport::MessageError;

// TRACKS carries tracking::TrackState as its integer value.
static_assert(static_cast<int8_t>(tracking::TrackState::kTracked) == track_t::STATE_TRACKED);
static_assert(static_cast<int8_t>(tracking::TrackState::kLost) == track_t::STATE_LOST);
static_assert(static_cast<int8_t>(tracking::TrackState::kEnded) == track_t::STATE_ENDED);

std::vector<float> toFloats(const Box& b) {
  return {static_cast<float>(b.x), static_cast<float>(b.y), static_cast<float>(b.w), static_cast<float>(b.h)};
}

// The transport's validation has checked that every box has 4 finite values.
Box toBox(const std::vector<float>& v) { return {v[0], v[1], v[2], v[3]}; }

std::vector<std::vector<float>> toFloatBoxes(const std::vector<Box>& boxes) {
  std::vector<std::vector<float>> out;
  out.reserve(boxes.size());
  for (const Box& b : boxes) out.push_back(toFloats(b));
  return out;
}

std::vector<Box> toBoxes(const std::vector<std::vector<float>>& boxes) {
  std::vector<Box> out;
  out.reserve(boxes.size());
  for (const auto& b : boxes) out.push_back(toBox(b));
  return out;
}

linear_model_t toMessage(int id, const detector::LinearModel& model) {
  if (model.calibration) {
    throw std::invalid_argument("model " + std::to_string(id) +
                                " has a Platt calibration, which model_set_t cannot carry");
  }
  linear_model_t m;
  m.id = id;
  m.template_rows = model.geometry.rows;
  m.template_cols = model.geometry.cols;
  m.template_level = model.geometry.level;
  m.dim = static_cast<int32_t>(model.weights.size());
  m.weights.assign(model.weights.data(), model.weights.data() + model.weights.size());
  m.bias = model.bias;
  return m;
}

detector::LinearModel toLinearModel(const linear_model_t& m, const std::string& feature_kind) {
  detector::LinearModel model;
  model.feature_kind = feature_kind;
  model.geometry = {m.template_rows, m.template_cols, m.template_level};
  model.weights = Eigen::Map<const Eigen::VectorXd>(m.weights.data(), static_cast<Eigen::Index>(m.weights.size()));
  model.bias = m.bias;
  return model;
}

}  // namespace

header_t toMessage(const FrameHeader& header) {
  header_t h;
  h.utime = header.utime;
  h.sequence = header.sequence;
  h.frame = header.frame;
  return h;
}

FrameHeader toFrameHeader(const header_t& header) { return {header.utime, header.sequence, header.frame}; }

namespace {

// FEATURES(t) of `frame` but for its levels' values (data), which the caller
// copies or moves in.
features_t featuresMessageWithoutValues(const pipeline::FeatureFrame& frame) {
  const features::QuantizedMap& map = frame.quantized;
  if (map.image_width != frame.image_width || map.image_height != frame.image_height) {
    throw std::invalid_argument("FeatureFrame " + std::to_string(frame.header.frame) + ": image " +
                                std::to_string(frame.image_width) + " x " + std::to_string(frame.image_height) +
                                " but its map was computed on " + std::to_string(map.image_width) + " x " +
                                std::to_string(map.image_height));
  }
  features_t msg;
  msg.header = nodes::toMessage(frame.header);
  msg.image_width = frame.image_width;
  msg.image_height = frame.image_height;
  msg.num_proposals = static_cast<int32_t>(frame.proposals.size());
  msg.boxes.reserve(frame.proposals.size());
  msg.objectness.reserve(frame.proposals.size());
  msg.component.reserve(frame.proposals.size());
  for (const proposals::Proposal& p : frame.proposals) {
    msg.boxes.push_back(toFloats(p.box));
    msg.objectness.push_back(static_cast<float>(p.objectness));
    if (p.component < -1 || p.component > INT16_MAX) {
      throw std::invalid_argument("proposal component " + std::to_string(p.component) + " cannot travel as int16");
    }
    msg.component.push_back(static_cast<int16_t>(p.component));
  }
  msg.feature_kind = map.kind;
  msg.feature_params_hash = static_cast<int64_t>(map.params_hash);
  msg.num_levels = static_cast<int32_t>(map.levels.size());
  for (const features::QuantizedLevel& q : map.levels) {
    feature_level_t level;
    level.cell_size = q.cell_size;
    level.scale = q.scale;
    level.rows = q.rows;
    level.cols = q.cols;
    level.channels = q.channels;
    level.channel_scale = q.channel_scale;
    level.size = static_cast<int32_t>(q.data.size());
    msg.levels.push_back(std::move(level));
  }
  return msg;
}

}  // namespace

features_t toMessage(const pipeline::FeatureFrame& frame) {
  features_t msg = featuresMessageWithoutValues(frame);
  for (std::size_t i = 0; i < msg.levels.size(); ++i) msg.levels[i].data = frame.quantized.levels[i].data;
  return msg;
}

features_t toMessage(pipeline::FeatureFrame&& frame) {
  features_t msg = featuresMessageWithoutValues(frame);
  for (std::size_t i = 0; i < msg.levels.size(); ++i) msg.levels[i].data = std::move(frame.quantized.levels[i].data);
  return msg;
}

pipeline::FeatureFrame toFeatureFrame(const features_t& msg) {
  pipeline::FeatureFrame frame;
  frame.header = toFrameHeader(msg.header);
  frame.image_width = msg.image_width;
  frame.image_height = msg.image_height;
  frame.proposals.reserve(msg.boxes.size());
  for (std::size_t i = 0; i < msg.boxes.size(); ++i) {
    proposals::Proposal p;
    p.box = toBox(msg.boxes[i]);
    p.objectness = msg.objectness[i];
    p.component = msg.component[i];
    frame.proposals.push_back(p);
  }
  features::QuantizedMap& map = frame.quantized;
  map.kind = msg.feature_kind;
  map.params_hash = static_cast<uint64_t>(msg.feature_params_hash);
  map.image_width = msg.image_width;
  map.image_height = msg.image_height;
  for (const feature_level_t& level : msg.levels) {
    features::QuantizedLevel q;
    q.cell_size = level.cell_size;
    q.scale = level.scale;
    q.rows = level.rows;
    q.cols = level.cols;
    q.channels = level.channels;
    q.channel_scale = level.channel_scale;
    q.data = level.data;
    map.levels.push_back(std::move(q));
  }
  try {
    frame.decode();
  } catch (const std::exception& e) {
    throw MessageError(std::string("feature map does not decode: ") + e.what());
  }
  return frame;
}

flow_t toMessage(const pipeline::FlowFrame& frame, const cv::Size& image_size) {
  const flow::QuantizedFlow& q = frame.quantized;
  if (frame.previous_frame >= 0 && (q.image_width != image_size.width || q.image_height != image_size.height)) {
    throw std::invalid_argument("FlowFrame " + std::to_string(frame.header.frame) + ": flow computed on " +
                                std::to_string(q.image_width) + " x " + std::to_string(q.image_height) + ", image is " +
                                std::to_string(image_size.width) + " x " + std::to_string(image_size.height));
  }
  flow_t msg;
  msg.header = toMessage(frame.header);
  msg.previous_frame = frame.previous_frame;
  msg.image_width = image_size.width;
  msg.image_height = image_size.height;
  msg.step = q.step;
  msg.rows = q.rows;
  msg.cols = q.cols;
  msg.scale = q.scale;
  msg.size = static_cast<int32_t>(q.data.size());
  msg.data = q.data;
  return msg;
}

pipeline::FlowFrame toFlowFrame(const flow_t& msg) {
  pipeline::FlowFrame frame;
  frame.header = toFrameHeader(msg.header);
  frame.previous_frame = msg.previous_frame;
  // The first frame's message names only the image size; its field is empty.
  if (msg.previous_frame >= 0) {
    flow::QuantizedFlow& q = frame.quantized;
    q.image_width = msg.image_width;
    q.image_height = msg.image_height;
    q.step = msg.step;
    q.rows = msg.rows;
    q.cols = msg.cols;
    q.scale = msg.scale;
    q.data = msg.data;
  }
  try {
    frame.decode();
  } catch (const std::exception& e) {
    throw MessageError(std::string("flow field does not decode: ") + e.what());
  }
  return frame;
}

track_list_t toTrackList(const pipeline::TrackFrame& frame) {
  track_list_t msg;
  msg.header = toMessage(frame.header);
  msg.num_tracks = static_cast<int32_t>(frame.tracks.size());
  for (const tracking::TrackedObject& t : frame.tracks) {
    track_t m;
    m.id = t.id;
    const std::vector<float> box = toFloats(t.box);
    std::copy(box.begin(), box.end(), m.box);
    m.score = static_cast<float>(t.score);
    m.state = static_cast<int8_t>(t.state);
    msg.tracks.push_back(m);
  }
  return msg;
}

sample_set_t toSampleSet(const pipeline::TrackFrame& frame) {
  sample_set_t msg;
  msg.header = toMessage(frame.header);
  msg.num_targets = static_cast<int32_t>(frame.samples.size());
  for (const tracking::SampleBoxes& s : frame.samples) {
    target_samples_t m;
    m.target_id = s.target_id;
    m.is_new = s.is_new;
    m.has_ended = s.has_ended;
    m.component = s.component;
    m.num_positives = static_cast<int32_t>(s.positives.size());
    m.positives = toFloatBoxes(s.positives);
    m.num_negatives = static_cast<int32_t>(s.negatives.size());
    m.negatives = toFloatBoxes(s.negatives);
    msg.targets.push_back(std::move(m));
  }
  return msg;
}

pipeline::TrackFrame toTrackFrame(const track_list_t& tracks) {
  pipeline::TrackFrame frame;
  frame.header = toFrameHeader(tracks.header);
  for (const track_t& t : tracks.tracks) {
    frame.tracks.push_back(
        {t.id, Box{t.box[0], t.box[1], t.box[2], t.box[3]}, t.score, static_cast<tracking::TrackState>(t.state)});
  }
  return frame;
}

pipeline::TrackFrame toTrackFrame(const sample_set_t& samples) {
  pipeline::TrackFrame frame;
  frame.header = toFrameHeader(samples.header);
  std::set<int> ids;
  for (std::size_t i = 0; i < samples.targets.size(); ++i) {
    const target_samples_t& m = samples.targets[i];
    if (!ids.insert(m.target_id).second) {
      throw MessageError("field targets[" + std::to_string(i) + "].target_id: target " + std::to_string(m.target_id) +
                         " appears twice in one frame");
    }
    tracking::SampleBoxes s;
    s.target_id = m.target_id;
    s.is_new = m.is_new;
    s.has_ended = m.has_ended;
    s.component = m.component;
    s.positives = toBoxes(m.positives);
    s.negatives = toBoxes(m.negatives);
    frame.samples.push_back(std::move(s));
  }
  return frame;
}

pipeline::TrackFrame toTrackFrame(const track_list_t& tracks, const sample_set_t& samples) {
  if (!(toFrameHeader(tracks.header) == toFrameHeader(samples.header))) {
    throw MessageError("TRACKS of frame " + std::to_string(tracks.header.frame) + " and SAMPLES of frame " +
                       std::to_string(samples.header.frame) + " have different headers");
  }
  pipeline::TrackFrame frame = toTrackFrame(tracks);
  frame.samples = toTrackFrame(samples).samples;
  return frame;
}

model_set_t toMessage(const pipeline::ModelFrame& frame) {
  const tracking::AppearanceModels& models = frame.models;
  if (models.category.empty()) {
    throw std::invalid_argument("ModelFrame " + std::to_string(frame.header.frame) + " has no category model");
  }
  model_set_t msg;
  msg.header = toMessage(frame.header);
  msg.feature_kind = models.category.front().feature_kind;
  auto requireKind = [&](const detector::LinearModel& m, const std::string& which) {
    if (m.feature_kind != msg.feature_kind) {
      throw std::invalid_argument(which + " is a '" + m.feature_kind + "' model; the set is '" + msg.feature_kind +
                                  "' (model_set_t carries one feature kind)");
    }
  };
  msg.num_components = static_cast<int32_t>(models.category.size());
  for (std::size_t c = 0; c < models.category.size(); ++c) {
    requireKind(models.category[c], "component " + std::to_string(c));
    msg.category.push_back(toMessage(static_cast<int>(c), models.category[c]));
  }
  double count = 0;
  for (double n : frame.category_counts) count += n;
  msg.category_count = std::llround(count);
  msg.num_targets = static_cast<int32_t>(models.targets.size());
  for (const auto& [id, model] : models.targets) {
    requireKind(model, "target " + std::to_string(id));
    msg.targets.push_back(toMessage(id, model));
  }
  return msg;
}

pipeline::ModelFrame toModelFrame(const model_set_t& msg) {
  pipeline::ModelFrame frame;
  frame.header = toFrameHeader(msg.header);
  for (std::size_t c = 0; c < msg.category.size(); ++c) {
    if (msg.category[c].id != static_cast<int32_t>(c)) {
      throw MessageError("field category[" + std::to_string(c) + "].id: expected the component index " +
                         std::to_string(c) + ", got " + std::to_string(msg.category[c].id));
    }
    frame.models.category.push_back(toLinearModel(msg.category[c], msg.feature_kind));
  }
  for (std::size_t i = 0; i < msg.targets.size(); ++i) {
    const linear_model_t& m = msg.targets[i];
    if (!frame.models.targets.emplace(m.id, toLinearModel(m, msg.feature_kind)).second) {
      throw MessageError("field targets[" + std::to_string(i) + "].id: target " + std::to_string(m.id) +
                         " appears twice");
    }
  }
  return frame;
}

}  // namespace odamot::nodes
