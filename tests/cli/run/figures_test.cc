// The drawing runs through the library: a scenario's case as frames, a landscape with its grid.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "cli/run/landscape_run.h"
#include "cli/run/render_run.h"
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

TEST(RenderRun, AScenariosCaseIsDrawnAsOneFramePerState) {
  const std::string dir = test::temp_dir("render-run");
  RenderRequest r;
  r.input = scenario(dir, "car", "car.safetensors");
  r.frames = dir + "/frames";
  r.options.width = 160;
  r.options.height = 120;
  int last_total = 0;
  RunHooks hooks;
  hooks.frames = [&](int, int total) { last_total = total; };
  std::string report;
  const RunStatus st = run_render(r, hooks, report);
  ASSERT_TRUE(st.ok()) << st.message;
  int frames = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir + "/frames"))
    frames += e.path().extension() == ".png";
  EXPECT_EQ(frames, last_total);
  EXPECT_GE(frames, 2);
  EXPECT_LE(frames, 13);
  // both outputs, or none, are refused before anything runs
  r.video = dir + "/v.mp4";
  EXPECT_EQ(run_render(r, hooks, report).code, kBadInput);
}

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
