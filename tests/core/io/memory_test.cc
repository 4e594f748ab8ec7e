#include "core/io/memory.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/engine/engine.h"
#include "envs/registry.h"
#include "test_util.h"

namespace camx {

TEST(Memory, SizesParseWithBinaryUnitsAndBadOnesAreRefused) {
  EXPECT_EQ(*parse_memory_size("512M"), 512ull << 20);
  EXPECT_EQ(*parse_memory_size("8G"), 8ull << 30);
  EXPECT_EQ(*parse_memory_size("1.5GiB"), 3ull << 29);
  EXPECT_EQ(*parse_memory_size("4096"), 4096u);
  EXPECT_EQ(*parse_memory_size("2k"), 2048u);
  for (const char* bad : {"", "G", "-1G", "0", "8Q", "nan", "inf", "1e30T"})
    EXPECT_FALSE(parse_memory_size(bad).ok()) << bad;
  EXPECT_NE(parse_memory_size("8Q").error().message.find("unknown unit 'Q'"), std::string::npos);
}

TEST(Memory, AnEstimateOverTheCapIsRefusedNamingBoth) {
  set_memory_cap(1 << 20);
  EXPECT_TRUE(check_memory(1 << 19, "x", "y").ok());
  const Status st = check_memory(3 << 20, "scenes 3 MiB", "lower the cases");
  set_memory_cap(0);
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.error().message.find("needs about 3.0 MiB (scenes 3 MiB), more than the 1.0 MiB "
                                    "--max-memory allows; lower the cases"),
            std::string::npos)
      << st.error().message;
  EXPECT_GT(available_memory(), 0u);
}

TEST(Memory, TheEngineEstimateGrowsWithTheMapTheCasesAndTheTraces) {
  const Env& car = *find_env("car");
  EvalConfig cfg;
  cfg.scene = *car.setting_params("mixed", 64, -1);
  const uint64_t small = engine_memory(car, cfg, 100, 2, 0).total();
  EXPECT_LT(small, 64ull << 20);
  // a 4096-cell side: the layout's cell arrays and obstacle buckets take about 44 bytes a cell
  cfg.scene.size = 4096;
  const EngineMemory big = engine_memory(car, cfg, 2, 2, 0);
  EXPECT_GT(big.workers, 1ull << 30);
  EXPECT_GT(engine_memory(car, cfg, 100, 2, 0).scenes, 50 * big.scenes / 2 - 1);
  EXPECT_GT(engine_memory(car, cfg, 2, 2, 4).traces, 0u);
}

TEST(Memory, RunsWhoseEstimateExceedsTheCapAreRefusedBeforeTheyStart) {
  const std::string dir = test::temp_dir("memory");
  const std::string camx = CAMX_BINARY;
  std::string out;
  EXPECT_EQ(
      test::run(
          camx + " eval --env car --method greedy --size 4096 --cases 100 --max-memory 1G --out " +
              dir + "/e 2>&1",
          &out),
      2);
  EXPECT_NE(out.find("needs about"), std::string::npos) << out;
  EXPECT_NE(out.find("more than the 1.0 GiB --max-memory allows"), std::string::npos) << out;
  EXPECT_FALSE(std::filesystem::exists(dir + "/e/episodes.csv"));
  EXPECT_EQ(test::run(camx + " eval --env car --max-memory 8Q 2>&1", &out), 2);
  EXPECT_NE(out.find("--max-memory: '8Q': unknown unit"), std::string::npos) << out;
  // a training batch of 1e8 graphs needs terabytes: refused on any machine
  const std::string cfg = dir + "/train.yaml";
  std::ofstream(cfg) << "env: car\nbatch: 100000000\n";
  EXPECT_EQ(test::run(camx + " train " + cfg + " --out " + dir + "/t 2>&1", &out), 2);
  EXPECT_NE(out.find("a batch"), std::string::npos) << out;
  EXPECT_NE(out.find("TiB"), std::string::npos) << out;
  // a sweep whose grid point would not fit: refused by check and by sweep, before any scene
  const std::string sweep = dir + "/sweep.yaml";
  std::ofstream(sweep) << "env: car\nmethods: [greedy]\ngrid:\n  size: [8, 4096]\ncases: 4\n";
  for (const std::string& cmd : {"check " + sweep, "sweep " + sweep + " --out " + dir + "/s"}) {
    EXPECT_EQ(test::run(camx + " " + cmd + " --max-memory 512M 2>&1", &out), 2) << cmd;
    EXPECT_NE(out.find("grid point 1 (agents 64, map 4096): needs about"), std::string::npos)
        << out;
  }
}

}  // namespace camx
