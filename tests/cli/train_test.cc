// `camx train` end to end.
#include <gtest/gtest.h>

#include <fstream>

#include "core/cam_model.h"
#include "test_util.h"

namespace camx {

namespace {

const std::string kCamx = CAMX_BINARY;

std::string write_config(const std::string& dir, const std::string& extra) {
  const std::string path = dir + "/train.yaml";
  std::ofstream(path) << "env: car\nseed: 3\nepisodes: 8\nhidden: 16\nlayers: 3\nmax_steps: 50\n"
                         "candidates: 100\nupdate_every: 4\nupdates: 2\nbatch: 16\n"
                      << extra;
  return path;
}

}  // namespace

TEST(TrainCli, BadConfigValuesAreRefusedNamingTheKey) {
  const std::string dir = test::temp_dir("train");
  struct Case {
    std::string extra, needle;
  };
  for (const Case& c : {Case{"lr: -0.1\n", "key 'lr': expected a positive number"},
                        Case{"batch: 0\n", "key 'batch': expected a positive integer"},
                        Case{"explore: 1.5\n", "key 'explore': expected a probability in [0, 1]"},
                        Case{"gama_free: 0.1\n", "unknown key 'gama_free' (did you mean 'gamma_free'?)"},
                        Case{"episodes: many\n", "key 'episodes': expected an integer"}}) {
    std::ofstream(dir + "/bad.yaml") << "env: car\n" << c.extra;
    std::string out;
    EXPECT_EQ(test::run(kCamx + " train " + dir + "/bad.yaml --out " + dir + "/o --quiet", &out), 2) << out;
    EXPECT_NE(out.find(c.needle), std::string::npos) << out;
    EXPECT_NE(out.find("bad.yaml"), std::string::npos) << out;
  }
}

TEST(TrainCli, WritesALogRowPerRoundAndAModelCamxCanEvaluate) {
  const std::string dir = test::temp_dir("train");
  std::string out;
  ASSERT_EQ(test::run(kCamx + " train " + write_config(dir, "") + " --out " + dir + "/run --quiet", &out), 0) << out;
  std::ifstream log(dir + "/run/train_log.csv");
  std::string header, row;
  std::getline(log, header);
  EXPECT_EQ(header, "episode,loss_free,loss_danger,loss_pair,loss,lr,unsafe_rate,success_rate,relabelled,admissible_ratio");
  int rows = 0;
  while (std::getline(log, row)) ++rows;
  EXPECT_EQ(rows, 2);
  auto m = load_cam_model(dir + "/run/model.safetensors");
  ASSERT_TRUE(m.ok()) << m.error().message;
  EXPECT_EQ(m->hidden, 16);
  EXPECT_EQ(m->metadata.at("episodes"), "8");
  EXPECT_EQ(m->metadata.at("seed"), "3");
  ASSERT_EQ(test::run(kCamx + " eval --model " + dir + "/run/model.safetensors --agents 8 --cases 2 --max-steps 30 --quiet --out " +
                          dir + "/eval",
                      &out),
            0)
      << out;
}

}  // namespace camx
