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

void usage(std::ostream& out) {
  out << "usage: odamot-minifv-train --output FILE [options] IMAGE_OR_FOLDER...\n"
         "  --output FILE          model file to write (YAML)\n"
         "  --components K         PCA dimensions (default 64, the paper's)\n"
         "  --bin-size N           pixels per spatial bin, even (default 4)\n"
         "  --colour               append local colour statistics to the descriptors\n"
         "  --min-gradient X       low-contrast fade threshold (default 0.01)\n"
         "  --step N               descriptor grid step for training, pixels (default 4)\n"
         "  --max-descriptors N    descriptors kept by uniform subsampling (default 200000)\n"
         "  --seed N               subsampling seed (default 1)\n";
}

long long parseInteger(const std::string& flag, const std::string& text, long long min) {
  size_t used = 0;
  long long v = 0;
  try {
    v = std::stoll(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || v < min) {
    throw std::invalid_argument(flag + ": expected an integer >= " + std::to_string(min) + ", got '" + text + "'");
  }
  return v;
}

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument(a + ": missing value");
      return argv[++i];
    };
    if (a == "--help" || a == "-h") {
      usage(std::cout);
      std::exit(0);
    } else if (a == "--output") {
      o.output = value();
    } else if (a == "--components") {
      o.components = static_cast<int>(parseInteger(a, value(), 1));
    } else if (a == "--bin-size") {
      o.descriptor.bin_size = static_cast<int>(parseInteger(a, value(), 2));
      if (o.descriptor.bin_size % 2 != 0) throw std::invalid_argument("--bin-size: must be even");
    } else if (a == "--colour") {
      o.descriptor.colour = true;
    } else if (a == "--min-gradient") {
      const std::string text = value();
      size_t used = 0;
      o.descriptor.min_gradient = std::stod(text, &used);
      if (used != text.size() || !(o.descriptor.min_gradient > 0)) {
        throw std::invalid_argument("--min-gradient: expected a positive number, got '" + text + "'");
      }
    } else if (a == "--step") {
      o.step = static_cast<int>(parseInteger(a, value(), 1));
    } else if (a == "--max-descriptors") {
      o.max_descriptors = parseInteger(a, value(), 1);
    } else if (a == "--seed") {
      o.seed = static_cast<uint64_t>(parseInteger(a, value(), 0));
    } else if (!a.empty() && a[0] == '-') {
      throw std::invalid_argument("unknown option '" + a + "'");
    } else {
      o.inputs.push_back(a);
    }
  }
  if (o.output.empty()) throw std::invalid_argument("--output is required");
  if (o.inputs.empty()) throw std::invalid_argument("no input images or folders given");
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

}  // namespace

int main(int argc, char** argv) {
  try {
    const Options o = parse(argc, argv);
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
  } catch (const std::invalid_argument& e) {
    std::cerr << "odamot-minifv-train: " << e.what() << "\n";
    usage(std::cerr);
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "odamot-minifv-train: " << e.what() << "\n";
    return 1;
  }
}
