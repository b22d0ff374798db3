#pragma once

// What the fuzz targets share: the libFuzzer entry point's signature, and a
// file holding the current input for readers that take a path.

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace odamot::fuzz {

// Writes the input to `name` in a folder of this process's own (under
// $TMPDIR) and returns its path; the name's extension is what some readers
// look at (cv::FileStorage picks XML or YAML by it).
inline std::string inputFile(const uint8_t* data, std::size_t size, const std::string& name) {
  static const std::filesystem::path dir = [] {
    const char* base = std::getenv("TMPDIR");
    const std::filesystem::path d =
        std::filesystem::path(base && *base ? base : "/tmp") / ("odamot-fuzz-" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  const std::filesystem::path path = dir / name;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return path.string();
}

}  // namespace odamot::fuzz

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size);
