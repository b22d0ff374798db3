// YAML through ConfigSection as the processes read it. Byte 0 even: a
// pipeline profile as a node loads it (sections transport and inputs, then
// PipelineParams); odd: a launch profile (launch::LaunchConfig::load). Byte
// 0 is not part of the file. Every mistake must be a ConfigError (or an
// InputError) naming the file and key; yaml-cpp's own exceptions escaping
// would be a finding.
#include "fuzz_input.hpp"
#include "launch_config.hpp"
#include "odamot/common/config.hpp"
#include "odamot/common/error.hpp"
#include "odamot/pipeline/params.hpp"
#include "odamot/transport/frame_schedule.hpp"
#include "odamot/transport/transport_params.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  using namespace odamot;
  if (size < 1) return 0;
  const std::string text(reinterpret_cast<const char*>(data + 1), size - 1);
  try {
    if (data[0] % 2 == 0) {
      const ConfigSection root = ConfigSection::loadString(text, "profile.yaml");
      transport::TransportParams::fromConfig(root.section("transport", true));
      transport::FrameBufferParams::fromConfig(root.section("inputs", true));
      pipeline::PipelineParams::fromConfig(root);
    } else {
      const std::string path = fuzz::inputFile(data + 1, size - 1, "launch.yaml");
      launch::LaunchConfig::load(
          path, {}, {{"root", "/r"}, {"bin", "/r/bin"}, {"run_dir", "/r/logs/x"}, {"url", ""}, {"prefix", ""}});
    }
  } catch (const ConfigError&) {
  } catch (const InputError&) {
  }
  return 0;
}
