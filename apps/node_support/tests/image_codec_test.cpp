// image_t as the player encodes it and the nodes decode it: every encoding
// round-trips (PNG and raw exactly, JPEG closely), and broken bytes are named.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include "node_test_frames.hpp"
#include "odamot/nodes/conversions.hpp"
#include "odamot/nodes/image_codec.hpp"

namespace odamot::nodes {
namespace {

using ::testing::HasSubstr;

image_t encoded(const cv::Mat& bgr, const std::string& format) {
  ImageEncodingParams params;
  params.format = format;
  image_t msg;
  msg.header = toMessage(kHeader);
  encodeImage(bgr, params, msg);
  return msg;
}

TEST(ImageCodec, EveryEncodingRoundTrips) {
  const cv::Mat bgr = texturedImage(0);
  for (const char* format : {"png", "raw"}) {
    const image_t msg = overTheWire(encoded(bgr, format));
    EXPECT_EQ(msg.width, bgr.cols);
    EXPECT_EQ(msg.height, bgr.rows);
    EXPECT_EQ(cv::norm(decodeImage(msg), bgr, cv::NORM_INF), 0.0) << format;
  }
  EXPECT_EQ(encoded(bgr, "png").encoding, int8_t{image_t::ENCODING_PNG});
  EXPECT_EQ(encoded(bgr, "raw").encoding, int8_t{image_t::ENCODING_BGR});
  const image_t jpeg = overTheWire(encoded(bgr, "jpeg"));
  EXPECT_EQ(jpeg.encoding, int8_t{image_t::ENCODING_JPEG});
  // Quality 95: a mean error of a few grey levels per value.
  EXPECT_LT(cv::norm(decodeImage(jpeg), bgr, cv::NORM_L1) / (bgr.total() * bgr.channels()), 3.0);
}

TEST(ImageCodec, RawBgrIsViewedInPlaceAndEveryOtherEncodingDecoded) {
  const cv::Mat bgr = texturedImage(0);
  const image_t raw = overTheWire(encoded(bgr, "raw"));
  std::string damage = "stale";
  const cv::Mat view = viewOrDecodeImage(raw, &damage);
  EXPECT_EQ(damage, "");
  EXPECT_EQ(view.data, raw.data.data());  // no copy
  EXPECT_EQ(cv::norm(view, bgr, cv::NORM_INF), 0.0);
  const image_t png = overTheWire(encoded(bgr, "png"));
  const cv::Mat decoded = viewOrDecodeImage(png);
  EXPECT_NE(decoded.data, png.data.data());
  EXPECT_EQ(cv::norm(decoded, bgr, cv::NORM_INF), 0.0);
}

TEST(ImageCodec, GreyRawDecodesToBgr) {
  cv::Mat grey;
  cv::cvtColor(texturedImage(0), grey, cv::COLOR_BGR2GRAY);
  image_t msg;
  msg.header = toMessage(kHeader);
  msg.width = grey.cols;
  msg.height = grey.rows;
  msg.encoding = image_t::ENCODING_GRAY;
  msg.data.assign(grey.data, grey.data + grey.total());
  msg.size = static_cast<int32_t>(msg.data.size());
  cv::Mat expected;
  cv::cvtColor(grey, expected, cv::COLOR_GRAY2BGR);
  EXPECT_EQ(cv::norm(decodeImage(overTheWire(msg)), expected, cv::NORM_INF), 0.0);
}

TEST(ImageCodec, BytesThatDoNotDecodeOrDisagreeWithTheHeaderAreRefused) {
  image_t msg = encoded(texturedImage(0)(cv::Rect(0, 0, 64, 48)), "png");
  msg.width = 128;
  msg.height = 96;
  EXPECT_THAT([&] { decodeImage(msg); },
              ::testing::ThrowsMessage<transport::MessageError>(HasSubstr("gives 64 x 48, expected")));
  msg = encoded(texturedImage(0), "png");
  msg.data.resize(40);
  msg.size = 40;
  EXPECT_THAT([&] { decodeImage(msg); },
              ::testing::ThrowsMessage<transport::MessageError>(HasSubstr("cannot decode the PNG bytes")));
}

TEST(ImageCodec, ATruncatedJpegDecodesAndItsDamageIsReported) {
  const cv::Mat bgr = texturedImage(0);
  image_t msg = encoded(bgr, "jpeg");
  std::string damage = "stale";
  EXPECT_EQ(decodeImage(msg, &damage).size(), bgr.size());
  EXPECT_EQ(damage, "");
  msg.data.resize(msg.data.size() / 2);
  msg.size = static_cast<int32_t>(msg.data.size());
  EXPECT_EQ(decodeImage(msg, &damage).size(), bgr.size());
  EXPECT_THAT(damage, HasSubstr("truncated: no EOI marker"));
}

}  // namespace
}  // namespace odamot::nodes
