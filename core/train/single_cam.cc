#include "core/train/single_cam.h"

#include <algorithm>
#include <cstring>

#include "core/engine/engine.h"
#include "core/policy/method.h"
#include "core/train/replay.h"

namespace camx {

namespace {

uint64_t episode_key(uint64_t seed, uint64_t episode) {
  return Stream(seed, episode, 0, 0, StreamPurpose::kScene).next();
}

// phi of the step-t candidates at state x
void score_state(const SingleWorld& w, const MlpCam& m, const float* x, uint64_t key, int t, int nc,
                 std::vector<float>& cand, std::vector<float>& phi, MlpScratch& s) {
  float f[16];
  w.features(x, f);
  cand.resize(static_cast<size_t>(nc) * w.action_dim);
  phi.resize(nc);
  sample_candidates(key, 0, t, nc, w.action_dim, cand.data());
  mlp_cam_phi(m.p, f, cand.data(), nc, phi.data(), s);
}

}  // namespace

SingleEpisode run_single_episode(const SingleWorld& w, const MlpCam& m, const float* start,
                                 const float* goal, const SingleRunOptions& opt,
                                 uint64_t episode_id) {
  const int S = w.state_dim, A = w.action_dim, nc = opt.candidates;
  const uint64_t key = episode_key(opt.seed, episode_id);
  SingleEpisode e;
  e.state_dim = S;
  e.action_dim = A;
  e.goal[0] = goal[0];
  e.goal[1] = goal[1];
  std::vector<float> x(start, start + S), next(S), cand, cost(nc), phi, cand2, phi2;
  std::vector<int> admissible;
  MlpScratch scratch;
  e.states.insert(e.states.end(), x.begin(), x.end());
  e.danger.push_back(w.danger(x.data()));
  for (int t = 0; t < opt.max_steps && !w.at_goal(x.data(), goal); ++t) {
    score_state(w, m, x.data(), key, t, nc, cand, phi, scratch);
    for (int j = 0; j < nc; ++j) cost[j] = w.preference(x.data(), cand.data() + j * A, goal);
    Stream rng(key, 0, 0, t, StreamPurpose::kExplore);
    const int pick =
        choose_candidate(phi.data(), cost.data(), nc, opt.threshold, opt.explore, rng, admissible);
    const int n_adm = static_cast<int>(admissible.size());
    e.feasible.push_back(n_adm > 0);
    e.boundary.push_back(n_adm > 0 && n_adm < nc);
    uint8_t leaves = 0;
    if (opt.invariance && e.boundary.back()) {
      // the most admissible action's successor, scored with the next step's candidates
      const int best = static_cast<int>(std::max_element(phi.begin(), phi.end()) - phi.begin());
      w.step(x.data(), cand.data() + best * A, next.data());
      score_state(w, m, next.data(), key, t + 1, nc, cand2, phi2, scratch);
      leaves = std::none_of(phi2.begin(), phi2.end(), [&](float p) { return p > opt.threshold; });
    }
    e.leaves.push_back(leaves);
    e.actions.insert(e.actions.end(), cand.begin() + pick * A, cand.begin() + (pick + 1) * A);
    w.step(x.data(), cand.data() + pick * A, next.data());
    x = next;
    e.states.insert(e.states.end(), x.begin(), x.end());
    e.danger.push_back(w.danger(x.data()));
    ++e.steps;
  }
  e.reached = w.at_goal(x.data(), goal);
  return e;
}

void InvarianceStats::add(const SingleEpisode& e) {
  ++trajectories;
  reached += e.reached;
  int64_t coll = 0;
  for (uint8_t d : e.danger) coll += d;
  collisions += coll;
  collision_free += coll == 0;
  states += e.steps;
  for (int t = 0; t < e.steps; ++t) {
    boundary += e.boundary[t];
    leaving += e.leaves[t];
    infeasible += !e.feasible[t];
    if (t + 1 < e.steps) inadmissible += e.feasible[t] && !e.feasible[t + 1];
  }
}

std::vector<SingleEpisode> run_single_cases(const SingleWorld& w, const MlpCam& m,
                                            const SingleRunOptions& opt, int cases, int threads) {
  std::vector<SingleEpisode> out(cases);
  parallel_indices(cases, threads, [&](int k) {
    Stream rng(opt.seed, static_cast<uint64_t>(k), 0, 0, StreamPurpose::kScene);
    float start[8];
    w.evaluation_start(rng, start);
    out[k] = run_single_episode(w, m, start, w.goal, opt, static_cast<uint64_t>(k));
  });
  return out;
}

SingleMaps single_maps(const SingleWorld& w, const MlpCam& m, const float* state, int grid,
                       int candidates, uint64_t seed, int threads) {
  SingleMaps maps;
  maps.nx = maps.ny = grid;
  const float cell = (w.hi - w.lo) / grid;
  maps.x0 = maps.y0 = w.lo + cell / 2;
  maps.x1 = maps.y1 = w.hi - cell / 2;
  const size_t cells = static_cast<size_t>(grid) * grid;
  maps.max_phi.resize(cells);
  maps.min_phi.resize(cells);
  maps.admissible.resize(cells);
  std::vector<float> cand(static_cast<size_t>(candidates) * w.action_dim);
  sample_candidates(seed, 0, 0, candidates, w.action_dim, cand.data());
  parallel_indices(grid, threads, [&](int r) {
    MlpScratch s;
    std::vector<float> phi(candidates), x(state, state + w.state_dim);
    float f[16];
    for (int c = 0; c < grid; ++c) {
      x[0] = maps.x0 + c * cell;
      x[1] = maps.y0 + r * cell;
      w.features(x.data(), f);
      mlp_cam_phi(m.p, f, cand.data(), candidates, phi.data(), s);
      const size_t i = static_cast<size_t>(r) * grid + c;
      maps.max_phi[i] = *std::max_element(phi.begin(), phi.end());
      maps.min_phi[i] = *std::min_element(phi.begin(), phi.end());
      const auto n =
          std::count_if(phi.begin(), phi.end(), [&](float p) { return p > m.threshold; });
      maps.admissible[i] = static_cast<float>(n) / candidates;
    }
  });
  return maps;
}

SingleTrainer::SingleTrainer(const SingleWorld& world, const TrainConfig& cfg)
    : world_(world),
      cfg_(cfg),
      model_(make_random_mlp_cam(world.feature_dim, world.action_dim, cfg.hidden, cfg.seed,
                                 world.name, 0.0f)),
      adam_(model_.p, cfg.lr, cfg.weight_decay),
      plateau_(cfg.plateau_factor, cfg.plateau_patience, cfg.min_lr),
      free_(cfg.buffer),
      danger_(cfg.buffer),
      pair_now_(cfg.buffer),
      pair_next_(cfg.buffer),
      best_params_(model_.p) {}

MlpCam SingleTrainer::best_model() const {
  MlpCam m = model_;
  if (best_) m.p = best_params_;
  m.threshold = cfg_.threshold;
  return m;
}

SingleValidation SingleTrainer::validate() const {
  MlpCam m = model_;
  m.threshold = cfg_.threshold;
  SingleRunOptions opt;
  opt.candidates = cfg_.candidates;
  opt.max_steps = cfg_.validation_max_steps;
  opt.threshold = cfg_.threshold;
  opt.invariance = true;
  opt.seed = Stream(cfg_.seed, 0, 0, 0, StreamPurpose::kValidation).next();
  InvarianceStats st;
  for (const SingleEpisode& e :
       run_single_cases(world_, m, opt, cfg_.validation_scenes, cfg_.threads))
    st.add(e);
  SingleValidation v;
  v.episode = episode_;
  v.unsafe_rate =
      static_cast<double>(st.collisions) / static_cast<double>(st.states + st.trajectories);
  v.success_rate = static_cast<double>(st.reached) / static_cast<double>(st.trajectories);
  v.leaving_share = st.leaving_share();
  return v;
}

void SingleTrainer::push_episode(const SingleEpisode& e) {
  const int F = world_.feature_dim, A = world_.action_dim;
  std::vector<uint8_t> label(e.danger.begin() + 1, e.danger.end());  // transition t: state t+1
  relabel(label, e.feasible);
  std::vector<float> row(F + A), next_row(F + A);
  auto fill = [&](int t, std::vector<float>& r) {
    world_.features(e.state(t), r.data());
    std::copy_n(e.action(t), A, r.data() + F);
  };
  for (int t = 0; t < e.steps; ++t) {
    fill(t, row);
    (label[t] ? danger_ : free_).push(row);
    if (t + 1 < e.steps && !label[t] && !label[t + 1]) {
      fill(t + 1, next_row);
      pair_now_.push(row);
      pair_next_.push(next_row);
    }
  }
}

MatT<float> SingleTrainer::draw(const Rows& rows, const std::vector<size_t>& idx) const {
  const int width = world_.feature_dim + world_.action_dim;
  MatT<float> x(static_cast<Eigen::Index>(idx.size()), width);
  for (size_t i = 0; i < idx.size(); ++i)
    std::memcpy(x.row(static_cast<Eigen::Index>(i)).data(), rows[idx[i]].data(),
                sizeof(float) * width);
  return x;
}

SingleTrainer::Round SingleTrainer::round() {
  const int M = std::min(cfg_.update_every, cfg_.episodes - episode_);
  std::vector<SingleEpisode> eps(M);
  SingleRunOptions opt;
  opt.candidates = cfg_.candidates;
  opt.max_steps = cfg_.max_steps;
  opt.explore = cfg_.explore;
  opt.seed = cfg_.seed;
  parallel_indices(M, cfg_.threads, [&](int k) {
    const uint64_t id = static_cast<uint64_t>(episode_ + k);
    Stream rng(cfg_.seed, id, 1, 0, StreamPurpose::kScene);
    float start[8], goal[2];
    world_.training_state(rng, start);
    world_.free_point(rng, goal);
    eps[k] = run_single_episode(world_, model_, start, goal, opt, id);
  });
  Round row;
  int64_t danger = 0, states = 0, reached = 0;
  for (const SingleEpisode& e : eps) {
    push_episode(e);
    for (int t = 1; t <= e.steps; ++t) danger += e.danger[t];
    states += e.steps;
    reached += e.reached;
  }
  episode_ += M;
  for (int u = 0; u < cfg_.updates; ++u) {
    Stream rng(cfg_.seed, static_cast<uint64_t>(round_), static_cast<uint64_t>(u), 0,
               StreamPurpose::kTrain);
    const std::vector<size_t> fi = draw_indices(free_.size(), cfg_.batch, rng);
    const std::vector<size_t> di = draw_indices(danger_.size(), cfg_.batch, rng);
    const std::vector<size_t> pi = draw_indices(pair_now_.size(), cfg_.batch, rng);
    MlpTape<float> tape[4] = {
        mlp_record(model_.p, draw(free_, fi)), mlp_record(model_.p, draw(danger_, di)),
        mlp_record(model_.p, draw(pair_now_, pi)), mlp_record(model_.p, draw(pair_next_, pi))};
    const VecT<float>* phi[4] = {&tape[0].phi, &tape[1].phi, &tape[2].phi, &tape[3].phi};
    const int n_of[4] = {static_cast<int>(fi.size()), static_cast<int>(di.size()),
                         static_cast<int>(pi.size()), static_cast<int>(pi.size())};
    VecT<float> dphi[4];
    const LossTerms t = loss_terms(phi, n_of, cfg_.cam.loss, dphi);
    MlpParams<float> grad = model_.p.zeros_like();
    for (int k = 0; k < 4; ++k)
      if (n_of[k] > 0) mlp_backward(model_.p, tape[k], dphi[k], grad);
    clip_grad_norm(grad, cfg_.clip);
    adam_.step(model_.p, grad);
    row.loss.free += t.free / cfg_.updates;
    row.loss.danger += t.danger / cfg_.updates;
    row.loss.pair += t.pair / cfg_.updates;
  }
  ++round_;
  row.episode = episode_;
  row.lr = adam_.lr();
  row.unsafe_rate = states ? static_cast<double>(danger) / states : 0.0;
  row.success_rate = M ? static_cast<double>(reached) / M : 0.0;
  if (episode_ / cfg_.validate_every > (episode_ - M) / cfg_.validate_every || done()) {
    SingleValidation v = validate();
    v.best = !best_ || v.unsafe_rate < best_->unsafe_rate ||
             (v.unsafe_rate == best_->unsafe_rate &&
              (v.success_rate > best_->success_rate ||
               (v.success_rate == best_->success_rate && v.leaving_share < best_->leaving_share)));
    if (v.best) {
      best_ = v;
      best_params_ = model_.p;
    }
    // the watched score: collisions, missed goals and boundary violations together
    adam_.set_lr(
        plateau_.step(v.unsafe_rate + (1.0 - v.success_rate) + v.leaving_share, adam_.lr()));
    row.validation = v;
  }
  return row;
}

}  // namespace camx

namespace camx {

ValidationSummary summary_of(const SingleValidation& v) {
  ValidationSummary s;
  s.episode = v.episode;
  s.unsafe_rate = v.unsafe_rate;
  s.success_rate = v.success_rate;
  s.best = v.best;
  s.leaving_share = v.leaving_share;
  return s;
}

std::string SingleTrainer::log_header() const {
  return "episode,loss_free,loss_danger,loss_pair,loss,lr,unsafe_rate,success_rate,"
         "val_unsafe_rate,val_success_rate,val_leaving_share,val_best\n";
}

RoundReport SingleTrainer::next_round() {
  const Round r = round();
  char line[320];
  const int len = std::snprintf(line, sizeof line, "%d,%.6f,%.6f,%.6f,%.6f,%.3g,%.6f,%.6f,",
                                r.episode, r.loss.free, r.loss.danger, r.loss.pair, r.loss.total(),
                                r.lr, r.unsafe_rate, r.success_rate);
  if (r.validation)
    std::snprintf(line + len, sizeof line - len, "%.6f,%.6f,%.6f,%d\n", r.validation->unsafe_rate,
                  r.validation->success_rate, r.validation->leaving_share,
                  r.validation->best ? 1 : 0);
  else
    std::snprintf(line + len, sizeof line - len, ",,,\n");
  return report_of(r, line);
}

std::optional<ValidationSummary> SingleTrainer::best_summary() const {
  if (!best_) return std::nullopt;
  return summary_of(*best_);
}

TensorFile SingleTrainer::best_model_file() const { return mlp_cam_to_tensors(best_model()); }

TensorFile SingleTrainer::last_model_file() const {
  MlpCam last = model_;
  last.threshold = cfg_.threshold;
  return mlp_cam_to_tensors(last);
}

}  // namespace camx
