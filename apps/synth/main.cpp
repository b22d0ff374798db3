// odamot-synth: writes a synthetic KITTI-format sequence (see odamot/io/synthetic.hpp).

#include <iostream>
#include <string>

#include "odamot/common/command_line.hpp"
#include "odamot/common/config.hpp"
#include "odamot/io/synthetic.hpp"

namespace {

const odamot::CommandLineSpec& commandLineSpec() {
  static const odamot::CommandLineSpec spec = [] {
    const odamot::io::SyntheticSceneParams defaults;
    odamot::CommandLineSpec s("odamot-synth", "odamot-synth --out DIR [--config FILE.yaml [--section NAME]] [options]",
                              "Writes DIR/image_02/SSSS/NNNNNN.png and DIR/label_02/SSSS.txt (KITTI tracking "
                              "format). Parameters come from the params defaults, then the YAML section, then the "
                              "options; the defaults below are the params defaults.");
    s.required("out", "DIR", "where the sequence goes")
        .option("config", "FILE", "a YAML file with the scene's section")
        .option("section", "NAME", "the section of --config", "synth")
        .option("style", "S", "appearance preset, source or target", defaults.style.name)
        .option("seed", "N", "the scene's seed", std::to_string(defaults.seed))
        .option("sequence", "N", "the KITTI sequence number (SSSS)", std::to_string(defaults.sequence))
        .option("frames", "N", "frames to write", std::to_string(defaults.frames))
        .option("width", "W", "image width", std::to_string(defaults.width))
        .option("height", "H", "image height", std::to_string(defaults.height))
        .option("fps", "F", "frame rate", odamot::numberText(defaults.fps))
        .option("threads", "N", "threads that render and write; the output does not depend on it",
                std::to_string(defaults.threads));
    return s;
  }();
  return spec;
}

}  // namespace

int main(int argc, char** argv) {
  odamot::io::SyntheticSceneParams params;
  std::string out;
  try {
    const odamot::CommandLine cl(commandLineSpec(), argc, argv);
    if (cl.help()) {
      std::cout << commandLineSpec().usage();
      return 0;
    }
    out = cl.required("out");
    if (cl.has("config")) {
      params = odamot::io::SyntheticSceneParams::fromConfig(
          odamot::ConfigSection::loadFile(cl.get("config")).section(cl.get("section")));
    }
    if (cl.has("style")) params.style = odamot::io::SyntheticStyle::named(cl.choice("style", {"source", "target"}));
    if (cl.has("seed")) params.seed = cl.integer("seed");
    if (cl.has("sequence")) params.sequence = cl.integer("sequence");
    if (cl.has("frames")) params.frames = cl.integer("frames");
    if (cl.has("width")) params.width = cl.integer("width");
    if (cl.has("height")) params.height = cl.integer("height");
    if (cl.has("fps")) params.fps = cl.real("fps");
    if (cl.has("threads")) params.threads = cl.integer("threads");
  } catch (const odamot::UsageError& e) {
    return odamot::reportUsageError(commandLineSpec(), e);
  } catch (const std::exception& e) {
    std::cerr << "odamot-synth: " << e.what() << "\n";
    return 1;
  }
  try {
    params.validate();
    const auto written = odamot::io::generateSyntheticSequence(params, out);
    std::cout << "odamot-synth: style " << params.style.name << ", seed " << params.seed << ": " << written.frames
              << " frames in " << written.image_dir << ", " << written.labels << " labels of " << written.tracks
              << " cars in " << written.label_file << "\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "odamot-synth: " << e.what() << "\n";
    return 1;
  }
}
