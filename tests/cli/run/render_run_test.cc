#include "cli/run/render_run.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "run_test_util.h"
#include "test_util.h"

namespace camx::run {

using test_inputs::scenario;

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

}  // namespace camx::run
