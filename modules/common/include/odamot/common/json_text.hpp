#pragma once

// The JSON text of one value, for the tools that write JSON by hand
// (odamot-eval's scores, odamot-benchmark's records, the run timing): one
// escaping rule and one number format, so that every file reads back alike.

#include <string>

namespace odamot {

// `text` quoted, with '"' and '\' escaped and control characters as \u00XX.
std::string jsonString(const std::string& text);

// The shortest text that reads back to the same double; null for NaN and
// infinities, which JSON cannot write.
std::string jsonNumber(double value);

}  // namespace odamot
