#include "odamot/common/checkpoint.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <utility>

#include "odamot/common/fingerprint.hpp"

namespace odamot {
namespace {

namespace fs = std::filesystem;

constexpr char kMagic[8] = {'O', 'D', 'A', 'M', 'O', 'T', 'C', 'K'};
// Larger files are refused before they are read: no node state comes near it.
constexpr std::size_t kMaxCheckpointBytes = std::size_t{1} << 30;

// Field tags: the type of the value that follows.
enum Tag : uint8_t {
  kU8 = 1,
  kI32 = 2,
  kI64 = 3,
  kU64 = 4,
  kF64 = 5,
  kString = 6,
  kF64s = 7,
  kI32s = 8,
  kBytes = 9,
};

const char* tagName(uint8_t t) {
  switch (t) {
    case kU8:
      return "u8";
    case kI32:
      return "i32";
    case kI64:
      return "i64";
    case kU64:
      return "u64";
    case kF64:
      return "f64";
    case kString:
      return "string";
    case kF64s:
      return "f64 array";
    case kI32s:
      return "i32 array";
    case kBytes:
      return "byte array";
    default:
      return "unknown tag";
  }
}

template <class T>
void appendLittleEndian(std::vector<uint8_t>& out, T value) {
  uint8_t bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  // Every supported build host is little-endian; the layout says so, too.
  static_assert(sizeof(T) <= 8);
  out.insert(out.end(), bytes, bytes + sizeof(T));
}

}  // namespace

void CheckpointWriter::tag(uint8_t t) { payload_.push_back(t); }

void CheckpointWriter::raw(const void* data, std::size_t size) {
  const auto* p = static_cast<const uint8_t*>(data);
  payload_.insert(payload_.end(), p, p + size);
}

template <class T>
void CheckpointWriter::scalar(uint8_t t, T value) {
  tag(t);
  appendLittleEndian(payload_, value);
}

template <class T>
void CheckpointWriter::array(uint8_t t, const T* values, std::size_t count) {
  tag(t);
  appendLittleEndian(payload_, static_cast<uint64_t>(count));
  raw(values, count * sizeof(T));
}

void CheckpointWriter::u8(uint8_t value) { scalar(kU8, value); }
void CheckpointWriter::i32(int32_t value) { scalar(kI32, value); }
void CheckpointWriter::i64(int64_t value) { scalar(kI64, value); }
void CheckpointWriter::u64(uint64_t value) { scalar(kU64, value); }
void CheckpointWriter::f64(double value) { scalar(kF64, value); }
void CheckpointWriter::str(const std::string& value) { array(kString, value.data(), value.size()); }
void CheckpointWriter::f64s(const double* values, std::size_t count) { array(kF64s, values, count); }
void CheckpointWriter::i32s(const std::vector<int32_t>& values) { array(kI32s, values.data(), values.size()); }
void CheckpointWriter::bytes(const std::vector<uint8_t>& values) { array(kBytes, values.data(), values.size()); }

CheckpointReader::CheckpointReader(std::vector<uint8_t> payload, std::string origin, std::size_t file_offset)
    : payload_(std::move(payload)), origin_(std::move(origin)), file_offset_(file_offset) {}

void CheckpointReader::fail(const char* field, const std::string& what) const {
  throw CheckpointError(origin_ + ": byte " + std::to_string(file_offset_ + pos_) + ", field '" + field + "': " + what);
}

void CheckpointReader::raw(void* out, std::size_t size, const char* field) {
  if (payload_.size() - pos_ < size) {
    fail(field, "needs " + std::to_string(size) + " bytes, " + std::to_string(payload_.size() - pos_) +
                    " left (truncated payload)");
  }
  if (size == 0) return;  // an empty array's data() may be null, which memcpy must not get
  std::memcpy(out, payload_.data() + pos_, size);
  pos_ += size;
}

void CheckpointReader::expectTag(uint8_t t, const char* field) {
  if (pos_ >= payload_.size()) fail(field, std::string("expected a ") + tagName(t) + ", the payload ended");
  const uint8_t got = payload_[pos_];
  if (got != t) {
    fail(field, std::string("expected a ") + tagName(t) + ", found a " + tagName(got) + " (tag " + std::to_string(got) +
                    "): written by another version of the node");
  }
  ++pos_;
}

uint64_t CheckpointReader::count(std::size_t element_size, const char* field) {
  uint64_t n = 0;
  raw(&n, sizeof n, field);
  const std::size_t left = payload_.size() - pos_;
  if (n > left / element_size) {
    fail(field, "announces " + std::to_string(n) + " elements of " + std::to_string(element_size) + " bytes, " +
                    std::to_string(left) + " bytes left");
  }
  return n;
}

template <class T>
T CheckpointReader::scalar(uint8_t t, const char* field) {
  expectTag(t, field);
  T v{};
  raw(&v, sizeof v, field);
  return v;
}

template <class Container>
Container CheckpointReader::array(uint8_t t, const char* field) {
  expectTag(t, field);
  using Element = typename Container::value_type;
  Container v(count(sizeof(Element), field), Element{});
  raw(v.data(), v.size() * sizeof(Element), field);
  return v;
}

uint8_t CheckpointReader::u8(const char* field) { return scalar<uint8_t>(kU8, field); }
int32_t CheckpointReader::i32(const char* field) { return scalar<int32_t>(kI32, field); }
int64_t CheckpointReader::i64(const char* field) { return scalar<int64_t>(kI64, field); }
uint64_t CheckpointReader::u64(const char* field) { return scalar<uint64_t>(kU64, field); }
double CheckpointReader::f64(const char* field) { return scalar<double>(kF64, field); }
std::string CheckpointReader::str(const char* field) { return array<std::string>(kString, field); }
std::vector<double> CheckpointReader::f64s(const char* field) { return array<std::vector<double>>(kF64s, field); }
std::vector<int32_t> CheckpointReader::i32s(const char* field) { return array<std::vector<int32_t>>(kI32s, field); }
std::vector<uint8_t> CheckpointReader::bytes(const char* field) { return array<std::vector<uint8_t>>(kBytes, field); }

int32_t CheckpointReader::i32(const char* field, int32_t min, int32_t max) {
  const int32_t v = i32(field);
  if (v < min || v > max) {
    pos_ -= sizeof(int32_t) + 1;
    fail(field, "expected " + std::to_string(min) + ".." + std::to_string(max) + ", got " + std::to_string(v));
  }
  return v;
}

void CheckpointReader::finish() const {
  if (!atEnd()) {
    throw CheckpointError(origin_ + ": " + std::to_string(payload_.size() - pos_) +
                          " payload bytes left after the last field (written by another version of the node)");
  }
}

std::vector<uint8_t> encodeCheckpoint(const CheckpointHeader& header, const std::vector<uint8_t>& payload) {
  std::vector<uint8_t> out(kMagic, kMagic + sizeof kMagic);
  appendLittleEndian(out, kCheckpointFormatVersion);
  CheckpointWriter head;
  head.str(header.kind);
  head.u64(header.profile_fingerprint);
  head.str(header.sequence);
  head.i32(header.frame);
  head.u64(payload.size());
  out.insert(out.end(), head.payload().begin(), head.payload().end());
  out.insert(out.end(), payload.begin(), payload.end());
  Fingerprint checksum;
  checksum.add(out.data(), out.size());
  appendLittleEndian(out, checksum.value());
  return out;
}

Checkpoint decodeCheckpoint(const uint8_t* data, std::size_t size, const std::string& origin) {
  constexpr std::size_t kFixed = sizeof kMagic + sizeof(uint32_t) + sizeof(uint64_t);
  if (size < kFixed) {
    throw CheckpointError(origin + ": " + std::to_string(size) + " bytes, too short for a checkpoint (truncated)");
  }
  if (std::memcmp(data, kMagic, sizeof kMagic) != 0) {
    throw CheckpointError(origin + ": not an ODAMOT checkpoint (no ODAMOTCK magic)");
  }
  uint32_t version = 0;
  std::memcpy(&version, data + sizeof kMagic, sizeof version);
  if (version != kCheckpointFormatVersion) {
    throw CheckpointError(origin + ": checkpoint format version " + std::to_string(version) + ", this build reads " +
                          std::to_string(kCheckpointFormatVersion));
  }
  uint64_t stored = 0;
  std::memcpy(&stored, data + size - sizeof stored, sizeof stored);
  Fingerprint checksum;
  checksum.add(data, size - sizeof stored);
  if (checksum.value() != stored) {
    throw CheckpointError(origin + ": checksum mismatch over " + std::to_string(size) +
                          " bytes (truncated or corrupt file)");
  }
  // Header and payload size, read like payload fields.
  const std::size_t body_start = sizeof kMagic + sizeof version;
  CheckpointReader head(std::vector<uint8_t>(data + body_start, data + size - sizeof stored), origin, body_start);
  Checkpoint result{{}, CheckpointReader({}, origin)};
  result.header.kind = head.str("kind");
  result.header.profile_fingerprint = head.u64("profile fingerprint");
  result.header.sequence = head.str("sequence");
  result.header.frame = head.i32("frame");
  const uint64_t payload_size = head.u64("payload size");
  const std::size_t payload_start = body_start + head.offset();
  const std::size_t payload_end = size - sizeof stored;
  if (payload_size != payload_end - payload_start) {
    throw CheckpointError(origin + ": byte " + std::to_string(payload_start) + ": payload size " +
                          std::to_string(payload_size) + ", but the file holds " +
                          std::to_string(payload_end - payload_start));
  }
  result.payload = CheckpointReader(std::vector<uint8_t>(data + payload_start, data + payload_start + payload_size),
                                    origin, payload_start);
  return result;
}

void writeCheckpointFile(const std::string& path, const CheckpointHeader& header, const std::vector<uint8_t>& payload) {
  const std::vector<uint8_t> bytes = encodeCheckpoint(header, payload);
  const fs::path target(path);
  std::error_code ec;
  if (target.has_parent_path()) fs::create_directories(target.parent_path(), ec);
  const std::string temporary = path + ".tmp." + std::to_string(::getpid());
  const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw InputError(temporary, 0, std::string("cannot write the checkpoint: ") + std::strerror(errno));
  std::size_t written = 0;
  while (written < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + written, bytes.size() - written);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int error = errno;
      ::close(fd);
      ::unlink(temporary.c_str());
      throw InputError(temporary, 0, std::string("cannot write the checkpoint: ") + std::strerror(error));
    }
    written += static_cast<std::size_t>(n);
  }
  // On disk before the rename: otherwise a power cut could leave the new name on an empty file.
  const bool synced = ::fsync(fd) == 0;
  ::close(fd);
  if (!synced || ::rename(temporary.c_str(), path.c_str()) != 0) {
    const int error = errno;
    ::unlink(temporary.c_str());
    throw InputError(path, 0, std::string("cannot put the checkpoint in place: ") + std::strerror(error));
  }
}

Checkpoint readCheckpointFile(const std::string& path) {
  std::error_code ec;
  const auto size = fs::file_size(path, ec);
  if (ec) throw CheckpointError(path + ": cannot read the checkpoint: " + ec.message());
  if (size > kMaxCheckpointBytes) {
    throw CheckpointError(path + ": " + std::to_string(size) + " bytes, more than any checkpoint holds (" +
                          std::to_string(kMaxCheckpointBytes) + ")");
  }
  std::ifstream in(path, std::ios::binary);
  std::vector<uint8_t> bytes(static_cast<std::size_t>(size));
  if (!in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()))) {
    throw CheckpointError(path + ": cannot read the checkpoint's " + std::to_string(size) + " bytes");
  }
  return decodeCheckpoint(bytes.data(), bytes.size(), path);
}

}  // namespace odamot
