#include "cli/run/sweep_run.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "cli/run/sweep_file.h"
#include "run_test_util.h"
#include "test_util.h"

namespace camx::run {

using test_inputs::sweep_file;

namespace {

RunStatus sweep(const std::string& file, const std::string& out, int shard = 1, int shards = 1,
                EngineProgress* progress = nullptr) {
  SweepRequest r;
  r.file = file;
  r.out = out;
  r.shard = shard;
  r.shards = shards;
  RunHooks hooks;
  hooks.progress = progress;
  std::string report;
  return run_sweep(r, hooks, report);
}

}  // namespace

TEST(SweepRun, ShardsRunThroughTheLibraryMergeIntoTheUnshardedBytes) {
  const std::string dir = test::temp_dir("sweep-run");
  const std::string file = sweep_file(dir);
  ASSERT_TRUE(sweep(file, dir + "/all").ok());
  ASSERT_TRUE(sweep(file, dir + "/s1", 1, 2).ok());
  ASSERT_TRUE(sweep(file, dir + "/s2", 2, 2).ok());
  std::string report;
  ASSERT_TRUE(merge_sweeps({dir + "/s1", dir + "/s2"}, dir + "/merged", false, report).ok());
  for (const char* f : {"episodes.csv", "summary.csv", "summary.md"})
    EXPECT_EQ(test::read_text(dir + "/merged/" + f), test::read_text(dir + "/all/" + f)) << f;
  // 12 episodes, a header and one row each
  const std::string rows = test::read_text(dir + "/all/episodes.csv");
  EXPECT_EQ(std::count(rows.begin(), rows.end(), '\n'), 13);
}

TEST(SweepRun, AStoppedSweepKeepsItsRowsAndItsRerunEndsWithTheSameBytes) {
  const std::string dir = test::temp_dir("sweep-stop");
  const std::string file = sweep_file(dir);
  ASSERT_TRUE(sweep(file, dir + "/ref").ok());
  EngineProgress stopped;
  stopped.stop = true;
  const RunStatus st = sweep(file, dir + "/run", 1, 1, &stopped);
  EXPECT_EQ(st.code, kInterrupted);
  EXPECT_TRUE(std::filesystem::exists(dir + "/run/manifest.json"));
  EXPECT_FALSE(std::filesystem::exists(dir + "/run/summary.csv"));
  ASSERT_TRUE(sweep(file, dir + "/run").ok());
  EXPECT_EQ(test::read_text(dir + "/run/episodes.csv"), test::read_text(dir + "/ref/episodes.csv"));
  EXPECT_EQ(test::read_text(dir + "/run/summary.csv"), test::read_text(dir + "/ref/summary.csv"));
}

TEST(SweepRun, TheRowsComeBackInMemoryAsWrittenThoseOfEarlierSessionsToo) {
  const std::string dir = test::temp_dir("sweep-rows");
  const std::string file = sweep_file(dir);
  SweepRequest r;
  r.file = file;
  r.out = dir + "/run";
  std::string report;
  Table rows, resumed;
  ASSERT_TRUE(run_sweep(r, RunHooks{}, report, &rows).ok()) << report;
  // a second session runs nothing and hands over the first one's rows
  ASSERT_TRUE(run_sweep(r, RunHooks{}, report, &resumed).ok()) << report;
  EXPECT_NE(report.find("(0 run now)"), std::string::npos) << report;
  EXPECT_EQ(resumed.rows, rows.rows);
  auto read = read_csv_table(dir + "/run/episodes.csv");
  ASSERT_TRUE(read.ok()) << read.error().message;
  EXPECT_EQ(rows.header, read->header);
  EXPECT_EQ(rows.rows, read->rows);
  EXPECT_EQ(rows.rows.size(), 12u);
}

TEST(SweepRun, CheckCountsTheEpisodesAndRefusesABadFile) {
  const std::string dir = test::temp_dir("sweep-check");
  std::string report;
  ASSERT_TRUE(check_sweep(sweep_file(dir), report).ok());
  EXPECT_NE(report.find("= 12 episodes"), std::string::npos) << report;
  std::ofstream(dir + "/bad.yaml") << "env: car\ncases: 0\n";
  const RunStatus st = check_sweep(dir + "/bad.yaml", report);
  EXPECT_EQ(st.code, kBadInput);
  EXPECT_NE(st.message.find("bad.yaml:2"), std::string::npos) << st.message;
}

// rows drawn with other candidates than the file now gives (the ur5's preferred action came in
// a later version, the file's text unchanged) are neither resumed nor merged
TEST(SweepRun, RowsOfOtherCandidatesAreNeitherResumedNorMerged) {
  const std::string dir = test::temp_dir("sweep-pref");
  const std::string file = dir + "/arms.yaml";
  std::ofstream(file) << "env: ur5\nmethods: [greedy]\ngrid:\n  agents: [2]\ncases: 2\n"
                         "max_steps: 3\n";
  ASSERT_TRUE(sweep(file, dir + "/a").ok());
  const std::string manifest = test::read_text(dir + "/a/manifest.json");
  EXPECT_NE(manifest.find("\"preferred_candidate\": true"), std::string::npos) << manifest;
  // the manifest of a version before the preferred candidate
  auto old = nlohmann::json::parse(manifest);
  old.erase("preferred_candidate");
  std::ofstream(dir + "/a/manifest.json") << old.dump(2);
  const RunStatus st = sweep(file, dir + "/a");
  EXPECT_EQ(st.code, kBadInput);
  EXPECT_NE(st.message.find("results drawn with uniform candidates only (preferred_candidate: "
                            "true now); pass --force"),
            std::string::npos)
      << st.message;
  // shards drawn both ways do not merge
  ASSERT_TRUE(sweep(file, dir + "/s1", 1, 2).ok());
  ASSERT_TRUE(sweep(file, dir + "/s2", 2, 2).ok());
  std::string report;
  ASSERT_TRUE(merge_sweeps({dir + "/s1", dir + "/s2"}, dir + "/m", true, report).ok());
  auto s2 = nlohmann::json::parse(test::read_text(dir + "/s2/manifest.json"));
  s2.erase("preferred_candidate");
  std::ofstream(dir + "/s2/manifest.json") << s2.dump(2);
  const RunStatus mixed = merge_sweeps({dir + "/s1", dir + "/s2"}, dir + "/m2", true, report);
  EXPECT_EQ(mixed.code, kBadInput);
  EXPECT_NE(mixed.message.find("s2 holds results drawn with uniform candidates only"),
            std::string::npos)
      << mixed.message;
  EXPECT_FALSE(std::filesystem::exists(dir + "/m2/episodes.csv"));
}

}  // namespace camx::run
