#include "odamot/common/error.hpp"

namespace odamot {

InputError::InputError(const std::string& file, int line, const std::string& what)
    : std::runtime_error(file + (line > 0 ? ":" + std::to_string(line) : std::string()) + ": " + what) {}

}  // namespace odamot
