#include "core/io/input_file.h"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <fstream>

#include "core/io/safetensors.h"
#include "core/io/scenario.h"
#include "core/train/train_config.h"
#include "envs/robot.h"
#include "render/trace_file.h"
#include "test_util.h"

namespace camx {

TEST(InputFile, SpecialFilesAndOversizedFilesAreRefusedByKindNamingThePath) {
  const std::string dir = test::temp_dir("input-file");
  const std::string fifo = dir + "/pipe";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  std::ofstream(dir + "/small") << "abc";
  auto says = [](const Status& st, const std::string& words) {
    return !st.ok() && st.error().message.find(words) != std::string::npos;
  };
  EXPECT_TRUE(check_input_file(dir + "/small", "x", 3).ok());
  EXPECT_TRUE(says(check_input_file(dir + "/small", "x", 2), "more than the 2 bytes"));
  EXPECT_TRUE(
      says(check_input_file(dir, "model file", 10), dir + ": the model file is a directory"));
  EXPECT_TRUE(says(check_input_file("/dev/zero", "model file", 10), "a character device"));
  EXPECT_TRUE(says(check_input_file(fifo, "trace", 10), "a FIFO"));
  EXPECT_TRUE(says(check_input_file(dir + "/none", "trace", 10), "No such file"));
  // every reader asks first: none blocks on the FIFO, reads /dev/zero forever or aborts on a
  // directory
  for (const std::string& p : {dir, fifo, std::string("/dev/zero")}) {
    auto m = read_safetensors(p);
    ASSERT_FALSE(m.ok());
    EXPECT_NE(m.error().message.find("not a regular file"), std::string::npos) << m.error().message;
    auto s = read_scenario(p);
    ASSERT_FALSE(s.ok());
    EXPECT_NE(s.error().message.find("not a regular file"), std::string::npos) << s.error().message;
    auto t = read_train_config(p);
    ASSERT_FALSE(t.ok());
    auto tr = render::read_trace(p);
    ASSERT_FALSE(tr.ok());
    EXPECT_NE(tr.error().message.find("not a regular file"), std::string::npos)
        << tr.error().message;
    auto r = load_robot(p, {}, 6, nullptr);
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.error().message.find("not a regular file"), std::string::npos) << r.error().message;
  }
}

TEST(InputFile, AKeyGivenTwiceIsRefusedWithBothLines) {
  const std::string dir = test::temp_dir("dup-keys");
  std::ofstream(dir + "/s.yaml") << "env: car\ncases: 1\nagents: 4\ncases: 2\n";
  auto s = read_scenario(dir + "/s.yaml");
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find("s.yaml:4:1: key 'cases' is given twice (first at line 2)"),
            std::string::npos)
      << s.error().message;
  std::ofstream(dir + "/t.yaml") << "env: car\nlr: 0.1\nlr: 0.2\n";
  auto t = read_train_config(dir + "/t.yaml");
  ASSERT_FALSE(t.ok());
  EXPECT_NE(t.error().message.find("key 'lr' is given twice"), std::string::npos);
}

}  // namespace camx
