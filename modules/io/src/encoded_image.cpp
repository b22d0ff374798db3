#include "odamot/io/encoded_image.hpp"

#include <zlib.h>

#include <cstring>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "odamot/common/error.hpp"

namespace odamot::io {
namespace {

uint32_t bigEndian32(const uint8_t* p) {
  return (uint32_t{p[0]} << 24) | (uint32_t{p[1]} << 16) | (uint32_t{p[2]} << 8) | uint32_t{p[3]};
}
uint32_t bigEndian16(const uint8_t* p) { return (uint32_t{p[0]} << 8) | uint32_t{p[1]}; }

std::string at(std::size_t offset) { return " at byte " + std::to_string(offset); }

std::string hexByte(uint8_t b) {
  static constexpr char kDigits[] = "0123456789abcdef";
  return std::string("0x") + kDigits[b >> 4] + kDigits[b & 15];
}

void inspectPng(const uint8_t* data, std::size_t size, EncodedImageInfo& info) {
  constexpr std::size_t kSignature = 8;
  std::size_t pos = kSignature;
  bool first = true;
  while (true) {
    if (size - pos < 12) {
      info.damage = "truncated: the file ends after " + std::to_string(size) + " bytes, inside a chunk header" +
                    at(pos) + ", before the IEND chunk";
      return;
    }
    const uint32_t length = bigEndian32(data + pos);
    char type[5] = {0, 0, 0, 0, 0};
    std::memcpy(type, data + pos + 4, 4);
    if (length > size - pos - 12) {
      info.damage = "truncated: chunk " + std::string(type) + at(pos) + " announces " + std::to_string(length) +
                    " bytes, the file ends after " + std::to_string(size);
      return;
    }
    const uint8_t* body = data + pos + 8;
    if (first) {
      first = false;
      if (std::strcmp(type, "IHDR") != 0 || length != 13) {
        info.damage = "corrupt: the first chunk is not a 13-byte IHDR";
        return;
      }
      const uint32_t w = bigEndian32(body), h = bigEndian32(body + 4);
      if (w == 0 || h == 0 || w > 0x7fffffffu || h > 0x7fffffffu) {
        info.damage = "corrupt: IHDR gives an image size of " + std::to_string(w) + " x " + std::to_string(h);
        return;
      }
      info.width = static_cast<int>(w);
      info.height = static_cast<int>(h);
    }
    const uint32_t stored = bigEndian32(body + length);
    const auto crc = static_cast<uint32_t>(::crc32(::crc32(0L, Z_NULL, 0), data + pos + 4, length + 4));
    if (crc != stored) {
      info.damage = "corrupt: chunk " + std::string(type) + at(pos) + " fails its CRC";
      return;
    }
    pos += 12 + length;
    if (std::strcmp(type, "IEND") == 0) return;
  }
}

bool isStartOfFrame(uint8_t marker) {
  // SOF0..SOF15, less DHT (C4), JPG (C8) and DAC (CC).
  return marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 && marker != 0xC8 && marker != 0xCC;
}

void inspectJpeg(const uint8_t* data, std::size_t size, EncodedImageInfo& info) {
  const std::string truncated = "truncated: no EOI marker in the " + std::to_string(size) + " bytes";
  std::size_t pos = 2;
  bool have_frame = false;
  while (true) {
    if (pos >= size) {
      info.damage = truncated;
      return;
    }
    if (data[pos] != 0xFF) {
      info.damage = "corrupt: expected a marker" + at(pos);
      return;
    }
    while (pos < size && data[pos] == 0xFF) ++pos;  // fill bytes
    if (pos >= size) {
      info.damage = truncated;
      return;
    }
    const uint8_t marker = data[pos++];
    if (marker == 0xD9) {
      if (!have_frame) info.damage = "corrupt: EOI before any frame header (SOF)";
      return;
    }
    if (marker == 0x01 || (marker >= 0xD0 && marker <= 0xD7)) continue;  // no length
    if (marker == 0x00 || marker == 0xD8) {
      info.damage = "corrupt: unexpected marker " + hexByte(marker) + at(pos - 1);
      return;
    }
    if (size - pos < 2) {
      info.damage = truncated;
      return;
    }
    const uint32_t length = bigEndian16(data + pos);
    if (length < 2 || length > size - pos) {
      info.damage = length < 2 ? "corrupt: segment length " + std::to_string(length) + at(pos) : truncated;
      return;
    }
    if (isStartOfFrame(marker)) {
      if (length < 8) {
        info.damage = "corrupt: frame header too short" + at(pos);
        return;
      }
      info.height = static_cast<int>(bigEndian16(data + pos + 3));
      info.width = static_cast<int>(bigEndian16(data + pos + 5));
      if (info.width == 0 || info.height == 0) {
        info.damage = "corrupt: frame header gives an image size of " + std::to_string(info.width) + " x " +
                      std::to_string(info.height);
        return;
      }
      have_frame = true;
    }
    pos += length;
    if (marker == 0xDA) {
      if (!have_frame) {
        info.damage = "corrupt: scan before any frame header (SOF)";
        return;
      }
      // Entropy-coded data: a 0xFF is followed by 0x00 (stuffing), a restart
      // marker, or the next marker.
      while (true) {
        const void* ff = pos < size ? std::memchr(data + pos, 0xFF, size - pos) : nullptr;
        if (ff == nullptr || static_cast<const uint8_t*>(ff) + 1 >= data + size) {
          info.damage = truncated + " (the scan data runs to the end of the file)";
          return;
        }
        pos = static_cast<std::size_t>(static_cast<const uint8_t*>(ff) - data);
        const uint8_t next = data[pos + 1];
        if (next == 0x00 || (next >= 0xD0 && next <= 0xD7) || next == 0xFF) {
          pos += next == 0xFF ? 1 : 2;
          continue;
        }
        break;
      }
    }
  }
}

}  // namespace

EncodedImageInfo inspectEncodedImage(const uint8_t* data, std::size_t size) {
  EncodedImageInfo info;
  static constexpr uint8_t kPngSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  if (size >= 8 && std::memcmp(data, kPngSignature, 8) == 0) {
    info.codec = ImageCodec::kPng;
    inspectPng(data, size, info);
  } else if (size >= 2 && data[0] == 0xFF && data[1] == 0xD8) {
    info.codec = ImageCodec::kJpeg;
    inspectJpeg(data, size, info);
  } else {
    info.damage = "neither PNG nor JPEG (no signature)";
  }
  return info;
}

cv::Mat decodeEncodedImage(const uint8_t* data, std::size_t size, const EncodedImageInfo& info,
                           const std::string& origin, cv::Size expected) {
  if (info.codec == ImageCodec::kUnknown) throw InputError(origin, 0, "cannot decode image: " + info.damage);
  const char* codec = info.codec == ImageCodec::kPng ? "PNG" : "JPEG";
  if (info.width <= 0 || info.height <= 0) {
    throw InputError(origin, 0, std::string("cannot decode the ") + codec + " bytes: " + info.damage);
  }
  if (int64_t{info.width} * info.height > kMaxDecodedPixels) {
    throw InputError(origin, 0,
                     std::string("the ") + codec + " header gives " + std::to_string(info.width) + " x " +
                         std::to_string(info.height) + " pixels, more than " + std::to_string(kMaxDecodedPixels));
  }
  if (!expected.empty() && (info.width != expected.width || info.height != expected.height)) {
    throw InputError(origin, 0,
                     std::string("the ") + codec + " header gives " + std::to_string(info.width) + " x " +
                         std::to_string(info.height) + ", expected " + std::to_string(expected.width) + " x " +
                         std::to_string(expected.height));
  }
  const cv::Mat bytes(1, static_cast<int>(size), CV_8UC1, const_cast<uint8_t*>(data));
  cv::Mat image;
  try {
    image = cv::imdecode(bytes, cv::IMREAD_COLOR);
  } catch (const cv::Exception& e) {
    throw InputError(origin, 0, std::string("cannot decode the ") + codec + " bytes (OpenCV: " + e.what() + ")");
  }
  if (image.empty()) {
    throw InputError(origin, 0,
                     std::string("cannot decode the ") + codec + " bytes (OpenCV refused them" +
                         (info.damage.empty() ? std::string(")") : "; " + info.damage + ")"));
  }
  if (image.cols != info.width || image.rows != info.height) {
    throw InputError(origin, 0,
                     "decodes to " + std::to_string(image.cols) + " x " + std::to_string(image.rows) +
                         ", but its header gives " + std::to_string(info.width) + " x " + std::to_string(info.height));
  }
  return image;
}

}  // namespace odamot::io
