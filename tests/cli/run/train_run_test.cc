#include "cli/run/train_run.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/nn/cam_model.h"
#include "envs/ur5.h"
#include "test_util.h"

namespace camx::run {

namespace {

Result<TrainPlan> plan(const std::string& dir, const std::string& yaml) {
  std::ofstream(dir + "/train.yaml") << yaml;
  TrainRequest r;
  r.config = dir + "/train.yaml";
  r.out = dir + "/out";
  return plan_train(r);
}

const char* kSmall =
    "env: car\nepisodes: 20\nvalidate_every: 10\nvalidation_scenes: 2\nupdate_every: 5\n"
    "updates: 2\nbatch: 16\nhidden: 16\nlayers: 2\nvalidation_max_steps: 40\nmax_steps: 40\n";

}  // namespace

TEST(TrainPlan, MixDensityFixesTheSecondSettingsObstacles) {
  const std::string dir = test::temp_dir("train-plan-mix");
  auto p = plan(dir, std::string(kSmall) + "mix_setting: train\nmix_every: 5\nmix_density: 0\n");
  ASSERT_TRUE(p.ok()) << p.error().message;
  const TrainConfig& c = p->config;
  EXPECT_EQ(c.cam.mix_every, 5);
  EXPECT_EQ(c.cam.mix_scene.setting, "train");
  EXPECT_EQ(c.cam.mix_scene.size, c.scene.size);
  EXPECT_DOUBLE_EQ(c.cam.mix_scene.density, 0.0);
  EXPECT_FALSE(c.cam.mix_scene.random_density);
  EXPECT_TRUE(c.scene.random_density);  // the main scenes keep theirs
  EXPECT_DOUBLE_EQ(c.scene.density, 30.0);
  // the mixed-in scenes are drawn obstacle-free
  const Env& env = *p->env;
  for (uint64_t seed = 0; seed < 5; ++seed) {
    auto ep = env.make_scene(c.cam.mix_scene, seed);
    ASSERT_TRUE(ep.ok()) << ep.error().message;
    EXPECT_EQ(ep->n_obstacles, 0);
    EXPECT_EQ(ep->n_agents, 3);
  }
  auto dense = plan(dir, std::string(kSmall) + "mix_setting: mixed\nagents: 3\nmix_density: 2.5\n");
  ASSERT_TRUE(dense.ok()) << dense.error().message;
  EXPECT_DOUBLE_EQ(dense->config.cam.mix_scene.density, 2.5);
  EXPECT_EQ(dense->config.cam.mix_scene.size, 32);
}

TEST(TrainPlan, EveryKeyLandsInTheConfig) {
  const std::string dir = test::temp_dir("train-plan");
  auto p = plan(dir,
                "env: dubins\nseed: 5\nepisodes: 7\nhidden: 32\nlayers: 2\nmax_steps: 99\n"
                "candidates: 300\nexplore: 0.2\nupdate_every: 3\nupdates: 4\nbatch: 8\nbuffer: 77\n"
                "lr: 0.01\nweight_decay: 0.5\nclip: 2\ngamma_free: 0.1\ngamma_danger: 0.2\n"
                "gamma_pair: 0.3\nlambda: 0.4\nrecovery: true\nthreads: 1\nthreshold: 0.05\n"
                "validate_every: 6\nvalidation_scenes: 9\nvalidation_setting: mixed\n"
                "validation_agents: 12\nvalidation_max_steps: 33\nplateau_patience: 5\n"
                "plateau_factor: 0.25\nmin_lr: 0.001\n");
  ASSERT_TRUE(p.ok()) << p.error().message;
  const TrainConfig& c = p->config;
  EXPECT_EQ(c.env, "dubins");
  EXPECT_EQ(c.seed, 5u);
  EXPECT_EQ(c.episodes, 7);
  EXPECT_EQ(c.hidden, 32);
  EXPECT_EQ(c.layers, 2);
  EXPECT_EQ(c.max_steps, 99);
  EXPECT_EQ(c.candidates, 300);
  EXPECT_DOUBLE_EQ(c.explore, 0.2);
  EXPECT_EQ(c.update_every, 3);
  EXPECT_EQ(c.updates, 4);
  EXPECT_EQ(c.batch, 8);
  EXPECT_EQ(c.buffer, 77u);
  EXPECT_DOUBLE_EQ(c.lr, 0.01);
  EXPECT_DOUBLE_EQ(c.weight_decay, 0.5);
  EXPECT_DOUBLE_EQ(c.clip, 2);
  EXPECT_FLOAT_EQ(c.cam.loss.gamma_free, 0.1f);
  EXPECT_FLOAT_EQ(c.cam.loss.gamma_danger, 0.2f);
  EXPECT_FLOAT_EQ(c.cam.loss.gamma_pair, 0.3f);
  EXPECT_FLOAT_EQ(c.cam.loss.lambda, 0.4f);
  EXPECT_TRUE(c.cam.recovery);
  EXPECT_EQ(c.threads, 1);
  EXPECT_FLOAT_EQ(c.threshold, 0.05f);
  EXPECT_EQ(c.validate_every, 6);
  EXPECT_EQ(c.validation_scenes, 9);
  EXPECT_EQ(c.validation_scene.setting, "mixed");
  EXPECT_EQ(c.validation_scene.agents, 12);
  EXPECT_EQ(c.validation_max_steps, 33);
  EXPECT_EQ(c.plateau_patience, 5);
  EXPECT_DOUBLE_EQ(c.plateau_factor, 0.25);
  EXPECT_DOUBLE_EQ(c.min_lr, 0.001);
  EXPECT_EQ(c.scene.setting, "train");
  // the arms validate on their own setting with their own arm count
  auto arms = plan(dir, "env: ur5\n");
  ASSERT_TRUE(arms.ok()) << arms.error().message;
  EXPECT_EQ(arms->config.validation_scene.setting, "ur5");
  EXPECT_EQ(arms->config.validation_scene.agents, 4);
  EXPECT_EQ(arms->config.select, Selection::kSafety);
  EXPECT_FALSE(arms->config.preferred_candidate);  // uniform candidates unless asked
  auto preferred = plan(dir, "env: ur5\npreferred_candidate: true\n");
  ASSERT_TRUE(preferred.ok()) << preferred.error().message;
  EXPECT_TRUE(preferred->config.preferred_candidate);
  auto ranked = plan(dir, "env: ur5\nselect: safety+success\n");
  ASSERT_TRUE(ranked.ok()) << ranked.error().message;
  EXPECT_EQ(ranked->config.select, Selection::kSafetyAndSuccess);
  auto single = plan(dir, "env: point\n");
  ASSERT_TRUE(single.ok());
  EXPECT_NE(single->world->single, nullptr);
}

TEST(TrainPlan, OutOfRangeAndNonFiniteValuesAreRefusedNamingTheKey) {
  const std::string dir = test::temp_dir("train-refused");
  for (const auto& [yaml, words] : std::vector<std::pair<std::string, std::string>>{
           {"lr: .inf\n", "key 'lr': expected a positive number"},
           {"lambda: .nan\n", "key 'lambda': expected a non-negative number"},
           {"threshold: .inf\n", "key 'threshold': expected a finite number"},
           {"hidden: 5000\n", "key 'hidden': expected an integer in [1, 4096]"},
           {"plateau_factor: 0\n", "key 'plateau_factor': expected a number in (0, 1]"},
           {"validation_agents: 0\n", "key 'validation_agents': expected a positive integer"},
           {"env: nowhere\n", "car, dubins, drone, ur5, point, dubins-single"},
           {"env: ur5\nrecovery: true\n", "the ur5 env does not measure penetration"},
           {"env: ur5\nvalidation_agents: 1\n",
            "key 'validation_agents': a CAM needs at least 2 agents in the ur5 env, got 1"},
           {"env: dubins\npreferred_candidate: true\n",
            "key 'preferred_candidate': the dubins env has no preferred action (car, drone, ur5 "
            "have)"},
           {"env: ur5\npreferred_candidate: sometimes\n",
            "key 'preferred_candidate': expected true or false, got 'sometimes'"},
           {"validation_scenes: 4\nvalidation_free_scenes: 5\n",
            "key 'validation_free_scenes': expected at most validation_scenes (4), got 5"},
           {"env: point\nvalidation_free_scenes: 1\n",
            "key 'validation_free_scenes': the single-agent"},
           {"select: success\n", "key 'select': expected safety or safety+success, got 'success'"},
           {"env: point\nselect: safety\n", "key 'select': the single-agent world point"},
           {"method: gcbfplus\nsafe_labels: some\n",
            "key 'safe_labels': expected all or rollout, got 'some'"},
           {"method: gcbfplus\nqp_alpha: -1\n", "key 'qp_alpha': expected a non-negative number"},
           {"qp_alpha: 0.1\n", "key 'qp_alpha': applies to method gcbfplus only"},
           {"method: gcbfplus\noptimizer: sgd\n",
            "key 'optimizer': expected adamw or adam, got 'sgd'"}}) {
    auto p = plan(dir, yaml);
    ASSERT_FALSE(p.ok()) << yaml;
    EXPECT_NE(p.error().message.find(words), std::string::npos) << p.error().message;
    EXPECT_NE(p.error().message.find("train.yaml"), std::string::npos) << p.error().message;
  }
}

// `urdf`: the arms train with another description (relative to the config file), which is part
// of the run's fingerprint; bad uses are refused naming the key
TEST(TrainPlan, ARobotDescriptionReplacesTheBuiltInOneForTheRun) {
  const std::string dir = test::temp_dir("train-urdf");
  std::filesystem::copy_file(ur5::builtin_urdf(), dir + "/arm.urdf");
  auto p = plan(dir, "env: ur5\nurdf: arm.urdf\n");
  ASSERT_TRUE(p.ok()) << p.error().message;
  EXPECT_EQ(p->config.robot_description, dir + "/arm.urdf");
  ASSERT_NE(p->env, nullptr);
  EXPECT_NE(p->env.get(), p->world->swarm);  // an env of its own
  bool named = false;
  for (const auto& [key, value] : config_fingerprint(p->config))
    named = named || (key == "urdf" && value == dir + "/arm.urdf");
  EXPECT_TRUE(named);
  auto builtin = plan(dir, "env: ur5\n");
  ASSERT_TRUE(builtin.ok());
  EXPECT_EQ(builtin->env.get(), builtin->world->swarm);
  EXPECT_TRUE(builtin->config.robot_description.empty());
  for (const auto& [yaml, words] : std::vector<std::pair<std::string, std::string>>{
           {"env: ur5\nurdf: missing.urdf\n", "key 'urdf': "},
           {"env: ur5\npackage_path: " + dir + "\n", "key 'package_path' needs key 'urdf'"},
           {"env: car\nurdf: arm.urdf\n", "key 'urdf': "},
           {"env: point\nurdf: arm.urdf\n", "key 'urdf': the single-agent world point"}}) {
    auto bad = plan(dir, yaml);
    ASSERT_FALSE(bad.ok()) << yaml;
    EXPECT_NE(bad.error().message.find(words), std::string::npos) << bad.error().message;
    EXPECT_NE(bad.error().message.find("train.yaml"), std::string::npos) << bad.error().message;
  }
  auto missing = plan(dir, "env: ur5\nurdf: missing.urdf\n");
  EXPECT_NE(missing.error().message.find(dir + "/missing.urdf"), std::string::npos)
      << missing.error().message;
}

TEST(TrainRun, ARunResumedFromItsCheckpointEndsWithTheUninterruptedRunsBytes) {
  const std::string dir = test::temp_dir("train-run");
  std::ofstream(dir + "/train.yaml") << kSmall;
  TrainRequest whole;
  whole.config = dir + "/train.yaml";
  whole.out = dir + "/whole";
  auto p = plan_train(whole);
  ASSERT_TRUE(p.ok()) << p.error().message;
  std::vector<std::string> status;
  RunHooks hooks;
  hooks.status = [&](const std::string& s, bool) { status.push_back(s); };
  std::string report;
  ASSERT_TRUE(run_train(*p, hooks, report).ok());
  EXPECT_NE(report.find("trained 20 episodes"), std::string::npos) << report;
  EXPECT_FALSE(status.empty());
  // the same run in two parts: 10 episodes, then --resume to 20
  TrainRequest first = whole;
  first.out = dir + "/parts";
  first.episodes = 10;
  auto p1 = plan_train(first);
  ASSERT_TRUE(p1.ok());
  ASSERT_TRUE(run_train(*p1, RunHooks{}, report).ok());
  TrainRequest rest = first;
  rest.episodes = 20;
  rest.resume = true;
  auto p2 = plan_train(rest);
  ASSERT_TRUE(p2.ok());
  ASSERT_TRUE(run_train(*p2, RunHooks{}, report).ok()) << report;
  for (const char* f : {"model.safetensors", "checkpoint.safetensors", "train_log.csv"})
    EXPECT_EQ(test::read_text(dir + "/parts/" + f), test::read_text(dir + "/whole/" + f)) << f;
  auto m = load_cam_model(dir + "/whole/model.safetensors");
  ASSERT_TRUE(m.ok()) << m.error().message;
  EXPECT_EQ(m->hidden, 16);
  // a new run into a directory that holds one is refused
  const RunStatus again = run_train(*p, RunHooks{}, report);
  EXPECT_EQ(again.code, kBadInput);
  EXPECT_NE(again.message.find("already holds a training run"), std::string::npos);
}

}  // namespace camx::run
