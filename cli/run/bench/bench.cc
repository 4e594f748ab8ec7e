#include "cli/run/bench/bench.h"

#include <Eigen/Core>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <thread>

#include "cli/run/eval_plan.h"
#include "cli/run/train_run.h"
#include "core/engine/engine.h"
#include "core/io/input_file.h"
#include "core/io/shipped.h"
#include "core/train/trainer.h"
#include "core/nn/cam_forward.h"
#include "core/nn/cam_model.h"
#include "core/nn/score_kernel.h"
#include "core/policy/cam.h"
#include "core/policy/greedy.h"
#include "core/policy/landscape.h"
#include "envs/registry.h"
#include "envs/robot.h"
#include "envs/swarm_scene.h"
#include "render/landscape_view.h"
#include "render/swarm_view.h"
#include "render/video.h"

namespace camx::run {

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// seconds per call of f, averaged over at least min_seconds (after one warm-up call)
template <class F>
double seconds_per_call(F&& f, double min_seconds) {
  f();
  int reps = 0;
  const auto t0 = Clock::now();
  double el = 0;
  do {
    f();
    ++reps;
    el = std::chrono::duration<double>(Clock::now() - t0).count();
  } while (el < min_seconds || reps < 3);
  return el / reps;
}

struct KernelFigures {
  double ours = 0, naive_eigen = 0, best_eigen = 0;  // pairs/s
};

// scoring S subgraph rows against C candidates: the fused kernel, the naive concat-then-GEMM
// form and the best plain-Eigen form (factored, broadcast add, GEMV), on `threads` workers
KernelFigures bench_kernel(const CamModel& m, int S, int C, int threads, double secs) {
  const int H = m.hidden, A = m.action_dim, blocks = C / kScoreBlock;
  if (A > 64) return {};  // the stack block below holds up to 64 action dimensions
  Stream rng(1, 0, 0, 0, StreamPurpose::kTrain);
  MatR h(S, H), act(C, A);
  for (int i = 0; i < h.size(); ++i) h.data()[i] = rng.uniform(-1.0f, 1.0f);
  for (int i = 0; i < act.size(); ++i) act.data()[i] = rng.uniform(-1.0f, 1.0f);
  MatR z(S, H);
  project_head(m, h.data(), S, z.data());
  const double pairs = static_cast<double>(S) * C;
  const int workers = threads > 0 ? threads : static_cast<int>(std::thread::hardware_concurrency());
  KernelFigures f;

  // ours: W_a a once per candidate, then the fused relu-dot per (row, candidate block)
  std::vector<float> u(static_cast<size_t>(blocks) * H * kScoreBlock);
  MatR act_t = act.transpose();  // (A x C): blocks of candidates are column ranges
  std::vector<float> phi(static_cast<size_t>(S) * C);
  f.ours = pairs / seconds_per_call(
                       [&] {
                         parallel_indices(blocks, threads, [&](int b) {
                           float at[64 * kScoreBlock];
                           for (int c = 0; c < A; ++c) {
                             for (int j = 0; j < kScoreBlock; ++j)
                               at[c * kScoreBlock + j] = act_t(c, b * kScoreBlock + j);
                           }
                           project_actions(m.field_wa.data(), H, A, at, kScoreBlock,
                                           u.data() + static_cast<size_t>(b) * H * kScoreBlock);
                         });
                         parallel_indices(S, threads, [&](int s) {
                           for (int b = 0; b < blocks; ++b) {
                             score_block(z.data() + static_cast<size_t>(s) * H,
                                         u.data() + static_cast<size_t>(b) * H * kScoreBlock,
                                         m.field_w2.data(), m.field_b2, H, kScoreBlock,
                                         phi.data() + static_cast<size_t>(s) * C + b * kScoreBlock);
                           }
                         });
                       },
                       secs);

  // naive: X = [h, a] for every pair, relu(X W1^T + b1) w2 + b2, rows split over workers
  {
    const int chunk = (S + workers - 1) / workers;
    std::vector<MatR> x(workers), y(workers);
    f.naive_eigen = pairs / seconds_per_call(
                                [&] {
                                  parallel_indices(workers, threads, [&](int w) {
                                    const int s0 = w * chunk, s1 = std::min(S, s0 + chunk);
                                    if (s0 >= s1) return;
                                    MatR& X = x[w];
                                    MatR& Y = y[w];
                                    X.resize(static_cast<Eigen::Index>(s1 - s0) * C, H + A);
                                    for (int s = s0; s < s1; ++s) {
                                      for (int j = 0; j < C; ++j) {
                                        const Eigen::Index r =
                                            static_cast<Eigen::Index>(s - s0) * C + j;
                                        X.row(r).head(H) = h.row(s);
                                        X.row(r).tail(A) = act.row(j);
                                      }
                                    }
                                    Y.noalias() = X * m.field.l0.wt;
                                    Y.rowwise() += m.field.l0.b.transpose();
                                    Eigen::VectorXf out = Y.cwiseMax(0.0f) * m.field_w2;
                                    out.array() += m.field_b2;
                                    phi[static_cast<size_t>(s0) * C] = out[0];
                                  });
                                },
                                secs);
  }

  // best plain Eigen: U = A W_a^T once, per row (U + z).relu() w2 as one GEMV
  {
    MatR ua = act * m.field_wa.transpose();  // (C x H)
    std::vector<MatR> tmp(S);
    f.best_eigen =
        pairs /
        seconds_per_call(
            [&] {
              ua.noalias() = act * m.field_wa.transpose();
              parallel_indices(S, threads, [&](int s) {
                MatR& t = tmp[s];
                t = (ua.rowwise() + z.row(s)).cwiseMax(0.0f);
                Eigen::Map<Eigen::VectorXf>(phi.data() + static_cast<size_t>(s) * C, C).noalias() =
                    t * m.field_w2;
              });
            },
            secs);
  }
  return f;
}

struct EncoderFigures {
  double gflops = 0, peak_gflops = 0;
  double rows_per_block = 0;
};

// the encoder over real block workloads of a mixed-setting scene, single thread, against the
// GEMM peak of an Eigen (4096 x 128) x (128 x 128) float product on the same thread
double gemm_peak_gflops(double secs) {
  MatR a = MatR::Random(4096, 128), b = MatR::Random(128, 128), c(4096, 128);
  const double t = seconds_per_call([&] { c.noalias() = a * b; }, secs);
  return 2.0 * 4096 * 128 * 128 / t * 1e-9;
}

// the encoder's GFLOP/s, one thread, on the blocks of one step of a scene (each agent's
// subgraphs drawn as the CAM method draws them) => f.gflops, f.rows_per_block
void scene_encoder(const Env& env, const CamModel& m, const Episode& ep, double secs,
                   EncoderFigures& f) {
  SwarmGraph g;
  EnvScratch es;
  env.build_graph(ep, g, es);
  // the block workloads of one step: subgraphs of kAgentBlock agents each
  struct Block {
    int first_edge, n_edges;
    Subgraphs sg;
  };
  std::vector<Block> blocks;
  std::vector<int> scratch;
  Subgraphs one;
  double flops = 0, rows = 0;
  for (int first = 0; first < ep.n_agents; first += kAgentBlock) {
    const int n = std::min(kAgentBlock, ep.n_agents - first);
    Block b{g.offset[first], g.offset[first + n] - g.offset[first], {}};
    b.sg.clear();
    for (int a = first; a < first + n; ++a) {
      Stream rng(0, 0, a, 0, StreamPurpose::kDecompose);
      decompose_random(g.type.data() + g.offset[a], g.edges_of(a), DecomposeLimits{}, rng, one,
                       scratch);
      append_subgraphs(b.sg, one, g.offset[a] - b.first_edge);
    }
    flops += encoder_flops(m, b.n_edges, b.sg);
    rows += b.sg.offset[b.sg.count];
    blocks.push_back(std::move(b));
  }
  f.rows_per_block = rows / blocks.size();
  EncoderScratch es2;
  std::vector<float> h;
  const double t = seconds_per_call(
      [&] {
        for (const Block& b : blocks) {
          h.resize(static_cast<size_t>(b.sg.count) * m.hidden);
          encode_subgraphs(m, g.feature.data() + static_cast<size_t>(b.first_edge) * g.edge_dim,
                           g.type.data() + b.first_edge, b.n_edges, b.sg, es2, h.data());
        }
      },
      secs);
  f.gflops = flops / t * 1e-9;
}

EncoderFigures bench_encoder(const Env& env, const CamModel& m, double secs) {
  EncoderFigures f;
  f.peak_gflops = gemm_peak_gflops(secs);
  auto params = setting_params(env.spec(), "mixed", 512, -1);
  auto ep = env.make_scene(*params, 0);
  scene_encoder(env, m, *ep, secs, f);
  return f;
}

struct E2E {
  int agents, candidates;
  double ms_per_agent_step;
};

// the engine over given scenes => milliseconds per agent-step
double ms_per_agent_step(const Env& env, const CamModel& m, const EvalConfig& cfg,
                         std::vector<Episode> scenes) {
  const auto t0 = Clock::now();
  auto results = run_scenes(env, &m, cfg, std::move(scenes), 0);
  const double el = std::chrono::duration<double>(Clock::now() - t0).count();
  double agent_steps = 0;
  for (const auto& r : results) agent_steps += static_cast<double>(r.agents) * r.steps;
  return 1000.0 * el / agent_steps;
}

// the mixed setting (32x32 up to 1024 agents, beyond that 512 agents' density) or, with
// fixed_density, every count at the density of 512 agents on 32x32 (side sqrt(2 N))
E2E bench_e2e(const Env& env, const CamModel& m, int agents, int candidates, int steps, int threads,
              bool fixed_density = false) {
  auto params = setting_params(env.spec(), "mixed", agents, -1);
  if (agents > 1024 || fixed_density)
    params->size = static_cast<int>(std::lround(std::sqrt(agents * 2.0)));
  EvalConfig cfg;
  cfg.scene = *params;
  cfg.policy.candidates = candidates;
  cfg.max_steps = steps;
  cfg.threads = threads;
  // enough episodes side by side to keep every core busy at small agent counts
  const int cases = std::max(2, 1024 / agents);
  std::vector<Episode> scenes;
  for (int k = 0; k < cases; ++k) scenes.push_back(std::move(*env.make_scene(*params, k)));
  return {agents, candidates, ms_per_agent_step(env, m, cfg, std::move(scenes))};
}

// a dense setting's decomposed CAM (and, as the baseline, the whole graph as one subgraph):
// `cases` episodes of `agents` at a fixed obstacle density, `steps` steps each
struct Dense {
  double ms_per_agent_step = 0, nodecomp_ms_per_agent_step = 0, obstacles = 0;
  double encoder_peak_fraction = 0;  // the encoder on its blocks, one thread
};
Dense bench_dense(const Env& env, const CamModel& m, const std::string& setting, int agents,
                  double density, int cases, int steps, int threads, double secs) {
  auto params = env.setting_params(setting, agents, -1);
  params->density = density;
  params->random_density = false;
  Dense d;
  std::vector<Episode> scenes;
  for (int k = 0; k < cases; ++k) {
    scenes.push_back(std::move(*env.make_scene(*params, k)));
    d.obstacles += scenes.back().n_obstacles / static_cast<double>(cases);
  }
  // the encoder on the first scene's first step, against the GEMM peak
  EncoderFigures f;
  f.peak_gflops = gemm_peak_gflops(secs);
  scene_encoder(env, m, scenes.front(), secs, f);
  d.encoder_peak_fraction = f.gflops / f.peak_gflops;
  for (const Method* method : {&cam_method(), &cam_nodecomp_method()}) {
    EvalConfig cfg;
    cfg.scene = *params;
    cfg.policy.method = method;
    cfg.max_steps = steps;
    cfg.threads = threads;
    cfg.task = &task_of_setting(setting);
    (method->decomposes() ? d.ms_per_agent_step : d.nodecomp_ms_per_agent_step) =
        ms_per_agent_step(env, m, cfg, scenes);
  }
  return d;
}

// dynamics + neighbour search + checks alone, 512 agents, random actions
double bench_env(const Env& env, int steps) {
  auto params = setting_params(env.spec(), "mixed", 512, -1);
  auto ep = env.make_scene(*params, 0);
  const int A = env.spec().action_dim, N = ep->n_agents;
  std::vector<float> actions(static_cast<size_t>(N) * A);
  std::vector<uint8_t> danger(N), at_goal(N);
  SwarmGraph g;
  EnvScratch es;
  Stream rng(3, 0, 0, 0, StreamPurpose::kExplore);
  const auto t0 = Clock::now();
  for (int t = 0; t < steps; ++t) {
    env.build_graph(*ep, g, es);
    for (float& a : actions) a = rng.uniform(-1.0f, 1.0f);
    env.step(*ep, actions.data());
    env.check(*ep, danger.data(), at_goal.data(), es);
  }
  const double el = std::chrono::duration<double>(Clock::now() - t0).count();
  return N * static_cast<double>(steps) / el;
}

// PyTorch eager on the same weights and shapes (cli/run/bench/bench_torch.py), or why not
nlohmann::json bench_torch(const std::string& model_path, int rows, int candidates, int threads) {
  const std::string script = shipped_file("cli/run/bench/bench_torch.py");
  if (!path_exists("/usr/bin/python3") || !path_exists(script)) {
    return {{"error", "/usr/bin/python3 or cli/run/bench/bench_torch.py is missing"}};
  }
  // the baseline's best case: OpenBLAS's own kernel choice (the two variables unset)
  const std::string cmd = "env -u OPENBLAS_CORETYPE -u OPENBLAS_L2_SIZE /usr/bin/python3 " +
                          script + " '" + model_path + "' --rows " + std::to_string(rows) +
                          " --candidates " + std::to_string(candidates) + " --threads " +
                          std::to_string(threads) + " 2>/dev/null";
  FILE* pipe = popen(cmd.c_str(), "r");
  if (!pipe) return {{"error", "cannot run python"}};
  std::string out;
  char buf[4096];
  size_t n;
  while ((n = fread(buf, 1, sizeof buf, pipe)) > 0) out.append(buf, n);
  pclose(pipe);
  try {
    return nlohmann::json::parse(out);
  } catch (const nlohmann::json::exception&) {
    return {{"error", "the torch baseline printed no result"}};
  }
}

// least-squares slope of log(y) against log(x)
double loglog_slope(const std::vector<double>& x, const std::vector<double>& y) {
  double mx = 0, my = 0;
  for (size_t i = 0; i < x.size(); ++i) {
    mx += std::log(x[i]);
    my += std::log(y[i]);
  }
  mx /= x.size();
  my /= y.size();
  double sxy = 0, sxx = 0;
  for (size_t i = 0; i < x.size(); ++i) {
    sxy += (std::log(x[i]) - mx) * (std::log(y[i]) - my);
    sxx += (std::log(x[i]) - mx) * (std::log(x[i]) - mx);
  }
  return sxy / sxx;
}

}  // namespace

struct RenderFigures {
  int agents = 0, frames = 0;
  double render_fps = 0, video_fps = 0;  // frames/s: scene + GL only; scene + GL + H.264
  double landscape_ms = 0, landscape_draw_ms = 0;
  int landscape_subgraphs = 0, landscape_edges = 0;
  std::string error;
};

// 1280x720 frames of a recorded mixed episode (rendered only, and rendered + encoded to MP4),
// and a 101 x 101 landscape (turn x heading, all subgraphs) of its most connected agent
RenderFigures bench_render(const Env& env, const CamModel& m, int agents, int steps, int threads) {
  RenderFigures f;
  f.agents = agents;
  EvalConfig cfg;
  auto params = setting_params(env.spec(), "mixed", agents, -1);
  cfg.scene = *params;
  cfg.max_steps = steps;
  cfg.threads = threads;
  cfg.record = true;
  render::TraceFile trace;
  trace.info.env = env.spec().name;
  trace.info.method = "cam";
  Status st =
      run_cases(env, &m, cfg, {0}, [&](size_t, const EpisodeResult& r) { trace.trace = *r.trace; });
  if (!st) return {.error = st.error().message};
  render::tune_malloc_for_rendering();
  const render::FrameOptions o;
  auto ren = render::Renderer::create(o.width, o.height, 0);
  if (!ren) return {.error = ren.error().message};
  render::Scene scene(o.width, o.height);
  render::Image img;
  const int K = trace.trace.states();
  f.frames = K;
  auto t0 = Clock::now();
  for (int k = 0; k < K; ++k) {
    render::swarm_frame(trace, k, o, scene);
    (*ren)->render(scene, img);
  }
  f.render_fps = K / std::chrono::duration<double>(Clock::now() - t0).count();
  const std::string tmp = (fs::temp_directory_path() / "camx-bench-frames.mp4").string();
  t0 = Clock::now();
  if (Status v = render::write_swarm_video(trace, tmp, o); !v) return {.error = v.error().message};
  f.video_fps = K / std::chrono::duration<double>(Clock::now() - t0).count();
  std::error_code ec;
  fs::remove(tmp, ec);

  // the landscape of the agent with the most edges at the last state
  auto ep = env.make_scene(cfg.scene, 0);
  if (!ep) return {.error = ep.error().message};
  std::copy_n(trace.trace.state.end() - static_cast<ptrdiff_t>(ep->state.size()), ep->state.size(),
              ep->state.begin());
  SwarmGraph g;
  EnvScratch scratch;
  env.build_graph(*ep, g, scratch);
  LandscapeSpec ls;
  for (int i = 0; i < agents; ++i)
    if (g.edges_of(i) > g.edges_of(ls.agent)) ls.agent = i;
  ls.x = {true, 0, -1, 1, "turn"};
  ls.y = {false, 2, -3.14159f, 3.14159f, "theta"};
  ls.action = {0.0f};
  ls.step = K - 1;
  t0 = Clock::now();
  auto land = cam_landscape(env, m, *ep, ls);
  if (!land) return {.error = land.error().message};
  const auto t1 = Clock::now();
  auto lren = render::Renderer::create(1200, 900, 4);
  if (!lren) return {.error = lren.error().message};
  render::Scene ls_scene(1200, 900);
  render::landscape_scene(*land, {"landscape", "", "turn", "theta", 0.0f}, **lren, ls_scene);
  (*lren)->render(ls_scene, img);
  const auto t2 = Clock::now();
  f.landscape_ms = std::chrono::duration<double, std::milli>(t2 - t0).count();
  f.landscape_draw_ms = std::chrono::duration<double, std::milli>(t2 - t1).count();
  f.landscape_subgraphs = land->subgraphs;
  f.landscape_edges = land->edges;
  return f;
}

// the reference mesh description beside the source tree, loaded once for sections 5b and 6
struct MeshArm {
  std::shared_ptr<const Robot> robot;
  std::string note;  // why there is none
};
MeshArm reference_arm(const Env* arm, const std::string& reference_dir) {
  const std::string path = reference_dir + "/ur5/ur5.urdf";
  if (!arm) return {nullptr, "no env of robot arms"};
  if (!path_exists(path)) return {nullptr, "no " + path};
  auto mesh = load_env_robot(*arm, path, "", nullptr);
  if (!mesh) return {nullptr, mesh.error().message};
  return {*mesh, ""};
}

struct UrRenderFigures {
  std::string error, mesh_note;
  int frames = 0;
  double primitive_fps = 0, mesh_fps = 0;  // drawn and H.264-encoded, 1280x720
};

// a greedy 4-arm episode from the fixed starts, drawn and encoded as the videos are
UrRenderFigures bench_ur5_render(const Env* env, const MeshArm& mesh) {
  UrRenderFigures f;
  if (!env) {
    f.error = "no env of robot arms";
    return f;
  }
  EvalConfig cfg;
  cfg.scene = *env->setting_params(env->spec().default_setting, 4, -1);
  cfg.policy.method = &greedy_method();
  cfg.max_steps = 40;
  cfg.record = true;
  render::TraceFile trace;
  trace.info.env = env->spec().name;
  trace.info.method = "greedy";
  Status st = run_cases(*env, nullptr, cfg, {0},
                        [&](size_t, const EpisodeResult& r) { trace.trace = *r.trace; });
  if (!st) {
    f.error = st.error().message;
    return f;
  }
  f.frames = trace.trace.states();
  const std::string tmp = (std::filesystem::temp_directory_path() / "camx-bench-ur5.mp4").string();
  auto time = [&](std::shared_ptr<const Robot> robot, double& fps) -> Status {
    render::FrameOptions o;
    o.robot = std::move(robot);
    const auto t0 = std::chrono::steady_clock::now();
    if (Status v = render::write_swarm_video(trace, tmp, o); !v) return v;
    fps = f.frames / std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return Ok{};
  };
  if (Status v = time(nullptr, f.primitive_fps); !v) {
    f.error = v.error().message;
    return f;
  }
  f.mesh_note = mesh.note;
  if (mesh.robot)
    if (Status v = time(mesh.robot, f.mesh_fps); !v) f.mesh_note = v.error().message;
  std::error_code ec;
  std::filesystem::remove(tmp, ec);
  return f;
}

struct UrFigures {
  std::string error, mesh_note;
  int checks = 0;
  double primitive_us = 0, mesh_us = 0, primitive_narrow = 0, mesh_narrow = 0;
};

// mean time of one check of the four arms against each other and the cubes over random
// configurations (the same configurations for both descriptions)
UrFigures bench_ur5_collision(const Env* arm, int checks, const MeshArm& mesh) {
  UrFigures f;
  f.checks = checks;
  const ArmFixtures* fixtures = arm ? env_fixtures(*arm) : nullptr;
  if (!fixtures) {
    f.error = "no env of robot arms";
    return f;
  }
  const size_t dof = static_cast<size_t>(fixtures->dof);
  std::vector<double> q(static_cast<size_t>(checks) * 4 * dof);
  Stream rng(5, 0, 0, 0, StreamPurpose::kScene);
  for (double& v : q) v = rng.uniform(-3.14159265f, 3.14159265f);
  auto time = [&](std::shared_ptr<const Robot> robot, double& us, double& narrow) {
    ArmCollision c(std::move(robot), fixtures->bases, fixtures->boxes);
    const int arms[4] = {0, 1, 2, 3};
    uint8_t hit[4];
    int64_t pairs = 0;
    const auto t0 = std::chrono::steady_clock::now();
    for (int k = 0; k < checks; ++k) {
      c.check(arms, 4, q.data() + static_cast<size_t>(k) * 4 * dof, hit);
      pairs += c.narrow_tests();
    }
    us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count() /
         checks;
    narrow = static_cast<double>(pairs) / checks;
  };
  // the built-in description, as the env loads it
  const std::shared_ptr<const Robot> builtin = env_robot(*arm);
  if (!builtin) {
    f.error = "the " + arm->spec().name + " env's built-in description does not load";
    return f;
  }
  time(builtin, f.primitive_us, f.primitive_narrow);
  f.mesh_note = mesh.note;
  if (mesh.robot) time(mesh.robot, f.mesh_us, f.mesh_narrow);
  return f;
}

namespace {

// the env whose frames are robot arms (the UR5), or null
const Env* arms_env() {
  for (const std::string& name : env_names())
    if (const Env* e = find_env(name); e->spec().view == EnvView::kArms) return e;
  return nullptr;
}

}  // namespace

namespace {

// what every section of camx bench uses: the request, the Car env and model, the thread count,
// the seconds per kernel measurement, the text and JSON written
struct Bench {
  const BenchRequest& a;
  const Env* env = nullptr;
  CamModel m;
  std::string model_path, model_name;
  MeshArm mesh_arm;  // the reference's UR5 meshes (sections 5b and 6), loaded once
  int cores = 1;
  double secs = 1.0;
  const std::function<void(const std::string&)>& text;
  nlohmann::json& j;
  void say(const std::string& s) const {
    if (text) text(s);
  }
};

std::string num(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return std::string(buf);
}

// 1. the scoring kernel against plain Eigen and PyTorch
void bench_section_kernel(Bench& b) {
  const BenchRequest& a = b.a;
  const CamModel& m = b.m;
  nlohmann::json& j = b.j;
  auto say = [&](const std::string& s) { b.say(s); };
  const int cores = b.cores;
  const double secs = b.secs;
  const std::string& model_path = b.model_path;
  // 1. scoring kernel
  const int rows = 64, cands = 2048;
  say("\n1. scoring kernel, " + std::to_string(rows) + " subgraph rows x " + std::to_string(cands) +
      " candidates (pairs/s)\n");
  for (int t : {1, cores}) {
    const KernelFigures k = bench_kernel(m, rows, cands, t, secs);
    nlohmann::json torch = a.quick ? nlohmann::json{{"error", "not run with --quick"}}
                                   : bench_torch(model_path, rows, cands, t);
    nlohmann::json kj = {{"threads", t},
                         {"kernel_pairs_per_s", k.ours},
                         {"naive_eigen_pairs_per_s", k.naive_eigen},
                         {"best_eigen_pairs_per_s", k.best_eigen},
                         {"kernel_vs_naive_eigen", k.ours / k.naive_eigen},
                         {"kernel_vs_best_eigen", k.ours / k.best_eigen}};
    say("   threads " + std::to_string(t) + ": kernel " + num("%.3g", k.ours) +
        ", naive concat-GEMM " + num("%.3g", k.naive_eigen) + " (x" +
        num("%.1f", k.ours / k.naive_eigen) + "), best plain Eigen " + num("%.3g", k.best_eigen) +
        " (x" + num("%.1f", k.ours / k.best_eigen) + ")");
    if (torch.contains("error")) {
      kj["torch"] = torch["error"];
      say(", torch skipped: " + torch["error"].get<std::string>() + "\n");
    } else {
      const double tn = torch["naive_pairs_per_s"], tf = torch["factored_pairs_per_s"];
      const double best = std::max(tn, tf);
      kj["torch_naive_pairs_per_s"] = tn;
      kj["torch_factored_pairs_per_s"] = tf;
      kj["kernel_vs_torch"] = k.ours / best;
      kj["torch_version"] = torch["torch_version"];
      say(", torch eager naive " + num("%.3g", tn) + " / factored " + num("%.3g", tf) + " (x" +
          num("%.1f", k.ours / best) + " the better one)\n");
    }
    j["kernel"].push_back(kj);
    if (t == cores && kj.contains("kernel_vs_torch")) j["kernel_vs_torch"] = kj["kernel_vs_torch"];
    if (cores == 1) break;
  }
}

// 2. the encoder against the GEMM peak
void bench_section_encoder(Bench& b) {
  const Env* env = b.env;
  const CamModel& m = b.m;
  nlohmann::json& j = b.j;
  auto say = [&](const std::string& s) { b.say(s); };
  const double secs = b.secs;
  // 2. encoder against the GEMM peak
  const EncoderFigures e = bench_encoder(*env, m, secs);
  j["encoder_gflops"] = e.gflops;
  j["gemm_peak_gflops"] = e.peak_gflops;
  j["encoder_peak_fraction"] = e.gflops / e.peak_gflops;
  j["encoder_rows_per_block"] = e.rows_per_block;
  say("\n2. encoder (one thread, mixed-512 blocks of " + std::to_string(kAgentBlock) + " agents, " +
      num("%.0f", e.rows_per_block) + " subgraph-edge rows per block): " + num("%.1f", e.gflops) +
      " GFLOP/s = " + num("%.0f", 100 * e.gflops / e.peak_gflops) + "% of the GEMM peak " +
      num("%.1f", e.peak_gflops) + " GFLOP/s\n");
}

// 3. end to end in the mixed setting, and its scaling
void bench_section_e2e(Bench& b) {
  const BenchRequest& a = b.a;
  const Env* env = b.env;
  const CamModel& m = b.m;
  nlohmann::json& j = b.j;
  auto say = [&](const std::string& s) { b.say(s); };
  // 3. end to end
  say("\n3. end to end, Car mixed setting, decomposition on (ms per agent-step)\n");
  std::vector<int> counts =
      a.quick ? std::vector<int>{8, 64, 256} : std::vector<int>{8, 64, 512, 2048};
  const std::vector<int> cand_counts =
      a.quick ? std::vector<int>{2000} : std::vector<int>{2000, 10000};
  std::vector<double> xs, ys;
  for (int c : cand_counts) {
    for (int n : counts) {
      const int steps = a.quick ? 3 : (n >= 2048 ? 20 : 40);
      const E2E r = bench_e2e(*env, m, n, c, steps, a.threads);
      j["ms_per_agent_step"]["mixed"][std::to_string(c)][std::to_string(n)] = r.ms_per_agent_step;
      say("   " + std::to_string(n) + " agents, " + std::to_string(c) +
          " candidates: " + num("%.4f", r.ms_per_agent_step) + "\n");
      if (c == 2000 && n >= 64) {
        xs.push_back(n);
        ys.push_back(r.ms_per_agent_step * n);
      }
    }
  }
  if (xs.size() >= 2) {
    const double slope = loglog_slope(xs, ys);
    j["mixed_scaling_exponent"] = slope;
    say("   mixed setting: time per step ~ agents^" + num("%.3f", slope) + " from 64 to " +
        std::to_string(counts.back()) +
        " agents (the 32x32 map gets denser as agents are added)\n");
  }
}

// the dense cases: when no candidate is admissible on every subgraph, many more are scored
void bench_section_dense(Bench& b) {
  const BenchRequest& a = b.a;
  const Env* env = b.env;
  const CamModel& m = b.m;
  nlohmann::json& j = b.j;
  auto say = [&](const std::string& s) { b.say(s); };
  // the dense cases: when no candidate is admissible on every subgraph, many more are scored
  // (0 when the mixed section did not run: `--only dense`)
  const nlohmann::json::json_pointer at(std::string("/ms_per_agent_step/mixed/2000/") +
                                        (a.quick ? "256" : "512"));
  const double mixed512 = j.contains(at) ? j.at(at).get<double>() : 0.0;
  struct Case {
    const char* setting;
    int agents;
    double density;
    int cases, steps;
  };
  const Case cases[] = {{"chase", 64, 15.0, 2, a.quick ? 3 : 128},
                        {"dynamic", 256, 10.0, 2, a.quick ? 3 : 40}};
  for (const Case& c : cases) {
    const Dense d =
        bench_dense(*env, m, c.setting, c.agents, c.density, c.cases, c.steps, a.threads, b.secs);
    const std::string n = std::to_string(c.agents);
    j["ms_per_agent_step"][c.setting][n] = d.ms_per_agent_step;
    j["dense"][c.setting] = {{"agents", c.agents},
                             {"density", c.density},
                             {"obstacles", d.obstacles},
                             {"ms_per_agent_step", d.ms_per_agent_step},
                             {"nodecomp_ms_per_agent_step", d.nodecomp_ms_per_agent_step},
                             {"encoder_peak_fraction", d.encoder_peak_fraction},
                             {"vs_mixed_512", mixed512 > 0 ? d.ms_per_agent_step / mixed512 : 0}};
    say("   " + std::string(c.setting) + ", " + n + " agents at density " + num("%.0f", c.density) +
        " (" + num("%.0f", d.obstacles) + " obstacles), " + std::to_string(c.steps) +
        " steps: " + num("%.4f", d.ms_per_agent_step) + " (" +
        (mixed512 > 0 ? "x" + num("%.2f", d.ms_per_agent_step / mixed512) +
                            " the mixed 512-agent figure; "
                      : std::string()) +
        "the whole graph as one subgraph " +
        num("%.4f", d.nodecomp_ms_per_agent_step) + "; its encoder at " +
        num("%.0f", 100 * d.encoder_peak_fraction) + "% of the GEMM peak)\n");
  }
}

// time per step at fixed agent and obstacle density: the linear-scaling figure
void bench_section_fixed_density(Bench& b) {
  const BenchRequest& a = b.a;
  const Env* env = b.env;
  const CamModel& m = b.m;
  nlohmann::json& j = b.j;
  auto say = [&](const std::string& s) { b.say(s); };
  // time per step at fixed agent and obstacle density: the linear-scaling figure
  std::vector<int> series =
      a.quick ? std::vector<int>{64, 128} : std::vector<int>{64, 128, 256, 512, 1024, 2048};
  std::vector<double> fx, fy;
  std::string line;
  for (int n : series) {
    const E2E r = bench_e2e(*env, m, n, 2000, a.quick ? 3 : 40, a.threads, true);
    j["fixed_density_ms_per_agent_step"][std::to_string(n)] = r.ms_per_agent_step;
    line += ' ';
    line += std::to_string(n);
    line += ':';
    line += num("%.4f", r.ms_per_agent_step);
    fx.push_back(n);
    fy.push_back(r.ms_per_agent_step * n);
  }
  const double slope = loglog_slope(fx, fy);
  j["scaling_exponent"] = slope;
  say("   fixed density (map side sqrt(2 N), 2000 candidates), ms per agent-step:" + line +
      "\n   time per step ~ agents^" + num("%.3f", slope) + " from " +
      std::to_string(series.front()) + " to " + std::to_string(series.back()) + " agents\n");
}

// 4. the environment alone
void bench_section_env(Bench& b) {
  const BenchRequest& a = b.a;
  const Env* env = b.env;
  nlohmann::json& j = b.j;
  auto say = [&](const std::string& s) { b.say(s); };
  // 4. environment alone
  const double env_rate = bench_env(*env, a.quick ? 20 : 200);
  j["env_agent_steps_per_s"] = env_rate;
  say("\n4. environment alone (512 agents: dynamics, neighbour search, checks): " +
      num("%.3g", env_rate) + " agent-steps/s\n");
}

// 4b. drawing a scene: a dynamic scene of N cars (starts, goals, obstacles at density 10 on a
// floor(sqrt(16 N)) map), the mean over a few case seeds, and the exponent of its growth
void bench_section_scenes(Bench& b) {
  std::vector<double> agents, seconds;
  std::string line = "\n4b. drawing a dynamic scene (density 10):";
  // (--quick: the smaller two, a smoke test that runs in sanitizer builds too)
  const std::vector<int> counts = b.a.quick ? std::vector<int>{512, 4096}
                                            : std::vector<int>{512, 4096, 65536};
  for (const int n : counts) {
    auto p = b.env->setting_params("dynamic", n, -1);
    if (!p) continue;
    const int seeds = n > 10000 ? 1 : 4;
    const auto t0 = std::chrono::steady_clock::now();
    for (int s = 0; s < seeds; ++s) (void)b.env->make_scene(*p, static_cast<uint64_t>(s));
    const double sec =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / seeds;
    agents.push_back(n);
    seconds.push_back(sec);
    b.j["scene_seconds"][std::to_string(n)] = sec;
    line += " " + std::to_string(n) + " agents " + num("%.3g", sec) + " s;";
  }
  const double slope = loglog_slope(agents, seconds);
  b.j["scene_exponent"] = slope;
  b.say(line + " exponent " + num("%.3f", slope) + " (linear: 1)\n");
}

// 4c. training: episodes per second of each trainer on its shipped Car config (the rollouts and
// rounds of updates of the first episodes, then one validation), the breakdown by phase, and the
// full recipe's wall time projected from them (its episodes at that rate plus its validations)
void bench_section_training(Bench& b) {
  std::string line = "\n4c. training, shipped Car configs (" + std::to_string(b.cores) +
                     " threads; episodes/s without validation, the share of each phase, one "
                     "validation in s, the full recipe projected):";
  // the products' share of the peak of all the threads (each thread's peak as one's)
  const double peak = gemm_peak_gflops(b.secs) * b.cores;
  line += " GEMM peak " + num("%.0f", peak) + " GFLOP/s;";
  b.j["training_gemm_peak_gflops"] = peak;
  // (--quick: one round of the CAM trainer alone)
  std::vector<std::pair<const char*, int>> runs = {{"train_car", 1}};
  if (!b.a.quick) runs = {{"train_car", 40}, {"train_car_ddpg", 40}, {"train_car_macbf", 4}};
  for (const auto& [config, episodes] : runs) {
    TrainRequest r;
    r.config = shipped_file(std::string("scenarios/train/") + config + ".yaml");
    r.threads = b.a.threads;
    auto plan = plan_train(r);
    nlohmann::json& out = b.j["training"][config];
    if (!plan) {
      b.j["training_episodes_per_s"][config] = nullptr;
      line += std::string("\n  ") + config + " (" + plan.error().message + ")";
      continue;
    }
    TrainConfig cfg = plan->config;
    const int recipe_episodes = cfg.episodes, recipe_validate_every = cfg.validate_every;
    cfg.episodes = episodes;
    // the last round ends with the one validation (--quick: none)
    if (!b.a.quick) cfg.validate_every = episodes;
    std::unique_ptr<Trainer> trainer = make_trainer(plan->env.get(), plan->world->single, cfg);
    while (!trainer->done()) (void)trainer->next_round();
    const PhaseClock& clock = trainer->clock();
    const double validation = clock.seconds("validation");
    const double train_sec = clock.total() - validation;
    const double rate = trainer->episode() / std::max(train_sec, 1e-9);
    const double projected = recipe_episodes / rate +
                             static_cast<double>(recipe_episodes / recipe_validate_every) * validation;
    b.j["training_episodes_per_s"][config] = rate;
    out["episodes_per_s"] = rate;
    out["recipe_episodes"] = recipe_episodes;
    out["validation_seconds"] = nullptr;
    out["projected_recipe_minutes"] = nullptr;
    if (!b.a.quick) {
      out["validation_seconds"] = validation;
      out["projected_recipe_minutes"] = projected / 60;
    }
    line += std::string("\n  ") + config + ": " + num("%.3g", rate) + " episodes/s;";
    const double gemm_sec = clock.seconds("forward") + clock.seconds("backward") +
                            clock.seconds("forward + backward");
    const double share = clock.flops() / std::max(gemm_sec, 1e-9) * 1e-9 / peak;
    out["gemm_peak_share"] = share;
    line += " forward and backward at " + num("%.0f", 100 * share) + "% of the peak;";
    for (const auto& [phase, sec] : clock.phases()) {
      if (phase == "validation") continue;
      out["phase_share"][phase] = sec / std::max(train_sec, 1e-9);
      line += " " + phase + " " + num("%.0f", 100 * sec / std::max(train_sec, 1e-9)) + "%";
    }
    if (!b.a.quick)
      line += "; validation " + num("%.3g", validation) + " s; " +
              std::to_string(recipe_episodes) + " episodes projected " +
              num("%.1f", projected / 60) + " min";
  }
  b.say(line + "\n");
}

// 5. rendering: frames, video and a landscape
void bench_section_render(Bench& b) {
  const BenchRequest& a = b.a;
  const Env* env = b.env;
  const CamModel& m = b.m;
  nlohmann::json& j = b.j;
  auto say = [&](const std::string& s) { b.say(s); };
  // 5. rendering
  {
    const RenderFigures r = bench_render(*env, m, a.quick ? 64 : 512, a.quick ? 8 : 100, a.threads);
    if (!r.error.empty()) {
      j["render"] = {{"error", r.error}};
      say("\n5. rendering skipped: " + r.error + "\n");
    } else {
      j["render"] = {{"agents", r.agents},
                     {"frames", r.frames},
                     {"render_frames_per_s", r.render_fps},
                     {"video_frames_per_s", r.video_fps},
                     {"video_vs_target_30", r.video_fps / 30.0},
                     {"landscape_ms", r.landscape_ms},
                     {"landscape_draw_ms", r.landscape_draw_ms},
                     {"landscape_subgraphs", r.landscape_subgraphs}};
      say("\n5. rendering (OSMesa llvmpipe, 1280x720): " + std::to_string(r.agents) +
          "-agent frames " + num("%.1f", r.render_fps) + " frames/s drawn, " +
          num("%.1f", r.video_fps) + " frames/s drawn and H.264-encoded (x" +
          num("%.2f", r.video_fps / 30.0) +
          " the 30 frames/s target)\n   101 x 101 landscape (turn x heading, " +
          std::to_string(r.landscape_edges) + " edges, " + std::to_string(r.landscape_subgraphs) +
          " subgraphs, 1200x900): " + num("%.0f", r.landscape_ms) + " ms (" +
          num("%.0f", r.landscape_draw_ms) + " ms of it drawing; x" +
          num("%.1f", 1000.0 / r.landscape_ms) + " under the 1 s target)\n");
    }
  }
}

// 5b. UR5 frames, with the reference meshes when they are there
void bench_section_ur5_frames(Bench& b) {
  nlohmann::json& j = b.j;
  auto say = [&](const std::string& s) { b.say(s); };
  const MeshArm& mesh_arm = b.mesh_arm;
  // 5b. UR5 frames (and 6. below), with the reference meshes when they are there
  {
    const UrRenderFigures u = bench_ur5_render(arms_env(), mesh_arm);
    if (!u.error.empty()) {
      j["ur5_render"] = {{"error", u.error}};
      say("   UR5 frames skipped: " + u.error + "\n");
    } else {
      j["ur5_render"] = {{"frames", u.frames},
                         {"primitive_frames_per_s", u.primitive_fps},
                         {"mesh_frames_per_s", u.mesh_fps},
                         {"mesh_vs_target_10", u.mesh_fps / 10.0}};
      say("   UR5 frames (4 arms, cubes, paths, 1280x720, drawn and H.264-encoded): built-in "
          "boxes " +
          num("%.1f", u.primitive_fps) + " frames/s, reference meshes " +
          (u.mesh_fps > 0 ? num("%.1f", u.mesh_fps) + " frames/s (x" +
                                num("%.2f", u.mesh_fps / 10.0) + " the 10 frames/s target)"
                          : "skipped (" + u.mesh_note + ")") +
          "\n");
    }
  }
}

// 6. UR5 collision checks
void bench_section_ur5_collision(Bench& b) {
  const BenchRequest& a = b.a;
  nlohmann::json& j = b.j;
  auto say = [&](const std::string& s) { b.say(s); };
  const MeshArm& mesh_arm = b.mesh_arm;
  // 6. UR5 collision checks
  {
    const UrFigures u = bench_ur5_collision(arms_env(), a.quick ? 500 : 20000, mesh_arm);
    if (!u.error.empty()) {
      j["ur5_collision"] = {{"error", u.error}};
      say("\n6. UR5 collision skipped: " + u.error + "\n");
    } else {
      j["ur5_collision"] = {{"checks", u.checks},
                            {"primitive_us", u.primitive_us},
                            {"primitive_vs_target_50us", 50.0 / u.primitive_us},
                            {"primitive_narrow_tests", u.primitive_narrow},
                            {"mesh_us", u.mesh_us},
                            {"mesh_narrow_tests", u.mesh_narrow}};
      say("\n6. UR5 collision check, 4 arms + 4 cubes, random joint angles in [-pi, pi]^5: "
          "built-in primitives " +
          num("%.1f", u.primitive_us) + " us per check (x" + num("%.1f", 50.0 / u.primitive_us) +
          " under the 50 us target; " + num("%.1f", u.primitive_narrow) +
          " narrow-phase pairs per check)" +
          (u.mesh_us > 0 ? ", reference meshes " + num("%.1f", u.mesh_us) + " us (" +
                               num("%.1f", u.mesh_narrow) + " pairs)"
                         : std::string(", meshes skipped (") + u.mesh_note + ")") +
          "\n");
    }
  }
}

// the Car model of sections 1 to 5 (the Car, the default world, is their env): the given
// file, the shipped one, the reference's, else a random one written to a temporary file
RunStatus bench_model(Bench& b) {
  const BenchRequest& a = b.a;
  b.env = find_env(kDefaultWorld);
  const Env* env = b.env;
  std::string& model_path = b.model_path;
  if (a.model) {
    model_path = *a.model;
  } else {
    for (const std::string& p : {shipped_model_file("car.safetensors"),
                                 a.reference_dir + "/models/car_v125.safetensors"}) {
      if (path_exists(p)) {
        model_path = fs::weakly_canonical(p).string();
        break;
      }
    }
  }
  CamModel& m = b.m;
  b.model_name = model_path;
  if (model_path.empty()) {
    m = make_random_cam_model(128, 3, env->spec().edge_dim, env->spec().action_dim, 1,
                              env->spec().name, 0.02f);
    b.model_name = "random (no Car model file found)";
    model_path = (fs::temp_directory_path() / "camx-bench-random.safetensors").string();
    if (auto st = write_safetensors(model_path, cam_model_to_tensors(m)); !st)
      return failed(st.error().message);
  } else {
    auto loaded = load_cam_model(model_path);
    if (!loaded) return bad_input(loaded.error().message);
    m = std::move(*loaded);
    // every case at the navigation threshold, the one bench figures have always used (the
    // chase's own, when the model has one, changes its episodes and not its cost per step)
    m.threshold = m.threshold_in(env->spec().default_setting);
  }
  if (auto st = model_fits_env(m, env->spec()); !st)
    return bad_input(model_path + ": a Car model is needed; this one " + st.error().message);
  b.cores = a.threads > 0 ? a.threads : static_cast<int>(std::thread::hardware_concurrency());
  b.secs = a.quick ? 0.02 : 1.0;
  return {};
}

// the sections in their order of printing
struct BenchSection {
  std::string name;
  void (*run)(Bench&);
};
const std::vector<BenchSection>& bench_sections() {
  static const std::vector<BenchSection> sections = {
      {"kernel", bench_section_kernel},
      {"encoder", bench_section_encoder},
      {"e2e", bench_section_e2e},
      {"dense", bench_section_dense},
      {"fixed-density", bench_section_fixed_density},
      {"env", bench_section_env},
      {"scenes", bench_section_scenes},
      {"training", bench_section_training},
      {"render", bench_section_render},
      // named after the arms env (the UR5), not spelled here
      {arms_env() ? arms_env()->spec().name : std::string("arms"), [](Bench& b) {
         b.mesh_arm = reference_arm(arms_env(), b.a.reference_dir);
         bench_section_ur5_frames(b);
         bench_section_ur5_collision(b);
       }}};
  return sections;
}

}  // namespace

RunStatus run_bench(const BenchRequest& a, const std::function<void(const std::string&)>& text,
                    nlohmann::json& j) {
  for (const std::string& name : a.only)
    if (std::none_of(bench_sections().begin(), bench_sections().end(),
                     [&](const BenchSection& s) { return s.name == name; }))
      return bad_input("--only: no section '" + name + "' (the sections: " +
                       bench_section_names() + ")");
  Bench b{a, nullptr, {}, {}, {}, {}, 1, 1.0, text, j};
  if (RunStatus st = bench_model(b); !st.ok()) return st;
  j = nlohmann::json::object();
  j["model"] = b.model_name;
  j["threads"] = b.cores;
  b.say("camx bench: model " + b.model_name + ", " + std::to_string(b.cores) + " threads\n");
  for (const BenchSection& s : bench_sections())
    if (a.only.empty() || std::find(a.only.begin(), a.only.end(), s.name) != a.only.end())
      s.run(b);
  return {};
}

std::string bench_section_names() {
  std::string names;
  for (const BenchSection& s : bench_sections()) names += (names.empty() ? "" : ", ") + s.name;
  return names;
}

}  // namespace camx::run
