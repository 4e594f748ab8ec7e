// `camx sweep`, `camx check` and `camx merge` end to end: validation, resume after kill -9,
// Ctrl-C, shards merged.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <thread>

#include "core/nn/cam_model.h"
#include "render/video.h"
#include "test_util.h"

namespace camx {

namespace {

namespace fs = std::filesystem;
const std::string kCamx = CAMX_BINARY;
const std::string kModel = std::string(CAMX_SOURCE_DIR) + "/scenarios/models/car.safetensors";

std::string write_sweep(const std::string& dir, const std::string& body,
                        const std::string& name = "sweep.yaml") {
  const std::string path = dir + "/" + name;
  std::ofstream(path) << body;
  return path;
}

// 3 points x 2 runs x `cases` cases of small mixed scenes
std::string small_sweep(const std::string& dir, int cases = 5) {
  return write_sweep(dir, "env: car\nsetting: mixed\nmethods: [cam, greedy]\nmodel: " + kModel +
                              "\ngrid:\n  agents: [2, 6, 12]\ncases: " + std::to_string(cases) +
                              "\nseed: 7\nmax_steps: 40\ncandidates: 64\n");
}

int run_sweep(const std::string& args, std::string* out = nullptr) {
  return test::run(kCamx + " sweep " + args + " --quiet", out);
}

int rows_of(const std::string& path) {
  const std::string t = test::read_text(path);
  return static_cast<int>(std::count(t.begin(), t.end(), '\n')) - 1;
}

}  // namespace

TEST(SweepCli, BadFilesAreRefusedWithFileLineAndColumn) {
  const std::string dir = test::temp_dir("sweep");
  const std::string wrong_env = dir + "/drone.safetensors";
  ASSERT_TRUE(write_safetensors(
                  wrong_env, cam_model_to_tensors(make_random_cam_model(8, 3, 20, 4, 1, "drone")))
                  .ok());
  struct Case {
    std::string body, needle;
  };
  const std::string head = "env: car\nsetting: mixed\n";
  for (const Case& c : {
           Case{head + "methds: [greedy]\n",
                "sweep.yaml:3:1: unknown key 'methds' (did you mean 'methods'?)"},
           Case{head + "methods: [greedy]\ncases: many\n",
                "sweep.yaml:4:8: key 'cases': expected an integer, got 'many'"},
           Case{head + "methods: [greedy]\ncases: 0\n",
                "sweep.yaml:4:8: key 'cases': expected an integer in [1, 1000000], got 0"},
           Case{head + "methods: [greedy, teleport]\n",
                "sweep.yaml:3:19: key 'methods': unknown method 'teleport'"},
           Case{head + "methods: [cam]\n", "method 'cam' needs a model"},
           Case{head + "methods: [cam]\nmodel: " + wrong_env + "\n",
                "sweep.yaml:4:8: model 'drone' (" + wrong_env + ") was trained for env 'drone'"},
           Case{head + "methods: [cam]\nmodel: " + wrong_env + "\nthreshold: high\n",
                "sweep.yaml:5:12: key 'threshold': expected a number, got 'high'"},
           Case{head + "methods: [greedy]\nthreshold: 0.1\n",
                "key 'threshold': applies to the CAM methods; the sweep has no model"},
           Case{head + "methods: [cam]\nmodel: missing.safetensors\n",
                "sweep.yaml:4:8: model 'missing': "},
           Case{head + "methods: [greedy]\ngrid:\n  agents: [4, -2]\n",
                "sweep.yaml:5:15: key 'grid.agents': expected values in [1, "},
           Case{head + "methods: [greedy]\ngrid:\n  agent: [4]\n",
                "sweep.yaml:5:3: unknown key 'agent' (did you mean 'agents'?)"},
           Case{head + "methods: [greedy]\ngrid:\n  obstacles: [4]\n",
                "key 'grid.obstacles': applies to the static setting only"},
           Case{"env: car\nsetting: static\nmethods: [greedy]\ngrid:\n  obstacles: [1000]\ncases: "
                "2\n",
                "case seed 0: "},
           Case{head + "methods: [greedy\n", "sweep.yaml:4:1: YAML syntax error"},
       }) {
    const std::string f = write_sweep(dir, c.body);
    std::string out;
    EXPECT_EQ(test::run(kCamx + " check " + f, &out), 2) << c.body << out;
    EXPECT_NE(out.find(c.needle), std::string::npos) << c.body << "\n" << out;
    EXPECT_EQ(test::run(kCamx + " sweep " + f + " --out " + dir + "/o --quiet", &out), 2) << out;
  }
  EXPECT_FALSE(fs::exists(dir + "/o/episodes.csv"));
  std::string out;
  EXPECT_EQ(test::run(kCamx + " check " + small_sweep(dir), &out), 0) << out;
  EXPECT_NE(out.find("3 grid points x 2 runs x 5 cases = 30 episodes"), std::string::npos) << out;
}

TEST(SweepCli, ResumeAfterKill9AtRandomMomentsEqualsAnUninterruptedRun) {
  const std::string dir = test::temp_dir("sweep");
  const std::string file = small_sweep(dir, 25);
  std::string out;
  ASSERT_EQ(run_sweep(file + " --out " + dir + "/whole", &out), 0) << out;
  ASSERT_EQ(rows_of(dir + "/whole/episodes.csv"), 150);
  const std::string run = dir + "/killed";
  std::mt19937 rng(12345);
  int killed = 0;
  for (int i = 0; i < 20; ++i) {
    const int before = fs::exists(run + "/episodes.csv") ? rows_of(run + "/episodes.csv") : 0;
    const int pid = test::spawn({kCamx, "sweep", file, "--out", run, "--quiet"});
    // every 4th kill lands at a random moment of the start (reading, checking, the manifest);
    // the others a random moment after the run has written a new row (often mid-row)
    if (i % 4 != 0) {
      const auto t0 = std::chrono::steady_clock::now();
      while (rows_of(run + "/episodes.csv") <= before &&
             std::chrono::steady_clock::now() - t0 < std::chrono::seconds(30)) {
        std::this_thread::sleep_for(std::chrono::microseconds(200));
      }
    }
    std::this_thread::sleep_for(std::chrono::microseconds(
        std::uniform_int_distribution<int>(0, i % 4 ? 3000 : 30000)(rng)));
    kill(pid, SIGKILL);
    int status = 0;
    waitpid(pid, &status, 0);
    killed += WIFSIGNALED(status);
    // what a killed run leaves is always readable by the next run
    if (fs::exists(run + "/episodes.csv")) {
      const std::string t = test::read_text(run + "/episodes.csv");
      EXPECT_EQ(t.rfind("point,", 0), 0u) << "iteration " << i;
    }
  }
  EXPECT_EQ(killed, 20) << "a run finished before its kill: the test would not exercise resuming";
  EXPECT_LT(rows_of(run + "/episodes.csv"), 150);
  ASSERT_EQ(run_sweep(file + " --out " + run, &out), 0) << out;
  EXPECT_EQ(test::read_text(run + "/episodes.csv"), test::read_text(dir + "/whole/episodes.csv"));
  EXPECT_EQ(test::read_text(run + "/summary.csv"), test::read_text(dir + "/whole/summary.csv"));
  // a finished sweep rerun runs nothing and changes nothing
  ASSERT_EQ(run_sweep(file + " --out " + run, &out), 0) << out;
  EXPECT_NE(out.find("(0 run now)"), std::string::npos) << out;
  EXPECT_EQ(test::read_text(run + "/episodes.csv"), test::read_text(dir + "/whole/episodes.csv"));
}

TEST(SweepCli, ATornLastLineIsRepairedAndItsEpisodeRunsAgain) {
  const std::string dir = test::temp_dir("sweep");
  const std::string file = small_sweep(dir);
  std::string out;
  ASSERT_EQ(run_sweep(file + " --out " + dir + "/a", &out), 0) << out;
  // cut the file in the middle of its last row
  const std::string full = test::read_text(dir + "/a/episodes.csv");
  std::ofstream(dir + "/a/episodes.csv", std::ios::trunc) << full.substr(0, full.size() - 9);
  ASSERT_EQ(test::run(kCamx + " sweep " + file + " --out " + dir + "/a", &out), 0) << out;
  EXPECT_NE(out.find("removed a torn last line"), std::string::npos) << out;
  EXPECT_NE(out.find("(1 run now)"), std::string::npos) << out;
  EXPECT_EQ(test::read_text(dir + "/a/episodes.csv"), full);
}

TEST(SweepCli, CtrlCStopsKeepsFinishedEpisodesAndExits130) {
  const std::string dir = test::temp_dir("sweep");
  const std::string file =
      write_sweep(dir,
                  "env: car\nsetting: mixed\nmethods: [greedy]\ngrid:\n  agents: [64]\n"
                  "cases: 400\nmax_steps: 200\ncandidates: 64\nthreads: 1\n");
  const int pid = test::spawn({kCamx, "sweep", file, "--out", dir + "/o", "--quiet"});
  const auto t0 = std::chrono::steady_clock::now();
  while (rows_of(dir + "/o/episodes.csv") < 3 &&
         std::chrono::steady_clock::now() - t0 < std::chrono::seconds(60)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  kill(pid, SIGINT);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 130);
  const int kept = rows_of(dir + "/o/episodes.csv");
  EXPECT_GE(kept, 3);
  EXPECT_LT(kept, 400);
  EXPECT_NE(test::read_text(dir + "/o/manifest.json").find("\"interrupted\""), std::string::npos);
}

TEST(SweepCli, ShardsMergedEqualTheUnshardedRunByteForByte) {
  const std::string dir = test::temp_dir("sweep");
  const std::string file = small_sweep(dir);
  std::string out;
  ASSERT_EQ(run_sweep(file + " --out " + dir + "/whole", &out), 0) << out;
  int total = 0;
  for (int i = 1; i <= 3; ++i) {
    ASSERT_EQ(run_sweep(file + " --out " + dir + "/s" + std::to_string(i) + " --shard " +
                            std::to_string(i) + "/3",
                        &out),
              0)
        << out;
    total += rows_of(dir + "/s" + std::to_string(i) + "/episodes.csv");
  }
  EXPECT_EQ(total, 30);
  // a shard directory resumed as another shard is refused
  EXPECT_EQ(run_sweep(file + " --out " + dir + "/s1 --shard 2/3", &out), 2) << out;
  EXPECT_NE(out.find("results of shard 1/3, not 2/3"), std::string::npos) << out;
  ASSERT_EQ(test::run(kCamx + " merge " + dir + "/s1 " + dir + "/s2 " + dir + "/s3 --out " + dir +
                          "/merged",
                      &out),
            0)
      << out;
  EXPECT_EQ(test::read_text(dir + "/merged/summary.csv"),
            test::read_text(dir + "/whole/summary.csv"));
  EXPECT_EQ(test::read_text(dir + "/merged/summary.md"),
            test::read_text(dir + "/whole/summary.md"));
  EXPECT_NE(test::read_text(dir + "/whole/summary.md").find("| 12 | - | 32x32 | greedy | - | 5 | "),
            std::string::npos);
  EXPECT_EQ(test::read_text(dir + "/merged/episodes.csv"),
            test::read_text(dir + "/whole/episodes.csv"));
  // an incomplete merge says what is missing
  ASSERT_EQ(test::run(kCamx + " merge " + dir + "/s1 " + dir + "/s3 --out " + dir + "/part", &out),
            0)
      << out;
  EXPECT_NE(out.find("10 of 30 episodes are still missing (shard 2/3: no directory given)"),
            std::string::npos)
      << out;
  // --complete refuses an incomplete merge and writes nothing; a complete one passes
  EXPECT_EQ(
      test::run(kCamx + " merge " + dir + "/s1 " + dir + "/s3 --complete --out " + dir + "/none",
                &out),
      1)
      << out;
  EXPECT_NE(out.find("nothing written"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(dir + "/none"));
  EXPECT_EQ(test::run(kCamx + " merge " + dir + "/s1 " + dir + "/s2 " + dir +
                          "/s3 --complete --out " + dir + "/all",
                      &out),
            0)
      << out;
}

TEST(SweepCli, TheSlurmArrayScriptRunsOneShardPerTask) {
  const std::string dir = test::temp_dir("sweep");
  const std::string file = small_sweep(dir);
  std::string out;
  ASSERT_EQ(run_sweep(file + " --out " + dir + "/whole", &out), 0) << out;
  const std::string script = std::string(CAMX_SOURCE_DIR) + "/scripts/slurm/slurm_sweep.sh";
  for (int i = 1; i <= 2; ++i) {
    ASSERT_EQ(test::run("CAMX=" + kCamx + " SLURM_ARRAY_TASK_ID=" + std::to_string(i) +
                            " SLURM_ARRAY_TASK_COUNT=2 bash " + script + " " + file + " " + dir +
                            "/array",
                        &out),
              0)
        << out;
    EXPECT_NE(out.find("shard " + std::to_string(i) + "/2"), std::string::npos) << out;
  }
  ASSERT_EQ(test::run(kCamx + " merge " + dir + "/array/shard-1 " + dir + "/array/shard-2 --out " +
                          dir + "/m",
                      &out),
            0)
      << out;
  EXPECT_EQ(test::read_text(dir + "/m/summary.csv"), test::read_text(dir + "/whole/summary.csv"));
  // the merge job's script: OUT/merged when every shard is complete
  const std::string merge = std::string(CAMX_SOURCE_DIR) + "/scripts/slurm/slurm_merge.sh";
  ASSERT_EQ(test::run("CAMX=" + kCamx + " bash " + merge + " " + dir + "/array 2", &out), 0) << out;
  EXPECT_EQ(test::read_text(dir + "/array/merged/episodes.csv"),
            test::read_text(dir + "/whole/episodes.csv"));
  // ... and nothing, naming the shard, when one is missing
  fs::rename(dir + "/array/shard-2", dir + "/shard-2-aside");
  fs::remove_all(dir + "/array/merged");
  EXPECT_EQ(test::run("CAMX=" + kCamx + " bash " + merge + " " + dir + "/array 2", &out), 1) << out;
  EXPECT_NE(out.find("(shard 2/2: no directory given)"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(dir + "/array/merged"));
  // outside a job array it says so
  EXPECT_NE(test::run("bash " + script + " " + file + " " + dir + "/array", &out), 0);
  EXPECT_NE(out.find("not running as a Slurm array task"), std::string::npos) << out;
}

// the arms' traces (joint-space goals, pos_dim 5) are read back and rendered as the swarms' are
TEST(SweepCli, AnArmsSweepWritesItsTraceAndVideo) {
  const std::string dir = test::temp_dir("sweep-ur5");
  const std::string file =
      write_sweep(dir,
                  "env: ur5\nmethods: [greedy]\ngrid:\n  agents: [2]\ncases: 1\n"
                  "max_steps: 4\ntraces:\n  cases: [0]\n  agents: [2]\n  video: true\n");
  std::string out;
  ASSERT_EQ(run_sweep(file + " --out " + dir + "/o", &out), 0) << out;
  const auto t = nlohmann::json::parse(test::read_text(dir + "/o/traces/p0-greedy-case0.json"));
  EXPECT_EQ(t["pos_dim"], 5);
  auto video = render::probe_video(dir + "/o/videos/p0-greedy-case0.mp4");
  ASSERT_TRUE(video.ok()) << video.error().message;
  EXPECT_EQ(video->frames, static_cast<int64_t>(t["states"].size()));
}

TEST(SweepCli, TracesHoldEveryStateOfTheChosenEpisodes) {
  const std::string dir = test::temp_dir("sweep");
  const std::string file =
      write_sweep(dir, "env: car\nsetting: mixed\nmethods: [cam, greedy]\nmodel: " + kModel +
                           "\ngrid:\n  agents: [2, 6]\ncases: 3\nmax_steps: 30\ncandidates: 64\n"
                           "traces:\n  cases: [1]\n  agents: [6]\n  video: true\n");
  std::string out;
  ASSERT_EQ(run_sweep(file + " --out " + dir + "/o", &out), 0) << out;
  // a video of each traced episode, one frame per state
  const auto states =
      nlohmann::json::parse(test::read_text(dir + "/o/traces/p1-cam-car-case1.json"))["states"]
          .size();
  auto video = render::probe_video(dir + "/o/videos/p1-cam-car-case1.mp4");
  ASSERT_TRUE(video.ok()) << video.error().message;
  EXPECT_EQ(video->frames, static_cast<int64_t>(states));
  EXPECT_TRUE(fs::exists(dir + "/o/videos/p1-greedy-case1.mp4"));
  EXPECT_EQ(std::distance(fs::directory_iterator(dir + "/o/videos"), fs::directory_iterator()), 2);
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir + "/o/traces"))
    names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  ASSERT_EQ(names, (std::vector<std::string>{"p1-cam-car-case1.json", "p1-greedy-case1.json"}));
  const auto t = nlohmann::json::parse(test::read_text(dir + "/o/traces/p1-greedy-case1.json"));
  EXPECT_EQ(t["format"], "camx-trace-1");
  EXPECT_EQ(t["agents"], 6);
  EXPECT_EQ(t["case_seed"], 1);
  ASSERT_EQ(t["goals"].size(), 6u);
  // the row of that episode: steps + 1 states, and the trace's collisions are the row's
  const std::string csv = test::read_text(dir + "/o/episodes.csv");
  const std::string key = "1,car,mixed,6,-1,32,1,greedy,,1,1,";
  const size_t at = csv.find(key);
  ASSERT_NE(at, std::string::npos) << csv;
  std::stringstream row(csv.substr(at + key.size()));
  std::string obstacles, steps, safety, reward, success, collisions;
  std::getline(row, obstacles, ',');
  std::getline(row, steps, ',');
  std::getline(row, safety, ',');
  std::getline(row, reward, ',');
  std::getline(row, success, ',');
  std::getline(row, collisions, '\n');
  ASSERT_EQ(t["states"].size(), static_cast<size_t>(std::stoi(steps) + 1));
  EXPECT_EQ(t["obstacles"].size(), static_cast<size_t>(std::stoi(obstacles)));
  int dangers = 0;
  for (const auto& d : t["danger"]) {
    for (const auto& v : d) dangers += v.get<int>();
  }
  EXPECT_EQ(dangers, std::stoi(collisions));
  // consecutive states of an agent are one car step apart (speed 0.05)
  const auto& s0 = t["states"][0][2];
  const auto& s1 = t["states"][1][2];
  EXPECT_NEAR(std::hypot(s1[0].get<double>() - s0[0].get<double>(),
                         s1[1].get<double>() - s0[1].get<double>()),
              0.05, 1e-5);
  // a trace key that names no grid agent count is refused
  const std::string badf = write_sweep(dir,
                                       "env: car\nsetting: mixed\nmethods: [greedy]\ngrid:\n  "
                                       "agents: [2]\ntraces:\n  cases: [0]\n  agents: [5]\n",
                                       "bad.yaml");
  EXPECT_EQ(test::run(kCamx + " check " + badf, &out), 2);
  EXPECT_NE(out.find("bad.yaml:8:11: key 'traces.agents': 5 is not an agent count of the grid"),
            std::string::npos)
      << out;
  const std::string badv = write_sweep(dir,
                                       "env: car\nsetting: mixed\nmethods: [greedy]\ngrid:\n  "
                                       "agents: [2]\ntraces:\n  cases: [0]\n  video: maybe\n",
                                       "badv.yaml");
  EXPECT_EQ(test::run(kCamx + " check " + badv, &out), 2);
  EXPECT_NE(out.find("badv.yaml:8:10: key 'traces.video'"), std::string::npos) << out;
  EXPECT_NE(out.find("true or false"), std::string::npos) << out;
}

TEST(SweepCli, AChangedScenarioIntoAnOldDirectoryIsRefusedUnlessForced) {
  const std::string dir = test::temp_dir("sweep");
  const std::string file = small_sweep(dir);
  std::string out;
  ASSERT_EQ(run_sweep(file + " --out " + dir + "/o", &out), 0) << out;
  const std::string before = test::read_text(dir + "/o/episodes.csv");
  std::ofstream(file, std::ios::app) << "threads: 1\n";
  EXPECT_EQ(run_sweep(file + " --out " + dir + "/o", &out), 2) << out;
  EXPECT_NE(out.find("another version of the scenario file"), std::string::npos) << out;
  EXPECT_EQ(test::read_text(dir + "/o/episodes.csv"), before);
  ASSERT_EQ(run_sweep(file + " --out " + dir + "/o --force", &out), 0) << out;
  // the old results were moved aside, not lost; the results do not depend on threads
  bool kept = false;
  for (const auto& e : fs::directory_iterator(dir + "/o")) {
    if (e.path().filename().string().rfind("replaced-", 0) == 0)
      kept = test::read_text((e.path() / "episodes.csv").string()) == before;
  }
  EXPECT_TRUE(kept);
  EXPECT_EQ(test::read_text(dir + "/o/episodes.csv"), before);
}

}  // namespace camx

namespace camx {

namespace {

// a random Car CAM of that seed at path
void write_small_model(const std::string& path, uint64_t seed) {
  ASSERT_TRUE(write_safetensors(
                  path, cam_model_to_tensors(make_random_cam_model(16, 2, 9, 1, seed, "car", 0.0f)))
                  .ok());
}

}  // namespace

// A model file that changed since a directory's rows ran with it: the sweep refuses to mix the
// two (nothing touched), --rerun-changed moves only that model's rows aside and runs them again,
// and shards that ran different versions do not merge.
TEST(SweepCli, AChangedModelIsRefusedOrRunAgainAlone) {
  const std::string dir = test::temp_dir("sweep");
  write_small_model(dir + "/m.safetensors", 4);
  const std::string file = write_sweep(
      dir,
      "env: car\nsetting: mixed\nmethods: [cam, greedy]\nmodel: m.safetensors\n"
      "grid:\n  agents: [2, 6]\n  size: [4]\ncases: 3\nseed: 7\nmax_steps: 30\ncandidates: 64\n");
  std::string out;
  ASSERT_EQ(run_sweep(file + " --out " + dir + "/o", &out), 0) << out;
  ASSERT_EQ(run_sweep(file + " --out " + dir + "/s1 --shard 1/2", &out), 0) << out;
  const std::string before = test::read_text(dir + "/o/episodes.csv");
  fs::copy_file(kModel, dir + "/m.safetensors", fs::copy_options::overwrite_existing);
  EXPECT_EQ(run_sweep(file + " --out " + dir + "/o", &out), 2) << out;
  EXPECT_NE(out.find("other versions of model 'm' (" + dir + "/m.safetensors: fingerprint "),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("--rerun-changed"), std::string::npos) << out;
  EXPECT_EQ(test::read_text(dir + "/o/episodes.csv"), before);
  // the new model's rows equal a fresh run's; greedy's are the old ones, kept
  ASSERT_EQ(run_sweep(file + " --out " + dir + "/o --rerun-changed", &out), 0) << out;
  EXPECT_NE(out.find("moved the 6 episodes of model 'm'"), std::string::npos) << out;
  ASSERT_EQ(run_sweep(file + " --out " + dir + "/fresh", &out), 0) << out;
  EXPECT_EQ(test::read_text(dir + "/o/episodes.csv"), test::read_text(dir + "/fresh/episodes.csv"));
  EXPECT_NE(test::read_text(dir + "/o/episodes.csv"), before);
  int aside = 0;
  for (const auto& e : fs::directory_iterator(dir + "/o"))
    if (e.path().filename().string().rfind("replaced-", 0) == 0)
      aside = rows_of((e.path() / "episodes.csv").string());
  EXPECT_EQ(aside, 6) << "the old model's rows are kept aside";
  // the directory now records the new file: a plain resume runs nothing
  ASSERT_EQ(run_sweep(file + " --out " + dir + "/o", &out), 0) << out;
  // shard 1 ran the old file, shard 2 the new one
  ASSERT_EQ(run_sweep(file + " --out " + dir + "/s2 --shard 2/2", &out), 0) << out;
  EXPECT_EQ(test::run(kCamx + " merge " + dir + "/s1 " + dir + "/s2 --out " + dir + "/m", &out), 2)
      << out;
  EXPECT_NE(out.find("another version of model 'm'"), std::string::npos) << out;
}

}  // namespace camx
