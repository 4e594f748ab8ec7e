// The single-agent worlds through `camx train`, `camx eval` and `camx landscape`.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/nn/cam_model.h"
#include "core/nn/mlp_cam.h"
#include "render/image.h"
#include "test_util.h"

namespace camx {

namespace {

namespace fs = std::filesystem;

int camx(const std::string& args, std::string* out = nullptr) {
  return test::run(std::string(CAMX_BINARY) + " " + args + " 2>&1", out);
}

std::string point_model(const std::string& dir, const std::string& env = "point", int F = 2) {
  const std::string path = dir + "/" + env + ".safetensors";
  EXPECT_TRUE(
      write_safetensors(path, mlp_cam_to_tensors(make_random_mlp_cam(F, 2, 16, 1, env, 0.0f)))
          .ok());
  return path;
}

std::vector<std::string> lines(const std::string& path) {
  std::istringstream in(test::read_text(path));
  std::vector<std::string> out;
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

}  // namespace

TEST(SingleCli, EvalWritesOneRowPerTrajectoryAndTheInvarianceSummary) {
  const std::string dir = test::temp_dir("single_eval");
  const std::string model = point_model(dir);
  std::string out;
  ASSERT_EQ(camx("eval --env point --cases 5 --candidates 128 --max-steps 40 --model " + model +
                     " --out " + dir + "/o --quiet",
                 &out),
            0)
      << out;
  EXPECT_NE(out.find("point: 5 trajectories"), std::string::npos) << out;
  const auto ep = lines(dir + "/o/episodes.csv");
  ASSERT_EQ(ep.size(), 6u);
  EXPECT_EQ(ep[0].rfind("env,case,start_x,start_y,steps,reached,collisions,boundary_states", 0),
            0u);
  const auto sm = lines(dir + "/o/summary.csv");
  ASSERT_EQ(sm.size(), 2u);
  EXPECT_EQ(sm[1].rfind("point,5,", 0), 0u) << sm[1];
  EXPECT_NE(sm[0].find("leaving_share,inadmissible_share"), std::string::npos);
}

TEST(SingleCli, BadInputsAreRefusedNamingTheKeyOrFile) {
  const std::string dir = test::temp_dir("single_bad");
  const std::string model = point_model(dir);
  std::string out;
  EXPECT_EQ(
      camx("eval --env point --setting mixed --model " + model + " --out " + dir + "/o", &out), 2);
  EXPECT_NE(out.find("key 'setting'"), std::string::npos) << out;
  EXPECT_EQ(
      camx("eval --env point --method greedy --model " + model + " --out " + dir + "/o", &out), 2);
  EXPECT_NE(out.find("key 'method'"), std::string::npos) << out;
  const std::string dub = point_model(dir, "dubins-single", 5);
  EXPECT_EQ(camx("eval --env point --model " + dub + " --out " + dir + "/o", &out), 2);
  EXPECT_NE(out.find("trained for env 'dubins-single'"), std::string::npos) << out;
  const std::string swarm = dir + "/car.safetensors";
  ASSERT_TRUE(
      write_safetensors(swarm, cam_model_to_tensors(make_random_cam_model(8, 1, 9, 1, 2))).ok());
  EXPECT_EQ(camx("eval --env point --model " + swarm + " --out " + dir + "/o", &out), 2);
  EXPECT_NE(out.find(swarm + ": metadata key 'kind'"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(dir + "/o/summary.csv"));
  std::ofstream(dir + "/t.yaml") << "env: point\nepisodes: 10\nvalidation_setting: mixed\n";
  EXPECT_EQ(camx("train " + dir + "/t.yaml --out " + dir + "/t", &out), 2);
  EXPECT_NE(out.find("key 'validation_setting'"), std::string::npos) << out;
  std::ofstream(dir + "/u.yaml") << "env: pointy\nepisodes: 10\n";
  EXPECT_EQ(camx("train " + dir + "/u.yaml --out " + dir + "/t", &out), 2);
  EXPECT_NE(out.find("unknown env 'pointy'"), std::string::npos) << out;
  EXPECT_NE(out.find("dubins-single"), std::string::npos) << out;
}

TEST(SingleCli, TrainWritesAnMlpModelThatEvalAndLandscapeUse) {
  const std::string dir = test::temp_dir("single_train");
  std::ofstream(dir + "/t.yaml") << "env: point\nseed: 3\nepisodes: 20\nhidden: 16\nmax_steps: 30\n"
                                    "candidates: 64\nvalidate_every: 10\nvalidation_scenes: 2\n"
                                    "validation_max_steps: 30\n";
  std::string out;
  ASSERT_EQ(camx("train " + dir + "/t.yaml --out " + dir + "/run --quiet", &out), 0) << out;
  auto m = load_mlp_cam(dir + "/run/model.safetensors");
  ASSERT_TRUE(m.ok()) << m.error().message;
  EXPECT_EQ(m->env, "point");
  EXPECT_EQ(m->p.hidden, 16);
  EXPECT_EQ(m->metadata.at("arch"), "cam-mlp");
  EXPECT_EQ(lines(dir + "/run/train_log.csv").size(), 3u);  // header + 2 rounds
  EXPECT_EQ(camx("train " + dir + "/t.yaml --out " + dir + "/run --resume", &out), 2);
  EXPECT_EQ(camx("train " + dir + "/t.yaml --out " + dir + "/run", &out), 2);  // holds a run
  EXPECT_NE(out.find("--force"), std::string::npos) << out;

  std::ofstream(dir + "/s.yaml") << "env: point\ncases: 2\ncandidates: 64\nmodel: " << dir
                                 << "/run/model.safetensors\nout: " << dir << "/e\n";
  ASSERT_EQ(camx("landscape " + dir + "/s.yaml --out " + dir + "/maps.png --grid 21 --csv " + dir +
                     "/maps.csv --width 900 --height 360 --quiet",
                 &out),
            0)
      << out;
  auto img = render::read_png(dir + "/maps.png");
  ASSERT_TRUE(img.ok()) << img.error().message;
  EXPECT_EQ(img->width, 900);
  EXPECT_EQ(img->height, 360);
  EXPECT_EQ(lines(dir + "/maps.csv").size(), 1u + 21u * 21u);
  EXPECT_EQ(camx("landscape " + dir + "/s.yaml --out " + dir + "/m2.png --x-axis vx", &out), 2);
}

}  // namespace camx
