// `camx calibrate`: the rule, the suite file's checks and the refusal of shipped case seeds, a
// small calibration end to end (its table, figure and model), and the override.
#include "cli/run/calibrate_run.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <tuple>

#include "core/io/safetensors.h"
#include "envs/registry.h"
#include "test_util.h"

namespace camx {
namespace {

namespace fs = std::filesystem;
using run::CalibrationRow;

const std::string kCamx = CAMX_BINARY;
const std::string kModel = std::string(CAMX_SOURCE_DIR) + "/scenarios/models/car.safetensors";

TEST(Calibration, TheRuleTakesTheHighestRewardSumThenTheSafestThenTheLowest) {
  const std::vector<double> t = {0.0, 0.02, 0.07};
  auto rows = [](double r0, double s0, double r1, double s1, double r2, double s2) {
    return std::vector<CalibrationRow>{
        {0.0, "a", 1, s0, r0, 1},  {0.0, "b", 1, 1.0, 1.0, 1},   {0.02, "a", 1, s1, r1, 1},
        {0.02, "b", 1, 1.0, 1.0, 1}, {0.07, "a", 1, s2, r2, 1}, {0.07, "b", 1, 1.0, 1.0, 1}};
  };
  EXPECT_EQ(run::choose_threshold(t, rows(1, 0.9, 3, 0.9, 2, 0.99)), 1);  // the reward sum
  EXPECT_EQ(run::choose_threshold(t, rows(1, 0.9, 3, 0.9, 3, 0.99)), 2);  // tie: the safer
  EXPECT_EQ(run::choose_threshold(t, rows(3, 0.99, 3, 0.9, 3, 0.99)), 0);  // then the lower
  // the sum is over the whole suite: a loss in one setting can outweigh gains in another
  std::vector<CalibrationRow> r = rows(2, 1, 2.5, 1, 2, 1);
  r[3].reward = 0.0;  // threshold 0.02 costs setting b a whole point
  EXPECT_EQ(run::choose_threshold(t, r), 0);
}

// --per-task: the same rule over each task's entries alone, for every setting of the task
TEST(Calibration, PerTaskTheRuleRunsOverEachTasksEntriesAlone) {
  run::Suite suite;
  suite.thresholds = {0.0, 0.02, 0.07};
  suite.entries = {{"mixed-64", "mixed", 64, -1, {}, 0}, {"dynamic-16", "dynamic", 16, -1, {}, 0},
                   {"chase-64", "chase", 64, -1, {}, 0}};
  // navigation is best at 0.02 (though dynamic alone would take 0.07), the chase at 0.07 by
  // more than navigation loses there
  const std::vector<CalibrationRow> rows = {
      {0.0, "mixed-64", 1, 1, 8.0, 1},   {0.02, "mixed-64", 1, 1, 8.7, 1},
      {0.07, "mixed-64", 1, 1, 6.5, 1},  {0.0, "dynamic-16", 1, 1, 7.0, 1},
      {0.02, "dynamic-16", 1, 1, 8.1, 1}, {0.07, "dynamic-16", 1, 1, 8.2, 1},
      {0.0, "chase-64", 1, 1, -50, 1},   {0.02, "chase-64", 1, 1, -14, 1},
      {0.07, "chase-64", 1, 1, 3.0, 1}};
  EXPECT_EQ(run::choose_threshold(suite.thresholds, rows), 2);
  const std::map<std::string, int> per =
      run::choose_task_thresholds(suite, rows, find_env("car")->spec());
  EXPECT_EQ(per, (std::map<std::string, int>{
                     {"chase", 2}, {"dynamic", 1}, {"mixed", 1}, {"static", 1}, {"train", 1}}));
  // a suite without the chase leaves the chase to the suite's threshold
  const std::vector<CalibrationRow> navigation(rows.begin(), rows.begin() + 6);
  run::Suite nav = suite;
  nav.entries.pop_back();
  EXPECT_EQ(run::choose_task_thresholds(nav, navigation, find_env("car")->spec()).count("chase"),
            0u);
}

std::string write(const std::string& dir, const std::string& name, const std::string& body) {
  std::ofstream(dir + "/" + name) << body;
  return dir + "/" + name;
}

TEST(Calibration, SuiteFilesAreCheckedAndShippedCaseSeedsRefused) {
  const std::string dir = test::temp_dir("calibrate");
  const EnvSpec& car = find_env("car")->spec();
  auto refused = [&](const std::string& body, const std::string& says) {
    auto s = run::read_suite(write(dir, "s.yaml", body), car);
    ASSERT_FALSE(s.ok()) << body;
    EXPECT_NE(s.error().message.find(says), std::string::npos) << s.error().message;
  };
  const std::string entries = "settings:\n  - {setting: mixed, agents: 8}\n";
  refused("seed: 0\n" + entries, "overlap the shipped tables");
  refused("seed: 999999\n" + entries, "below 1000000");
  refused("seed: 1000000\nsettings:\n  - {setting: swarm, agents: 8}\n", "no setting 'swarm'");
  refused("seed: 1000000\nsettings:\n  - {setting: mixed, agnets: 8}\n", "did you mean 'agents'");
  refused("seed: 1000000\nthresholds: [0.02, 2]\n" + entries, "in [-1, 1]");
  refused("seed: 1000000\ncases: x\n" + entries, "s.yaml:2:");
  refused("seed: 1000000\n", "no settings");
  auto ok = run::read_suite(
      write(dir, "s.yaml", "seed: 2000000\ncases: 3\n" + entries +
                               "  - {setting: chase, agents: 16, density: 0, label: free}\n"),
      car);
  ASSERT_TRUE(ok.ok()) << ok.error().message;
  ASSERT_EQ(ok->entries.size(), 2u);
  EXPECT_EQ(ok->entries[0].label, "mixed-8");
  EXPECT_EQ(ok->entries[1].label, "free");
  EXPECT_EQ(ok->thresholds, run::default_suite(car).thresholds);
  // the default suite: every setting but training's, the chasing game with and without
  // obstacles, from a seed no shipped table uses
  const run::Suite d = run::default_suite(car);
  EXPECT_GE(d.seed, run::kCalibrationSeeds);
  std::set<std::string> labels;
  for (const auto& e : d.entries) labels.insert(e.label);
  EXPECT_EQ(labels, (std::set<std::string>{"static-3-obstacles10", "dynamic-16", "dynamic-128",
                                           "mixed-64", "mixed-256", "chase-64",
                                           "chase-64-density0"}));
  EXPECT_EQ(run::default_suite(find_env("ur5")->spec()).entries.size(), 3u);
}

// every shipped scenario, sweep and experiment file, and every seed the docs' commands name,
// stays below the calibrations' case seeds
TEST(Calibration, NoShippedTableUsesACalibrationsCaseSeeds) {
  int files = 0;
  const std::regex seed(R"((?:^|\n)\s*seed:\s*(\d+))"), cases(R"((?:^|\n)\s*cases:\s*(\d+))"),
      flag(R"(--seed[ =](\d+))");
  for (const char* root : {"scenarios", "docs"})
    for (const auto& f : fs::recursive_directory_iterator(std::string(CAMX_SOURCE_DIR) + "/" + root)) {
      const std::string ext = f.path().extension().string();
      if (ext != ".yaml" && ext != ".md") continue;
      const std::string text = test::read_text(f.path().string());
      long long first = 0, count = 100;
      std::smatch m;
      // (training configs have no case seeds; calibration suites start at the bound)
      const std::string path = f.path().string();
      if (ext == ".yaml" && path.find("/train/") == std::string::npos &&
          path.find("/calibration/") == std::string::npos) {
        if (std::regex_search(text, m, seed)) first = std::stoll(m[1]);
        if (std::regex_search(text, m, cases)) count = std::stoll(m[1]);
        EXPECT_LE(first + count, static_cast<long long>(run::kCalibrationSeeds)) << f.path();
        ++files;
      }
      for (auto it = std::sregex_iterator(text.begin(), text.end(), flag);
           it != std::sregex_iterator(); ++it)
        EXPECT_LT(std::stoll((*it)[1]) + 1000, static_cast<long long>(run::kCalibrationSeeds))
            << f.path();
    }
  EXPECT_GT(files, 20);
}

// the rule by hand over the calibration table's rows of one entry label => its threshold
std::string best_of(const std::vector<std::vector<std::string>>& rows, const std::string& label) {
  std::string best;
  double best_reward = 0;
  for (size_t i = 1; i < rows.size(); ++i)
    if (rows[i][1] == label && (best.empty() || std::stod(rows[i][4]) > best_reward + 1e-9))
      best = rows[i][0], best_reward = std::stod(rows[i][4]);
  return best;
}

// `--per-task` over the same suite (resumed, nothing run again): each task's threshold by the rule
// over its entry, written for its settings, used by eval in them and said so; --threshold still
// wins; a bad setting threshold is refused naming its key
void expect_per_task_thresholds(const std::string& dir, const std::string& suite,
                                   const std::string& out,
                                   const std::vector<std::vector<std::string>>& rows) {
  std::string said;
  ASSERT_EQ(test::run(kCamx + " calibrate " + kModel + " --suite " + suite + " --out " + out +
                          " --per-task 2>&1",
                      &said),
            0)
      << said;
  EXPECT_NE(said.find("0 episodes to run"), std::string::npos) << said;
  EXPECT_NE(said.find("per task: chase " + best_of(rows, "chase-free") + " (chase); navigation " +
                      best_of(rows, "mixed-12") + " (dynamic, mixed, static, train)"),
            std::string::npos)
      << said;
  const std::string model = out + "/model.safetensors";
  auto file = read_safetensors(model);
  ASSERT_TRUE(file.ok());
  EXPECT_EQ(std::stod(file->metadata.at("threshold.chase")), std::stod(best_of(rows, "chase-free")));
  for (const char* setting : {"train", "static", "dynamic", "mixed"})
    EXPECT_EQ(std::stod(file->metadata.at("threshold." + std::string(setting))),
              std::stod(best_of(rows, "mixed-12")));
  EXPECT_TRUE(file->metadata.count("calibration.per_task"));
  const std::string common = " --agents 6 --cases 2 --max-steps 30 --quiet";
  for (const auto& [setting, label] :
       {std::pair{"chase", "chase-free"}, std::pair{"dynamic", "mixed-12"}}) {
    const std::string t = best_of(rows, label), flags = " --setting " + std::string(setting) + common;
    ASSERT_EQ(test::run(kCamx + " eval --model " + model + flags + " --out " + dir + "/p" +
                            setting + " 2>&1",
                        &said),
              0)
        << said;
    char shown[32];  // as eval prints it
    std::snprintf(shown, sizeof shown, "%.6f", std::stod(t));
    EXPECT_NE(said.find("(threshold " + std::string(shown) + ", the model's for " + setting + ")"),
              std::string::npos)
        << said;
    ASSERT_EQ(test::run(kCamx + " eval --model " + kModel + " --threshold " + t + flags +
                        " --out " + dir + "/q" + setting),
              0);
    EXPECT_EQ(test::without_wall_time(dir + "/p" + setting + "/episodes.csv"),
              test::without_wall_time(dir + "/q" + setting + "/episodes.csv"));
  }
  ASSERT_EQ(test::run(kCamx + " eval --model " + model + " --setting chase --threshold 0.5" +
                          common + " --out " + dir + "/ov 2>&1",
                      &said),
            0);
  EXPECT_NE(said.find("(threshold 0.500000)"), std::string::npos) << said;
  // a setting without its own threshold takes the default, and says so
  TensorFile partial = *file;
  partial.metadata.erase("threshold.dynamic");
  ASSERT_TRUE(write_safetensors(dir + "/partial.safetensors", partial).ok());
  ASSERT_EQ(test::run(kCamx + " eval --model " + dir + "/partial.safetensors --setting dynamic" +
                          common + " --out " + dir + "/dy 2>&1",
                      &said),
            0);
  EXPECT_NE(said.find("the model's default)"), std::string::npos) << said;
  for (const auto& [key, value, words] :
       {std::tuple{"threshold.chase", "often", "metadata key 'threshold.chase' is 'often'"},
        std::tuple{"threshold.nowhere", "0.1", "no setting 'nowhere'"}}) {
    TensorFile bad = *file;
    bad.metadata[key] = value;
    ASSERT_TRUE(write_safetensors(dir + "/bad.safetensors", bad).ok());
    EXPECT_EQ(test::run(kCamx + " eval --model " + dir + "/bad.safetensors" + common + " --out " +
                            dir + "/bad 2>&1",
                        &said),
              2);
    EXPECT_NE(said.find(words), std::string::npos) << said;
  }
}

TEST(Calibration, ASmallSuiteEndToEnd) {
  const std::string dir = test::temp_dir("calibrate");
  const std::string suite =
      write(dir, "suite.yaml",
            "seed: 1000000\ncases: 2\nthresholds: [0, 0.02, 0.07]\nmax_steps: 60\n"
            "settings:\n  - {setting: mixed, agents: 12}\n"
            "  - {setting: chase, agents: 8, density: 0, label: chase-free}\n");
  const std::string out = dir + "/cal";
  std::string said;
  ASSERT_EQ(test::run(kCamx + " calibrate " + kModel + " --suite " + suite + " --out " + out +
                          " --quiet 2>&1",
                      &said),
            0)
      << said;
  // the table: every threshold of every entry, read back to apply the rule by hand
  const auto rows = test::read_csv(out + "/calibration.csv");
  ASSERT_EQ(rows.size(), 7u);
  EXPECT_EQ(rows[0][0], "threshold");
  std::map<std::string, double> sum;
  for (size_t i = 1; i < rows.size(); ++i) {
    EXPECT_EQ(rows[i][2], "2");
    sum[rows[i][0]] += std::stod(rows[i][4]);
  }
  std::string best;
  for (const auto& [t, s] : sum)
    if (best.empty() || s > sum[best] + 1e-9) best = t;
  auto model = read_safetensors(out + "/model.safetensors");
  ASSERT_TRUE(model.ok());
  EXPECT_EQ(std::stod(model->metadata.at("threshold")), std::stod(best));
  for (const char* key : {"calibration.rule", "calibration.suite", "calibration.thresholds",
                          "calibration.table", "calibration.source"})
    EXPECT_TRUE(model->metadata.count(key)) << key;
  EXPECT_NE(model->metadata.at("calibration.suite").find("from 1000000"), std::string::npos);
  EXPECT_GT(fs::file_size(out + "/calibration.png"), 1000u);
  EXPECT_NE(said.find("threshold " + best), std::string::npos) << said;
  // the calibrated model evaluates at its threshold; --threshold overrides it: the episodes
  // equal the original model's at that threshold
  const std::string common = " --agents 6 --cases 2 --max-steps 30 --quiet";
  ASSERT_EQ(test::run(kCamx + " eval --model " + out + "/model.safetensors" + common + " --out " +
                          dir + "/e1 2>&1",
                      &said),
            0);
  EXPECT_NE(said.find("(threshold " + std::string(best == "0.07" ? "0.07" : best)),
            std::string::npos)
      << said;
  for (const std::string t : {"0", "0.07"}) {
    ASSERT_EQ(test::run(kCamx + " eval --model " + out + "/model.safetensors --threshold " + t +
                        common + " --out " + dir + "/o" + t),
              0);
    ASSERT_EQ(test::run(kCamx + " eval --model " + kModel + " --threshold " + t + common +
                        " --out " + dir + "/r" + t),
              0);
    EXPECT_EQ(test::without_wall_time(dir + "/o" + t + "/episodes.csv"),
              test::without_wall_time(dir + "/r" + t + "/episodes.csv"));
  }
  // a second run resumes, with another thread count too (results do not depend on it): nothing
  // is run again and the same choice is made
  ASSERT_EQ(test::run(kCamx + " calibrate " + kModel + " --suite " + suite + " --out " + out +
                          " --threads 1 2>&1",
                      &said),
            0)
      << said;
  EXPECT_NE(said.find("0 episodes to run"), std::string::npos) << said;
  expect_per_task_thresholds(dir, suite, out, rows);
  // seeds of the shipped tables are refused before anything runs
  write(dir, "bad.yaml", "seed: 0\nsettings:\n  - {setting: mixed, agents: 8}\n");
  EXPECT_EQ(test::run(kCamx + " calibrate " + kModel + " --suite " + dir + "/bad.yaml --out " +
                          dir + "/bad 2>&1",
                      &said),
            2);
  EXPECT_NE(said.find("bad.yaml: case seeds from 0 overlap"), std::string::npos) << said;
}

}  // namespace
}  // namespace camx
