// MOTChallenge files: gt/gt.txt and det/det.txt (io::readMotFile, even byte
// 0) and seqinfo.ini (io::readMotSequenceInfo, odd). Byte 0 is not part of
// the file.
#include "fuzz_input.hpp"
#include "odamot/common/error.hpp"
#include "odamot/io/mot_format.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  try {
    if (data[0] % 2 == 0) {
      odamot::io::readMotFile(odamot::fuzz::inputFile(data + 1, size - 1, "gt.txt"));
    } else {
      odamot::io::readMotSequenceInfo(odamot::fuzz::inputFile(data + 1, size - 1, "seqinfo.ini"));
    }
  } catch (const odamot::InputError&) {
  }
  return 0;
}
