// Every scenario, sweep file and training config camx ships is read and checked the way its
// command would: models loaded, every sweep scene generated.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "cli/run/calibrate_run.h"
#include "cli/run/eval_plan.h"
#include "cli/run/sweep_file.h"
#include "cli/run/sweep_run.h"
#include "cli/run/train_run.h"
#include "envs/registry.h"

namespace camx::run {

namespace {

namespace fs = std::filesystem;

// every shipped file, by folder: eval scenarios, sweeps, training configs, experiments (sweeps
// that compare models)
std::vector<fs::path> shipped() {
  std::vector<fs::path> files;
  for (const char* folder : {"eval", "sweeps", "train", "experiments", "calibration"})
    for (const auto& e : fs::directory_iterator(fs::path(CAMX_SOURCE_DIR) / "scenarios" / folder))
      if (e.path().extension() == ".yaml") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

// the file names ../shared (the reference models): it can be checked only where that is present
bool needs_shared(const fs::path& p) {
  std::ifstream in(p);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return text.find("shared/reference") != std::string::npos;
}

}  // namespace

TEST(ShippedScenarios, EveryFileIsReadAndCheckedByItsCommand) {
  const auto files = shipped();
  ASSERT_GE(files.size(), 27u);
  const bool shared = fs::exists(fs::path(CAMX_SOURCE_DIR) / "../shared/reference/models");
  int evals = 0, sweeps = 0, trainings = 0, suites = 0, skipped = 0;
  for (const fs::path& p : files) {
    const std::string name = p.filename().string(), folder = p.parent_path().filename().string();
    SCOPED_TRACE(folder + "/" + name);
    if (needs_shared(p) && !shared) {
      ++skipped;
      continue;
    }
    if (folder == "train") {
      TrainRequest r;
      r.config = p.string();
      r.out = "unused";
      auto plan = plan_train(r);
      ASSERT_TRUE(plan.ok()) << plan.error().message;
      EXPECT_GT(plan->config.episodes, 0);
      ++trainings;
    } else if (folder == "calibration") {
      // a calibration suite of some env (one whose settings it names), its case seeds from
      // kCalibrationSeeds
      std::string errors;
      bool read = false;
      for (const std::string& env : env_names()) {
        auto suite = read_suite(p.string(), find_env(env)->spec());
        if (!suite.ok()) {
          errors += env + ": " + suite.error().message + "\n";
          continue;
        }
        read = true;
        EXPECT_GE(suite->seed, kCalibrationSeeds);
        break;
      }
      ASSERT_TRUE(read) << errors;
      ++suites;
    } else if (folder == "sweeps" || folder == "experiments") {
      std::string report;
      const RunStatus st = check_sweep(p.string(), report);
      ASSERT_TRUE(st.ok()) << st.message;
      auto spec = read_sweep(p.string(), true);
      ASSERT_TRUE(spec.ok());
      EXPECT_GT(spec->jobs(), 0);
      EXPECT_NE(spec->base.task, nullptr);
      ++sweeps;
    } else {
      EvalRequest r;
      r.scenario = p.string();
      auto plan = plan_eval(r);
      ASSERT_TRUE(plan.ok()) << plan.error().message;
      EXPECT_EQ(plan->swarm() != nullptr,
                dynamic_cast<const SingleEval*>(plan->world.get()) == nullptr);
      ++evals;
    }
  }
  if (skipped > 0)
    std::cout << "[ note ] " << skipped
              << " shipped files name ../shared/reference, which is not present; not checked\n";
  EXPECT_EQ(evals + sweeps + trainings + suites + skipped, static_cast<int>(files.size()));
  EXPECT_GE(suites, 1);
  EXPECT_GE(evals, 5);
  EXPECT_GE(trainings, 6);
}

// the scenarios folder holds its five kinds of file in their folders, and the models and robot
// descriptions they name
TEST(ShippedScenarios, EveryFileIsInTheFolderOfItsKind) {
  for (const auto& e : fs::directory_iterator(fs::path(CAMX_SOURCE_DIR) / "scenarios")) {
    const std::string name = e.path().filename().string();
    EXPECT_TRUE(e.is_directory()) << name << " is not in a folder of scenarios/";
    EXPECT_TRUE(name == "eval" || name == "sweeps" || name == "train" || name == "experiments" ||
                name == "calibration" || name == "models" || name == "robots")
        << name;
  }
}

}  // namespace camx::run
