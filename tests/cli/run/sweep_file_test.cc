#include "cli/run/sweep_file.h"

#include <gtest/gtest.h>

#include <fstream>

#include "core/policy/cam.h"
#include "core/policy/ddpg.h"
#include "core/policy/greedy.h"
#include "core/policy/macbf.h"
#include "core/policy/potential_field.h"
#include "run_test_util.h"
#include "test_util.h"

namespace camx::run {

using test_inputs::sweep_file;

TEST(SweepFile, AFilesGridIsItsPointsAndItsRunConfigTheEnvsDefaultsOverridden) {
  const std::string dir = test::temp_dir("sweep-file");
  auto spec = read_sweep(sweep_file(dir));
  ASSERT_TRUE(spec.ok()) << spec.error().message;
  EXPECT_EQ(spec->points.size(), 2u);
  EXPECT_EQ(spec->runs.size(), 2u);
  EXPECT_EQ(spec->jobs(), 12);
  EXPECT_EQ(spec->base.cases, 3);
  EXPECT_EQ(spec->base.max_steps, 60);
  EXPECT_EQ(spec->base.policy.candidates, 2000);  // the car's default
  const EvalConfig c = spec->config(1, 1);
  EXPECT_EQ(c.scene.min_obstacles, 4);
  EXPECT_EQ(c.policy.method, &greedy_method());
  EXPECT_EQ(c.cases, 3);
  EXPECT_EQ(sweep_job(*spec, 1, 1, 2), 11);
}

TEST(SweepFile, TheEnvsDefaultsFillWhatTheFileLeavesOut) {
  const std::string dir = test::temp_dir("sweep-defaults");
  std::ofstream(dir + "/arms.yaml") << "env: ur5\nmethods: [greedy]\n";
  auto arms = read_sweep(dir + "/arms.yaml");
  ASSERT_TRUE(arms.ok()) << arms.error().message;
  EXPECT_EQ(arms->setting, "ur5");
  EXPECT_EQ(arms->points.at(0).agents, 4);
  EXPECT_EQ(arms->base.policy.candidates, 20000);
  EXPECT_EQ(arms->base.max_steps, 256);
  EXPECT_TRUE(arms->base.policy.preferred_candidate);
  std::ofstream(dir + "/uniform.yaml")
      << "env: ur5\nmethods: [greedy]\npreferred_candidate: false\n";
  auto uniform = read_sweep(dir + "/uniform.yaml");
  ASSERT_TRUE(uniform.ok()) << uniform.error().message;
  EXPECT_FALSE(uniform->base.policy.preferred_candidate);
  std::ofstream(dir + "/carpref.yaml")
      << "env: dubins\nmethods: [greedy]\npreferred_candidate: true\n";
  auto carpref = read_sweep(dir + "/carpref.yaml");
  ASSERT_FALSE(carpref.ok());
  EXPECT_NE(
      carpref.error().message.find("carpref.yaml:3:22: key 'preferred_candidate': the dubins env "
                                   "has no preferred action"),
      std::string::npos)
      << carpref.error().message;
  std::ofstream(dir + "/chase.yaml") << "env: drone\nsetting: chase\nmethods: [greedy]\n"
                                        "grid:\n  agents: [16]\n  density: [0, 5]\n";
  auto chase = read_sweep(dir + "/chase.yaml");
  ASSERT_TRUE(chase.ok()) << chase.error().message;
  EXPECT_EQ(chase->base.max_steps, 256);
  EXPECT_TRUE(chase->base.task->goals_are_agents());
  ASSERT_EQ(chase->points.size(), 2u);
  EXPECT_FALSE(chase->points[1].scene.random_density);  // a grid density is every scene's
  EXPECT_EQ(chase->points[1].scene.density, 5.0);
  std::ofstream(dir + "/bad.yaml") << "env: car\nsetting: mixed\nmethods: [greedy]\ngrid:\n"
                                      "  obstacles: [3]\n";
  auto bad = read_sweep(dir + "/bad.yaml");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message.find("static setting only"), std::string::npos);
  std::ofstream(dir + "/pf.yaml") << "env: ur5\nmethods: [potential-field]\n";
  auto pf = read_sweep(dir + "/pf.yaml");
  ASSERT_FALSE(pf.ok());
  EXPECT_NE(pf.error().message.find("joint angles"), std::string::npos);
  // a lone arm's graph is empty: a CAM cannot drive it, greedy can
  std::ofstream(dir + "/one.yaml") << "env: ur5\nmethods: [greedy, cam]\nmodel: " << CAMX_SOURCE_DIR
                                   << "/scenarios/models/ur5.safetensors\n"
                                   << "grid:\n  agents: [2, 1]\n";
  auto one = read_sweep(dir + "/one.yaml");
  ASSERT_FALSE(one.ok());
  EXPECT_NE(one.error().message.find("one.yaml:5:3: grid point (agents 1), method cam: a CAM needs "
                                     "at least 2 agents in the ur5 env, got 1"),
            std::string::npos)
      << one.error().message;
  std::ofstream(dir + "/one_greedy.yaml") << "env: ur5\nmethods: [greedy]\ngrid:\n  agents: [1]\n";
  EXPECT_TRUE(read_sweep(dir + "/one_greedy.yaml").ok());
}

}  // namespace camx::run

namespace camx::run {

TEST(SweepFile, AnErrorAboutAKeyTheFileLeavesOutNamesTheFile) {
  // the default method (cam) needs a model the file does not name: no position to point at
  const std::string dir = test::temp_dir("sweep-absent");
  std::ofstream(dir + "/s.yaml") << "env: car\nsetting: mixed\n";
  auto s = read_sweep(dir + "/s.yaml");
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().message.rfind(dir + "/s.yaml: key 'methods'", 0), 0u) << s.error().message;
}

TEST(SweepFile, AKeyGivenTwiceAnywhereIsRefused) {
  const std::string dir = test::temp_dir("sweep-dup");
  for (const std::string& body : {std::string("cases: 2\ncases: 3\n"),
                                  std::string("grid:\n  obstacles: [0]\n  obstacles: [1]\n")}) {
    std::ofstream(dir + "/d.yaml") << "env: car\nsetting: static\nmethods: [greedy]\n" << body;
    auto spec = read_sweep(dir + "/d.yaml");
    ASSERT_FALSE(spec.ok()) << body;
    EXPECT_NE(spec.error().message.find("is given twice"), std::string::npos)
        << spec.error().message;
  }
}

}  // namespace camx::run

namespace camx::run {

// `models: {name: {path: P, threshold: T}}`: one file at two admissibility thresholds, each its
// own model name; the entry's threshold is over the sweep's, which is over the file's own
TEST(SweepFile, AModelEntryCarriesItsOwnThreshold) {
  const std::string dir = test::temp_dir("sweep-threshold");
  const std::string model = CAMX_SOURCE_DIR "/scenarios/models/car.safetensors";
  std::ofstream(dir + "/t.yaml") << "env: car\nsetting: mixed\nmethods: [cam, greedy]\n"
                                    "threshold: 0.03\nmodels:\n  own: "
                                 << model << "\n  strict: {path: " << model
                                 << ", threshold: 0.07}\n";
  auto spec = read_sweep(dir + "/t.yaml");
  ASSERT_TRUE(spec.ok()) << spec.error().message;
  ASSERT_EQ(spec->models.size(), 2u);
  EXPECT_EQ(spec->models[0].model->threshold, 0.03f);
  EXPECT_EQ(spec->models[1].model->threshold, 0.07f);
  EXPECT_EQ(spec->runs.size(), 3u);  // cam twice, greedy once
  std::ofstream(dir + "/u.yaml")
      << "env: car\nsetting: mixed\nmethods: [cam]\nmodels:\n  a: {path: " << model << "}\n";
  auto plain = read_sweep(dir + "/u.yaml");
  ASSERT_TRUE(plain.ok()) << plain.error().message;
  EXPECT_EQ(plain->models[0].model->threshold, 0.02f);  // the file's own
  // a model calibrated per task: its threshold of the sweep's setting, unless the sweep gives one
  std::ofstream(dir + "/c.yaml") << "env: car\nsetting: chase\nmethods: [cam]\nmodels:\n  a: "
                                 << model << "\n  b: {path: " << model << ", threshold: 0.03}\n";
  auto chase = read_sweep(dir + "/c.yaml");
  ASSERT_TRUE(chase.ok()) << chase.error().message;
  EXPECT_EQ(chase->models[0].model->threshold, 0.1f);
  EXPECT_EQ(chase->models[1].model->threshold, 0.03f);

  struct Case {
    std::string entry, needle;
  };
  for (const Case& c : {
           Case{"{path: " + model + ", treshold: 0.1}", "t.yaml:5:" /* the key's position */},
           Case{"{path: " + model + ", treshold: 0.1}",
                "unknown key 'treshold' (did you mean 'threshold'?)"},
           Case{"{threshold: 0.1}",
                "key 'models.a': expected a model file, or a mapping with 'path'"},
           Case{"{path: " + model + ", threshold: .nan}",
                "key 'models.a.threshold': expected a finite number"},
           Case{"{path: " + model + ", threshold: low}",
                "key 'models.a.threshold': expected a number, got 'low'"},
           Case{"{path: [a, b]}", "key 'models.a.path': expected a string"},
           Case{"{path: x, path: y}", "is given twice"},
       }) {
    std::ofstream(dir + "/t.yaml")
        << "env: car\nsetting: mixed\nmethods: [cam]\nmodels:\n  a: " << c.entry << "\n";
    auto bad = read_sweep(dir + "/t.yaml");
    ASSERT_FALSE(bad.ok()) << c.entry;
    EXPECT_NE(bad.error().message.find(c.needle), std::string::npos) << bad.error().message;
  }
  std::ofstream(dir + "/b.yaml") << "env: car\nsetting: mixed\nmethods: [ddpg]\nmodels:\n  ddpg: "
                                    "{path: " CAMX_SOURCE_DIR
                                    "/scenarios/models/car_ddpg.safetensors, threshold: 0.1}\n";
  auto baseline = read_sweep(dir + "/b.yaml");
  ASSERT_FALSE(baseline.ok());
  EXPECT_NE(baseline.error().message.find("applies to CAM models; ddpg is a learned baseline"),
            std::string::npos)
      << baseline.error().message;
}

}  // namespace camx::run
