#include <gtest/gtest.h>

#include "odamot/common/fingerprint.hpp"

namespace odamot {
namespace {

TEST(Fingerprint, HashTextIsZeroPaddedLowerCaseHex) {
  EXPECT_EQ(hashText(0), "0x0000000000000000");
  EXPECT_EQ(hashText(255), "0x00000000000000ff");
  EXPECT_EQ(hashText(0x0123456789abcdefull), "0x0123456789abcdef");
  EXPECT_EQ(hashText(~0ull), "0xffffffffffffffff");
}

}  // namespace
}  // namespace odamot
