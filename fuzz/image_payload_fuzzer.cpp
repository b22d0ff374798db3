// IMAGE payloads as the features and flow nodes decode them
// (nodes::decodeImage: io::inspectEncodedImage, then OpenCV under its
// checks). The input is an image file: PNG or JPEG bytes get a message whose
// size is the file header's, as the player's would; other bytes are a raw
// grey (byte 0 even) or BGR (odd) image whose width is byte 1 + 1.
#include "fuzz_input.hpp"
#include "odamot/image_t.hpp"
#include "odamot/io/encoded_image.hpp"
#include "odamot/nodes/image_codec.hpp"
#include "odamot/transport/message_codec.hpp"
#include "odamot/transport/validate.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  using namespace odamot;
  image_t msg;
  msg.header.sequence = "fuzz";
  const io::EncodedImageInfo info = io::inspectEncodedImage(data, size);
  if (info.codec != io::ImageCodec::kUnknown) {
    msg.encoding = info.codec == io::ImageCodec::kPng ? image_t::ENCODING_PNG : image_t::ENCODING_JPEG;
    msg.width = info.width;
    msg.height = info.height;
    msg.data.assign(data, data + size);
  } else {
    if (size < 2) return 0;
    msg.encoding = data[0] % 2 == 0 ? image_t::ENCODING_GRAY : image_t::ENCODING_BGR;
    const int channels = msg.encoding == image_t::ENCODING_GRAY ? 1 : 3;
    msg.width = data[1] + 1;
    msg.height = static_cast<int32_t>((size - 2) / (static_cast<std::size_t>(msg.width) * channels));
    msg.data.assign(data + 2, data + 2 + static_cast<std::size_t>(msg.width) * msg.height * channels);
  }
  msg.size = static_cast<int32_t>(msg.data.size());
  try {
    transport::validate(msg);
    std::string damage;
    nodes::decodeImage(msg, &damage);
  } catch (const transport::MessageError&) {
  }
  return 0;
}
