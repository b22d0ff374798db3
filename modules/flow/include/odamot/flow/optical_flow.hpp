#pragma once

#include <string>

#include <opencv2/core.hpp>

#include "odamot/common/config.hpp"
#include "odamot/flow/flow_field.hpp"

namespace cv {
class DenseOpticalFlow;
}

namespace odamot::flow {

struct FlowParams {
  // "deepflow": cv::optflow DeepFlow, the paper's choice (§4.1); "dis": DIS,
  // the fast profile's choice.
  std::string method = "deepflow";
  // DIS preset: "ultrafast", "fast" or "medium" (cv::DISOpticalFlow presets).
  std::string dis_preset = "fast";
  // Images are resized by this factor before the flow is computed, and the
  // flow is resized back to full resolution: DeepFlow costs about 2.3 s at
  // 1242x375 on one core, about a quarter of that at 0.5.
  double resize_factor = 1.0;
  // Message encoding (flow_t): grid step in image pixels (block averaging)...
  int message_step = 4;
  // ...and image pixels per int16 quantum.
  double message_scale = 1.0 / 64;

  // Keys: method, dis_preset, resize_factor, message_step, message_scale.
  static FlowParams fromConfig(const ConfigSection& section);
};

// Dense optical flow between consecutive frames, by DeepFlow or DIS.
// Results do not depend on the OpenCV thread count (checked by a test).
// Not thread-safe: one instance per thread (the OpenCV algorithm keeps buffers).
class OpticalFlow {
 public:
  explicit OpticalFlow(const FlowParams& params);

  // Full-resolution flow from `previous` to `current` (8-bit grey or BGR, same
  // size): a point at p in `previous` is at p + flow(p) in `current`.
  FlowField compute(const cv::Mat& previous, const cv::Mat& current) const;

  const FlowParams& params() const { return params_; }

 private:
  FlowParams params_;
  cv::Ptr<cv::DenseOpticalFlow> algorithm_;
};

}  // namespace odamot::flow
