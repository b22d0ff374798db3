#pragma once

// Valid messages of the process graph, the smallest that pass
// transport::validate, for the tests to start from (and to break on purpose).

#include <cstdint>
#include <string>
#include <vector>

#include "odamot/features_t.hpp"
#include "odamot/flow_t.hpp"
#include "odamot/header_t.hpp"
#include "odamot/image_t.hpp"
#include "odamot/track_list_t.hpp"

namespace odamot::testing {

// Frame `frame` of `sequence` at 10 Hz: utime is frame x 100 ms.
inline header_t frameHeader(const std::string& sequence, int frame) {
  header_t h;
  h.sequence = sequence;
  h.frame = frame;
  h.utime = int64_t{frame} * 100000;
  return h;
}

// A raw image of `width` x `height`, every byte `value`: grey (1 byte a
// pixel) or BGR (3).
inline image_t rawImage(const header_t& header, int width, int height, uint8_t value = 7, bool bgr = false) {
  image_t msg;
  msg.header = header;
  msg.width = width;
  msg.height = height;
  msg.encoding = bgr ? image_t::ENCODING_BGR : image_t::ENCODING_GRAY;
  msg.size = width * height * (bgr ? 3 : 1);
  msg.data.assign(static_cast<std::size_t>(msg.size), value);
  return msg;
}

// FEATURES of a `width` x `height` image with one proposal and no feature map.
inline features_t proposalFeatures(const header_t& header, int width = 32, int height = 16) {
  features_t msg;
  msg.header = header;
  msg.image_width = width;
  msg.image_height = height;
  msg.num_proposals = 1;
  msg.boxes = {{1, 1, 4, 4}};
  msg.objectness = {0.5f};
  msg.component = {-1};
  msg.feature_kind = "fhog";
  msg.num_levels = 0;
  return msg;
}

// FLOW of a 32 x 16 image from the frame before: a 1 x 2 grid of 16-pixel blocks.
inline flow_t smallFlow(const header_t& header) {
  flow_t msg;
  msg.header = header;
  msg.previous_frame = header.frame - 1;
  msg.image_width = 32;
  msg.image_height = 16;
  msg.step = 16;
  msg.rows = 1;
  msg.cols = 2;
  msg.scale = 1.0f / 64;
  msg.size = 4;
  msg.data = {1, 2, 3, 4};
  return msg;
}

inline track_t track(int id, float x, float y, float w, float h, int8_t state = track_t::STATE_TRACKED) {
  track_t t;
  t.id = id;
  t.box[0] = x;
  t.box[1] = y;
  t.box[2] = w;
  t.box[3] = h;
  t.score = 0.9f;
  t.state = state;
  return t;
}

inline track_list_t trackList(const std::string& sequence, int frame, std::vector<track_t> tracks) {
  track_list_t msg;
  msg.header = frameHeader(sequence, frame);
  msg.num_tracks = static_cast<int32_t>(tracks.size());
  msg.tracks = std::move(tracks);
  return msg;
}

}  // namespace odamot::testing
