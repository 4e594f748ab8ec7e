#include "cli/run/eval_run.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "test_util.h"

namespace camx::run {

namespace {

EvalPlan small_plan(const std::string& out) {
  EvalRequest r;
  r.flags.env = "car";
  r.flags.model = std::string(CAMX_SOURCE_DIR) + "/scenarios/models/car.safetensors";
  r.flags.agents = 8;
  r.flags.cases = 2;
  r.flags.max_steps = 30;
  r.flags.size = 5;
  r.flags.out = out;
  auto p = plan_eval(r);
  EXPECT_TRUE(p.ok()) << p.error().message;
  return *p;
}

}  // namespace

TEST(EvalRun, WritesTheEnginesResultsAndSaysWhatItDid) {
  const std::string dir = test::temp_dir("eval-run");
  const EvalPlan plan = small_plan(dir);
  std::vector<std::string> notes;
  RunHooks hooks;
  hooks.note = [&](const std::string& s) { notes.push_back(s); };
  int watched = 0;
  hooks.watch = [&](const EngineProgress&, int64_t total, const std::string&) {
    watched += static_cast<int>(total);
    return std::shared_ptr<void>();
  };
  EvalOutcome out;
  const RunStatus st = run_eval(plan, hooks, out);
  ASSERT_TRUE(st.ok()) << st.message;
  EXPECT_EQ(watched, 2);
  ASSERT_EQ(out.episodes.size(), 2u);
  // the same numbers as the engine run directly
  auto direct = run_episodes(*plan.swarm()->env, &plan.swarm()->cam, plan.swarm()->config);
  ASSERT_TRUE(direct.ok());
  for (size_t k = 0; k < 2; ++k) {
    EXPECT_EQ(out.episodes[k].steps, (*direct)[k].steps);
    EXPECT_EQ(out.episodes[k].metrics.collisions, (*direct)[k].metrics.collisions);
    EXPECT_DOUBLE_EQ(out.episodes[k].metrics.reward, (*direct)[k].metrics.reward);
  }
  EXPECT_EQ(test::read_text(dir + "/episodes.csv"), eval_episodes_csv(plan, out.episodes));
  EXPECT_EQ(test::read_text(dir + "/summary.csv"), eval_summary_csv(plan, out.episodes));
  ASSERT_FALSE(notes.empty());
  EXPECT_NE(notes[0].find("8 agents"), std::string::npos) << notes[0];
  EXPECT_NE(out.report.find("safety"), std::string::npos);
  // a trace of one case is that case's episode
  auto trace = record_case(plan, 1);
  ASSERT_TRUE(trace.ok());
  EXPECT_EQ(trace->trace.states(), out.episodes[1].steps + 1);
  EXPECT_EQ(trace->info.case_index, 1);
}

TEST(EvalRun, AStopFlagEndsTheRunWithoutWritingResults) {
  const std::string dir = test::temp_dir("eval-stop");
  const EvalPlan plan = small_plan(dir);
  EngineProgress progress;
  progress.stop = true;
  RunHooks hooks;
  hooks.progress = &progress;
  EvalOutcome out;
  const RunStatus st = run_eval(plan, hooks, out);
  EXPECT_EQ(st.code, kInterrupted);
  EXPECT_NE(st.message.find("nothing written"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(dir + "/episodes.csv"));
}

TEST(EvalRun, AnUnwritableOutputIsBadInputBeforeAnyEpisode) {
  const std::string dir = test::temp_dir("eval-unwritable");
  test::run("touch " + dir + "/file");
  const EvalPlan plan = small_plan(dir + "/file/sub");
  EvalOutcome out;
  const RunStatus st = run_eval(plan, RunHooks{}, out);
  EXPECT_EQ(st.code, kBadInput);
  EXPECT_TRUE(out.episodes.empty());
}

}  // namespace camx::run
