#include <cstdint>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "odamot/control_t.hpp"
#include "odamot/features_t.hpp"
#include "odamot/flow_t.hpp"
#include "odamot/image_t.hpp"
#include "odamot/model_set_t.hpp"
#include "odamot/module_status_t.hpp"
#include "odamot/sample_set_t.hpp"
#include "odamot/track_list_t.hpp"

namespace {

odamot::header_t header(int frame) {
  odamot::header_t h;
  h.utime = 100000LL * frame;
  h.sequence = "0017";
  h.frame = frame;
  return h;
}

template <class T>
std::vector<uint8_t> encode(const T& msg) {
  std::vector<uint8_t> buf(msg.getEncodedSize());
  EXPECT_EQ(msg.encode(buf.data(), 0, static_cast<int>(buf.size())), static_cast<int>(buf.size()));
  return buf;
}

// Encodes, decodes, and checks the decoded message encodes to the same bytes;
// returns the decoded message for field checks.
template <class T>
T roundTrip(const T& msg) {
  const std::vector<uint8_t> bytes = encode(msg);
  T decoded;
  EXPECT_EQ(decoded.decode(bytes.data(), 0, static_cast<int>(bytes.size())), static_cast<int>(bytes.size()));
  EXPECT_EQ(encode(decoded), bytes);
  // A truncated payload must be refused, not read past its end.
  T partial;
  EXPECT_LT(partial.decode(bytes.data(), 0, static_cast<int>(bytes.size()) - 1), 0);
  return decoded;
}

TEST(LcmTypes, ImageRoundTrips) {
  odamot::image_t m;
  m.header = header(3);
  m.width = 4;
  m.height = 2;
  m.encoding = odamot::image_t::ENCODING_BGR;
  m.data.resize(24);
  for (int i = 0; i < 24; ++i) m.data[i] = static_cast<uint8_t>(i * 7);
  m.size = 24;
  const auto d = roundTrip(m);
  EXPECT_EQ(d.header.sequence, "0017");
  EXPECT_EQ(d.header.frame, 3);
  EXPECT_EQ(d.header.utime, 300000);
  EXPECT_EQ(d.data, m.data);
}

TEST(LcmTypes, FeaturesRoundTrip) {
  odamot::features_t m;
  m.header = header(5);
  m.image_width = 1242;
  m.image_height = 375;
  m.num_proposals = 2;
  m.boxes = {{1, 2, 30, 40}, {5.5f, 6.25f, 70, 80}};
  m.objectness = {0.5f, -1.25f};
  m.component = {-1, 3};
  m.feature_kind = "fhog";
  m.feature_params_hash = 0x1234567890LL;
  odamot::feature_level_t level;
  level.cell_size = 8;
  level.scale = 1;
  level.rows = 2;
  level.cols = 3;
  level.channels = 2;
  level.channel_scale = {0.01f, 0.5f};
  level.size = 12;
  level.data = {1, -2, 3, -4, 5, -6, 7, -8, 9, -10, 32767, -32767};
  m.num_levels = 1;
  m.levels = {level};
  const auto d = roundTrip(m);
  EXPECT_EQ(d.boxes[1][1], 6.25f);
  EXPECT_EQ(d.component[1], 3);
  EXPECT_EQ(d.levels[0].data[10], 32767);
  EXPECT_EQ(d.levels[0].channel_scale[1], 0.5f);
}

TEST(LcmTypes, FlowRoundTrips) {
  odamot::flow_t m;
  m.header = header(1);
  m.previous_frame = 0;
  m.image_width = 16;
  m.image_height = 8;
  m.step = 4;
  m.rows = 2;
  m.cols = 4;
  m.scale = 1.0f / 64;
  m.size = 16;
  for (int i = 0; i < 16; ++i) m.data.push_back(static_cast<int16_t>(i * 100 - 800));
  EXPECT_EQ(roundTrip(m).data, m.data);
}

TEST(LcmTypes, TrackListRoundTrips) {
  odamot::track_list_t m;
  m.header = header(9);
  odamot::track_t t;
  t.id = 7;
  t.box[0] = 1;
  t.box[1] = 2;
  t.box[2] = 3;
  t.box[3] = 4;
  t.score = 0.75f;
  t.state = odamot::track_t::STATE_LOST;
  m.tracks = {t, t};
  m.tracks[1].id = 8;
  m.num_tracks = 2;
  const auto d = roundTrip(m);
  EXPECT_EQ(d.tracks[1].id, 8);
  EXPECT_EQ(d.tracks[0].state, int8_t{odamot::track_t::STATE_LOST});
}

TEST(LcmTypes, SampleSetRoundTrips) {
  odamot::sample_set_t m;
  m.header = header(2);
  odamot::target_samples_t s;
  s.target_id = 3;
  s.is_new = true;
  s.has_ended = false;
  s.component = 1;
  s.positives = {{1, 2, 3, 4}};
  s.num_positives = 1;
  s.negatives = {{5, 6, 7, 8}, {9, 10, 11, 12}};
  s.num_negatives = 2;
  m.targets = {s};
  m.num_targets = 1;
  const auto d = roundTrip(m);
  EXPECT_TRUE(d.targets[0].is_new);
  EXPECT_EQ(d.targets[0].negatives[1][2], 11);
}

TEST(LcmTypes, ModelSetRoundTrips) {
  odamot::model_set_t m;
  m.header = header(4);
  m.feature_kind = "fhog";
  odamot::linear_model_t w;
  w.id = 0;
  w.template_rows = 1;
  w.template_cols = 1;
  w.template_level = 1;
  w.dim = 3;
  w.weights = {0.1, -0.2, 1e-9};
  w.bias = -1.5;
  m.category = {w};
  m.num_components = 1;
  m.category_count = 12;
  w.id = 42;
  m.targets = {w};
  m.num_targets = 1;
  const auto d = roundTrip(m);
  EXPECT_EQ(d.targets[0].id, 42);
  EXPECT_EQ(d.category[0].weights[2], 1e-9);
  EXPECT_EQ(d.category[0].template_level, 1);
  EXPECT_EQ(d.category_count, 12);
}

TEST(LcmTypes, StatusAndControlRoundTrip) {
  odamot::module_status_t s;
  s.header = header(11);
  s.module = "tracker";
  s.wall_utime = 1;
  s.state = odamot::module_status_t::STATE_RUNNING;
  s.processing_ms = 12.5f;
  s.input_lag_ms = 3;
  s.queue_depth = 2;
  s.frames_processed = 11;
  s.frames_dropped = 0;
  s.errors = 1;
  s.last_error = "FEATURES: truncated payload";
  EXPECT_EQ(roundTrip(s).last_error, s.last_error);
  odamot::control_t c;
  c.header = header(144);
  c.kind = odamot::control_t::KIND_END_OF_SEQUENCE;
  c.sender = "player";
  EXPECT_EQ(roundTrip(c).kind, int8_t{odamot::control_t::KIND_END_OF_SEQUENCE});
}

TEST(LcmTypes, FingerprintsMatchTheRecordedList) {
  const std::map<std::string, int64_t> now{
      {"control_t", odamot::control_t::getHash()},
      {"feature_level_t", odamot::feature_level_t::getHash()},
      {"features_t", odamot::features_t::getHash()},
      {"flow_t", odamot::flow_t::getHash()},
      {"header_t", odamot::header_t::getHash()},
      {"image_t", odamot::image_t::getHash()},
      {"linear_model_t", odamot::linear_model_t::getHash()},
      {"model_set_t", odamot::model_set_t::getHash()},
      {"module_status_t", odamot::module_status_t::getHash()},
      {"sample_set_t", odamot::sample_set_t::getHash()},
      {"target_samples_t", odamot::target_samples_t::getHash()},
      {"track_list_t", odamot::track_list_t::getHash()},
      {"track_t", odamot::track_t::getHash()},
  };
  std::ostringstream current;
  for (const auto& [name, hash] : now) current << name << " 0x" << std::hex << static_cast<uint64_t>(hash) << "\n";

  std::ifstream in(ODAMOT_FINGERPRINTS_FILE);
  ASSERT_TRUE(in) << "cannot read " << ODAMOT_FINGERPRINTS_FILE;
  std::map<std::string, int64_t> recorded;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    std::string name, hex;
    fields >> name >> hex;
    recorded[name] = static_cast<int64_t>(std::stoull(hex, nullptr, 16));
  }
  EXPECT_EQ(recorded, now) << "A message schema changed. If deliberate, review the change and replace the "
                              "entries in lcmtypes/fingerprints.txt with:\n"
                           << current.str();
}

}  // namespace
