#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "odamot/common/json_text.hpp"

namespace odamot {
namespace {

TEST(JsonText, StringsEscapeQuotesBackslashesAndControlCharacters) {
  EXPECT_EQ(jsonString("plain"), "\"plain\"");
  EXPECT_EQ(jsonString("a\"b\\c"), "\"a\\\"b\\\\c\"");
  EXPECT_EQ(jsonString(std::string("tab\tnl\n\x01\0", 9)), "\"tab\\u0009nl\\u000a\\u0001\\u0000\"");
  EXPECT_EQ(jsonString("caf\xc3\xa9"), "\"caf\xc3\xa9\"");  // UTF-8 passes through
}

TEST(JsonText, NumbersAreTheShortestTextThatReadsBackAndNullWhenNotFinite) {
  EXPECT_EQ(jsonNumber(0.1), "0.1");
  EXPECT_EQ(jsonNumber(-2.0), "-2");
  EXPECT_EQ(jsonNumber(1.0 / 3.0), "0.3333333333333333");
  EXPECT_EQ(std::stod(jsonNumber(1.0 / 3.0)), 1.0 / 3.0);
  EXPECT_EQ(jsonNumber(std::numeric_limits<double>::quiet_NaN()), "null");
  EXPECT_EQ(jsonNumber(std::numeric_limits<double>::infinity()), "null");
  EXPECT_EQ(jsonNumber(-std::numeric_limits<double>::infinity()), "null");
}

}  // namespace
}  // namespace odamot
