#pragma once

// A process's state after a frame, as a file: what a restarted tracker or
// learner loads to go on where it stopped (docs/operations.md, "Restart and
// resume"). The container is versioned and checked; what a node puts in the
// payload is its own business (its fields, in its order).
//
// File layout (integers little-endian):
//   "ODAMOTCK"             8 bytes, the magic
//   format version         u32, kCheckpointFormatVersion
//   kind                   string: the writer ("tracker", "learner")
//   profile fingerprint    u64: of the configuration that wrote it
//   sequence, frame        string, i32: the last frame whose outputs the state follows
//   payload size           u64
//   (kind to payload size are tagged fields, like the payload's)
//   payload                typed fields, each a one-byte tag then its value
//   checksum               u64, FNV-1a of every byte before it
// Strings and arrays carry a u64 count. The reader checks the magic, the
// version, every tag, every count against the bytes left, and the checksum:
// a truncated, corrupt or foreign file is a CheckpointError naming the file,
// the byte offset and the field, never a crash or a silent misread.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "odamot/common/error.hpp"

namespace odamot {

inline constexpr uint32_t kCheckpointFormatVersion = 1;

class CheckpointError : public InputError {
 public:
  explicit CheckpointError(const std::string& what) : InputError(what) {}
};

struct CheckpointHeader {
  std::string kind;
  uint64_t profile_fingerprint = 0;
  std::string sequence;
  int32_t frame = -1;
};

// Builds a payload field by field.
class CheckpointWriter {
 public:
  void u8(uint8_t value);
  void i32(int32_t value);
  void i64(int64_t value);
  void u64(uint64_t value);
  void f64(double value);
  void str(const std::string& value);
  void f64s(const double* values, std::size_t count);
  void f64s(const std::vector<double>& values) { f64s(values.data(), values.size()); }
  void i32s(const std::vector<int32_t>& values);
  void bytes(const std::vector<uint8_t>& values);

  const std::vector<uint8_t>& payload() const { return payload_; }

 private:
  void tag(uint8_t t);
  void raw(const void* data, std::size_t size);
  // A tagged value; a tagged u64 count and `count` elements.
  template <class T>
  void scalar(uint8_t t, T value);
  template <class T>
  void array(uint8_t t, const T* values, std::size_t count);
  std::vector<uint8_t> payload_;
};

// Reads a payload back in the order it was written. Every read names the
// field it expects, which errors repeat.
class CheckpointReader {
 public:
  CheckpointReader(std::vector<uint8_t> payload, std::string origin, std::size_t file_offset = 0);

  uint8_t u8(const char* field);
  int32_t i32(const char* field);
  int64_t i64(const char* field);
  uint64_t u64(const char* field);
  double f64(const char* field);
  std::string str(const char* field);
  std::vector<double> f64s(const char* field);
  std::vector<int32_t> i32s(const char* field);
  std::vector<uint8_t> bytes(const char* field);
  // An i32 within [min, max].
  int32_t i32(const char* field, int32_t min, int32_t max);

  bool atEnd() const { return pos_ == payload_.size(); }
  // Bytes read so far.
  std::size_t offset() const { return pos_; }
  // Throws unless every byte was read (a payload of a newer or other writer).
  void finish() const;
  // Throws a CheckpointError at the current offset.
  [[noreturn]] void fail(const char* field, const std::string& what) const;

 private:
  void expectTag(uint8_t t, const char* field);
  void raw(void* out, std::size_t size, const char* field);
  uint64_t count(std::size_t element_size, const char* field);
  // The read counterparts of CheckpointWriter::scalar and ::array.
  template <class T>
  T scalar(uint8_t t, const char* field);
  template <class Container>
  Container array(uint8_t t, const char* field);

  std::vector<uint8_t> payload_;
  std::string origin_;
  std::size_t file_offset_;
  std::size_t pos_ = 0;
};

struct Checkpoint {
  CheckpointHeader header;
  CheckpointReader payload;
};

// The file's bytes for `header` and `payload`.
std::vector<uint8_t> encodeCheckpoint(const CheckpointHeader& header, const std::vector<uint8_t>& payload);
// Checks and splits a checkpoint; `origin` names it in errors (a path).
Checkpoint decodeCheckpoint(const uint8_t* data, std::size_t size, const std::string& origin);

// Writes atomically: a temporary file beside `path`, flushed to disk, then
// renamed over it, so a process killed mid-write leaves the previous
// checkpoint whole. Creates missing folders. Throws InputError on failure.
void writeCheckpointFile(const std::string& path, const CheckpointHeader& header, const std::vector<uint8_t>& payload);
// Throws CheckpointError (file missing, unreadable, corrupt).
Checkpoint readCheckpointFile(const std::string& path);

}  // namespace odamot
