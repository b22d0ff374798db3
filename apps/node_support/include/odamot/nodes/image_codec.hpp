#pragma once

// IMAGE(t): the frame as image_t carries it, encoded by the player and
// decoded by the nodes that compute on it.

#include <string>

#include <opencv2/core.hpp>

#include "odamot/common/config.hpp"
#include "odamot/image_t.hpp"

namespace odamot::nodes {

// How decoded frames are put into image_t (the player's YAML section `encoding`).
struct ImageEncodingParams {
  // png (lossless), jpeg (lossy, smaller) or raw (BGR bytes, largest, no codec time).
  std::string format = "png";
  // PNG zlib level 0..9; every level is lossless, 1 is the fastest that still compresses.
  int png_compression = 1;
  // JPEG quality 1..100.
  int jpeg_quality = 95;

  static ImageEncodingParams fromConfig(const ConfigSection& section);
};

// Fills `msg` (all but the header) with the 8-bit BGR `bgr` encoded as
// `params` says. Throws InputError if the codec fails.
void encodeImage(const cv::Mat& bgr, const ImageEncodingParams& params, image_t& msg);

// IMAGE(t) as 8-bit BGR (grey and BGR raw, PNG, JPEG). Throws MessageError for
// bytes that do not decode, or whose PNG/JPEG header gives another size than
// the message (checked before decoding). `damage`, when given, receives what
// io::inspectEncodedImage found wrong with bytes that still decoded (a JPEG
// cut short decodes with grey rows), else "".
cv::Mat decodeImage(const image_t& msg, std::string* damage = nullptr);

// As decodeImage, but raw BGR is not copied: the Mat is a read-only view of
// `msg.data`, valid while `msg` lives and is unchanged. For a stage that only
// reads the frame (the features node); one that keeps it (flow keeps the
// previous image) takes decodeImage's own copy.
cv::Mat viewOrDecodeImage(const image_t& msg, std::string* damage = nullptr);

}  // namespace odamot::nodes
