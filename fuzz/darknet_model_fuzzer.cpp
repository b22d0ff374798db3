// The Darknet model reader (features::loadDarknetModel): the cfg parser, the
// layer walk that places every layer's parameters in the .weights file, the
// weights file's header and size, the heads, the class names. The input is
// the three files in one:
//   <cfg text> "\n#names\n" <names text> "\n#weights\n" <weights bytes>
// (without the markers the whole input is the cfg). The target writes the
// digest list for them, so that mutations get past the SHA-256 check to the
// parsers behind it. Seeds: config/models/yolo-fastest-1.1 (odamot-fuzz-seeds).
#include <fstream>
#include <string>

#include "fuzz_input.hpp"
#include "odamot/common/error.hpp"
#include "odamot/common/sha256.hpp"
#include "odamot/features/darknet.hpp"

namespace {

const std::string kNamesMarker = "\n#names\n";
const std::string kWeightsMarker = "\n#weights\n";

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  const std::string input(reinterpret_cast<const char*>(data), size);
  std::string cfg = input, names = "person\n", weights;
  if (const std::size_t n = input.find(kNamesMarker); n != std::string::npos) {
    cfg = input.substr(0, n);
    names = input.substr(n + kNamesMarker.size());
    if (const std::size_t w = names.find(kWeightsMarker); w != std::string::npos) {
      weights = names.substr(w + kWeightsMarker.size());
      names.resize(w);
    }
  }
  auto file = [](const std::string& bytes, const std::string& name) {
    return odamot::fuzz::inputFile(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size(), name);
  };
  odamot::features::DarknetFiles files;
  files.cfg = file(cfg, "model.cfg");
  files.weights = file(weights, "model.weights");
  files.names = file(names, "model.names");
  const std::string digests = odamot::sha256Hex(cfg) + "  model.cfg\n" + odamot::sha256Hex(weights) +
                              "  model.weights\n" + odamot::sha256Hex(names) + "  model.names\n";
  files.digests = file(digests, "SHA256SUMS");
  try {
    const odamot::features::DarknetModel model = odamot::features::loadDarknetModel(files);
    model.classIndex("person");
  } catch (const odamot::InputError&) {
  }
  return 0;
}
