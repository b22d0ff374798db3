#include "datasets.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>

#include "odamot/common/error.hpp"
#include "odamot/io/kitti_labels.hpp"
#include "odamot/io/mot_format.hpp"

namespace odamot::pretrain {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> parts;
  std::stringstream in(s);
  for (std::string part; std::getline(in, part, sep);) parts.push_back(part);
  return parts;
}

// trueLocations files: "N: (row,col) ..." or "N: (row,col,width) ...".
std::vector<LabeledImage> uiucTest(const std::string& dir, bool multi_scale) {
  const std::string file = (fs::path(dir) / (multi_scale ? "trueLocations_Scale.txt" : "trueLocations.txt")).string();
  const std::string images = (fs::path(dir) / (multi_scale ? "TestImages_Scale" : "TestImages")).string();
  std::ifstream in(file);
  if (!in) throw InputError(file, 0, "cannot open the UIUC ground truth");
  std::vector<LabeledImage> out;
  const std::regex entry(multi_scale ? R"(\((-?\d+),(-?\d+),(\d+)\))" : R"(\((-?\d+),(-?\d+)\))");
  int line_number = 0;
  for (std::string line; std::getline(in, line);) {
    ++line_number;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const size_t colon = line.find(':');
    if (colon == std::string::npos) throw InputError(file, line_number, "expected 'N: (row,col) ...'");
    LabeledImage image;
    image.path = (fs::path(images) / ("test-" + line.substr(0, colon) + ".pgm")).string();
    const std::string rest = line.substr(colon + 1);
    for (std::sregex_iterator it(rest.begin(), rest.end(), entry), end; it != end; ++it) {
      const double row = std::stod((*it)[1]), col = std::stod((*it)[2]);
      const double width = multi_scale ? std::stod((*it)[3]) : 100.0;
      image.objects.push_back({col, row, width, width / 2.5});
    }
    out.push_back(std::move(image));
  }
  return out;
}

std::vector<LabeledImage> kitti(const std::string& label_file, const std::string& image_dir, const std::string& type,
                                const GroundTruthRules& rules) {
  const std::string neighbour = type == "Car" ? "Van" : type == "Pedestrian" ? "Person_sitting" : "";
  std::map<int, LabeledImage> frames;
  for (const auto& entry : fs::directory_iterator(image_dir)) {
    const std::string ext = entry.path().extension().string();
    if (ext != ".png" && ext != ".jpg") continue;
    const std::string stem = entry.path().stem().string();
    if (stem.empty() || !std::all_of(stem.begin(), stem.end(), ::isdigit)) continue;
    frames[std::stoi(stem)].path = entry.path().string();
  }
  if (frames.empty()) throw InputError(image_dir, 0, "no numbered .png/.jpg frames");
  for (const io::KittiObject& o : io::readKittiFile(label_file)) {
    const auto it = frames.find(o.frame);
    if (it == frames.end()) continue;
    if (o.type == type) {
      const bool counted =
          o.box.h >= rules.min_height && o.occluded <= rules.max_occlusion && o.truncated <= rules.max_truncation;
      (counted ? it->second.objects : it->second.ignored).push_back(o.box);
    } else if (o.type == "DontCare" || o.type == neighbour) {
      it->second.ignored.push_back(o.box);
    }
  }
  std::vector<LabeledImage> out;
  for (auto& [frame, image] : frames) out.push_back(std::move(image));
  return out;
}

std::vector<LabeledImage> mot(const std::string& dir, const GroundTruthRules& rules) {
  const io::MotSequenceInfo info = io::readMotSequenceInfo((fs::path(dir) / "seqinfo.ini").string());
  std::vector<LabeledImage> out(static_cast<size_t>(info.length));
  for (int f = 0; f < info.length; ++f) {
    std::ostringstream name;
    name << std::setw(6) << std::setfill('0') << f + 1 << info.image_ext;
    out[static_cast<size_t>(f)].path = (fs::path(dir) / info.image_dir / name.str()).string();
  }
  for (const io::MotObject& o : io::readMotFile((fs::path(dir) / "gt/gt.txt").string())) {
    if (o.frame < 1 || o.frame > info.length) continue;
    // MOT boxes are 1-based.
    const Box box{o.box.x - 1, o.box.y - 1, o.box.w, o.box.h};
    const bool counted = o.confidence != 0 && box.h >= rules.min_height;
    (counted ? out[static_cast<size_t>(o.frame - 1)].objects : out[static_cast<size_t>(o.frame - 1)].ignored)
        .push_back(box);
  }
  return out;
}

}  // namespace

std::vector<LabeledImage> loadLabeledImages(const std::string& spec, const GroundTruthRules& rules, int every) {
  const std::vector<std::string> parts = split(spec, ':');
  std::vector<LabeledImage> all;
  if (parts.size() == 2 && parts[0] == "uiuc-test") {
    all = uiucTest(parts[1], false);
  } else if (parts.size() == 2 && parts[0] == "uiuc-scale") {
    all = uiucTest(parts[1], true);
  } else if (parts.size() == 4 && parts[0] == "kitti") {
    all = kitti(parts[1], parts[2], parts[3], rules);
  } else if (parts.size() == 2 && parts[0] == "mot") {
    all = mot(parts[1], rules);
  } else {
    throw std::invalid_argument("source '" + spec +
                                "': expected uiuc-test:<dir>, uiuc-scale:<dir>, kitti:<labels>:<images>:<type> "
                                "or mot:<sequence dir>");
  }
  std::vector<LabeledImage> kept;
  for (size_t i = 0; i < all.size(); i += static_cast<size_t>(std::max(1, every))) kept.push_back(all[i]);
  return kept;
}

std::vector<std::string> uiucTrainImages(const std::string& uiuc_dir, bool positives) {
  const fs::path dir = fs::path(uiuc_dir) / "TrainImages";
  if (!fs::is_directory(dir)) throw InputError(dir.string(), 0, "UIUC TrainImages folder not found");
  const std::string prefix = positives ? "pos-" : "neg-";
  std::vector<std::pair<int, std::string>> numbered;
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind(prefix, 0) == 0 && entry.path().extension() == ".pgm") {
      numbered.emplace_back(std::stoi(name.substr(prefix.size())), entry.path().string());
    }
  }
  std::sort(numbered.begin(), numbered.end());
  std::vector<std::string> out;
  for (auto& [n, path] : numbered) out.push_back(std::move(path));
  return out;
}

}  // namespace odamot::pretrain
