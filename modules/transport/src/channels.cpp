#include "odamot/transport/channels.hpp"

namespace odamot::transport {

std::string prefixedChannel(std::string_view prefix, std::string_view base) {
  std::string name(prefix);
  name += base;
  return name;
}

}  // namespace odamot::transport
