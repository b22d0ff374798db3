// Our model file (detector::loadModelFile), then the checks a profile's
// loader runs on it (CategoryModel::validate): refused with an InputError, or
// a model that scores.
#include "fuzz_input.hpp"
#include "odamot/common/error.hpp"
#include "odamot/detector/model_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  try {
    odamot::detector::loadModelFile(odamot::fuzz::inputFile(data, size, "model.yaml"));
  } catch (const odamot::InputError&) {
  }
  return 0;
}
