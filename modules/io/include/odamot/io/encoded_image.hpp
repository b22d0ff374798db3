#pragma once

// PNG and JPEG bytes checked before they are decoded. OpenCV decodes a
// truncated JPEG without an error (libjpeg fills the missing rows with grey
// and only prints a warning), and a PNG whose data is corrupt may decode to
// wrong pixels; a camera or a disk that cuts files short must not go
// unnoticed. The checks walk the file's structure:
// - PNG: the signature, then every chunk's length and CRC, IHDR first, IEND last;
// - JPEG: SOI, every marker segment's length, the entropy-coded data of each
//   scan up to the next marker, and the EOI marker at the end.
// They also read the image size from the header (IHDR, SOF), so a decoder is
// never asked to allocate for a size nobody expects.

#include <cstddef>
#include <cstdint>
#include <string>

#include <opencv2/core.hpp>

namespace odamot::io {

enum class ImageCodec { kUnknown, kPng, kJpeg };

struct EncodedImageInfo {
  ImageCodec codec = ImageCodec::kUnknown;
  // From the header; 0 when no header was found.
  int width = 0;
  int height = 0;
  // What is wrong with the structure, e.g. "truncated: no EOI marker after
  // 5000 bytes"; empty when the file is whole.
  std::string damage;
};

// Never throws; the input may be anything.
EncodedImageInfo inspectEncodedImage(const uint8_t* data, std::size_t size);

// The largest image any source of ODAMOT produces, and more (8192 x 8192).
inline constexpr int64_t kMaxDecodedPixels = int64_t{8192} * 8192;

// Decodes PNG or JPEG bytes to 8-bit BGR, after inspectEncodedImage: throws
// InputError (naming `origin`) unless the header gives a size within
// kMaxDecodedPixels (and equal to `expected`, when that is not empty), or
// when OpenCV cannot decode the bytes. Damage found by the inspection does
// not stop the decoding: the caller reports `info.damage` and decides.
cv::Mat decodeEncodedImage(const uint8_t* data, std::size_t size, const EncodedImageInfo& info,
                           const std::string& origin, cv::Size expected = {});

}  // namespace odamot::io
