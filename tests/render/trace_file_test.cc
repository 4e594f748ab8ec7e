#include "render/trace_file.h"

#include <gtest/gtest.h>

#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <regex>

#include "test_util.h"

namespace camx::render {

namespace {

EpisodeTrace small_trace() {
  EpisodeTrace t;
  t.n_agents = 2;
  t.n_obstacles = 1;
  t.state_dim = 3;
  t.pos_dim = 2;
  t.map_size = 4;
  t.goal = {1, 2, 3, 3.5f};
  t.obstacle = {0.5f, 0.25f};
  // two states
  t.state = {0, 1, 2, 3, 0.1f, 0.2f, 0.5f, 1.5f, 2.5f, 3.5f, 0.3f, 0.4f};
  t.danger = {0, 0, 1, 0};
  t.at_goal = {0, 0, 0, 1};
  return t;
}

void write(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

}  // namespace

TEST(TraceFile, WrittenAndReadBackIsTheSameEpisode) {
  const std::string dir = test::temp_dir("trace");
  TraceInfo info;
  info.env = std::string("car");
  info.setting = std::string("mixed");
  info.method = std::string("cam");
  info.model = std::string("m");
  info.point = 3;
  info.case_index = 7;
  info.case_seed = 12;
  info.metrics.collisions = 1;
  info.metrics.safety_rate = 0.75;
  const EpisodeTrace t = small_trace();
  write(dir + "/t.json", trace_json(info, t));
  auto r = read_trace(dir + "/t.json");
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r->info.env, "car");
  EXPECT_EQ(r->info.point, 3);
  EXPECT_EQ(r->info.case_index, 7);
  EXPECT_EQ(r->info.case_seed, 12u);
  EXPECT_DOUBLE_EQ(r->info.metrics.safety_rate, 0.75);
  EXPECT_EQ(r->trace.states(), 2);
  EXPECT_EQ(r->trace.state, t.state);
  EXPECT_EQ(r->trace.goal, t.goal);
  EXPECT_EQ(r->trace.obstacle, t.obstacle);
  EXPECT_EQ(r->trace.danger, t.danger);
  EXPECT_EQ(r->trace.at_goal, t.at_goal);
}

// the arms' trace: 5 joint angles, the goal a joint configuration (pos_dim 5), fixed places
TEST(TraceFile, AnArmsTraceIsReadBackWithItsJointSpaceGoals) {
  const std::string dir = test::temp_dir("trace-ur5");
  TraceInfo info;
  info.env = std::string("ur5");
  EpisodeTrace t;
  t.n_agents = 2;
  t.state_dim = 5;
  t.pos_dim = 5;
  t.map_size = 2;
  t.slot = {0, 3};
  t.goal = {0.1f, 0.2f, 0.3f, 0.4f, 0.5f, -0.1f, -0.2f, -0.3f, -0.4f, -0.5f};
  t.state = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10};
  t.danger = {0, 1};
  t.at_goal = {0, 0};
  write(dir + "/arms.json", trace_json(info, t));
  auto r = read_trace(dir + "/arms.json");
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r->trace.pos_dim, 5);
  EXPECT_EQ(r->trace.goal, t.goal);
  EXPECT_EQ(r->trace.state, t.state);
  EXPECT_EQ(r->trace.slot, t.slot);
}

TEST(TraceFile, DamagedFilesAreRefusedNamingTheFileAndKey) {
  const std::string dir = test::temp_dir("trace-bad");
  TraceInfo info;
  info.env = std::string("car");
  const std::string good = trace_json(info, small_trace());
  ASSERT_TRUE(read_trace((write(dir + "/ok.json", good), dir + "/ok.json")).ok());
  auto refused = [&](const std::string& text, const std::string& words) {
    write(dir + "/bad.json", text);
    auto r = read_trace(dir + "/bad.json");
    ASSERT_FALSE(r.ok()) << text.substr(0, 80);
    EXPECT_NE(r.error().message.find(dir + "/bad.json"), std::string::npos) << r.error().message;
    EXPECT_NE(r.error().message.find(words), std::string::npos) << r.error().message;
  };
  refused("not json", "");
  refused(good.substr(0, good.size() / 2), "");
  // a key removed
  std::string no_state = good;
  const size_t at = no_state.find("\"states\"");
  ASSERT_NE(at, std::string::npos);
  no_state.replace(at, 8, "\"stat_s\"");
  refused(no_state, "states");
  EXPECT_FALSE(read_trace(dir + "/missing.json").ok());
}

// hostile files: wrong types of optional keys, declared sizes the file does not hold, shapes
// the renderer would read past, non-finite numbers
TEST(TraceFile, DeclaredShapesAndOptionalKeysAreCheckedBeforeUse) {
  const std::string dir = test::temp_dir("trace-hostile");
  TraceInfo info;
  info.env = std::string("car");
  const nlohmann::json good = nlohmann::json::parse(trace_json(info, small_trace()));
  auto refused = [&](const std::function<void(nlohmann::json&)>& edit, const std::string& words) {
    nlohmann::json j = good;
    edit(j);
    write(dir + "/bad.json", j.dump());
    auto r = read_trace(dir + "/bad.json");
    ASSERT_FALSE(r.ok()) << j.dump().substr(0, 200);
    EXPECT_NE(r.error().message.find(dir + "/bad.json"), std::string::npos) << r.error().message;
    EXPECT_NE(r.error().message.find(words), std::string::npos) << r.error().message;
  };
  refused([](auto& j) { j["format"] = 1; }, "key 'format'");
  refused([](auto& j) { j["case"] = "x"; }, "key 'case' must be a non-negative integer");
  refused([](auto& j) { j["case_seed"] = -3; }, "key 'case_seed'");
  refused([](auto& j) { j["setting"] = 7; }, "key 'setting' must be a string");
  refused([](auto& j) { j["chase"] = "yes"; }, "key 'chase' must be true or false");
  refused([](auto& j) { j["point"] = 1e12; }, "key 'point'");
  refused([](auto& j) { j["agents"] = 1000000000; }, "'agents'");
  refused([](auto& j) { j["agents"] = 3; }, "key 'states[0]' must have 3 entries");
  refused([](auto& j) { j["state_dim"] = 4; }, "env 'car' has state_dim 3");
  refused([](auto& j) { j["env"] = "drone"; }, "env 'drone' has state_dim");
  refused([](auto& j) { j["obstacles"][0] = {0.5}; }, "key 'obstacles' entry 0 must hold 2");
  refused([](auto& j) { j["map_size"] = 1e30; }, "key 'map_size'");
  refused([](auto& j) { j["states"][1][0][0] = 1e300; }, "states[1]' entry 0 is out of range");
  refused([](auto& j) { j["states"][1][1] = {1.0}; }, "states[1]' entry 1 must hold 3");
  refused([](auto& j) { j["danger"][1] = {1}; }, "key 'danger' state 1 must hold 2 flags");
  refused([](auto& j) { j["at_goal"][0][1] = "x"; }, "key 'at_goal' state 0");
  refused([](auto& j) { j["slot"] = {0, 1}; }, "env 'car' has no fixed places");
  refused(
      [](auto& j) {
        j["env"] = "boat";
        j["state_dim"] = 5;
        j["pos_dim"] = 4;
      },
      "key 'pos_dim' must be 2 or 3 for env 'boat'");
  refused([](auto& j) { j["pos_dim"] = 4; }, "[2, state_dim]");
  // an overflowing literal is refused too (nlohmann's parser: not JSON)
  write(dir + "/inf.json",
        std::regex_replace(good.dump(), std::regex("\"map_size\":[0-9.]+"), "\"map_size\":1e999"));
  auto r = read_trace(dir + "/inf.json");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find(dir + "/inf.json"), std::string::npos) << r.error().message;
}

}  // namespace camx::render
