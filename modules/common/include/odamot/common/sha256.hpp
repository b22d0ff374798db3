#pragma once

// SHA-256 (FIPS 180-4), for checking that model files are the ones a profile
// was made for (config/models/*/SHA256SUMS, the format of `sha256sum`).

#include <cstddef>
#include <cstdint>
#include <string>

namespace odamot {

// The digest of `bytes`, as 64 lower-case hexadecimal digits.
std::string sha256Hex(const void* bytes, std::size_t size);
std::string sha256Hex(const std::string& bytes);

// The digest of a file's contents. Throws InputError naming the file when it
// cannot be read.
std::string sha256OfFile(const std::string& path);

}  // namespace odamot
