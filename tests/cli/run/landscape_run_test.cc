#include "cli/run/landscape_run.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "run_test_util.h"
#include "test_util.h"

namespace camx::run {

using test_inputs::scenario;

TEST(LandscapeRun, WritesTheFigureAndOneCsvRowPerGridPoint) {
  const std::string dir = test::temp_dir("landscape-run");
  LandscapeRequest r;
  r.scenario = scenario(dir, "dubins", "dubins.safetensors");
  r.out = dir + "/land.png";
  r.csv = dir + "/land.csv";
  r.grid = 7;
  r.step = 3;
  r.agent = 2;
  r.width = 400;
  r.height = 300;
  std::string report;
  const RunStatus st = run_landscape(r, RunHooks{}, report);
  ASSERT_TRUE(st.ok()) << st.message;
  EXPECT_TRUE(std::filesystem::exists(r.out));
  const std::string csv = test::read_text(*r.csv);
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "accel,turn,phi");  // the env's action names
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 7 * 7);
  r.agent = 6;  // not in the scene
  EXPECT_EQ(run_landscape(r, RunHooks{}, report).code, kBadInput);
  r.agent = 0;
  r.x = "nowhere";
  const RunStatus axis = run_landscape(r, RunHooks{}, report);
  EXPECT_EQ(axis.code, kBadInput);
  EXPECT_NE(axis.message.find("accel"), std::string::npos) << axis.message;
}

}  // namespace camx::run
