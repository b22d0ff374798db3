#pragma once

// The Yolo-Fastest 1.1 model shipped in config/models/ (always present in a
// clone) and a real frame to run it on (opencv-doc's vtest.avi, a Debian
// dependency of the project), for the tests of the cnn features, the head
// import and the head-decoded proposals.

#include <filesystem>
#include <fstream>
#include <string>

#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>

#include "odamot/common/sha256.hpp"
#include "odamot/features/cnn.hpp"

namespace odamot::testing {

inline std::filesystem::path yoloFastestDir() {
  return std::filesystem::path(ODAMOT_SOURCE_DIR) / "config/models/yolo-fastest-1.1";
}

inline features::CnnParams yoloFastestParams(const std::filesystem::path& dir = yoloFastestDir()) {
  features::CnnParams p;
  p.cfg = (dir / "yolo-fastest-1.1.cfg").string();
  p.weights = (dir / "yolo-fastest-1.1.weights").string();
  p.names = (dir / "coco.names").string();
  return p;
}

// A copy of the model files in `dir` with a fresh SHA256SUMS, so a test can
// change a file and still get past the digest check to the error it wants.
inline features::CnnParams copyOfYoloFastest(const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir);
  for (const char* name : {"yolo-fastest-1.1.cfg", "yolo-fastest-1.1.weights", "coco.names"}) {
    std::filesystem::copy_file(yoloFastestDir() / name, dir / name, std::filesystem::copy_options::overwrite_existing);
  }
  return yoloFastestParams(dir);
}

inline void rewriteDigests(const features::CnnParams& p) {
  std::ofstream out(std::filesystem::path(p.cfg).parent_path() / "SHA256SUMS");
  for (const std::string& file : {p.cfg, p.weights, p.names}) {
    out << sha256OfFile(file) << "  " << std::filesystem::path(file).filename().string() << "\n";
  }
}

inline constexpr const char* kVtestVideo = "/usr/share/doc/opencv-doc/examples/data/vtest.avi";

// Frame `index` of vtest.avi (768x576, people walking), or an empty image.
inline cv::Mat vtestFrame(int index) {
  cv::VideoCapture video(kVtestVideo);
  cv::Mat frame;
  for (int i = 0; i <= index && video.read(frame); ++i) {
  }
  return frame;
}

}  // namespace odamot::testing
