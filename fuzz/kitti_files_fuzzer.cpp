// KITTI tracking label and result files (io::readKittiFile): every row is
// read or refused with an InputError naming the line and the field.
#include "fuzz_input.hpp"
#include "odamot/common/error.hpp"
#include "odamot/io/kitti_labels.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  const std::string path = odamot::fuzz::inputFile(data, size, "0017.txt");
  try {
    const auto rows = odamot::io::readKittiFile(path);
    // What was read can be written back as a result file's rows.
    for (const auto& row : rows) odamot::io::formatKittiRow(row, row.score.has_value());
  } catch (const odamot::InputError&) {
  }
  return 0;
}
