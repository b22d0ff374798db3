// The checkpoint container (decodeCheckpoint): magic, version, header,
// payload size, checksum, then payload fields read back with every tag and
// count checked. Each input runs twice: as it is, and with its last 8 bytes
// replaced by the right checksum, so that mutations reach the parser behind
// the checksum instead of all failing at it. The payload is read in the
// seed's pattern (odamot-fuzz-seeds writes it).
#include <cstring>
#include <vector>

#include "fuzz_input.hpp"
#include "odamot/common/checkpoint.hpp"
#include "odamot/common/fingerprint.hpp"

namespace {

void readAll(const uint8_t* data, std::size_t size) {
  using namespace odamot;
  try {
    Checkpoint c = decodeCheckpoint(data, size, "fuzz.ckpt");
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
