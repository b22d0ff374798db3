#pragma once

#include <opencv2/core.hpp>

namespace odamot::flow {

// A dense displacement field from one frame to the next, possibly on a
// coarser grid than the image. Sample (r, c) stands for the image block
// [c * step, (c + 1) * step) x [r * step, (r + 1) * step) (pixel (c, r)
// covers [c, c + 1) x [r, r + 1)); its centre is ((c + 0.5) * step, (r + 0.5) * step).
struct FlowField {
  // rows x cols, CV_32FC2: (dx, dy) in image pixels.
  cv::Mat vectors;
  int image_width = 0;
  int image_height = 0;
  // Image pixels per sample side: 1 for a full-resolution field.
  int step = 1;

  int rows() const { return vectors.rows; }
  int cols() const { return vectors.cols; }
  cv::Point2f at(int r, int c) const { return vectors.at<cv::Point2f>(r, c); }
};

}  // namespace odamot::flow
