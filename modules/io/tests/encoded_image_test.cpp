#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "odamot/common/error.hpp"
#include "odamot/io/encoded_image.hpp"

namespace odamot::io {
namespace {

using ::testing::HasSubstr;

std::vector<uint8_t> encoded(const char* ext, cv::Size size = {96, 64}) {
  cv::Mat image(size, CV_8UC3);
  cv::randu(image, 0, 255);
  std::vector<uint8_t> bytes;
  EXPECT_TRUE(cv::imencode(ext, image, bytes));
  return bytes;
}

EncodedImageInfo inspect(const std::vector<uint8_t>& bytes) { return inspectEncodedImage(bytes.data(), bytes.size()); }

TEST(EncodedImage, WholeFilesHaveNoDamageAndTheirHeaderSize) {
  for (const char* ext : {".png", ".jpg"}) {
    const EncodedImageInfo info = inspect(encoded(ext));
    EXPECT_EQ(info.damage, "") << ext;
    EXPECT_EQ(info.width, 96) << ext;
    EXPECT_EQ(info.height, 64) << ext;
  }
  EXPECT_EQ(inspect(encoded(".png")).codec, ImageCodec::kPng);
  EXPECT_EQ(inspect(encoded(".jpg")).codec, ImageCodec::kJpeg);
  // A progressive JPEG has several scans.
  std::vector<uint8_t> progressive;
  cv::Mat image(64, 96, CV_8UC3, cv::Scalar(10, 200, 30));
  ASSERT_TRUE(cv::imencode(".jpg", image, progressive, {cv::IMWRITE_JPEG_PROGRESSIVE, 1}));
  EXPECT_EQ(inspect(progressive).damage, "");
}

TEST(EncodedImage, EveryTruncationIsFoundAndDecodingStillWorksOrFailsCleanly) {
  for (const char* ext : {".png", ".jpg"}) {
    const std::vector<uint8_t> whole = encoded(ext);
    for (std::size_t size = 0; size + 1 < whole.size(); size += 97) {
      const std::vector<uint8_t> cut(whole.begin(), whole.begin() + static_cast<std::ptrdiff_t>(size));
      const EncodedImageInfo info = inspect(cut);
      EXPECT_NE(info.damage, "") << ext << " cut to " << size << " bytes";
      try {
        const cv::Mat image = decodeEncodedImage(cut.data(), cut.size(), info, "frame.bin");
        EXPECT_EQ(image.size(), cv::Size(96, 64));
      } catch (const InputError& e) {
        EXPECT_THAT(e.what(), HasSubstr("frame.bin: cannot decode"));
      }
    }
  }
}

TEST(EncodedImage, AFlippedBitInPngDataFailsTheChunkCrc) {
  std::vector<uint8_t> png = encoded(".png");
  png[png.size() / 2] ^= 0x01;
  EXPECT_THAT(inspect(png).damage, HasSubstr("fails its CRC"));
}

TEST(EncodedImage, AHeaderOfAHugeOrUnexpectedSizeIsRefusedBeforeOpenCvAllocates) {
  std::vector<uint8_t> png = encoded(".png");
  // IHDR width at bytes 16..19: 60000 x 64, then a CRC that no longer matches.
  png[16] = 0;
  png[17] = 0;
  png[18] = 0xEA;
  png[19] = 0x60;
  png[20] = 0;
  png[21] = 0x01;
  png[22] = 0x00;
  png[23] = 0x00;
  const EncodedImageInfo info = inspect(png);
  EXPECT_EQ(info.width, 60000);
  try {
    decodeEncodedImage(png.data(), png.size(), info, "big.png");
    FAIL() << "decoded a 60000 x 65536 header";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("more than"));
  }
  const std::vector<uint8_t> jpeg = encoded(".jpg");
  try {
    decodeEncodedImage(jpeg.data(), jpeg.size(), inspect(jpeg), "IMAGE(3)", cv::Size(1242, 375));
    FAIL() << "decoded a 96 x 64 image where 1242 x 375 was expected";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("gives 96 x 64, expected 1242 x 375"));
  }
}

TEST(EncodedImage, GarbageIsNeitherCodec) {
  const std::vector<uint8_t> garbage{1, 2, 3, 4, 5, 6, 7, 8, 9};
  const EncodedImageInfo info = inspect(garbage);
  EXPECT_EQ(info.codec, ImageCodec::kUnknown);
  EXPECT_THROW(decodeEncodedImage(garbage.data(), garbage.size(), info, "x"), InputError);
  EXPECT_EQ(inspectEncodedImage(nullptr, 0).codec, ImageCodec::kUnknown);
}

}  // namespace
}  // namespace odamot::io
