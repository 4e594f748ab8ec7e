// `camx eval` end to end: the binary's exit codes, messages and CSV files.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "core/nn/cam_model.h"
#include "test_util.h"

namespace camx {

namespace {

const std::string kCamx = CAMX_BINARY;

int camx(const std::string& args, std::string* out = nullptr) {
  return test::run(kCamx + " " + args, out);
}

void expect_refused(const std::string& args, const std::string& needle) {
  std::string out;
  EXPECT_EQ(camx(args, &out), 2) << args << "\n" << out;
  EXPECT_NE(out.find(needle), std::string::npos) << args << "\n" << out;
}

std::string small_model(const std::string& dir, const std::string& env = "car") {
  const std::string path = dir + "/small.safetensors";
  EXPECT_TRUE(write_safetensors(
                  path, cam_model_to_tensors(make_random_cam_model(16, 3, 9, 1, 4, env, 0.0f)))
                  .ok());
  return path;
}

double summary_value(const std::string& dir, const std::string& column) {
  const auto rows = test::read_csv(dir + "/summary.csv");
  for (size_t c = 0; c < rows[0].size(); ++c) {
    if (rows[0][c] == column) return std::stod(rows[1][c]);
  }
  ADD_FAILURE() << "no column " << column;
  return 0;
}

}  // namespace

TEST(EvalCli, BadInputIsRefusedWithExitCode2BeforeAnyWork) {
  const std::string dir = test::temp_dir("cli");
  const std::string out = " --out " + dir + "/o";
  expect_refused("eval --bogus 1" + out, "bogus");
  expect_refused("eval --agents 0 --method greedy" + out, "--agents must be a positive integer");
  expect_refused("eval --cases -2 --method greedy" + out, "--cases must be a positive integer");
  expect_refused("eval --agents notanumber" + out,
                 "--agents: expected an integer, got 'notanumber'");
  expect_refused("eval --candidates 0 --method greedy" + out, "--candidates must be in");
  expect_refused("eval --max-steps 0 --method greedy" + out,
                 "--max-steps must be a positive integer");
  expect_refused("eval --setting mixed --agents 2000 --method greedy" + out,
                 "too few for 2000 agents");
  expect_refused("eval --setting dynamic --size 2 --agents 8 --method greedy" + out,
                 "too few for 8 agents");
  expect_refused("eval --env plane --method greedy" + out, "unknown env 'plane'");
  expect_refused("eval --method magic" + out, "unknown method 'magic'");
  expect_refused("eval --setting windy --method greedy" + out, "unknown setting 'windy'");
  expect_refused("eval --model " + dir + "/none.safetensors" + out,
                 "cannot read the model file: No such file");
  expect_refused("eval --model " + small_model(dir, "drone") + out, "trained for env 'drone'");
  expect_refused("eval --method greedy --out /proc/camx-cannot-write",
                 "cannot write to the output directory");
  expect_refused("eval --method greedy --threshold 0.1" + out,
                 "--threshold applies to the CAM methods");
  expect_refused("eval --model " + small_model(dir, "car") + " --threshold nan" + out,
                 "--threshold must be a finite number");
  expect_refused("eval --env ur5 --method greedy --preferred-candidate maybe" + out,
                 "--preferred-candidate: expected true or false, got 'maybe'");
  expect_refused("eval --env dubins --method greedy --preferred-candidate true" + out,
                 "the dubins env has no preferred action");
  {
    std::ofstream(dir + "/pref.yaml") << "env: ur5\nmethod: greedy\npreferred_candidate: 2\n";
    expect_refused("eval " + dir + "/pref.yaml" + out,
                   "pref.yaml:3:22: key 'preferred_candidate': expected true or false, got '2'");
  }
  {
    std::ofstream(dir + "/bad.yaml") << "env: car\nagnts: 5\n";
    expect_refused("eval " + dir + "/bad.yaml" + out,
                   "bad.yaml:2:1: unknown key 'agnts' (did you mean 'agents'?)");
  }
  // run from another directory, the default model is still the shipped one
  {
    std::string msg;
    EXPECT_EQ(test::run("cd " + dir + " && " + kCamx +
                            " eval --agents 8 --cases 1 --max-steps 20 --quiet --out o2",
                        &msg),
              0)
        << msg;
    EXPECT_NE(msg.find("cam (threshold 0.020000, the model's for mixed)"), std::string::npos)
        << msg;
  }
  EXPECT_FALSE(std::filesystem::exists(dir + "/o/episodes.csv"));
}

TEST(EvalCli, WritesEpisodesAndSummaryCsv) {
  const std::string dir = test::temp_dir("cli");
  std::string out;
  ASSERT_EQ(camx("eval --method greedy --setting mixed --agents 8 --cases 3 --max-steps 40 --quiet "
                 "--out " +
                     dir,
                 &out),
            0)
      << out;
  const auto ep = test::read_csv(dir + "/episodes.csv");
  ASSERT_EQ(ep.size(), 4u);
  EXPECT_EQ(ep[0], (std::vector<std::string>{"env", "setting", "agents", "obstacles", "case_seed",
                                             "method", "steps", "safety_rate", "reward",
                                             "success_rate", "collisions", "wall_time_s"}));
  for (int k = 1; k <= 3; ++k) {
    EXPECT_EQ(ep[k][0], "car");
    EXPECT_EQ(ep[k][2], "8");
    EXPECT_EQ(ep[k][4], std::to_string(k - 1));
    EXPECT_EQ(ep[k][5], "greedy");
    EXPECT_LE(std::stoi(ep[k][6]), 40);
    // safety = 1 - collisions / ((steps + 1) * agents)
    EXPECT_NEAR(std::stod(ep[k][7]), 1.0 - std::stod(ep[k][10]) / ((std::stoi(ep[k][6]) + 1) * 8.0),
                1e-6);
  }
  const auto sm = test::read_csv(dir + "/summary.csv");
  ASSERT_EQ(sm.size(), 2u);
  EXPECT_EQ(sm[1][4], "3");
  EXPECT_NE(out.find("wrote"), std::string::npos);
}

// `camx eval ARGS` at each thread count into OUT/t<threads>: every run's episodes equal the
// first's
void expect_same_episodes_for_threads(const std::string& args, const std::string& out,
                                      std::initializer_list<int> threads) {
  std::string reference;
  for (int t : threads) {
    const std::string o = out + "/t" + std::to_string(t);
    std::string said;
    ASSERT_EQ(camx("eval " + args + " --quiet --threads " + std::to_string(t) + " --out " + o,
                   &said),
              0)
        << said;
    const std::string csv = test::without_wall_time(o + "/episodes.csv");
    if (reference.empty())
      reference = csv;
    else
      EXPECT_EQ(csv, reference) << args << ", threads " << t;
  }
}

TEST(EvalCli, SameResultsForAnyThreadCount) {
  const std::string dir = test::temp_dir("cli");
  const std::string model = small_model(dir);
  expect_same_episodes_for_threads(
      "--model " + model + " --setting mixed --size 8 --agents 24 --cases 4 --max-steps 60", dir,
      {1, 2, 8});
}

// ORCA on each env it applies to: the same episodes for any thread count, and it avoids more
// than the preference alone does
TEST(EvalCli, OrcaGivesTheSameResultsForAnyThreadCountInEveryEnv) {
  const std::string dir = test::temp_dir("cli");
  for (const std::string env : {"car", "dubins", "drone"}) {
    expect_same_episodes_for_threads(
        "--env " + env + " --method orca --setting mixed --size 8 --agents 24 --cases 3 "
                         "--max-steps 60",
        dir + "/" + env, {1, 2});
    const std::string g = dir + "/" + env + "greedy";
    ASSERT_EQ(camx("eval --env " + env +
                   " --method greedy --setting mixed --size 8 --agents 24 --cases 3 "
                   "--max-steps 60 --quiet --out " +
                   g),
              0);
    const double orca_safety =
        std::stod(test::read_csv(dir + "/" + env + "/t1/summary.csv")[1][5]);
    const double greedy_safety = std::stod(test::read_csv(g + "/summary.csv")[1][5]);
    EXPECT_GT(orca_safety, greedy_safety) << env;
  }
  std::string out;
  EXPECT_EQ(camx("eval --env ur5 --method orca --cases 1 --quiet --out " + dir + "/u 2>&1", &out),
            2);
  EXPECT_NE(out.find("positions and velocities"), std::string::npos) << out;
  EXPECT_EQ(camx("eval --env point --method orca --cases 1 --quiet --out " + dir + "/p 2>&1", &out),
            2);
  EXPECT_NE(out.find("orca"), std::string::npos) << out;
}

TEST(EvalCli, AnEpisodeDoesNotDependOnWhichEpisodesRunBesideIt) {
  const std::string dir = test::temp_dir("cli");
  const std::string model = small_model(dir);
  const std::string common =
      " --model " + model + " --setting mixed --size 8 --agents 20 --max-steps 40 --quiet";
  ASSERT_EQ(camx("eval" + common + " --cases 5 --out " + dir + "/all"), 0);
  ASSERT_EQ(camx("eval" + common + " --seed 3 --cases 2 --threads 1 --out " + dir + "/part"), 0);
  const auto all = test::read_csv(dir + "/all/episodes.csv");
  const auto part = test::read_csv(dir + "/part/episodes.csv");
  ASSERT_EQ(part.size(), 3u);
  for (int k = 1; k <= 2; ++k) {
    auto a = all[3 + k], b = part[k];
    a.pop_back();  // wall time
    b.pop_back();
    EXPECT_EQ(a, b) << "case seed " << b[4];
  }
}

TEST(EvalCli, BenchPrintsEveryFigureAsJson) {
  std::string out;
  ASSERT_EQ(camx("bench --quick --json 2>/dev/null", &out), 0) << out;
  const auto j = nlohmann::json::parse(out.substr(out.find('{')));
  for (const char* key :
       {"kernel", "encoder_peak_fraction", "ms_per_agent_step", "scaling_exponent",
        "mixed_scaling_exponent", "env_agent_steps_per_s", "fixed_density_ms_per_agent_step"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_GT(j["kernel"][0]["kernel_pairs_per_s"].get<double>(), 0.0);
  // --quick times for milliseconds: only that each figure was measured, not its size
  EXPECT_GT(j["encoder_peak_fraction"].get<double>(), 0.0);
  EXPECT_GT(j["gemm_peak_gflops"].get<double>(), 0.0);
  EXPECT_GT(j["ms_per_agent_step"]["mixed"]["2000"]["64"].get<double>(), 0.0);
  EXPECT_GT(j["ms_per_agent_step"]["chase"]["64"].get<double>(), 0.0);
  EXPECT_GT(j["ms_per_agent_step"]["dynamic"]["256"].get<double>(), 0.0);
  EXPECT_GT(j["dense"]["chase"]["obstacles"].get<double>(), 10.0);
  EXPECT_GT(j["dense"]["chase"]["encoder_peak_fraction"].get<double>(), 0.0);
  EXPECT_GT(j["env_agent_steps_per_s"].get<double>(), 0.0);
  // the scenes' drawing and the training section (--quick: one CAM round, no validation)
  EXPECT_GT(j["scene_seconds"]["4096"].get<double>(), 0.0);
  const auto& car = j["training"]["train_car"];
  EXPECT_GT(car["episodes_per_s"].get<double>(), 0.0);
  EXPECT_GT(car["gemm_peak_share"].get<double>(), 0.0);
  double share = 0;
  for (const char* phase : {"rollout", "forward", "backward", "optimiser"}) {
    EXPECT_GT(car["phase_share"][phase].get<double>(), 0.0) << phase;
    share += car["phase_share"][phase].get<double>();
  }
  EXPECT_GT(share, 0.9);
  EXPECT_LE(share, 1.0 + 1e-9);
  EXPECT_TRUE(car["projected_recipe_minutes"].is_null());
  // the arms' sections find their env, its fixtures and its built-in description
  EXPECT_FALSE(j["ur5_collision"].contains("error")) << j["ur5_collision"].dump();
  EXPECT_GT(j["ur5_collision"]["primitive_us"].get<double>(), 0.0);
  EXPECT_GT(j["ur5_collision"]["primitive_narrow_tests"].get<double>(), 0.0);
  EXPECT_GT(j["ur5_render"]["frames"].get<int>(), 0);
}

TEST(EvalCli, BenchRunsTheNamedSectionsOnly) {
  std::string out;
  ASSERT_EQ(camx("bench --quick --json --only scenes 2>/dev/null", &out), 0) << out;
  const auto j = nlohmann::json::parse(out.substr(out.find('{')));
  EXPECT_TRUE(j.contains("scene_seconds"));
  EXPECT_FALSE(j.contains("kernel"));
  EXPECT_FALSE(j.contains("training"));
  // a section that reads another's figure runs alone too (dense: the mixed 512-agent figure)
  ASSERT_EQ(camx("bench --quick --json --only dense 2>/dev/null", &out), 0) << out;
  const auto d = nlohmann::json::parse(out.substr(out.find('{')));
  EXPECT_TRUE(d.contains("dense"));
  EXPECT_FALSE(d["ms_per_agent_step"].contains("mixed"));
  EXPECT_EQ(camx("bench --only scenes,nope 2>&1", &out), 2);
  EXPECT_NE(out.find("no section 'nope'"), std::string::npos) << out;
  EXPECT_NE(out.find("training"), std::string::npos) << out;
}

TEST(EvalCli, ScenarioFileAndFlagsAgree) {
  const std::string dir = test::temp_dir("cli");
  std::ofstream(dir + "/s.yaml")
      << "env: car\nsetting: mixed\nagents: 8\ncases: 2\nmethod: greedy\nmax_steps: 30\n";
  ASSERT_EQ(camx("eval " + dir + "/s.yaml --quiet --out " + dir + "/a"), 0);
  ASSERT_EQ(camx("eval --setting mixed --agents 8 --cases 2 --method greedy --max-steps 30 --quiet "
                 "--out " +
                 dir + "/b"),
            0);
  EXPECT_EQ(test::without_wall_time(dir + "/a/episodes.csv"), test::without_wall_time(dir + "/b/episodes.csv"));
}

TEST(EvalCli, TheShippedModelIsTheDefaultAndSafe) {
  const std::string shipped = std::string(CAMX_SOURCE_DIR) + "/scenarios/models/car.safetensors";
  auto m = load_cam_model(shipped);
  ASSERT_TRUE(m.ok()) << m.error().message;
  EXPECT_EQ(m->env, "car");
  EXPECT_EQ(m->hidden, 128);
  // calibrated per task (docs/guide/calibration.md): navigation 0.02, the chase 0.1
  for (const char* setting : {"train", "static", "dynamic", "mixed"})
    EXPECT_FLOAT_EQ(m->threshold_in(setting), 0.02f) << setting;
  EXPECT_FLOAT_EQ(m->threshold_in("chase"), 0.1f);
  const std::string dir = test::temp_dir("cli");
  std::string out;
  // from the source tree the default model path resolves to the shipped file
  ASSERT_EQ(
      test::run("cd " + std::string(CAMX_SOURCE_DIR) + " && " + kCamx +
                    " eval --setting mixed --agents 64 --cases 4 --quiet --out " + dir + "/cam",
                &out),
      0)
      << out;
  ASSERT_EQ(camx("eval --method greedy --setting mixed --agents 64 --cases 4 --quiet --out " + dir +
                 "/greedy"),
            0);
  const double cam = summary_value(dir + "/cam", "safety_rate_mean");
  EXPECT_GE(cam, 0.99);
  EXPECT_LT(summary_value(dir + "/greedy", "safety_rate_mean"), cam - 0.03);
}

TEST(EvalCli, ThresholdOverridesTheModelsAndIsNamedInTheSummaryLine) {
  const std::string model = std::string(CAMX_SOURCE_DIR) + "/scenarios/models/car.safetensors";
  const std::string dir = test::temp_dir("cli");
  const std::string run =
      "eval --model " + model + " --setting mixed --agents 16 --cases 2 --max-steps 60 --quiet";
  std::string own, never;
  ASSERT_EQ(camx(run + " --out " + dir + "/own", &own), 0) << own;
  // nothing is admissible at a huge threshold: every agent takes its argmax phi, not the goal
  ASSERT_EQ(camx(run + " --threshold 1e9 --out " + dir + "/never", &never), 0) << never;
  EXPECT_NE(own.find("cam (threshold 0.020000, the model's for mixed)"), std::string::npos) << own;
  EXPECT_NE(never.find("cam (threshold 1000000000.000000)"), std::string::npos) << never;
  EXPECT_GT(summary_value(dir + "/own", "reward_mean"),
            summary_value(dir + "/never", "reward_mean") + 0.5);
}

TEST(EvalCli, TheShippedDubinsModelIsSafeAtItsCalibratedThreshold) {
  const std::string dir = test::temp_dir("cli");
  std::string out;
  // the shipped scenario (no threshold key: the model's calibrated 0.1) at 32 agents, a few cases
  ASSERT_EQ(
      test::run(
          "cd " + std::string(CAMX_SOURCE_DIR) + " && " + kCamx +
              " eval scenarios/eval/dubins_mixed_64.yaml --agents 32 --cases 3 --quiet --out " +
              dir + "/cam",
          &out),
      0)
      << out;
  EXPECT_NE(out.find("(threshold 0.100000)"), std::string::npos) << out;
  ASSERT_EQ(
      camx(
          "eval --env dubins --method greedy --setting mixed --agents 32 --cases 3 --quiet --out " +
          dir + "/greedy"),
      0);
  const double cam = summary_value(dir + "/cam", "safety_rate_mean");
  EXPECT_GE(cam, 0.99);
  EXPECT_GE(summary_value(dir + "/cam", "success_rate_mean"), 0.95);
  EXPECT_LT(summary_value(dir + "/greedy", "safety_rate_mean"), cam - 0.03);
}

TEST(EvalCli, ReferenceModelIsSafeWhereGreedyIsNot) {
  CAMX_REQUIRE_REFERENCE(model, "models/car_v125.safetensors");
  const std::string dir = test::temp_dir("cli");
  const std::string common = " --setting mixed --agents 64 --cases 4 --quiet";
  ASSERT_EQ(camx("eval --model " + model + common + " --out " + dir + "/cam"), 0);
  ASSERT_EQ(camx("eval --method greedy" + common + " --out " + dir + "/greedy"), 0);
  const double cam = summary_value(dir + "/cam", "safety_rate_mean");
  const double greedy = summary_value(dir + "/greedy", "safety_rate_mean");
  EXPECT_GE(cam, 0.99);
  EXPECT_LT(greedy, cam - 0.03);
  EXPECT_GT(summary_value(dir + "/cam", "success_rate_mean"), 0.9);
}

TEST(EvalCli, PotentialFieldBaselineNeedsNoModelAndAvoidsWhatGreedyHits) {
  const std::string dir = test::temp_dir("cli");
  const std::string common =
      " --setting mixed --agents 32 --cases 3 --max-steps 120 --candidates 200 --quiet";
  ASSERT_EQ(camx("eval --method potential-field --model /nonexistent.safetensors" + common +
                 " --out " + dir + "/pf"),
            0);
  ASSERT_EQ(camx("eval --method greedy" + common + " --out " + dir + "/greedy"), 0);
  const double pf = summary_value(dir + "/pf", "safety_rate_mean");
  const double greedy = summary_value(dir + "/greedy", "safety_rate_mean");
  // the repulsive term keeps agents off obstacles and each other that greedy drives into
  EXPECT_GT(pf, greedy + 0.05);
  EXPECT_GT(pf, 0.99);
}

}  // namespace camx

namespace camx {

TEST(EvalCli, SigtermStopsTheRunWritesNothingAndExits130) {
  const std::string dir = test::temp_dir("eval-sigterm");
  const int pid = test::spawn({CAMX_BINARY, "eval", "--method", "greedy", "--agents", "64",
                               "--cases", "400", "--max-steps", "300", "--candidates", "64",
                               "--threads", "1", "--quiet", "--out", dir + "/o"});
  // the output directory is made (and probed) once the plan holds, before the episodes run
  const auto t0 = std::chrono::steady_clock::now();
  while (!std::filesystem::exists(dir + "/o") &&
         std::chrono::steady_clock::now() - t0 < std::chrono::seconds(60))
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  kill(pid, SIGTERM);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 130);
  EXPECT_FALSE(std::filesystem::exists(dir + "/o/episodes.csv"));
  EXPECT_FALSE(std::filesystem::exists(dir + "/o/summary.csv"));
}

}  // namespace camx
