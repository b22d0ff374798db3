#pragma once

// What the node_support tests start from: a textured image, a header, and
// the trip a message makes from one node to another.

#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "odamot/common/header.hpp"
#include "odamot/transport/message_codec.hpp"
#include "odamot/transport/validate.hpp"

namespace odamot::nodes {

// Through the bytes, as a node receives it.
template <class Msg>
Msg overTheWire(const Msg& msg) {
  transport::validate(msg);
  const std::vector<uint8_t> bytes = transport::encodeMessage(msg);
  return transport::decodeMessage<Msg>(bytes.data(), bytes.size());
}

inline cv::Mat texturedImage(int shift) {
  cv::Mat image(96, 128, CV_8UC3);
  cv::RNG rng(7);
  rng.fill(image, cv::RNG::UNIFORM, 0, 255);
  cv::GaussianBlur(image, image, cv::Size(7, 7), 2);
  cv::Mat shifted;
  const cv::Mat m = (cv::Mat_<double>(2, 3) << 1, 0, shift, 0, 1, 0);
  cv::warpAffine(image, shifted, m, image.size(), cv::INTER_LINEAR, cv::BORDER_REFLECT);
  return shifted;
}

inline const FrameHeader kHeader{1'200'000, "0042", 12};

}  // namespace odamot::nodes
