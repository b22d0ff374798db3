#pragma once

// The Yolo-Fastest 1.1 model shipped in config/models/ (always present in a
// clone) and a real frame to run it on (opencv-doc's vtest.avi, a Debian
// dependency of the project), for the tests of the cnn features, the head
// import and the head-decoded proposals.

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/dnn.hpp>
#include <opencv2/videoio.hpp>

#include "odamot/common/box.hpp"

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

// One output row of OpenCV's own YOLO region layers, the reference the head
// import and the head-decoded proposals are checked against.
struct YoloReferenceRow {
  int level = 0;  // 0: stride 16 (layer yolo_130), 1: stride 32 (yolo_121)
  int anchor = 0;
  int row = 0, col = 0;  // the cell that scored the box
  Box box;               // in the padded input's pixels, unclipped
  double objectness = 0;
  double person = 0;  // objectness * sigmoid(person logit), 0 below the layer's threshold

  int component() const { return 3 * level + anchor; }
};

// OpenCV's Darknet import of the model run on `image` laid out on the
// extractor's input canvas (grey padding right and below), every row of both
// YOLO layers.
inline std::vector<YoloReferenceRow> openCvYoloRows(const features::CnnExtractor& extractor, const cv::Mat& image) {
  const std::string dir = yoloFastestDir().string();
  cv::dnn::Net net = cv::dnn::readNetFromDarknet(dir + "/yolo-fastest-1.1.cfg", dir + "/yolo-fastest-1.1.weights");
  const features::CnnInputGeometry g = extractor.pooler().inputGeometry(image.cols, image.rows);
  cv::Mat canvas(g.height, g.width, CV_8UC3, cv::Scalar::all(128));
  image.copyTo(canvas(cv::Rect(0, 0, image.cols, image.rows)));
  net.setInput(cv::dnn::blobFromImage(canvas, 1.0 / 255, cv::Size(), cv::Scalar(), true, false));
  std::vector<cv::Mat> outs;
  net.forward(outs, std::vector<std::string>{"yolo_130", "yolo_121"});
  std::vector<YoloReferenceRow> rows;
  for (int level = 0; level < 2; ++level) {
    const int stride = level == 0 ? 16 : 32, cols = g.width / stride;
    for (int i = 0; i < outs[level].rows; ++i) {
      const float* r = outs[level].ptr<float>(i);
      YoloReferenceRow y;
      y.level = level;
      y.anchor = i % 3;
      y.col = (i / 3) % cols;
      y.row = (i / 3) / cols;
      const double w = r[2] * g.width, h = r[3] * g.height;
      y.box = {r[0] * g.width - w / 2, r[1] * g.height - h / 2, w, h};
      y.objectness = r[4];
      y.person = r[5];
      rows.push_back(y);
    }
  }
  return rows;
}

}  // namespace odamot::testing
