#include "odamot/flow/optical_flow.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <opencv2/imgproc.hpp>
#include <opencv2/optflow.hpp>
#include <opencv2/video/tracking.hpp>

namespace odamot::flow {
namespace {

int disPreset(const std::string& name) {
  if (name == "ultrafast") return cv::DISOpticalFlow::PRESET_ULTRAFAST;
  if (name == "fast") return cv::DISOpticalFlow::PRESET_FAST;
  if (name == "medium") return cv::DISOpticalFlow::PRESET_MEDIUM;
  throw std::invalid_argument("flow: unknown DIS preset '" + name + "' (expected ultrafast, fast or medium)");
}

cv::Mat toGrey(const cv::Mat& image, const char* which) {
  if (image.empty()) throw std::invalid_argument(std::string("flow: the ") + which + " image is empty");
  if (image.depth() != CV_8U || (image.channels() != 1 && image.channels() != 3)) {
    throw std::invalid_argument(std::string("flow: the ") + which + " image must be 8-bit grey or BGR, got type " +
                                cv::typeToString(image.type()));
  }
  if (image.channels() == 1) return image;
  cv::Mat grey;
  cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
  return grey;
}

}  // namespace

FlowParams FlowParams::fromConfig(const ConfigSection& section) {
  FlowParams p;
  section.read("method", p.method, {"deepflow", "dis"});
  section.read("dis_preset", p.dis_preset, {"ultrafast", "fast", "medium"});
  section.read("resize_factor", p.resize_factor, Range<double>{0.1, 1.0});
  section.read("message_step", p.message_step, Range<int>{1, 64});
  section.read("message_scale", p.message_scale, Range<double>{1e-6, 1.0});
  section.finish();
  return p;
}

OpticalFlow::OpticalFlow(const FlowParams& params) : params_(params) {
  if (!(params_.resize_factor > 0 && params_.resize_factor <= 1)) {
    throw std::invalid_argument("flow: resize_factor must be in (0, 1], got " + std::to_string(params_.resize_factor));
  }
  if (params_.method == "deepflow") {
    algorithm_ = cv::optflow::createOptFlow_DeepFlow();
  } else if (params_.method == "dis") {
    algorithm_ = cv::DISOpticalFlow::create(disPreset(params_.dis_preset));
  } else {
    throw std::invalid_argument("flow: unknown method '" + params_.method + "' (expected deepflow or dis)");
  }
}

FlowField OpticalFlow::compute(const cv::Mat& previous, const cv::Mat& current) const {
  const cv::Mat from = toGrey(previous, "previous");
  const cv::Mat to = toGrey(current, "current");
  if (from.size() != to.size()) {
    throw std::invalid_argument("flow: image sizes differ: previous " + std::to_string(from.cols) + "x" +
                                std::to_string(from.rows) + ", current " + std::to_string(to.cols) + "x" +
                                std::to_string(to.rows));
  }
  FlowField field;
  field.image_width = from.cols;
  field.image_height = from.rows;
  field.step = 1;
  if (params_.resize_factor == 1.0) {
    algorithm_->calc(from, to, field.vectors);
    return field;
  }
  const cv::Size small(std::max(1, static_cast<int>(std::lround(from.cols * params_.resize_factor))),
                       std::max(1, static_cast<int>(std::lround(from.rows * params_.resize_factor))));
  cv::Mat small_from, small_to, small_flow;
  cv::resize(from, small_from, small, 0, 0, cv::INTER_AREA);
  cv::resize(to, small_to, small, 0, 0, cv::INTER_AREA);
  algorithm_->calc(small_from, small_to, small_flow);
  cv::resize(small_flow, field.vectors, from.size(), 0, 0, cv::INTER_LINEAR);
  field.vectors = field.vectors.mul(
      cv::Scalar(static_cast<double>(from.cols) / small.width, static_cast<double>(from.rows) / small.height));
  return field;
}

}  // namespace odamot::flow
