// cv::dpm XML models (detector::importDpmModel, through cv::FileStorage).
#include "fuzz_input.hpp"
#include "odamot/common/error.hpp"
#include "odamot/detector/dpm_import.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  try {
    odamot::detector::importDpmModel(odamot::fuzz::inputFile(data, size, "model.xml"), "pedestrian");
  } catch (const odamot::InputError&) {
  }
  return 0;
}
