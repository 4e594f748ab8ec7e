#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include "cli/run/eval_plan.h"
#include "cli/run/eval_run.h"
#include "cli/run/landscape_run.h"
#include "cli/run/output.h"
#include "test_util.h"

namespace camx::run {

TEST(SingleRun, AnEvaluationOfASingleAgentWorldWritesOneRowPerTrajectory) {
  const std::string dir = test::temp_dir("single-run");
  EvalRequest r;
  r.flags.env = "point";
  r.flags.model = std::string(CAMX_SOURCE_DIR) + "/scenarios/models/point.safetensors";
  r.flags.cases = 3;
  r.flags.candidates = 200;
  r.flags.out = dir;
  auto plan = plan_eval(r);
  ASSERT_TRUE(plan.ok()) << plan.error().message;
  EvalOutcome out;
  const RunStatus st = run_eval(*plan, RunHooks{}, out);
  ASSERT_TRUE(st.ok()) << st.message;
  const std::string csv = test::read_text(dir + "/episodes.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 4);
  EXPECT_EQ(csv.substr(0, 9), "env,case,");
  EXPECT_NE(out.report.find("3 trajectories"), std::string::npos) << out.report;
  EXPECT_TRUE(out.episodes.empty());  // no swarm episodes
  // the rows in memory are the file's
  auto read = read_csv_table(dir + "/episodes.csv");
  ASSERT_TRUE(read.ok()) << read.error().message;
  EXPECT_EQ(out.single_episodes.rows, read->rows);
  EXPECT_EQ(out.single_episodes.rows.size(), 3u);
  // what needs a swarm env is refused by name
  EXPECT_EQ(plan->swarm(), nullptr);
  auto trace = record_case(*plan, 0);
  ASSERT_FALSE(trace.ok());
  EXPECT_EQ(trace.error().message, "point has no episode trace (a single-agent world)");
  // its maps through the landscape run, which dispatches here
  LandscapeRequest l;
  l.scenario = std::string(CAMX_SOURCE_DIR) + "/scenarios/eval/point.yaml";
  l.out = dir + "/maps.png";
  l.grid = 5;
  l.width = 400;
  l.height = 300;
  std::string report;
  ASSERT_TRUE(plan->world->maps(l, *plan, RunHooks{}, report).ok());
  EXPECT_TRUE(std::filesystem::exists(dir + "/maps.png"));
  l.agent = 1;
  EXPECT_EQ(plan->world->maps(l, *plan, RunHooks{}, report).code, kBadInput);
}

}  // namespace camx::run
