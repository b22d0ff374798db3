// Every message type as a node receives it: decoded from raw bytes
// (transport::decodeMessage), validated (transport::validate), and for the
// pipeline's channels turned into the stages' value types (odamot/nodes
// conversions). Byte 0 picks the type; the rest is the LCM payload.
// Anything but a MessageError (or the conversions' invalid_argument) escaping
// is a finding: a node must survive every message.
#include <stdexcept>

#include "fuzz_input.hpp"
#include "odamot/control_t.hpp"
#include "odamot/features_t.hpp"
#include "odamot/flow_t.hpp"
#include "odamot/image_t.hpp"
#include "odamot/model_set_t.hpp"
#include "odamot/module_status_t.hpp"
#include "odamot/nodes/conversions.hpp"
#include "odamot/nodes/image_codec.hpp"
#include "odamot/sample_set_t.hpp"
#include "odamot/track_list_t.hpp"
#include "odamot/transport/message_codec.hpp"
#include "odamot/transport/validate.hpp"

namespace {

using namespace odamot;

template <class Msg>
Msg received(const uint8_t* data, std::size_t size) {
  Msg msg = transport::decodeMessage<Msg>(data, size);
  transport::validate(msg);
  return msg;
}

void receive(uint8_t type, const uint8_t* data, std::size_t size) {
  switch (type % 9) {
    case 0: {
      const image_t msg = received<image_t>(data, size);
      nodes::decodeImage(msg);
      break;
    }
    case 1:
      nodes::toFeatureFrame(received<features_t>(data, size));
      break;
    case 2:
      nodes::toFlowFrame(received<flow_t>(data, size));
      break;
    case 3:
      nodes::toTrackFrame(received<track_list_t>(data, size));
      break;
    case 4:
      nodes::toTrackFrame(received<sample_set_t>(data, size));
      break;
    case 5:
      nodes::toModelFrame(received<model_set_t>(data, size));
      break;
    case 6:
      received<module_status_t>(data, size);
      break;
    case 7:
      received<control_t>(data, size);
      break;
    default:
      received<header_t>(data, size);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  try {
    receive(data[0], data + 1, size - 1);
  } catch (const transport::MessageError&) {
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
