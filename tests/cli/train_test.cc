// `camx train` end to end.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

#include "core/nn/cam_model.h"
#include "test_util.h"

namespace camx {

namespace {

const std::string kCamx = CAMX_BINARY;

// a small config with `extra` keys (an `updates:` there replaces the default 2)
std::string write_config(const std::string& dir, const std::string& extra) {
  const std::string path = dir + "/train.yaml";
  const bool updates = extra.find("updates:") != std::string::npos;
  std::ofstream(path) << "env: car\nseed: 3\nepisodes: 8\nhidden: 16\nlayers: 3\nmax_steps: 50\n"
                         "candidates: 100\nupdate_every: 4\n"
                      << (updates ? "" : "updates: 2\n") << "batch: 16\n"
                      << extra;
  return path;
}

}  // namespace

TEST(TrainCli, BadConfigValuesAreRefusedNamingTheKey) {
  const std::string dir = test::temp_dir("train");
  struct Case {
    std::string extra, needle;
  };
  for (const Case& c :
       {Case{"lr: -0.1\n", "key 'lr': expected a positive number"},
        Case{"batch: 0\n", "key 'batch': expected a positive integer"},
        Case{"explore: 1.5\n", "key 'explore': expected a probability in [0, 1]"},
        Case{"gama_free: 0.1\n", "unknown key 'gama_free' (did you mean 'gamma_free'?)"},
        Case{"episodes: many\n", "key 'episodes': expected an integer"},
        Case{"recovery: maybe\n", "key 'recovery': expected true or false"},
        Case{"env: ur5\nrecovery: true\n",
             "key 'recovery': the ur5 env does not measure penetration"},
        Case{"setting: train-parked\n",
             "key 'setting': unknown setting 'train-parked' (expected train"},
        Case{"env: ur5\nagents: 5\n", "key 'agents': the ur5 setting train has 2 to 4 arms, got 5"},
        Case{"agents: 10\n", "key 'agents': a 3x3 map has 9 cells, too few for 10"},
        Case{"agents: 0\n", "key 'agents': expected a positive integer, got 0"},
        Case{"init: /nonexistent/car.safetensors\n", "key 'init': "},
        Case{"init: " + std::string(CAMX_SOURCE_DIR) + "/scenarios/models/drone.safetensors\n",
             "key 'init': " + std::string(CAMX_SOURCE_DIR) +
                 "/scenarios/models/drone.safetensors is a CAM of env drone, hidden 128, layers 3; "
                 "this run trains env car, hidden 128"},
        Case{"method: ddpg\ninit: " + std::string(CAMX_SOURCE_DIR) +
                 "/scenarios/models/car.safetensors\n",
             "key 'init': " + std::string(CAMX_SOURCE_DIR) + "/scenarios/models/car.safetensors"},
        Case{"method: ddpg\ninit: " + std::string(CAMX_SOURCE_DIR) +
                 "/scenarios/models/car_macbf.safetensors\n",
             "key 'init': " + std::string(CAMX_SOURCE_DIR) +
                 "/scenarios/models/car_macbf.safetensors is a macbf model; this run trains ddpg"},
        Case{"method: ddpg\ninit: " + std::string(CAMX_SOURCE_DIR) +
                 "/scenarios/models/drone_ddpg.safetensors\n",
             "key 'init': " + std::string(CAMX_SOURCE_DIR) +
                 "/scenarios/models/drone_ddpg.safetensors is a ddpg model of env drone, hidden "
                 "128, layers 3; this run trains env car"},
        Case{"env: point\ninit: x.safetensors\n",
             "key 'init': the single-agent world point trains its MLP CAMs from random weights"},
        Case{"mix_every: 2\n", "key 'mix_every' needs key 'mix_setting'"},
        Case{"mix_density: 0\n", "key 'mix_density' needs key 'mix_setting'"},
        Case{"mix_setting: train\nmix_density: -1\n",
             "key 'mix_density': expected a non-negative number"},
        Case{"mix_setting: static\nmix_density: 1\n",
             "key 'mix_density': setting static places a count of obstacles, not a density"},
        Case{"greedy_agents: 1.5\n", "key 'greedy_agents': expected a probability in [0, 1]"},
        Case{"method: ddpg\ngreedy_agents: 0.2\n",
             "key 'greedy_agents': applies to method cam only"},
        Case{"env: point\ngreedy_agents: 0.2\n",
             "key 'greedy_agents': the single-agent world point has no other agents"},
        Case{"mix_greedy_agents: 0.2\n", "key 'mix_greedy_agents' needs key 'mix_setting'"},
        Case{"mix_setting: train\nmix_greedy_agents: 2\n",
             "key 'mix_greedy_agents': expected a probability in [0, 1]"},
        Case{"method: ddpg\nmix_greedy_agents: 0.2\n",
             "key 'mix_greedy_agents': applies to method cam only"},
        Case{"mix_setting: chase\nmix_every: 0\n", "key 'mix_every': expected a positive integer"},
        Case{"mix_setting: chaos\n", "key 'mix_setting': unknown setting 'chaos'"},
        Case{"method: macbf\nmix_setting: chase\n",
             "key 'mix_setting': applies to method cam only"},
        Case{"env: ur5\nsetting: mixed\n",
             "key 'setting': unknown setting 'mixed' for the ur5 env"}}) {
    std::ofstream(dir + "/bad.yaml")
        << (c.extra.rfind("env:", 0) == 0 ? "" : "env: car\n") << c.extra;
    std::string out;
    EXPECT_EQ(test::run(kCamx + " train " + dir + "/bad.yaml --out " + dir + "/o --quiet", &out), 2)
        << out;
    EXPECT_NE(out.find(c.needle), std::string::npos) << out;
    EXPECT_NE(out.find("bad.yaml"), std::string::npos) << out;
  }
}

TEST(TrainCli, WritesALogRowPerRoundAndAModelCamxCanEvaluate) {
  const std::string dir = test::temp_dir("train");
  std::string out;
  ASSERT_EQ(
      test::run(kCamx + " train " + write_config(dir, "") + " --out " + dir + "/run --quiet", &out),
      0)
      << out;
  std::ifstream log(dir + "/run/train_log.csv");
  std::string header, row;
  std::getline(log, header);
  EXPECT_EQ(header,
            "episode,loss_free,loss_danger,loss_pair,loss,lr,unsafe_rate,success_rate,relabelled,"
            "admissible_ratio,"
            "val_unsafe_rate,val_success_rate,val_reward,val_best");
  int rows = 0;
  while (std::getline(log, row)) ++rows;
  EXPECT_EQ(rows, 2);
  auto m = load_cam_model(dir + "/run/model.safetensors");
  ASSERT_TRUE(m.ok()) << m.error().message;
  EXPECT_EQ(m->hidden, 16);
  EXPECT_EQ(m->metadata.at("episodes"), "8");
  EXPECT_EQ(m->metadata.at("seed"), "3");
  ASSERT_EQ(
      test::run(kCamx + " eval --model " + dir +
                    "/run/model.safetensors --agents 8 --cases 2 --max-steps 30 --quiet --out " +
                    dir + "/eval",
                &out),
      0)
      << out;
}

TEST(TrainCli, ResumeAfterKill9GivesTheUninterruptedRunsLogAndModels) {
  const std::string dir = test::temp_dir("train");
  const std::string cfg = write_config(dir, "validate_every: 8\nvalidation_scenes: 2\n");
  // episodes 8 in the config; 40 from the flag
  std::string out;
  ASSERT_EQ(test::run(kCamx + " train " + cfg + " --episodes 40 --threads 2 --out " + dir +
                          "/whole --quiet",
                      &out),
            0)
      << out;
  // the same run, killed right after its first checkpoint
  const std::string run = dir + "/killed";
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    execl(kCamx.c_str(), kCamx.c_str(), "train", cfg.c_str(), "--episodes", "40", "--threads", "2",
          "--out", run.c_str(), "--quiet", static_cast<char*>(nullptr));
    _exit(127);
  }
  const auto t0 = std::chrono::steady_clock::now();
  while (!std::filesystem::exists(run + "/state.safetensors") &&
         std::chrono::steady_clock::now() - t0 < std::chrono::seconds(60)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the run ended before it could be killed";
  // without --resume an existing run is not overwritten
  EXPECT_EQ(test::run(kCamx + " train " + cfg + " --episodes 40 --out " + run + " --quiet", &out),
            2)
      << out;
  EXPECT_NE(out.find("pass --resume to continue it or --force to start over"), std::string::npos)
      << out;
  ASSERT_EQ(test::run(kCamx + " train " + cfg + " --episodes 40 --threads 1 --out " + run +
                          " --resume --quiet",
                      &out),
            0)
      << out;
  EXPECT_EQ(test::read_text(run + "/train_log.csv"), test::read_text(dir + "/whole/train_log.csv"));
  EXPECT_EQ(test::read_text(run + "/model.safetensors"),
            test::read_text(dir + "/whole/model.safetensors"));
  EXPECT_EQ(test::read_text(run + "/checkpoint.safetensors"),
            test::read_text(dir + "/whole/checkpoint.safetensors"));
  auto m = load_cam_model(run + "/model.safetensors");
  ASSERT_TRUE(m.ok()) << m.error().message;
  EXPECT_TRUE(m->metadata.count("validation_safety_rate"));
  EXPECT_TRUE(m->metadata.count("validation_success_rate"));
  // a resume with another config is refused naming the key
  const std::string other =
      write_config(dir, "validate_every: 8\nvalidation_scenes: 2\nupdates: 3\n");
  EXPECT_EQ(
      test::run(kCamx + " train " + other + " --episodes 40 --out " + run + " --resume --quiet",
                &out),
      2)
      << out;
  EXPECT_NE(out.find("updates = 2 but the config now says 3"), std::string::npos) << out;
}

}  // namespace camx
