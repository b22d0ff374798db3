// odamot-synth: writes a synthetic KITTI-format sequence (see odamot/io/synthetic.hpp).

#include <cstdlib>
#include <iostream>
#include <map>
#include <string>

#include "odamot/common/config.hpp"
#include "odamot/io/synthetic.hpp"

namespace {

const char* const kUsage =
    "usage: odamot-synth --out DIR [--config FILE.yaml [--section NAME]] [--style source|target]\n"
    "                    [--seed N] [--sequence N] [--frames N] [--width W] [--height H] [--fps F]\n"
    "                    [--threads N]\n"
    "Writes DIR/image_02/SSSS/NNNNNN.png and DIR/label_02/SSSS.txt (KITTI tracking format).\n"
    "Parameters come from the params defaults, then the YAML section (default 'synth'), then the flags.\n";

int toInt(const std::string& flag, const std::string& text) {
  std::size_t used = 0;
  const int v = std::stoi(text, &used);
  if (used != text.size()) throw std::invalid_argument(flag + ": expected an integer, got '" + text + "'");
  return v;
}

double toDouble(const std::string& flag, const std::string& text) {
  std::size_t used = 0;
  const double v = std::stod(text, &used);
  if (used != text.size()) throw std::invalid_argument(flag + ": expected a number, got '" + text + "'");
  return v;
}

}  // namespace

int main(int argc, char** argv) {
  std::map<std::string, std::string> flags;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "-h" || arg == "--help") {
      std::cout << kUsage;
      return 0;
    }
    if (arg.rfind("--", 0) != 0 || i + 1 >= argc) {
      std::cerr << "odamot-synth: bad argument '" << arg << "'\n" << kUsage;
      return 2;
    }
    flags[arg] = argv[++i];
  }
  try {
    const auto flag = [&](const std::string& name) -> const std::string* {
      const auto it = flags.find(name);
      return it == flags.end() ? nullptr : &it->second;
    };
    const std::string* out = flag("--out");
    if (!out) {
      std::cerr << "odamot-synth: --out is required\n" << kUsage;
      return 2;
    }
    odamot::io::SyntheticSceneParams params;
    if (const std::string* config = flag("--config")) {
      const std::string section = flag("--section") ? *flag("--section") : "synth";
      params = odamot::io::SyntheticSceneParams::fromConfig(odamot::ConfigSection::loadFile(*config).section(section));
    }
    for (const auto& [name, value] : flags) {
      if (name == "--out" || name == "--config" || name == "--section") continue;
      if (name == "--style")
        params.style = odamot::io::SyntheticStyle::named(value);
      else if (name == "--seed")
        params.seed = toInt(name, value);
      else if (name == "--sequence")
        params.sequence = toInt(name, value);
      else if (name == "--frames")
        params.frames = toInt(name, value);
      else if (name == "--width")
        params.width = toInt(name, value);
      else if (name == "--height")
        params.height = toInt(name, value);
      else if (name == "--fps")
        params.fps = toDouble(name, value);
      else if (name == "--threads")
        params.threads = toInt(name, value);
      else
        throw std::invalid_argument("unknown flag " + name);
    }
    params.validate();
    const auto written = odamot::io::generateSyntheticSequence(params, *out);
    std::cout << "odamot-synth: style " << params.style.name << ", seed " << params.seed << ": " << written.frames
              << " frames in " << written.image_dir << ", " << written.labels << " labels of " << written.tracks
              << " cars in " << written.label_file << "\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "odamot-synth: " << e.what() << "\n";
    return 1;
  }
}
