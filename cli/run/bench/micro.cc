// Google Benchmark suite of camx's kernels (built with the tests, run by hand:
// build/camx_microbench); `camx bench` (bench.cc) is the report with ratios.
// Each kernel is measured beside its plain reference or baseline form in the same run.
#include <benchmark/benchmark.h>

#include "core/nn/cam_forward.h"
#include "core/nn/cam_model.h"
#include "core/nn/score_kernel.h"
#include "core/policy/cam.h"
#include "core/policy/ddpg.h"
#include "core/policy/decompose.h"
#include "core/policy/greedy.h"
#include "core/policy/macbf.h"
#include "core/policy/method.h"
#include "core/policy/potential_field.h"
#include "envs/car.h"
#include "envs/swarm_scene.h"

namespace camx {
namespace {

const CamModel& model() {
  static const CamModel m = make_random_cam_model(128, 3, 9, 1, 1, "car", 0.0f);
  return m;
}

struct HeadData {
  std::vector<float> z, u;
  HeadData() : z(128), u(128 * kScoreBlock) {
    Stream rng(1, 0, 0, 0, StreamPurpose::kTrain);
    for (float& v : z) v = rng.uniform(-1.0f, 1.0f);
    for (float& v : u) v = rng.uniform(-1.0f, 1.0f);
  }
};

void BM_ScoreBlock(benchmark::State& state) {
  const HeadData d;
  float phi[kScoreBlock];
  for (auto _ : state) {
    score_block(d.z.data(), d.u.data(), model().field_w2.data(), 0.1f, 128, kScoreBlock, phi);
    benchmark::DoNotOptimize(phi);
  }
  state.SetItemsProcessed(state.iterations() * kScoreBlock);
}
BENCHMARK(BM_ScoreBlock);

void BM_ScoreBlockReference(benchmark::State& state) {
  const HeadData d;
  float phi[kScoreBlock];
  for (auto _ : state) {
    score_block_reference(d.z.data(), d.u.data(), model().field_w2.data(), 0.1f, 128, kScoreBlock,
                          phi);
    benchmark::DoNotOptimize(phi);
  }
  state.SetItemsProcessed(state.iterations() * kScoreBlock);
}
BENCHMARK(BM_ScoreBlockReference);

// the naive form: concatenate [h, a] for each pair, then the full first layer as a GEMM
void BM_ScoreNaiveConcatGemm(benchmark::State& state) {
  const CamModel& m = model();
  MatR x(kScoreBlock, 129), y(kScoreBlock, 128);
  x.setRandom();
  Eigen::VectorXf phi(kScoreBlock);
  for (auto _ : state) {
    y.noalias() = x * m.field.l0.wt;
    y.rowwise() += m.field.l0.b.transpose();
    phi.noalias() = y.cwiseMax(0.0f) * m.field_w2;
    benchmark::DoNotOptimize(phi.data());
  }
  state.SetItemsProcessed(state.iterations() * kScoreBlock);
}
BENCHMARK(BM_ScoreNaiveConcatGemm);

struct Scene {
  CarEnv car;
  Episode ep;
  SwarmGraph g;
  Scene() {
    auto p = setting_params(car.spec(), "mixed", 512, -1);
    ep = std::move(*car.make_scene(*p, 0));
    EnvScratch s;
    car.build_graph(ep, g, s);
  }
};

const Scene& scene() {
  static const Scene s;
  return s;
}

void BM_SelectActionsBlock(benchmark::State& state) {
  const Scene& s = scene();
  PolicyConfig cfg;
  cfg.candidates = static_cast<int>(state.range(0));
  PolicyScratch scratch;
  std::vector<float> actions(kAgentBlock);
  int first = 0;
  for (auto _ : state) {
    act_agents(s.car, &model(), cfg, s.ep, s.g, first, kAgentBlock, 0, 0, scratch, actions.data());
    first = (first + kAgentBlock) % (s.ep.n_agents - kAgentBlock);
  }
  state.SetItemsProcessed(state.iterations() * kAgentBlock);
}
BENCHMARK(BM_SelectActionsBlock)->Arg(2000)->Arg(10000);

void BM_CarPreference(benchmark::State& state) {
  const Scene& s = scene();
  std::vector<float> a(2000), cost(2000);
  sample_candidates(0, 0, 0, 2000, 1, a.data());
  for (auto _ : state) {
    s.car.preference(s.ep, 0, a.data(), 2000, cost.data());
    benchmark::DoNotOptimize(cost.data());
  }
  state.SetItemsProcessed(state.iterations() * 2000);
}
BENCHMARK(BM_CarPreference);

void BM_CarGraphStepCheck(benchmark::State& state) {
  const Scene& s = scene();
  Episode ep = s.ep;
  SwarmGraph g;
  EnvScratch es;
  std::vector<float> actions(ep.n_agents, 0.1f);
  std::vector<uint8_t> danger(ep.n_agents), at_goal(ep.n_agents);
  for (auto _ : state) {
    s.car.build_graph(ep, g, es);
    s.car.step(ep, actions.data());
    s.car.check(ep, danger.data(), at_goal.data(), es);
  }
  state.SetItemsProcessed(state.iterations() * ep.n_agents);
}
BENCHMARK(BM_CarGraphStepCheck);

}  // namespace
}  // namespace camx

BENCHMARK_MAIN();
