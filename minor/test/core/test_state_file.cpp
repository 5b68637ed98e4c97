// The state file's container: magic, version, length and checksum are checked
// before the payload is handed on.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include "minor/state_file.h"

using namespace minor;

namespace {

std::string payload() {
  std::string p;
  for (int i = 0; i < 300; ++i)
    p.push_back(static_cast<char>((i * 37 + 11) & 0xFF));
  return p;
}

}  // namespace

TEST(StateFile, APayloadRoundTrips) {
  std::string out, error;
  ASSERT_TRUE(unwrapStatePayload(wrapStatePayload(payload()), "f", &out, &error)) << error;
  EXPECT_EQ(out, payload());
}

TEST(StateFile, EveryTruncationIsRefused) {
  const std::string file = wrapStatePayload(payload());
  for (size_t n = 0; n < file.size(); ++n) {
    std::string out = "untouched", error;
    EXPECT_FALSE(unwrapStatePayload(file.substr(0, n), "f", &out, &error)) << n;
    EXPECT_FALSE(error.empty()) << n;
    EXPECT_EQ(out, "untouched") << n;
  }
  std::string out, error;
  EXPECT_FALSE(unwrapStatePayload(file + "x", "f", &out, &error));
  EXPECT_NE(error.find("trailing"), std::string::npos) << error;
}

TEST(StateFile, AnotherVersionIsRefusedByName) {
  std::string file = wrapStatePayload(payload());
  file[kStateMagicSize] = static_cast<char>(kStateFormatVersion + 1);
  std::string out, error;
  EXPECT_FALSE(unwrapStatePayload(file, "old.state", &out, &error));
  EXPECT_NE(error.find("version " + std::to_string(kStateFormatVersion + 1)), std::string::npos)
      << error;
  EXPECT_NE(error.find("old.state"), std::string::npos) << error;
}

TEST(StateFile, AnyFlippedByteIsRefused) {
  const std::string file = wrapStatePayload(payload());
  for (size_t i = 0; i < file.size(); ++i)
    for (int bit : {0, 7}) {
      std::string damaged = file;
      damaged[i] = static_cast<char>(damaged[i] ^ (1 << bit));
      std::string out, error;
      EXPECT_FALSE(unwrapStatePayload(damaged, "f", &out, &error)) << "byte " << i;
      EXPECT_FALSE(error.empty());
    }
}

TEST(StateFile, WritesAtomicallyAndReadsBack) {
  char dir[] = "/tmp/minor_state_file_XXXXXX";
  ASSERT_NE(mkdtemp(dir), nullptr);
  const std::string path = std::string(dir) + "/a.state";
  std::string error, out;
  ASSERT_TRUE(writeStateFile(path, payload(), &error)) << error;
  ASSERT_TRUE(readStateFile(path, &out, &error)) << error;
  EXPECT_EQ(out, payload());
  // A write that fails (no such folder) says so.
  EXPECT_FALSE(writeStateFile(std::string(dir) + "/missing/b.state", payload(), &error));
  EXPECT_FALSE(error.empty());
  EXPECT_FALSE(readStateFile(std::string(dir) + "/none.state", &out, &error));
  EXPECT_NE(error.find("cannot open"), std::string::npos) << error;
  std::remove(path.c_str());
  rmdir(dir);
}
