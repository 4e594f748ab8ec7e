// The single-agent worlds: the MLP CAM (gradients, file), the worlds, episodes, the
// forward-invariance statistics, the maps and the trainer.
#include "core/train/single_cam.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/base/single_world.h"
#include "core/nn/mlp_cam.h"
#include "envs/dubins.h"
#include "envs/registry.h"
#include "test_util.h"

namespace camx {

namespace {

// phi(x, a) = c + sy * y + k * a_y, written as w2 . relu(l1 relu(l0 [f, a])) with the linear
// term split into relu(z) - relu(-z)
MlpCam linear_model(const SingleWorld& w, float c, float sy, float k, float threshold = 0.0f) {
  MlpCam m;
  m.env = w.name;
  m.threshold = threshold;
  const int F = w.feature_dim, A = w.action_dim;
  m.p.input_dim = F;
  m.p.action_dim = A;
  m.p.hidden = 2;
  m.p.l0.w = MatT<float>::Zero(2, F + A);
  m.p.l0.w(0, 1) = sy;     // feature 1 is y in both worlds
  m.p.l0.w(0, F + 1) = k;  // action 1 is vy (point) / turn (dubins)
  m.p.l0.w.row(1) = -m.p.l0.w.row(0);
  m.p.l0.b = VecT<float>(2);
  m.p.l0.b << c, -c;
  m.p.l1.w = MatT<float>::Identity(2, 2);
  m.p.l1.b = VecT<float>::Zero(2);
  m.p.l2.w = MatT<float>(1, 2);
  m.p.l2.w << 1, -1;
  m.p.l2.b = VecT<float>::Zero(1);
  return m;
}

}  // namespace

TEST(MlpCam, GradientsMatchFiniteDifferences) {
  const MlpCam m = make_random_mlp_cam(5, 2, 8, 3, "dubins-single");
  MlpParams<double> p = cast_params<double>(m.p);
  Stream rng(1, 0, 0, 0, StreamPurpose::kTrain);
  MatT<double> x(7, 7);
  for (int i = 0; i < x.size(); ++i) x.data()[i] = rng.uniform(-1.5f, 1.5f);
  VecT<double> dphi(7);
  for (int i = 0; i < 7; ++i) dphi[i] = rng.uniform(-1.0f, 1.0f);
  MlpParams<double> g = p.zeros_like();
  mlp_backward(p, mlp_record(p, x), dphi, g);
  auto loss = [&](const MlpParams<double>& q) { return dphi.dot(mlp_record(q, x).phi); };
  std::vector<double*> pv, gv;
  std::vector<Eigen::Index> n;
  p.for_each([&](auto& a) {
    pv.push_back(a.data());
    n.push_back(a.size());
  });
  g.for_each([&](auto& a) { gv.push_back(a.data()); });
  int checked = 0;
  for (size_t k = 0; k < pv.size(); ++k)
    for (Eigen::Index i = 0; i < n[k]; ++i) {
      const double keep = pv[k][i], h = 1e-6;
      pv[k][i] = keep + h;
      const double up = loss(p);
      pv[k][i] = keep - h;
      const double down = loss(p);
      pv[k][i] = keep;
      EXPECT_NEAR(gv[k][i], (up - down) / (2 * h), 1e-6) << "array " << k << " entry " << i;
      ++checked;
    }
  EXPECT_EQ(checked, 8 * 7 + 8 + 8 * 8 + 8 + 8 + 1);
}

TEST(MlpCam, CandidatePhiEqualsTheBatchedForward) {
  const MlpCam m = make_random_mlp_cam(2, 2, 16, 5, "point");
  const float f[2] = {0.3f, -1.1f};
  std::vector<float> a = {0.1f, 0.9f, -1.0f, 1.0f, 0.5f, -0.25f};
  std::vector<float> phi(3);
  MlpScratch s;
  mlp_cam_phi(m.p, f, a.data(), 3, phi.data(), s);
  MatT<float> x(3, 4);
  for (int j = 0; j < 3; ++j) x.row(j) << f[0], f[1], a[2 * j], a[2 * j + 1];
  const VecT<float> ref = mlp_record(m.p, x).phi;
  for (int j = 0; j < 3; ++j) EXPECT_NEAR(phi[j], ref[j], 1e-5);
}

TEST(MlpCam, FileRoundTripAndErrorsNameTheFileAndKey) {
  const std::string dir = test::temp_dir("mlp_cam");
  MlpCam m = make_random_mlp_cam(2, 2, 16, 5, "point", 0.02f);
  const std::string path = dir + "/m.safetensors";
  ASSERT_TRUE(write_safetensors(path, mlp_cam_to_tensors(m)).ok());
  auto back = load_mlp_cam(path);
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(back->env, "point");
  EXPECT_FLOAT_EQ(back->threshold, 0.02f);
  EXPECT_EQ(back->p.l1.w, m.p.l1.w);

  TensorFile f = mlp_cam_to_tensors(m);
  f.tensors.erase("net.2.bias");
  auto missing = mlp_cam_from_tensors(f, "x.safetensors");
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.error().message.find("x.safetensors: key 'net.2.bias' is missing"),
            std::string::npos)
      << missing.error().message;
  f = mlp_cam_to_tensors(m);
  f.metadata["hidden"] = "32";
  auto shape = mlp_cam_from_tensors(f, "x.safetensors");
  ASSERT_FALSE(shape.ok());
  EXPECT_NE(shape.error().message.find("net.0.weight"), std::string::npos);
  f = mlp_cam_to_tensors(m);
  f.metadata.erase("kind");
  auto kind = mlp_cam_from_tensors(f, "x.safetensors");
  ASSERT_FALSE(kind.ok());
  EXPECT_NE(kind.error().message.find("'kind'"), std::string::npos);
}

TEST(SingleCam, AnUpwardModelDrivesThroughTheGapWithEveryStateOnTheBoundary) {
  // phi = vy: admissible iff the action moves up; the straight line x = 0 is free
  const SingleWorld& w = *find_single_world("point");
  const MlpCam m = linear_model(w, 0, 0, 1);
  SingleRunOptions opt;
  opt.candidates = 256;
  opt.invariance = true;
  const std::vector<SingleEpisode> eps = run_single_cases(w, m, opt, 4, 2);
  InvarianceStats st;
  for (const auto& e : eps) {
    st.add(e);
    EXPECT_TRUE(e.reached);
    EXPECT_LT(e.steps, 90);  // 3.2 to go at up to 0.05 per step
    for (int t = 0; t < e.steps; ++t) EXPECT_GT(e.action(t)[1], 0.0f);
  }
  EXPECT_EQ(st.reached, 4);
  EXPECT_EQ(st.collision_free, 4);
  EXPECT_EQ(st.boundary, st.states);  // some candidates go up, some down, everywhere
  EXPECT_EQ(st.leaving, 0);
  EXPECT_EQ(st.inadmissible, 0);
  EXPECT_EQ(st.infeasible, 0);
  // the same trajectories for any thread count
  const std::vector<SingleEpisode> one = run_single_cases(w, m, opt, 4, 1);
  for (int k = 0; k < 4; ++k) EXPECT_EQ(one[k].states, eps[k].states);
}

TEST(SingleCam, InvarianceStatisticsCountTheStatesThatLeaveTheAdmissibleSet) {
  // phi = 0.5 - y + 0.1 vy: at y in (0.4, 0.6) some actions are admissible, above 0.6 none.
  // Moving up greedily, the agent crosses y = 0.6 once: one inadmissible transition; the
  // boundary states just below 0.6 have an argmax successor above it: at least one leaves.
  const SingleWorld& w = *find_single_world("point");
  const MlpCam m = linear_model(w, 0.5f, -1, 0.1f);
  SingleRunOptions opt;
  opt.candidates = 256;
  opt.invariance = true;
  const SingleEpisode e = run_single_cases(w, m, opt, 1, 1)[0];
  InvarianceStats st;
  st.add(e);
  EXPECT_EQ(st.inadmissible, 1);
  EXPECT_GE(st.leaving, 1);
  EXPECT_GT(st.infeasible, 0);
  for (int t = 0; t < e.steps; ++t) {
    const float y = e.state(t)[1];
    EXPECT_EQ(e.feasible[t] != 0, y < 0.6f) << t;  // 0.5 - y + 0.1 vy > 0 for some vy
    if (y < 0.4f - 1e-4f) {
      EXPECT_FALSE(e.boundary[t]) << t;
    }
  }
}

TEST(SingleCam, MapsHoldTheMaxMinAndAdmissibleShareOfEveryPosition) {
  const SingleWorld& w = *find_single_world("point");
  const MlpCam m = linear_model(w, 0.5f, -1, 0.1f);
  const float state[2] = {0, 0};
  const SingleMaps maps = single_maps(w, m, state, 21, 400, 7, 2);
  ASSERT_EQ(maps.max_phi.size(), 21u * 21u);
  const float cell = 4.0f / 21;
  for (int r = 0; r < 21; ++r) {
    const float y = -2 + cell * (r + 0.5f);
    const size_t i = static_cast<size_t>(r) * 21 + 7;
    EXPECT_NEAR(maps.max_phi[i], 0.6f - y, 2e-3) << r;  // the best vy is ~1
    EXPECT_NEAR(maps.min_phi[i], 0.4f - y, 2e-3) << r;
    if (y < 0.38f) {
      EXPECT_EQ(maps.admissible[i], 1.0f);
    }
    if (y > 0.62f) {
      EXPECT_EQ(maps.admissible[i], 0.0f);
    }
  }
}

TEST(SingleCam, TrainingIsDeterministicAndLearnsThatTheRectanglesAreUnsafe) {
  const SingleWorld& w = *find_single_world("point");
  TrainConfig cfg;
  cfg.hidden = 32;
  cfg.episodes = 120;
  cfg.max_steps = 60;
  cfg.candidates = 200;
  cfg.validate_every = 60;
  cfg.validation_scenes = 4;
  cfg.validation_max_steps = 60;
  cfg.threads = 2;
  SingleTrainer a(w, cfg);
  while (!a.done()) a.round();
  cfg.threads = 1;
  SingleTrainer b(w, cfg);
  while (!b.done()) b.round();
  EXPECT_EQ(a.model().p.l0.w, b.model().p.l0.w);
  EXPECT_EQ(a.model().p.l2.b, b.model().p.l2.b);
  ASSERT_TRUE(a.best_validation().has_value());
  // phi inside every rectangle is below the free space's (candidate max over a few actions)
  const MlpCam& m = a.model();
  std::vector<float> cand(2 * 64), phi(64);
  Stream rng(9, 0, 0, 0, StreamPurpose::kCandidates);
  for (float& c : cand) c = rng.uniform(-1, 1);
  MlpScratch s;
  auto best = [&](float x, float y) {
    const float f[2] = {x, y};
    mlp_cam_phi(m.p, f, cand.data(), 64, phi.data(), s);
    return *std::max_element(phi.begin(), phi.end());
  };
  const float free_phi = best(1.5f, 1.5f);
  for (const Rect& r : w.rects) EXPECT_LT(best(r.cx, r.cy), free_phi) << r.cx << "," << r.cy;
}

}  // namespace camx
