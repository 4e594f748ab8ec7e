#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "envs/ur5.h"
#include "render/landscape_view.h"
#include "render/plot.h"
#include "render/swarm_view.h"

namespace camx::render {

namespace {

bool reddish(const uint8_t* p) { return p[0] > 150 && p[1] < 90 && p[2] < 90; }

// two agents and one obstacle on a 4 x 4 map, agent 1 in collision at state 1
TraceFile small_trace() {
  TraceFile f;
  f.info.env = "car";
  f.info.method = "cam";
  EpisodeTrace& t = f.trace;
  t.n_agents = 2, t.n_obstacles = 1, t.state_dim = 3, t.pos_dim = 2, t.map_size = 4;
  t.goal = {3.5f, 0.5f, 3.5f, 3.5f};  // x row, y row
  t.obstacle = {2.0f, 2.0f};
  // states (x row, y row, theta row) at two steps
  t.state = {1.0f, 3.0f, 1.0f, 1.0f, 0.0f, 1.57f, 1.05f, 3.0f, 1.0f, 1.05f, 0.0f, 1.57f};
  t.danger = {0, 0, 0, 1};
  t.at_goal = {0, 0, 0, 0};
  return f;
}

}  // namespace

TEST(SwarmView, AgentsObstaclesGoalsAndCollisionsAreWhereTheTraceSays) {
  const TraceFile f = small_trace();
  FrameOptions o;
  o.width = 320, o.height = 240, o.trail = 0;
  auto r = Renderer::create(o.width, o.height, 0);
  ASSERT_TRUE(r.ok()) << r.error().message;
  Scene s(o.width, o.height);
  Image img;
  // the map's placement, as swarm_frame computes it: square, below the title band
  const float title_h = std::max(24.0f, o.height * 0.06f),
              margin = std::max(6.0f, o.height * 0.015f);
  const float avail_h = o.height - title_h - 2 * margin,
              scale = std::min(o.width - 2 * margin, avail_h) / 4;
  const float ox = (o.width - scale * 4) / 2, oy = title_h + margin + (avail_h - scale * 4) / 2;
  auto px = [&](float x, float y) {
    return std::pair<int, int>(std::lround(ox + x * scale), std::lround(oy + (4 - y) * scale));
  };

  swarm_frame(f, 1, o, s);
  (*r)->render(s, img);
  const Rgba a0 = hue_color(0.0f), a1 = hue_color(0.5f);
  auto [x0, y0] = px(1.05f, 1.0f);  // agent 0 (hue 0) at state 1
  auto [x1, y1] = px(3.0f, 1.05f);  // agent 1 (hue 0.5)
  const uint8_t* p0 = img.at(x0, y0 + 4);
  EXPECT_NEAR(p0[0], a0.r * 255, 6);
  EXPECT_NEAR(p0[1], a0.g * 255, 6);
  const uint8_t* p1 = img.at(x1 + 3, y1 + 2);  // clear of its heading arrow (up)
  EXPECT_NEAR(p1[1], a1.g * 255, 6);
  EXPECT_NEAR(p1[2], a1.b * 255, 6);
  auto [xo, yo] = px(2.0f, 2.0f);  // the obstacle: dark blue
  EXPECT_LT(img.at(xo, yo)[0], 60);
  EXPECT_GT(img.at(xo, yo)[2], 100);
  auto [xg, yg] = px(3.5f, 3.5f);  // agent 0's goal: pale red
  EXPECT_GT(img.at(xg, yg)[0], 230);
  EXPECT_GT(img.at(xg, yg)[1], 150);
  // agent 1 is in collision at state 1: a red ring around it, none around agent 0
  auto [xr, yr] = px(3.0f, 1.05f + 0.21f);
  EXPECT_TRUE(reddish(img.at(xr, yr)));
  auto [xq, yq] = px(1.05f, 1.0f + 0.21f);
  EXPECT_FALSE(reddish(img.at(xq, yq)));
  auto [xb, yb] = px(0.5f, 3.0f);  // empty map: white
  EXPECT_GT(img.at(xb, yb)[0], 250);
  EXPECT_GT(img.at(xb, yb)[2], 250);
  // and no ring at state 0
  swarm_frame(f, 0, o, s);
  (*r)->render(s, img);
  EXPECT_FALSE(reddish(img.at(xr, yr)));
}

TEST(LandscapeView, TheLevelSetLiesWhereAKnownPhiIsZero) {
  // phi = 0.25 - (x^2 + y^2) on [-1, 1]^2: zero on the circle of radius 0.5
  Landscape L;
  L.nx = L.ny = 101;
  for (int i = 0; i < 101; ++i)
    L.xs.push_back(-1.0f + 0.02f * i), L.ys.push_back(-1.0f + 0.02f * i);
  for (int j = 0; j < 101; ++j)
    for (int i = 0; i < 101; ++i) L.phi.push_back(0.25f - (L.xs[i] * L.xs[i] + L.ys[j] * L.ys[j]));
  L.min = 0.25f - 2.0f, L.max = 0.25f;
  // marching squares: every segment end on the circle (grid units: 50 + 25 r)
  const std::vector<float> seg = level_set(L.phi, 101, 101, 0.0f);
  ASSERT_GT(seg.size(), 100u);
  for (size_t k = 0; k < seg.size(); k += 2)
    EXPECT_NEAR(std::hypot(seg[k] - 50, seg[k + 1] - 50), 25.0, 0.05);

  auto r = Renderer::create(600, 450, 4);
  ASSERT_TRUE(r.ok());
  Scene s(600, 450);
  LandscapeLabels lab;
  const LandscapeGeometry g = landscape_scene(L, lab, **r, s);
  Image img;
  (*r)->render(s, img);
  // on the side facing the camera the contour is drawn on the surface at phi = 0
  int on = 0, off = 0, checked = 0;
  for (float a = -2.2f; a <= -0.3f; a += 0.1f) {
    auto red_near = [&](float rad) {
      float x, y, d;
      s.project({rad * std::cos(a), rad * std::sin(a), g.z(0.25f - rad * rad) + 0.012f}, x, y, d);
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx)
          if (reddish(img.at(std::lround(x) + dx, std::lround(y) + dy))) return true;
      return false;
    };
    ++checked;
    on += red_near(0.5f);
    off += red_near(0.3f) + red_near(0.75f);
  }
  EXPECT_GE(on, checked - 1);
  EXPECT_EQ(off, 0);
}

TEST(Plot, TicksAreNiceAndLabelsCarryTheirDecimals) {
  EXPECT_EQ(nice_ticks(0, 10, 5), (std::vector<double>{0, 2, 4, 6, 8, 10}));
  const auto t = nice_ticks(0.99941, 1.00008, 5);
  ASSERT_GE(t.size(), 4u);
  EXPECT_NEAR(t[1] - t[0], 0.0001, 1e-12);
  EXPECT_GE(t.front(), 0.99941);
  EXPECT_LE(t.back(), 1.00008);
  EXPECT_EQ(tick_label(0.9996, 0.0002), "0.9996");
  EXPECT_EQ(tick_label(64, 1), "64");
  const auto flat = nice_ticks(3, 3, 5);  // a flat range still gets ticks around it
  ASSERT_GE(flat.size(), 2u);
  EXPECT_LE(flat.front(), 3.0);
  EXPECT_GE(flat.back(), 3.0);
}

TEST(Plot, SeriesAreDrawnInTheirColoursAtTheirPoints) {
  Figure fig;
  Panel p;
  p.xlabel = "agents";
  p.ylabel = "safety rate";
  p.log_x = true;
  p.series = {{"cam", {64, 256, 512}, {0.9, 0.8, 0.7}, {0.01, 0.01, 0.01}},
              {"greedy", {64, 256, 512}, {0.5, 0.4, 0.3}, {0, 0, 0}}};
  fig.panels = {p};
  auto r = Renderer::create(400, 300, 4);
  ASSERT_TRUE(r.ok());
  Scene s(400, 300);
  plot_scene(fig, **r, s);
  Image img;
  (*r)->render(s, img);
  // count pixels of each series colour: both lines are there, in their own colours
  auto count = [&](Rgba c) {
    int n = 0;
    for (int y = 0; y < 300; ++y)
      for (int x = 0; x < 400; ++x) {
        const uint8_t* q = img.at(x, y);
        n += std::abs(q[0] - c.r * 255) < 8 && std::abs(q[1] - c.g * 255) < 8 &&
             std::abs(q[2] - c.b * 255) < 8;
      }
    return n;
  };
  EXPECT_GT(count(series_color(0)), 300);
  EXPECT_GT(count(series_color(1)), 300);
  EXPECT_EQ(count(series_color(2)), 0);
}

}  // namespace camx::render

namespace camx::render {

TEST(SwarmView, DroneFramesAre3DWithCylindersSpheresAndTranslucentGoals) {
  TraceFile f;
  f.info.env = "drone";
  EpisodeTrace& t = f.trace;
  t.n_agents = 2, t.n_obstacles = 1, t.state_dim = 9, t.pos_dim = 3, t.map_size = 4;
  t.goal = {3.0f, 1.0f, 3.0f, 3.0f, 1.0f, 1.5f};  // x row, y row, z row
  t.obstacle = {2.0f, 2.0f};
  t.state.assign(9 * 2, 0.0f);
  t.state[0] = 1.0f, t.state[1] = 3.0f;  // x
  t.state[2] = 1.0f, t.state[3] = 3.0f;  // y
  t.state[4] = 1.0f, t.state[5] = 0.5f;  // z
  t.danger = {0, 0};
  t.at_goal = {0, 0};
  FrameOptions o;
  o.width = 320, o.height = 240;
  auto r = Renderer::create(o.width, o.height, 4);
  ASSERT_TRUE(r.ok());
  Scene s(o.width, o.height);
  Image img;
  swarm_frame(f, 0, o, s);
  (*r)->render(s, img);
  float x, y, d;
  // agent 0 (hue 0, red) at (1, 1, 1): its sphere's centre is reddish
  ASSERT_TRUE(s.project({1.0f, 1.0f, 1.0f}, x, y, d));
  const uint8_t* p = img.at(std::lround(x), std::lround(y));
  EXPECT_GT(p[0], p[1] + 40) << int(p[0]) << " " << int(p[1]) << " " << int(p[2]);
  // the cylinder's top at (2, 2, 2.2) is dark blue
  ASSERT_TRUE(s.project({2.0f, 2.0f, 2.2f}, x, y, d));
  p = img.at(std::lround(x), std::lround(y));
  EXPECT_LT(p[0], 80);
  EXPECT_GT(p[2], p[0]);
  // agent 1's translucent goal at (1, 3, 1.5) over the floor: a pale blend, neither white nor
  // the full hue
  ASSERT_TRUE(s.project({1.0f, 3.0f, 1.5f}, x, y, d));
  p = img.at(std::lround(x), std::lround(y));
  EXPECT_LT(p[0], 245);
  EXPECT_GT(p[0], 120);
  // top-down on request: the 2-D layout (the title band, then the map square)
  o.top_down = true;
  swarm_frame(f, 0, o, s);
  EXPECT_TRUE(s.batches.size() >= 1 && s.batches[0].kind == Batch::kFlat);
}

TEST(ArmView, TheArmCoversItsLinksProjectionsAndTurnsRedInCollision) {
  // one arm (base 0) at its test start over two states, in collision at state 1
  TraceFile f;
  f.info.env = "ur5";
  f.info.method = "cam";
  EpisodeTrace& t = f.trace;
  t.n_agents = 1, t.state_dim = 5, t.pos_dim = 5, t.map_size = 2;
  t.slot = {0};
  for (int k = 0; k < 2; ++k)
    for (int c = 0; c < 5; ++c) t.state.push_back(static_cast<float>(ur5::starts()[0][c]));
  t.goal.assign(t.state.begin(), t.state.begin() + 5);
  t.danger = {0, 1};
  t.at_goal = {0, 0};
  auto robot = load_robot(ur5::builtin_urdf(), {}, 5);
  ASSERT_TRUE(robot.ok()) << robot.error().message;
  FrameOptions o;
  o.width = 320, o.height = 240;
  auto r = Renderer::create(o.width, o.height, 0);
  ASSERT_TRUE(r.ok());
  Scene s(o.width, o.height);
  Image free_img, hit_img;
  swarm_frame(f, 0, o, s);
  (*r)->render(s, free_img);
  // the projections of the forearm's and upper arm's link origins lie on the arm
  std::vector<Eigen::Isometry3d> poses(robot->links.size());
  double q[5];
  for (int c = 0; c < 5; ++c) q[c] = ur5::starts()[0][c];
  robot->link_poses(ur5::bases()[0], q, poses.data());
  int checked = 0;
  for (size_t l = 0; l < robot->links.size(); ++l) {
    if (robot->links[l].name != "forearm_link" && robot->links[l].name != "upper_arm_link")
      continue;
    // the middle of the link's first box, in the world
    const RobotShape& box = robot->links[l].collision.at(robot->links[l].collision.size() / 2);
    const Eigen::Vector3f c = (poses[l] * box.origin).translation().cast<float>();
    float x, y, d;
    ASSERT_TRUE(s.project(c, x, y, d));
    const uint8_t* p = free_img.at(static_cast<int>(x), static_cast<int>(y));
    // not the white background, not the grey floor: an arm colour (saturated)
    const int hi = std::max({p[0], p[1], p[2]}), lo = std::min({p[0], p[1], p[2]});
    EXPECT_GT(hi - lo, 40) << robot->links[l].name << " at " << x << "," << y;
    ++checked;
  }
  EXPECT_EQ(checked, 2);
  swarm_frame(f, 1, o, s);
  (*r)->render(s, hit_img);
  int red = 0;
  for (int y = 0; y < o.height; ++y)
    for (int x = 0; x < o.width; ++x)
      red += reddish(hit_img.at(x, y)) && !reddish(free_img.at(x, y));
  EXPECT_GT(red, 100);  // the arm in collision is drawn red
}

}  // namespace camx::render
