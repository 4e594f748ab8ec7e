#include "cli/run/output.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "test_util.h"

namespace camx::run {

TEST(Output, AtomicWritesLeaveTheWholeFileAndNoTemporary) {
  const std::string dir = test::temp_dir("output");
  std::string err;
  ASSERT_TRUE(write_atomic(dir + "/a.txt", "first\n", err)) << err;
  ASSERT_TRUE(write_atomic(dir + "/a.txt", "second\n", err)) << err;
  EXPECT_EQ(read_all(dir + "/a.txt"), "second\n");
  EXPECT_FALSE(std::filesystem::exists(dir + "/a.txt.tmp"));
  EXPECT_FALSE(write_atomic(dir + "/no/such/dir/a.txt", "x", err));
  EXPECT_NE(err.find(dir + "/no/such/dir/a.txt"), std::string::npos) << err;
}

TEST(Output, FingerprintsAreFnv1a64OfTheBytes) {
  const std::string dir = test::temp_dir("fingerprint");
  std::string err;
  ASSERT_TRUE(write_atomic(dir + "/a", "a", err));
  ASSERT_TRUE(write_atomic(dir + "/empty", "", err));
  EXPECT_EQ(file_fingerprint(dir + "/a"), "af63dc4c8601ec8c");      // FNV-1a 64 of "a"
  EXPECT_EQ(file_fingerprint(dir + "/empty"), "cbf29ce484222325");  // its offset basis
  EXPECT_EQ(file_fingerprint(dir + "/missing"), "");
}

TEST(Output, TimesAndNumbersPrintAsTheCommandsShowThem) {
  EXPECT_EQ(human_time(42), "42s");
  EXPECT_EQ(human_time(185), "3m05s");
  EXPECT_EQ(human_time(3720), "1h02m");
  EXPECT_EQ(human_time(-1), "--");
  EXPECT_EQ(fmt6(0.5), "0.500000");
  std::string err;
  const std::string dir = test::temp_dir("writable");
  EXPECT_TRUE(writable_directory(dir + "/new/sub", err));
  test::run("touch " + dir + "/f");
  EXPECT_FALSE(writable_directory(dir + "/f/sub", err));
  EXPECT_NE(err.find(dir + "/f/sub"), std::string::npos);
}

}  // namespace camx::run
