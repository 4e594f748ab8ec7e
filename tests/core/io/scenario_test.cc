#include "core/io/scenario.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "test_util.h"

namespace camx {

namespace {

std::string write(const std::string& text) {
  const std::string path = test::temp_dir("scn") + "/s.yaml";
  std::ofstream(path) << text;
  return path;
}

}  // namespace

TEST(Scenario, ReadsKeysAndResolvesTheModelAgainstTheFile) {
  const std::string path = write(
      "env: car\nsetting: mixed\nagents: 64\ncases: 20\nseed: 5\n"
      "density: 1.5\nmodel: models/car.safetensors\n");
  auto s = read_scenario(path);
  ASSERT_TRUE(s.ok()) << s.error().message;
  EXPECT_EQ(*s->env, "car");
  EXPECT_EQ(*s->agents, 64);
  EXPECT_EQ(*s->cases, 20);
  EXPECT_EQ(*s->seed, 5u);
  EXPECT_DOUBLE_EQ(*s->density, 1.5);
  EXPECT_EQ(*s->model,
            std::filesystem::path(path).parent_path().string() + "/models/car.safetensors");
  EXPECT_FALSE(s->method.has_value());
}

TEST(Scenario, UnknownKeyNamesLineColumnAndTheNearestKey) {
  auto s = read_scenario(write("env: car\n  \nagnets: 3\n"));
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find("s.yaml:3:1: unknown key 'agnets' (did you mean 'agents'?)"),
            std::string::npos)
      << s.error().message;
}

TEST(Scenario, WrongTypesAndSyntaxErrorsAreReportedWithTheirPlace) {
  auto s = read_scenario(write("env: car\nagents: many\n"));
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find("s.yaml:2:9: key 'agents': expected an integer, got 'many'"),
            std::string::npos)
      << s.error().message;
  auto t = read_scenario(write("env: [car\n"));
  ASSERT_FALSE(t.ok());
  EXPECT_NE(t.error().message.find("YAML syntax error"), std::string::npos) << t.error().message;
  auto u = read_scenario(write("seed: -3\n"));
  ASSERT_FALSE(u.ok());
  EXPECT_NE(u.error().message.find("key 'seed'"), std::string::npos) << u.error().message;
  auto v = read_scenario("/nonexistent/s.yaml");
  ASSERT_FALSE(v.ok());
  EXPECT_NE(v.error().message.find("cannot read the scenario file"), std::string::npos);
}

TEST(Scenario, ShippedScenariosParse) {
  for (const char* name : {"eval/car_mixed_64.yaml"}) {
    auto s = read_scenario(std::string(CAMX_SOURCE_DIR) + "/scenarios/" + name);
    ASSERT_TRUE(s.ok()) << s.error().message;
  }
}

}  // namespace camx
