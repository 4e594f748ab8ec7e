// The UR5 env through `camx eval`, `camx check` and `camx render`.
#include <gtest/gtest.h>

#include <filesystem>

#include "render/video.h"
#include "test_util.h"

namespace camx {

namespace {

int camx(const std::string& args, std::string* out = nullptr) {
  return test::run(std::string(CAMX_BINARY) + " " + args + " 2>&1", out);
}

}  // namespace

TEST(Ur5Cli, GreedyArmsWriteTheirCsvAndVideoAndBadDescriptionsAreRefused) {
  const std::string dir = test::temp_dir("ur5_cli");
  std::string out;
  ASSERT_EQ(camx("eval --env ur5 --agents 2 --cases 2 --method greedy --max-steps 20 --out " + dir +
                     "/o --video " + dir + "/v.mp4 --width 320 --height 240 --quiet",
                 &out),
            0)
      << out;
  EXPECT_NE(test::read_text(dir + "/o/summary.csv").find("ur5,ur5,2,greedy,2,"), std::string::npos);
  auto probe = render::probe_video(dir + "/v.mp4");
  ASSERT_TRUE(probe.ok()) << probe.error().message;
  EXPECT_GE(probe->frames, 2);
  EXPECT_EQ(
      camx("eval --env ur5 --urdf " + dir + "/none.urdf --method greedy --out " + dir + "/p", &out),
      2);
  EXPECT_NE(out.find("none.urdf: no such robot description"), std::string::npos) << out;
  EXPECT_EQ(
      camx("eval --env car --urdf " + dir + "/none.urdf --method greedy --out " + dir + "/p", &out),
      2);
  EXPECT_NE(out.find("apply to the ur5 env only"), std::string::npos) << out;
  EXPECT_EQ(camx("eval --env ur5 --setting mixed --method greedy --out " + dir + "/p", &out), 2);
  EXPECT_NE(out.find("expected ur5, train, train-near or train-parked"), std::string::npos) << out;
  EXPECT_EQ(camx("eval --env ur5 --method potential-field --out " + dir + "/p", &out), 2);
  EXPECT_NE(out.find("joint angles"), std::string::npos) << out;
  // one arm: its graph is empty (the cubes are not in it), so a CAM is refused and greedy runs
  EXPECT_EQ(camx("eval --env ur5 --agents 1 --out " + dir + "/p", &out), 2);
  EXPECT_NE(out.find("a CAM needs at least 2 agents in the ur5 env, got 1"), std::string::npos)
      << out;
  EXPECT_EQ(camx("eval --env ur5 --agents 1 --method cam-nodecomp --out " + dir + "/p", &out), 2);
  EXPECT_FALSE(std::filesystem::exists(dir + "/p/summary.csv"));
  EXPECT_EQ(
      camx("eval --env ur5 --agents 1 --cases 1 --max-steps 5 --method greedy --quiet --out " +
               dir + "/g",
           &out),
      0)
      << out;
  ASSERT_EQ(
      camx("check " + std::string(CAMX_SOURCE_DIR) + "/scenarios/sweeps/ur5_sweep.yaml", &out), 0)
      << out;
}

TEST(Ur5Cli, TheMeshDescriptionEvaluatesAndRendersLikeTheBuiltIn) {
  CAMX_REQUIRE_REFERENCE(urdf, "ur5/ur5.urdf");
  const std::string dir = test::temp_dir("ur5_mesh");
  std::string out;
  ASSERT_EQ(
      camx("eval --env ur5 --agents 4 --cases 1 --method greedy --max-steps 10 --urdf " + urdf +
               " --out " + dir + "/o --video " + dir + "/v.mp4 --width 320 --height 240",
           &out),
      0)
      << out;
  // the malformed base visual is reported once
  size_t n = 0;
  for (size_t at = out.find("base_link"); at != std::string::npos;
       at = out.find("base_link", at + 1))
    ++n;
  EXPECT_GE(n, 1u);
  EXPECT_LE(n, 2u) << out;  // once for the run, at most once more for the video's description
  EXPECT_TRUE(std::filesystem::exists(dir + "/v.mp4"));
}

}  // namespace camx
