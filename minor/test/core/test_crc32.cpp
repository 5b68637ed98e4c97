// crc32: the standard CRC-32 (as zlib and PNG), in one call or in pieces.
#include <gtest/gtest.h>

#include <string>

#include "minor/crc32.h"

using namespace minor;

TEST(Crc32, IsTheStandardOne) {
  // The check value of CRC-32/ISO-HDLC, and of nothing at all.
  EXPECT_EQ(crc32("123456789", 9), 0xCBF43926U);
  EXPECT_EQ(crc32("", 0), 0u);
}

TEST(Crc32, ContinuesAcrossPieces) {
  const std::string text = "IHDR chunk bytes, then more of them";
  const uint32_t whole = crc32(text.data(), text.size());
  const uint32_t first = crc32(text.data(), 10);
  EXPECT_EQ(crc32(text.data() + 10, text.size() - 10, first), whole);
  EXPECT_NE(crc32(text.data() + 1, text.size() - 1), whole);  // one byte fewer: another sum
}
