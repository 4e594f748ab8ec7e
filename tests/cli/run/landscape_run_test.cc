#include "cli/run/landscape_run.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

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

// a state axis reaches as far as the env says (EnvSpec::state_reach): the drone's roll, pitch
// and yaw a full turn either side, its position 0.5
TEST(LandscapeRun, AStateAxisSpansTheEnvsReachOfThatVariable) {
  const std::string dir = test::temp_dir("landscape-reach");
  LandscapeRequest r;
  r.scenario = scenario(dir, "drone", "drone.safetensors");
  r.out = dir + "/land.png";
  r.csv = dir + "/land.csv";
  r.grid = 3;
  r.width = 300;
  r.height = 200;
  r.x.emplace("x");
  const std::vector<std::string> angles = {"roll", "pitch", "yaw"};
  for (const std::string& angle : angles) {
    r.y = angle;
    std::string report;
    const RunStatus st = run_landscape(r, RunHooks{}, report);
    ASSERT_TRUE(st.ok()) << st.message;
    std::istringstream csv(test::read_text(*r.csv));
    std::string line;
    std::getline(csv, line);
    EXPECT_EQ(line.substr(0, 2), "x,");
    EXPECT_NE(line.find(angle), std::string::npos) << line;
    std::vector<std::pair<double, double>> xy;
    while (std::getline(csv, line)) {
      double x = 0, y = 0;
      ASSERT_EQ(std::sscanf(line.c_str(), "%lf,%lf", &x, &y), 2) << line;
      xy.emplace_back(x, y);
    }
    ASSERT_EQ(xy.size(), 9u);
    EXPECT_NEAR(xy.front().first, -0.5, 1e-6);
    EXPECT_NEAR(xy.back().first, 0.5, 1e-6);
    EXPECT_NEAR(xy.front().second, -3.14159265, 1e-5) << angle;
    EXPECT_NEAR(xy.back().second, 3.14159265, 1e-5) << angle;
  }
}

}  // namespace camx::run
