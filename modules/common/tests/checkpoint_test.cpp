#include <filesystem>
#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "odamot/common/checkpoint.hpp"

namespace odamot {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

CheckpointHeader exampleHeader() { return {"tracker", 0x1234abcdull, "0017", 41}; }

std::vector<uint8_t> examplePayload() {
  CheckpointWriter w;
  w.i32(3);
  w.f64(-0.125);
  w.str("car");
  w.f64s({1.0, 2.5, -3.0});
  w.i32s({7, 8});
  w.u64(99);
  return w.payload();
}

std::string errorOf(const std::vector<uint8_t>& bytes) {
  try {
    Checkpoint c = decodeCheckpoint(bytes.data(), bytes.size(), "state/tracker.ckpt");
    c.payload.i32("targets");
    c.payload.f64("sigma");
    c.payload.str("category");
    c.payload.f64s("weights");
    c.payload.i32s("ids");
    c.payload.u64("next id");
    c.payload.finish();
  } catch (const CheckpointError& e) {
    return e.what();
  }
  return "";
}

TEST(Checkpoint, RoundTripKeepsHeaderAndEveryField) {
  const std::vector<uint8_t> bytes = encodeCheckpoint(exampleHeader(), examplePayload());
  Checkpoint c = decodeCheckpoint(bytes.data(), bytes.size(), "x");
  EXPECT_EQ(c.header.kind, "tracker");
  EXPECT_EQ(c.header.profile_fingerprint, 0x1234abcdull);
  EXPECT_EQ(c.header.sequence, "0017");
  EXPECT_EQ(c.header.frame, 41);
  EXPECT_EQ(c.payload.i32("n"), 3);
  EXPECT_EQ(c.payload.f64("sigma"), -0.125);
  EXPECT_EQ(c.payload.str("category"), "car");
  EXPECT_EQ(c.payload.f64s("w"), (std::vector<double>{1.0, 2.5, -3.0}));
  EXPECT_EQ(c.payload.i32s("ids"), (std::vector<int32_t>{7, 8}));
  EXPECT_EQ(c.payload.u64("next"), 99u);
  EXPECT_NO_THROW(c.payload.finish());
}

TEST(Checkpoint, EmptyArraysRoundTrip) {
  CheckpointWriter w;
  w.str("");
  w.f64s(std::vector<double>{});
  w.i32s({});
  w.bytes({});
  const std::vector<uint8_t> bytes = encodeCheckpoint(exampleHeader(), w.payload());
  Checkpoint c = decodeCheckpoint(bytes.data(), bytes.size(), "x");
  EXPECT_EQ(c.payload.str("name"), "");
  EXPECT_TRUE(c.payload.f64s("weights").empty());
  EXPECT_TRUE(c.payload.i32s("ids").empty());
  EXPECT_TRUE(c.payload.bytes("image").empty());
  EXPECT_NO_THROW(c.payload.finish());
}

TEST(Checkpoint, EveryTruncationIsAClearError) {
  const std::vector<uint8_t> bytes = encodeCheckpoint(exampleHeader(), examplePayload());
  for (std::size_t size = 0; size < bytes.size(); ++size) {
    const std::string error = errorOf(std::vector<uint8_t>(bytes.begin(), bytes.begin() + size));
    EXPECT_THAT(error, HasSubstr("state/tracker.ckpt")) << size;
  }
}

TEST(Checkpoint, EveryFlippedByteIsCaught) {
  const std::vector<uint8_t> bytes = encodeCheckpoint(exampleHeader(), examplePayload());
  for (std::size_t i = 0; i < bytes.size(); ++i) {
    std::vector<uint8_t> corrupt = bytes;
    corrupt[i] ^= 0x40;
    EXPECT_NE(errorOf(corrupt), "") << "flipped byte " << i;
  }
}

TEST(Checkpoint, NamesTheFieldAndOffsetOfATypeMismatch) {
  const std::vector<uint8_t> bytes = encodeCheckpoint(exampleHeader(), examplePayload());
  Checkpoint c = decodeCheckpoint(bytes.data(), bytes.size(), "t.ckpt");
  c.payload.i32("targets");
  try {
    c.payload.str("category");
    FAIL() << "read a string where a f64 was written";
  } catch (const CheckpointError& e) {
    EXPECT_THAT(e.what(), HasSubstr("field 'category': expected a string, found a f64"));
    EXPECT_THAT(e.what(), HasSubstr("t.ckpt: byte "));
  }
}

TEST(Checkpoint, RefusesAnotherVersionAndLeftoverFields) {
  std::vector<uint8_t> bytes = encodeCheckpoint(exampleHeader(), examplePayload());
  bytes[8] = 2;  // the version's low byte; the checksum no longer matters, the version is checked first
  EXPECT_THAT(errorOf(bytes), HasSubstr("format version 2, this build reads 1"));
  const std::vector<uint8_t> good = encodeCheckpoint(exampleHeader(), examplePayload());
  Checkpoint c = decodeCheckpoint(good.data(), good.size(), "t.ckpt");
  c.payload.i32("targets");
  EXPECT_THROW(c.payload.finish(), CheckpointError);
}

TEST(Checkpoint, FileWriteIsAtomicAndReadable) {
  const fs::path dir = fs::path(::testing::TempDir()) / "ckpt" / "state";
  const std::string path = (dir / "learner.ckpt").string();
  writeCheckpointFile(path, exampleHeader(), examplePayload());
  writeCheckpointFile(path, exampleHeader(), examplePayload());
  std::size_t files = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    ++files;
    EXPECT_EQ(entry.path().filename(), "learner.ckpt") << "a temporary file was left behind";
  }
  EXPECT_EQ(files, 1u);
  EXPECT_EQ(readCheckpointFile(path).header.frame, 41);
  std::ofstream(path, std::ios::binary | std::ios::trunc) << "ODAMOTCK";
  EXPECT_THROW(readCheckpointFile(path), CheckpointError);
  EXPECT_THROW(readCheckpointFile((dir / "missing.ckpt").string()), CheckpointError);
}

}  // namespace
}  // namespace odamot
