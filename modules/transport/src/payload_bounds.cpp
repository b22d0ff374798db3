#include <cstring>
#include <string>

#include "odamot/transport/message_codec.hpp"

namespace odamot::transport::detail {
namespace {

// Walks an LCM payload as the generated decoder will (big-endian fields,
// strings as an int32 length with the NUL, then the bytes) and checks every
// array count and string length against the bytes left. The generated code
// resizes its vectors to a count before it reads a byte of the array, so a
// garbage count of 2^31 with a valid fingerprint would allocate gigabytes; it
// checks a string's length only from above, so a negative one overflows
// `length - 1` and copies gigabytes (both found by fuzzing:
// fuzz/corpus/lcm_messages/). Checked here, either is a MessageError.
class Cursor {
 public:
  Cursor(const void* data, std::size_t size, const char* type)
      : bytes_(static_cast<const uint8_t*>(data)), size_(size), type_(type) {}

  void skip(std::size_t n, const char* field) {
    need(n, field);
    pos_ += n;
  }
  int32_t i32(const char* field) {
    need(4, field);
    const uint8_t* b = bytes_ + pos_;
    pos_ += 4;
    return static_cast<int32_t>((uint32_t{b[0]} << 24) | (uint32_t{b[1]} << 16) | (uint32_t{b[2]} << 8) | b[3]);
  }
  void string(const char* field) {
    const int32_t length = i32(field);
    if (length < 1 || static_cast<std::size_t>(length) > size_ - pos_) {
      fail(field, "string length " + std::to_string(length) + " with " + std::to_string(size_ - pos_) + " bytes left");
    }
    pos_ += static_cast<std::size_t>(length);
  }
  // An array count, each element taking at least `element_bytes`.
  int32_t count(const char* field, std::size_t element_bytes) {
    const int32_t n = i32(field);
    if (n < 0 || static_cast<uint64_t>(n) * element_bytes > size_ - pos_) {
      fail(field, "count " + std::to_string(n) + " of elements of " + std::to_string(element_bytes) +
                      " bytes or more, but " + std::to_string(size_ - pos_) + " bytes are left");
    }
    return n;
  }

 private:
  void need(std::size_t n, const char* field) {
    if (size_ - pos_ < n) fail(field, "truncated payload");
  }
  [[noreturn]] void fail(const char* field, const std::string& what) const {
    throw MessageError(std::string("truncated or corrupt ") + type_ + " payload of " + std::to_string(size_) +
                       " bytes: field " + field + ": " + what);
  }

  const uint8_t* bytes_;
  std::size_t size_;
  const char* type_;
  std::size_t pos_ = 8;  // after the fingerprint
};

void header(Cursor& c) {
  c.skip(8, "header.utime");
  c.string("header.sequence");
  c.skip(4, "header.frame");
}

void featureLevel(Cursor& c) {
  c.skip(16, "levels[].cell_size..cols");
  c.skip(4ull * static_cast<std::size_t>(c.count("levels[].channels", 4)), "levels[].channel_scale");
  c.skip(2ull * static_cast<std::size_t>(c.count("levels[].size", 2)), "levels[].data");
}

void linearModel(Cursor& c) {
  c.skip(16, "model id and template");
  c.skip(8ull * static_cast<std::size_t>(c.count("model dim", 8)), "model weights");
  c.skip(8, "model bias");
}

void targetSamples(Cursor& c) {
  c.skip(10, "targets[].target_id..component");
  c.skip(16ull * static_cast<std::size_t>(c.count("targets[].num_positives", 16)), "targets[].positives");
  c.skip(16ull * static_cast<std::size_t>(c.count("targets[].num_negatives", 16)), "targets[].negatives");
}

}  // namespace

void checkArrayCounts(const char* type_name, const void* data, std::size_t size) {
  Cursor c(data, size, type_name);
  const std::string type = type_name;
  if (type == "image_t") {
    header(c);
    c.skip(9, "width, height, encoding");
    c.skip(static_cast<std::size_t>(c.count("size", 1)), "data");
  } else if (type == "features_t") {
    header(c);
    c.skip(8, "image size");
    const std::size_t proposals = static_cast<std::size_t>(c.count("num_proposals", 22));
    c.skip(22 * proposals, "boxes, objectness, component");
    c.string("feature_kind");
    c.skip(8, "feature_params_hash");
    const int32_t levels = c.count("num_levels", 24);
    for (int32_t i = 0; i < levels; ++i) featureLevel(c);
  } else if (type == "flow_t") {
    header(c);
    c.skip(28, "previous_frame..scale");
    c.skip(2ull * static_cast<std::size_t>(c.count("size", 2)), "data");
  } else if (type == "track_list_t") {
    header(c);
    c.skip(25ull * static_cast<std::size_t>(c.count("num_tracks", 25)), "tracks");
  } else if (type == "sample_set_t") {
    header(c);
    const int32_t targets = c.count("num_targets", 18);
    for (int32_t i = 0; i < targets; ++i) targetSamples(c);
  } else if (type == "model_set_t") {
    header(c);
    c.string("feature_kind");
    const int32_t components = c.count("num_components", 24);
    for (int32_t i = 0; i < components; ++i) linearModel(c);
    c.skip(8, "category_count");
    const int32_t targets = c.count("num_targets", 24);
    for (int32_t i = 0; i < targets; ++i) linearModel(c);
  } else if (type == "module_status_t") {
    header(c);
    c.string("module");
    c.skip(53, "wall_utime..corrupt_frames");
    c.string("last_error");
  } else if (type == "control_t") {
    header(c);
    c.skip(1, "kind");
    c.string("sender");
  } else if (type == "header_t") {
    header(c);
  }
}

}  // namespace odamot::transport::detail
