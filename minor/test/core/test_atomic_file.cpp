// Files written whole or not at all.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <thread>

#include "file_helpers.h"
#include "minor/atomic_file.h"
#include "temp_dir.h"

using namespace minor;

// Map files were written in place, so a kill during ~save_map left a
// truncated PNG. Now a failed write leaves the previous file as it was and no
// temporary behind.
TEST(AtomicFile, AFailedWriteLeavesThePreviousFile) {
  const TempDir dir;
  const std::string path = dir.file("minor_atomic.txt");
  std::string err;
  ASSERT_TRUE(writeFileAtomically(path, "old contents\n", &err)) << err;
  const int status = withFileSizeLimit(64, [&] {
    std::string e;
    return writeFileAtomically(path, std::string(10000, 'x'), &e);
  });
  EXPECT_EQ(status, 1) << "the oversized write must report failure";
  EXPECT_EQ(readFile(path), "old contents\n");
  // Nothing left beside it.
  size_t files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir.path())) {
    EXPECT_EQ(entry.path().filename(), "minor_atomic.txt");
    ++files;
  }
  EXPECT_EQ(files, 1u);
}

// Two writers of one file leave one of their files, whole.
TEST(AtomicFile, TwoWritersOfOneFileLeaveOneWholeFile) {
  const TempDir dir;
  const std::string path = dir.file("minor_two_writers.txt");
  const std::string a(200000, 'a'), b(300000, 'b');
  std::thread ta([&] {
    std::string e;
    for (int i = 0; i < 20; ++i)
      writeFileAtomically(path, a, &e);
  });
  std::thread tb([&] {
    std::string e;
    for (int i = 0; i < 20; ++i)
      writeFileAtomically(path, b, &e);
  });
  ta.join();
  tb.join();
  const std::string got = readFile(path);
  EXPECT_TRUE(got == a || got == b) << "a file of " << got.size() << " bytes";
}
