// Estimates the mini Fisher Vector model (PCA to K dimensions and one diagonal
// Gaussian, paper §3.1) from the dense descriptors of source-domain images and
// writes it as a YAML model file for MiniFvExtractor.
//
//   odamot-minifv-train --output minifv.yaml [options] IMAGE_OR_FOLDER...
//
// Folders contribute their .png/.jpg/.jpeg/.pgm/.ppm/.bmp files in name order.
// Descriptors are subsampled uniformly (reservoir sampling, seeded), so the
// model depends only on the inputs and the options.

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "odamot/common/command_line.hpp"
#include "odamot/common/error.hpp"
#include "odamot/common/random.hpp"
#include "odamot/features/minifv_model.hpp"

namespace fs = std::filesystem;
using odamot::features::DenseDescriptorParams;
using odamot::features::DescriptorRows;
using odamot::features::MiniFvModel;

namespace {

struct Options {
  std::string output;
  std::vector<std::string> inputs;
  DenseDescriptorParams descriptor;
  int components = 64;
  int step = 4;
  long long max_descriptors = 200000;
  uint64_t seed = 1;
};

const odamot::CommandLineSpec& commandLineSpec() {
  static const odamot::CommandLineSpec spec = [] {
    const Options defaults;
    odamot::CommandLineSpec s("odamot-minifv-train", "odamot-minifv-train --output FILE [options] IMAGE_OR_FOLDER...",
                              "Estimates the mini Fisher Vector model (PCA to K dimensions and one diagonal "
                              "Gaussian, paper section 3.1) from the dense descriptors of source-domain images.");
    s.positionals("IMAGE_OR_FOLDER...",
                  "images, or folders whose .png/.jpg/.jpeg/.pgm/.ppm/.bmp files count in name order")
        .required("output", "FILE", "model file to write (YAML)")
        .option("components", "K", "PCA dimensions (the paper's)", std::to_string(defaults.components))
        .option("bin-size", "N", "pixels per spatial bin, even", std::to_string(defaults.descriptor.bin_size))
        .flag("colour", "append local colour statistics to the descriptors")
        .option("min-gradient", "X", "low-contrast fade threshold",
                odamot::numberText(defaults.descriptor.min_gradient))
        .option("step", "N", "descriptor grid step for training, pixels", std::to_string(defaults.step))
        .option("max-descriptors", "N", "descriptors kept by uniform subsampling",
                std::to_string(defaults.max_descriptors))
        .option("seed", "N", "subsampling seed", std::to_string(defaults.seed));
    return s;
  }();
  return spec;
}

Options parse(const odamot::CommandLine& cl) {
  Options o;
  o.output = cl.required("output");
  o.components = cl.integerAtLeast("components", 1);
  o.descriptor.bin_size = cl.integerAtLeast("bin-size", 2);
  if (o.descriptor.bin_size % 2 != 0) throw odamot::UsageError("--bin-size: must be even");
  o.descriptor.colour = cl.flag("colour");
  o.descriptor.min_gradient = cl.real("min-gradient");
  if (!(o.descriptor.min_gradient > 0)) {
    throw odamot::UsageError("--min-gradient: expected a positive number, got '" + cl.get("min-gradient") + "'");
  }
  o.step = cl.integerAtLeast("step", 1);
  o.max_descriptors = cl.integerAtLeast("max-descriptors", 1);
  o.seed = static_cast<uint64_t>(cl.integerAtLeast("seed", 0));
  o.inputs = cl.positional();
  if (o.inputs.empty()) throw odamot::UsageError("no input images or folders given");
  return o;
}

std::vector<fs::path> imageFiles(const std::vector<std::string>& inputs) {
  static const std::vector<std::string> kExtensions{".png", ".jpg", ".jpeg", ".pgm", ".ppm", ".bmp"};
  std::vector<fs::path> files;
  for (const auto& input : inputs) {
    if (fs::is_directory(input)) {
      std::vector<fs::path> found;
      for (const auto& entry : fs::directory_iterator(input)) {
        std::string ext = entry.path().extension().string();
        std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
        if (entry.is_regular_file() && std::find(kExtensions.begin(), kExtensions.end(), ext) != kExtensions.end()) {
          found.push_back(entry.path());
        }
      }
      std::sort(found.begin(), found.end());
      if (found.empty()) throw odamot::InputError(input, 0, "folder holds no images");
      files.insert(files.end(), found.begin(), found.end());
    } else if (fs::is_regular_file(input)) {
      files.emplace_back(input);
    } else {
      throw odamot::InputError(input, 0, "no such image or folder");
    }
  }
  return files;
}

// Samples dense descriptors of the images, fits the model and saves it.
int train(const Options& o) {
  const std::vector<fs::path> files = imageFiles(o.inputs);
  const int d = o.descriptor.dimension();
  DescriptorRows kept(0, d);
  kept.resize(std::min<long long>(o.max_descriptors, 1 << 20), d);
  long long seen = 0, stored = 0;
  odamot::Rng rng(o.seed);
  for (const auto& file : files) {
    const cv::Mat image = cv::imread(file.string(), cv::IMREAD_COLOR);
    if (image.empty()) throw odamot::InputError(file.string(), 0, "cannot read the image (missing or corrupt)");
    const DescriptorRows rows = computeDenseDescriptors(image, o.step, o.descriptor).values;
    for (Eigen::Index i = 0; i < rows.rows(); ++i, ++seen) {
      // Reservoir sampling (Vitter's algorithm R): every descriptor is kept
      // with the same probability.
      long long slot = seen;
      if (seen >= o.max_descriptors) {
        slot = static_cast<long long>(rng.below(static_cast<uint64_t>(seen) + 1));
        if (slot >= o.max_descriptors) continue;
      }
      if (slot >= kept.rows()) kept.conservativeResize(std::min<long long>(o.max_descriptors, 2 * kept.rows()), d);
      kept.row(slot) = rows.row(i);
      stored = std::max(stored, slot + 1);
    }
  }
  kept.conservativeResize(stored, d);
  const MiniFvModel model = MiniFvModel::fit(kept, o.descriptor, o.components);
  model.save(o.output);
  std::cout << "odamot-minifv-train: " << files.size() << " images, " << seen << " descriptors (" << stored
            << " used), " << d << " -> " << o.components << " dimensions, explained variance "
            << model.explained_variance << "; wrote " << o.output << "\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return odamot::runTool(commandLineSpec(), argc, argv, parse, train); }
