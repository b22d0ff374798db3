#pragma once

// Line and field parsing shared by the KITTI and MOTChallenge readers: every
// error names the file, the line and the field.

#include <string>
#include <string_view>
#include <vector>

namespace odamot::io::detail {

// One line of a text file, for error messages.
struct LineRef {
  const std::string& file;
  int line;
};

// The lines of a file, without their terminators (\n or \r\n). Throws
// InputError when the file cannot be opened.
std::vector<std::string> readLines(const std::string& path);

// Splits on runs of spaces and tabs (KITTI) or on single commas with optional
// surrounding blanks (MOTChallenge).
std::vector<std::string_view> splitBlanks(std::string_view line);
std::vector<std::string_view> splitCommas(std::string_view line);

bool isBlank(std::string_view line);

// A finite decimal number; InputError naming `field` otherwise.
double parseNumber(std::string_view text, const LineRef& where, const std::string& field);
// An integer, also written as an integral decimal ("3" or "3.000000", as the
// KITTI devkit's int(float(x)) reads it).
int parseInteger(std::string_view text, const LineRef& where, const std::string& field);

// Writes `text` to `path`, creating missing parent folders; InputError on failure.
void writeTextFile(const std::string& path, const std::string& text);

// Fixed-point text with `decimals` digits, C locale, never "-0.000".
std::string formatFixed(double value, int decimals);

}  // namespace odamot::io::detail
