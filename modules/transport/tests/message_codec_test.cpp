#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "odamot/features_t.hpp"
#include "odamot/flow_t.hpp"
#include "odamot/image_t.hpp"
#include "odamot/model_set_t.hpp"
#include "odamot/module_status_t.hpp"
#include "odamot/track_list_t.hpp"
#include "odamot/transport/message_codec.hpp"
#include "odamot/transport/validate.hpp"
#include "odamot_test/messages.hpp"

namespace odamot::transport {
namespace {

using ::testing::HasSubstr;

using odamot::testing::frameHeader;

image_t grayImage(int width, int height) { return odamot::testing::rawImage(frameHeader("0017", 3), width, height); }

features_t smallFeatures() {
  features_t msg;
  msg.header = frameHeader("0017", 3);
  msg.image_width = 64;
  msg.image_height = 32;
  msg.num_proposals = 2;
  msg.boxes = {{1, 2, 10, 20}, {5, 5, 8, 8}};
  msg.objectness = {0.5f, -1.0f};
  msg.component = {-1, 2};
  msg.feature_kind = "fhog";
  msg.num_levels = 1;
  feature_level_t level;
  level.cell_size = 8;
  level.scale = 1;
  level.rows = 4;
  level.cols = 8;
  level.channels = 2;
  level.channel_scale = {0.01f, 0.02f};
  level.size = 4 * 8 * 2;
  level.data.assign(64, 1);
  msg.levels = {level};
  return msg;
}

template <class Msg>
std::string decodeError(const std::vector<uint8_t>& bytes) {
  try {
    decodeMessage<Msg>(bytes.data(), bytes.size());
  } catch (const MessageError& e) {
    return e.what();
  }
  return "";
}

template <class Msg>
std::string validationError(const Msg& msg) {
  try {
    validate(msg);
  } catch (const MessageError& e) {
    return e.what();
  }
  return "";
}

TEST(MessageCodec, RoundTrips) {
  const features_t sent = smallFeatures();
  const std::vector<uint8_t> bytes = encodeMessage(sent);
  const features_t got = decodeMessage<features_t>(bytes.data(), bytes.size());
  EXPECT_EQ(encodeMessage(got), bytes);
  EXPECT_EQ(got.boxes[1][2], 8.0f);
}

TEST(MessageCodec, EveryFailureSaysWhatWasWrong) {
  const std::vector<uint8_t> image = encodeMessage(grayImage(4, 2));
  EXPECT_THAT(decodeError<image_t>({1, 2, 3}), HasSubstr("3 bytes is too short for an image_t"));
  // An image on a channel that expects features.
  EXPECT_THAT(decodeError<features_t>(image), HasSubstr("is not features_t's 0x"));
  std::vector<uint8_t> truncated(image.begin(), image.end() - 3);
  EXPECT_THAT(decodeError<image_t>(truncated), HasSubstr("truncated or corrupt image_t payload"));
  std::vector<uint8_t> longer = image;
  longer.push_back(0);
  EXPECT_THAT(decodeError<image_t>(longer), HasSubstr("1 bytes after the message's end"));
  // A negative data size (byte 8 + header + 4 + 4 + 1 starts `size`).
  std::vector<uint8_t> negative = image;
  const std::size_t size_at = image.size() - 8 - 4;
  negative[size_at] = 0xFF;
  EXPECT_THAT(decodeError<image_t>(negative), HasSubstr("image_t payload"));
}

TEST(MessageCodec, ACountBeyondThePayloadIsRefusedBeforeAnythingIsAllocated) {
  // features_t with 2^31 - 1 proposals announced in a small payload: the
  // generated decoder would resize its vectors to that first (fuzzing found
  // it: fuzz/corpus/lcm_messages/).
  features_t f = smallFeatures();
  f.num_proposals = 0;
  f.boxes.clear();
  f.objectness.clear();
  f.component.clear();
  std::vector<uint8_t> bytes = encodeMessage(f);
  // num_proposals follows the fingerprint, the header and the image size.
  const std::size_t at = 8 + 8 + 4 + f.header.sequence.size() + 1 + 4 + 8;
  ASSERT_EQ(bytes[at + 3], 0);
  bytes[at] = 0x7F;
  bytes[at + 1] = bytes[at + 2] = bytes[at + 3] = 0xFF;
  EXPECT_THAT(decodeError<features_t>(bytes), HasSubstr("field num_proposals: count 2147483647"));
  f = smallFeatures();
  std::vector<uint8_t> whole = encodeMessage(f);
  for (std::size_t cut = 8; cut < whole.size(); ++cut) {
    EXPECT_THAT(decodeError<features_t>(std::vector<uint8_t>(whole.begin(), whole.begin() + cut)),
                HasSubstr("features_t payload"))
        << cut;
  }
}

TEST(MessageCodec, ANegativeStringLengthIsRefusedBeforeItIsCopied) {
  // The generated decoder checks a string's length only from above; -2^31
  // overflowed `length - 1` and copied gigabytes (fuzzing found it:
  // fuzz/corpus/lcm_messages/status-string-length-negative-crash).
  module_status_t status;
  status.header.sequence = "vtest";
  status.module = "tracker";
  status.last_error = "";
  std::vector<uint8_t> bytes = encodeMessage(status);
  // last_error's length is the payload's last int32 but its one NUL byte.
  const std::size_t at = bytes.size() - 1 - 4;
  ASSERT_EQ(bytes[at + 3], 1);
  bytes[at] = 0x80;
  bytes[at + 1] = bytes[at + 2] = bytes[at + 3] = 0x00;
  EXPECT_THAT(decodeError<module_status_t>(bytes), HasSubstr("field last_error: string length -2147483648"));
  bytes[at] = 0;
  EXPECT_THAT(decodeError<module_status_t>(bytes), HasSubstr("field last_error: string length 0"));
}

TEST(Validate, AcceptsWellFormedMessages) {
  EXPECT_EQ(validationError(grayImage(4, 2)), "");
  EXPECT_EQ(validationError(smallFeatures()), "");
}

TEST(Validate, ImageSizesMustMatchTheEncoding) {
  image_t msg = grayImage(4, 2);
  msg.encoding = image_t::ENCODING_BGR;
  EXPECT_THAT(validationError(msg), HasSubstr("field size: is 8 but rows x cols x 3"));
  msg.encoding = image_t::ENCODING_PNG;
  EXPECT_THAT(validationError(msg), HasSubstr("PNG signature"));
  msg.encoding = 9;
  EXPECT_THAT(validationError(msg), HasSubstr("field encoding: expected 0 (grey)"));
  msg = grayImage(4, 2);
  msg.size = 9;
  EXPECT_THAT(validationError(msg), HasSubstr("field data: has 8 elements but size is 9"));
  msg = grayImage(4, 2);
  msg.header.sequence.clear();
  EXPECT_THAT(validationError(msg), HasSubstr("header.sequence: is empty"));
}

TEST(Validate, FeaturesMustBeFiniteAndConsistent) {
  features_t msg = smallFeatures();
  msg.boxes[1][0] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THAT(validationError(msg), HasSubstr("field boxes[1][0]: expected a finite number, got nan"));
  msg = smallFeatures();
  msg.num_proposals = 3;
  EXPECT_THAT(validationError(msg), HasSubstr("field boxes: has 2 elements but num_proposals is 3"));
  msg = smallFeatures();
  msg.boxes[0][3] = -1;
  EXPECT_THAT(validationError(msg), HasSubstr("boxes[0]: negative size"));
  msg = smallFeatures();
  msg.levels[0].channel_scale[1] = std::numeric_limits<float>::infinity();
  EXPECT_THAT(validationError(msg), HasSubstr("levels[0].channel_scale[1]: expected a finite number"));
  msg = smallFeatures();
  msg.levels[0].channel_scale[0] = -0.5f;
  EXPECT_THAT(validationError(msg), HasSubstr("field levels[0].channel_scale[0]: expected >= 0, got -0.5"));
  msg = smallFeatures();
  msg.boxes[1].pop_back();
  EXPECT_THAT(validationError(msg), HasSubstr("field boxes[1]: expected 4 values (x, y, w, h), got 3"));
  msg = smallFeatures();
  msg.objectness[1] = std::numeric_limits<float>::infinity();
  EXPECT_THAT(validationError(msg), HasSubstr("field objectness[1]: expected a finite number, got inf"));
  msg = smallFeatures();
  msg.levels[0].rows = 5;
  EXPECT_THAT(validationError(msg), HasSubstr("levels[0].size: is 64 but rows x cols x 2 = 5 x 8 x 2 = 80"));
}

TEST(Validate, FlowTracksAndModels) {
  flow_t flow = odamot::testing::smallFlow(frameHeader("s", 5));
  flow.previous_frame = 3;
  EXPECT_THAT(validationError(flow), HasSubstr("previous_frame: expected 4 or -1"));
  flow.previous_frame = 4;
  EXPECT_EQ(validationError(flow), "");

  track_list_t tracks;
  tracks.header = frameHeader("s", 5);
  tracks.num_tracks = 2;
  tracks.tracks.resize(2);
  tracks.tracks[0] = {1, {0, 0, 5, 5}, 0.9f, track_t::STATE_TRACKED};
  tracks.tracks[1] = {2, {NAN, 0, 5, 5}, 0.1f, track_t::STATE_LOST};
  EXPECT_EQ(validationError(tracks), "");
  tracks.tracks[1].state = track_t::STATE_TRACKED;
  EXPECT_THAT(validationError(tracks), HasSubstr("tracks[1].box[0]: expected a finite number"));
  tracks.tracks[1] = {1, {0, 0, 5, 5}, 0.1f, track_t::STATE_TRACKED};
  EXPECT_THAT(validationError(tracks), HasSubstr("id 1 appears twice"));
  tracks.tracks[1] = {2, {0, 0, 5, 5}, 1.5f, track_t::STATE_TRACKED};
  EXPECT_THAT(validationError(tracks), HasSubstr("score: expected a probability in [0, 1]"));

  model_set_t models;
  models.header = frameHeader("s", 5);
  models.category_count = 1;
  models.num_targets = 0;
  models.feature_kind = "fhog";
  models.num_components = 1;
  linear_model_t w;
  w.id = 0;
  w.template_rows = 2;
  w.template_cols = 2;
  w.template_level = -1;
  w.dim = 8;
  w.weights.assign(8, 0.5);
  w.bias = 0;
  models.category = {w};
  EXPECT_EQ(validationError(models), "");
  models.category[0].weights[3] = std::nan("");
  EXPECT_THAT(validationError(models), HasSubstr("category[0].weights[3]: expected a finite number"));
  models.category[0] = w;
  models.category[0].dim = 6;
  models.category[0].weights.resize(6);
  EXPECT_THAT(validationError(models), HasSubstr("6 is not a multiple of the template's 2 x 2 cells"));
}

}  // namespace
}  // namespace odamot::transport
