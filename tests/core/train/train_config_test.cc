#include "core/train/train_config.h"

#include <gtest/gtest.h>

#include <fstream>
#include <set>

#include "core/policy/method.h"
#include "core/train/trainer.h"
#include "test_util.h"

namespace camx {

namespace {

bool says(const Result<TrainFile>& r, const std::string& needle) {
  return !r.ok() && r.error().message.find(needle) != std::string::npos;
}

Result<TrainFile> read_text(const std::string& text, std::string dir = "") {
  if (dir.empty()) dir = test::temp_dir("train-config");
  std::ofstream(dir + "/t.yaml") << text;
  return read_train_config(dir + "/t.yaml");
}

}  // namespace

TEST(TrainConfig, EveryKeyIsWrittenOnceWithItsHelpAndATrainerThatReadsIt) {
  std::set<std::string> seen;
  for (const TrainKey& k : train_keys()) {
    EXPECT_TRUE(seen.insert(k.name).second) << k.name << " is in the table twice";
    EXPECT_GT(std::string(k.help).size(), 10u) << k.name;
    // the help says what the key does; which trainer reads it is the table's, not the help's
    EXPECT_EQ(std::string(k.help).find("cam:"), std::string::npos) << k.name;
    if (*k.method) {
      auto m = find_method(k.method);
      ASSERT_TRUE(m.ok()) << k.name << ": " << k.method;
      EXPECT_TRUE(is_trained(**m)) << k.name;
    }
  }
  EXPECT_STREQ(train_key("noise").method, "ddpg");
  EXPECT_STREQ(train_key("alternate").method, "macbf");
  EXPECT_STREQ(train_key("gamma_pair").method, "cam");
  EXPECT_STREQ(train_key("lr").method, "");
}

TEST(TrainConfig, AFileSetsTheFieldsOfItsKeysAndRecordsWhichItGives) {
  auto t = read_text(
      "env: dubins\nmethod: ddpg\nlr: 0.25\nbuffer: 77\nseed: 18446744073709551615\n"
      "noise: 0.5\nthreshold: -0.5\nrecovery: true\nagents: 6\ngamma_pair: 0.125\n");
  ASSERT_TRUE(t.ok()) << t.error().message;
  EXPECT_EQ(t->config.env, "dubins");
  EXPECT_EQ(t->method, "ddpg");
  EXPECT_EQ(t->config.lr, 0.25);
  EXPECT_EQ(t->config.buffer, 77u);
  EXPECT_EQ(t->config.seed, 18446744073709551615ull);
  EXPECT_EQ(t->config.ddpg.noise, 0.5);
  EXPECT_EQ(t->config.threshold, -0.5f);
  EXPECT_TRUE(t->config.cam.recovery);
  EXPECT_EQ(t->agents, 6);
  EXPECT_EQ(t->config.cam.loss.gamma_pair, 0.125f);
  EXPECT_TRUE(t->has("noise"));
  EXPECT_FALSE(t->has("warmup"));
  EXPECT_EQ(t->config.ddpg.warmup, DdpgTrainConfig{}.warmup);
  EXPECT_EQ(train_key_text(t->config, "noise"), "0.5");
  EXPECT_EQ(train_key_text(t->config, "buffer"), "77");
  EXPECT_EQ(train_key_text(t->config, "recovery"), "true");
}

TEST(TrainConfig, ValuesOutOfAKeysRangeOrItsTypeAreRefusedWithTheLine) {
  EXPECT_TRUE(says(read_text("env: car\nlr: -0.1\n"),
                   "t.yaml:2:5: key 'lr': expected a positive number, got -0.1"));
  EXPECT_TRUE(says(read_text("buffer: -5\n"), "key 'buffer': expected a positive integer, got -5"));
  EXPECT_TRUE(says(read_text("hidden: 5000\n"), "key 'hidden': expected an integer in [1, 4096]"));
  // beyond an int field's range, not wrapped around
  EXPECT_TRUE(says(read_text("episodes: 99999999999\n"), "key 'episodes': expected a positive"));
  EXPECT_TRUE(says(read_text("threshold: .inf\n"), "key 'threshold': expected a finite number"));
  EXPECT_TRUE(
      says(read_text("episodes: many\n"), "key 'episodes': expected an integer, got 'many'"));
  EXPECT_TRUE(says(read_text("seed: -1\n"), "key 'seed': expected a non-negative integer"));
  EXPECT_TRUE(says(read_text("recovery: maybe\n"), "key 'recovery': expected true or false"));
  EXPECT_TRUE(says(read_text("nosie: 0.1\n"), "unknown key 'nosie' (did you mean 'noise'?)"));
  EXPECT_TRUE(says(read_text("init: [a, b]\n"), "key 'init': expected a string"));
}

TEST(TrainConfig, PathsAreRelativeToTheFile) {
  const std::string dir = test::temp_dir("train-config");
  auto t = read_text("init: m/a.safetensors\nurdf: /abs/arm.urdf\n", dir);
  ASSERT_TRUE(t.ok()) << t.error().message;
  EXPECT_EQ(t->init, dir + "/m/a.safetensors");
  EXPECT_EQ(t->urdf, "/abs/arm.urdf");
  EXPECT_EQ(t->package_path, "");
}

}  // namespace camx
