#include "cli/run/landscape_run.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "test_util.h"

namespace camx::run {

namespace {

std::string scenario(const std::string& dir, const std::string& env, const std::string& model) {
  const std::string path = dir + "/" + env + ".yaml";
  std::ofstream(path) << "env: " << env << "\nsetting: mixed\nagents: 6\nsize: 6\ncases: 1\n"
                      << "max_steps: 12\nmodel: " CAMX_SOURCE_DIR "/scenarios/models/" << model
                      << "\n";
  return path;
}

}  // namespace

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
