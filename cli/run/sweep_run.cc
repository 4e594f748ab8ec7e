#include "cli/run/sweep_run.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <thread>

#include "cli/run/eval_plan.h"
#include "cli/run/output.h"
#include "cli/run/sweep_file.h"
#include "core/engine/engine.h"
#include "core/io/dir_lock.h"
#include "core/io/input_file.h"
#include "core/io/output_file.h"
#include "core/nn/cam_model.h"
#include "envs/registry.h"
#include "render/swarm_view.h"
#include "render/trace_file.h"

namespace camx::run {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

std::string git_revision() {
  std::string rev;
  if (FILE* p = popen("git -C '" CAMX_SOURCE_DIR "' rev-parse HEAD 2>/dev/null", "r")) {
    char buf[128];
    while (std::fgets(buf, sizeof buf, p)) rev += buf;
    pclose(p);
  }
  while (!rev.empty() && (rev.back() == '\n' || rev.back() == '\r')) rev.pop_back();
  return rev.empty() ? "unknown" : rev;
}

json machine() {
  char host[256] = {0};
  gethostname(host, sizeof host - 1);
  std::string cpu;
  std::ifstream info("/proc/cpuinfo");
  for (std::string line; cpu.empty() && std::getline(info, line);) {
    if (line.rfind("model name", 0) == 0 && line.find(':') != std::string::npos)
      cpu = line.substr(line.find(':') + 2);
  }
  return {{"hostname", host}, {"cpus", std::thread::hardware_concurrency()}, {"cpu_model", cpu}};
}

// rows of an episodes.csv: the header checked, a torn last line (a write cut by a kill) cut off
// the file when `repair`, every other line parsed; errors name the file and line
Result<std::vector<SweepRow>> read_rows(const SweepSpec& spec, const fs::path& path, bool repair,
                                        const RunHooks* hooks = nullptr) {
  std::vector<SweepRow> rows;
  if (!path_exists(path)) return rows;
  std::string text = read_all(path);
  if (!text.empty() && text.back() != '\n') {
    const size_t keep = text.rfind('\n') == std::string::npos ? 0 : text.rfind('\n') + 1;
    if (repair) {
      std::error_code ec;
      fs::resize_file(path, keep, ec);
      if (ec) return Error{path.string() + ": cannot cut its torn last line: " + ec.message()};
      if (hooks)
        hooks->warn(
            path.string() +
            ": removed a torn last line (an episode cut by an interruption; it runs again)");
    }
    text.resize(keep);
  }
  std::istringstream in(text);
  std::string line;
  int n = 0;
  std::set<int64_t> seen;
  while (std::getline(in, line)) {
    ++n;
    if (n == 1) {
      if (line != sweep_episode_header()) {
        return Error{path.string() + ":1: not the header of a sweep's episodes.csv (expected '" +
                     sweep_episode_header() + "')"};
      }
      continue;
    }
    auto row = parse_sweep_row(spec, line);
    if (!row) return Error{path.string() + ":" + std::to_string(n) + ": " + row.error().message};
    if (!seen.insert(sweep_job(spec, row->point, row->run, row->case_index)).second) {
      return Error{path.string() + ":" + std::to_string(n) + ": a second row for the same episode"};
    }
    rows.push_back(std::move(*row));
  }
  return rows;
}

// rows in canonical (job) order, as a whole file
std::string episodes_text(const SweepSpec& spec, std::vector<SweepRow> rows) {
  std::sort(rows.begin(), rows.end(), [&](const SweepRow& a, const SweepRow& b) {
    return sweep_job(spec, a.point, a.run, a.case_index) <
           sweep_job(spec, b.point, b.run, b.case_index);
  });
  std::string text = sweep_episode_header() + "\n";
  for (const SweepRow& r : rows) text += r.line + "\n";
  return text;
}

json point_json(const SweepSpec& spec, int p, double wall) {
  const SweepPoint& pt = spec.points[p];
  return {{"point", p},      {"agents", pt.agents},   {"min_obstacles", pt.obstacles},
          {"size", pt.size}, {"density", pt.density}, {"wall_s", wall}};
}

// every scene of the sweep can be generated (before any episode runs)
Status check_scenes(const SweepSpec& spec, const Env& env) {
  // the memory first: each worker holds one scene (and its trace, when traced) at a time
  const int workers = spec.base.threads > 0
                          ? spec.base.threads
                          : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  for (size_t p = 0; p < spec.points.size(); ++p)
    for (size_t r = 0; r < spec.runs.size(); ++r) {
      const EvalConfig cfg = spec.config(static_cast<int>(p), static_cast<int>(r));
      if (Status st = check_run_memory(env, cfg, workers, workers); !st)
        return Error{spec.path + ": grid point " + std::to_string(p) + " (agents " +
                     std::to_string(spec.points[p].agents) + ", map " +
                     std::to_string(cfg.scene.size) + "): " + st.error().message};
    }
  std::vector<std::string> errors(spec.points.size());
  parallel_indices(static_cast<int>(spec.points.size()), spec.base.threads, [&](int p) {
    for (int k = 0; k < spec.base.cases && errors[p].empty(); ++k) {
      auto scene = env.make_scene(spec.points[p].scene, spec.base.seed + k);
      if (!scene) {
        errors[p] = spec.path + ": grid point " + std::to_string(p) + " (agents " +
                    std::to_string(spec.points[p].agents) + ", obstacles " +
                    std::to_string(spec.points[p].obstacles) + "), case seed " +
                    std::to_string(spec.base.seed + k) + ": " + scene.error().message;
      }
    }
  });
  for (const auto& e : errors) {
    if (!e.empty()) return Error{e};
  }
  return Ok{};
}

// DIR/traces/<file> of an episode
std::string trace_name(const SweepSpec& spec, int point, int run, int case_index) {
  const SweepRun& r = spec.runs[run];
  std::ostringstream name;
  name << 'p' << point << '-' << r.method->name() << (r.model.empty() ? "" : "-") << r.model
       << "-case" << case_index << ".json";
  return name.str();
}

// every state of an episode as JSON (the renderer's trace format)
std::string sweep_trace_json(const SweepSpec& spec, int point, int run, int case_index,
                             const EpisodeResult& res) {
  const SweepRun& r = spec.runs[run];
  render::TraceInfo info;
  info.env = spec.env;
  info.setting = spec.setting;
  info.point = point;
  info.method = r.method->name();
  info.model = r.model;
  info.case_index = case_index;
  info.case_seed = res.case_seed;
  info.metrics = res.metrics;
  return render::trace_json(info, *res.trace);
}

}  // namespace

RunStatus check_sweep(const std::string& file, std::string& report) {
  auto spec = read_sweep(file, true);
  if (!spec) return bad_input(spec.error().message);
  if (auto st = check_scenes(*spec, *find_env(spec->env)); !st)
    return bad_input(st.error().message);
  report = file + ": ok; env " + spec->env + ", setting " + spec->setting + ", " +
           std::to_string(spec->points.size()) + " grid points x " +
           std::to_string(spec->runs.size()) + " runs x " + std::to_string(spec->base.cases) +
           " cases = " + std::to_string(spec->jobs()) + " episodes\n";
  return {};
}

namespace {

// each model's file fingerprint, by name, read once per session
std::map<std::string, std::string> model_fingerprints(const SweepSpec& spec) {
  std::map<std::string, std::string> f;
  for (const SweepModel& m : spec.models) f[m.name] = file_fingerprint(m.path);
  return f;
}

// The models of the spec whose files (their fingerprints now) changed since a directory's rows ran
// with them (the fingerprints its manifest records; a manifest without one says nothing), and
// what changed: "model 'ddpg' (PATH: fingerprint A when they ran, B now)".
std::set<std::string> changed_models(const json& manifest, const SweepSpec& spec,
                                     const std::map<std::string, std::string>& fingerprints,
                                     std::string& what) {
  std::set<std::string> changed;
  const json models = manifest.value("models", json::object());
  for (const SweepModel& m : spec.models) {
    if (!models.is_object() || !models.contains(m.name) || !models[m.name].is_object()) continue;
    const std::string old = models[m.name].value("fnv1a64", std::string());
    const std::string& now = fingerprints.at(m.name);
    if (old.empty() || old == now) continue;
    changed.insert(m.name);
    what += (what.empty() ? "" : "; ") + ("model '" + m.name + "' (" + m.path + ": fingerprint " +
                                          old + " when they ran, " + now + " now)");
  }
  return changed;
}

// One run of a sweep into its directory: the manifest (what ran, where, from what), the rows
// found there and those this run adds, the episodes file appended row by row.
class SweepSession {
 public:
  SweepSession(const SweepRequest& a, const SweepSpec& spec, const RunHooks& hooks,
               const fs::path& out)
      : a_(a),
        spec_(spec),
        hooks_(hooks),
        out_(out),
        episodes_(out / "episodes.csv"),
        manifest_path_(out / "manifest.json"),
        hash_(file_fingerprint(a.file)),
        shard_(std::to_string(a.shard) + "/" + std::to_string(a.shards)),
        progress_(hooks.progress ? *hooks.progress : own_) {}

  // the directory: its rows resumed, or another version's results refused (moved aside with
  // --force); the manifest written as running
  RunStatus open();
  // this shard's missing episodes, point by point; every finished one a row on disk
  RunStatus run();
  // the canonical episodes.csv, the summaries, the traced episodes' videos
  RunStatus finish(std::string& report, Table* episodes);

 private:
  bool pending(int p, int r, int k) const {
    const int64_t j = sweep_job(spec_, p, r, k);
    return j % a_.shards == a_.shard - 1 && !done_.count(j);
  }
  // the rows of the changed models moved into OUT/replaced-<time>/episodes.csv, to run again
  RunStatus rerun_models(const std::set<std::string>& changed, const std::string& what);
  // the pending cases of (point, run) that are traced (or not) through the engine
  std::string run_cases_of(int p, int r, bool traced, LineAppender& f);
  void write_manifest(const std::string& status);

  const SweepRequest& a_;
  const SweepSpec& spec_;
  const RunHooks& hooks_;
  const fs::path out_, episodes_, manifest_path_;
  const std::string hash_, shard_;
  EngineProgress own_;
  EngineProgress& progress_;
  std::vector<SweepRow> rows_;
  std::set<int64_t> done_;
  std::vector<double> wall_;  // (points) seconds spent on each, over every session
  json sessions_, session_, models_;
  int64_t ran_ = 0;
};

RunStatus SweepSession::open() {
  const fs::path summary = out_ / "summary.csv", scenario_copy = out_ / "scenario.yaml";
  std::error_code ec;
  fs::create_directories(out_, ec);
  if (ec)
    return bad_input("cannot create the output directory " + out_.string() + ": " + ec.message());
  json manifest = json::object();
  const std::map<std::string, std::string> fingerprints = model_fingerprints(spec_);
  std::set<std::string> changed;
  std::string changed_what;
  if (path_exists(manifest_path_)) {
    try {
      manifest = json::parse(read_all(manifest_path_));
    } catch (const json::exception& e) {
      return bad_input(manifest_path_.string() + ": not valid JSON (" + e.what() + ")");
    }
    const std::string old_hash = manifest.value("/scenario/fnv1a64"_json_pointer, std::string());
    const std::string old_shard = manifest.value("shard", std::string("1/1"));
    // the env's default candidates may change between versions of camx (the file's text does
    // not say): rows drawn otherwise are not resumed
    const bool old_pref = manifest.value("preferred_candidate", false);
    const bool pref = spec_.base.policy.preferred_candidate;
    changed = changed_models(manifest, spec_, fingerprints, changed_what);
    std::string why;
    if (old_hash != hash_)
      why = "results of another version of the scenario file (fingerprint " + old_hash + ", now " +
            hash_ + ")";
    else if (old_shard != shard_)
      why = "results of shard " + old_shard + ", not " + shard_;
    else if (old_pref != pref)
      why = std::string("results drawn ") +
            (old_pref ? "with the env's preferred action as a candidate"
                      : "with uniform candidates only") +
            " (preferred_candidate: " + (pref ? "true" : "false") + " now)";
    else if (!changed.empty() && !a_.rerun_changed)
      why = "results of other versions of " + changed_what +
            " (--rerun-changed runs only their episodes again)";
    if (!why.empty()) {
      if (!a_.force)
        return bad_input(out_.string() + " holds " + why +
                         "; pass --force to move them aside and start over");
      const fs::path aside = out_ / ("replaced-" + utc_now());
      fs::create_directories(aside, ec);
      for (const fs::path& p :
           {episodes_, summary, out_ / "summary.md", manifest_path_, scenario_copy}) {
        if (path_exists(p)) fs::rename(p, aside / p.filename(), ec);
      }
      if (ec)
        return bad_input("cannot move the old results into " + aside.string() + ": " +
                         ec.message());
      hooks_.warn("moved the old results into " + aside.string());
      manifest = json::object();
      changed.clear();
    }
  } else if (path_exists(episodes_)) {
    return bad_input(episodes_.string() +
                     " exists without a manifest.json; refusing to mix results (move it away)");
  }
  auto old_rows = read_rows(spec_, episodes_, true, &hooks_);
  if (!old_rows) return bad_input(old_rows.error().message);
  rows_ = std::move(*old_rows);
  if (!changed.empty())
    if (RunStatus st = rerun_models(changed, changed_what); !st.ok()) return st;
  for (const SweepRow& r : rows_) done_.insert(sweep_job(spec_, r.point, r.run, r.case_index));

  wall_.assign(spec_.points.size(), 0.0);
  if (manifest.contains("points")) {
    for (const auto& p : manifest["points"]) {
      const int i = p.value("point", -1);
      if (i >= 0 && i < static_cast<int>(wall_.size())) wall_[i] = p.value("wall_s", 0.0);
    }
  }
  models_ = json::object();
  for (const SweepModel& m : spec_.models) {
    models_[m.name] = {{"path", m.path}, {"fnv1a64", fingerprints.at(m.name)}};
    if (!m.model) continue;
    // a CAM's threshold, and how it was chosen when its file has one per setting
    models_[m.name]["threshold"] = m.model->threshold;
    if (!m.threshold_source.empty())
      hooks_.say("model " + m.name + ": threshold " + fmt6(m.model->threshold) + " (" +
                 m.threshold_source + ")");
  }
  sessions_ = manifest.value("sessions", json::array());
  session_ = {{"start", utc_now()},
              {"threads", spec_.base.threads},
              {"episodes_run", 0},
              {"status", "running"}};
  std::string err;
  if (!write_atomic(scenario_copy, read_all(a_.file), err)) return bad_input(err);
  write_manifest("running");
  return {};
}

RunStatus SweepSession::rerun_models(const std::set<std::string>& changed,
                                     const std::string& what) {
  std::vector<SweepRow> keep, moved;
  for (SweepRow& r : rows_)
    (changed.count(spec_.runs[r.run].model) ? moved : keep).push_back(std::move(r));
  rows_ = std::move(keep);
  if (moved.empty()) return {};
  const fs::path aside = out_ / ("replaced-" + utc_now());
  std::error_code ec;
  fs::create_directories(aside, ec);
  std::string err;
  // the moved rows on disk before episodes.csv loses them
  if (ec || !write_atomic(aside / "episodes.csv", episodes_text(spec_, moved), err) ||
      !write_atomic(episodes_, episodes_text(spec_, rows_), err))
    return failed(err.empty() ? "cannot create " + aside.string() + ": " + ec.message() : err);
  hooks_.warn("moved the " + std::to_string(moved.size()) + " episodes of " + what + " into " +
              (aside / "episodes.csv").string() + "; they run again");
  return {};
}

void SweepSession::write_manifest(const std::string& status) {
  json m = {{"camx_version", CAMX_VERSION},
            {"git_revision", git_revision()},
            {"scenario",
             {{"path", fs::absolute(a_.file).lexically_normal().string()}, {"fnv1a64", hash_}}},
            {"models", models_},
            {"machine", machine()},
            {"threads", spec_.base.threads},
            {"shard", shard_},
            {"episodes_total", spec_.jobs()},
            {"episodes_done", static_cast<int64_t>(rows_.size())}};
  if (spec_.base.policy.preferred_candidate) m["preferred_candidate"] = true;
  json s = session_;
  s["end"] = utc_now();
  s["episodes_run"] = ran_;
  s["status"] = status;
  json all = sessions_;
  all.push_back(s);
  m["sessions"] = all;
  double total = 0;
  m["points"] = json::array();
  for (size_t p = 0; p < spec_.points.size(); ++p) {
    m["points"].push_back(point_json(spec_, static_cast<int>(p), wall_[p]));
    total += wall_[p];
  }
  m["wall_s"] = total;
  std::string err;
  if (!write_atomic(manifest_path_, m.dump(2) + "\n", err)) hooks_.warn(err);
}

std::string SweepSession::run_cases_of(int p, int r, bool traced, LineAppender& f) {
  std::vector<uint64_t> seeds;
  std::vector<int> case_of;
  for (int k = 0; k < spec_.base.cases; ++k) {
    if (pending(p, r, k) && spec_.traced(p, k) == traced) {
      seeds.push_back(spec_.base.seed + k);
      case_of.push_back(k);
    }
  }
  if (seeds.empty()) return "";
  const CamModel* model = nullptr;
  for (const SweepModel& m : spec_.models) {
    if (m.name == spec_.runs[r].model && spec_.runs[r].method->uses_cam()) model = m.model.get();
  }
  EvalConfig cfg = spec_.config(p, r);
  cfg.record = traced;
  std::string failure;
  auto st = run_cases(
      *find_env(spec_.env), model, cfg, seeds,
      [&](size_t i, const EpisodeResult& res) {
        if (res.trace) {
          // the trace before the row: a row on disk always has its trace
          std::error_code tec;
          fs::create_directories(out_ / "traces", tec);
          std::string terr;
          if (!write_atomic(out_ / "traces" / trace_name(spec_, p, r, case_of[i]),
                            sweep_trace_json(spec_, p, r, case_of[i], res), terr)) {
            if (failure.empty()) failure = terr;
            progress_.stop = true;
            return;
          }
        }
        SweepRow row{p, r, case_of[i],
                     sweep_episode_row(spec_, p, r, case_of[i], res.case_seed, res.obstacles,
                                       res.steps, res.metrics)};
        // one complete row per write: a kill leaves at most one torn line, a failed write none
        if (Status wst = f.append(row.line + "\n"); !wst) {
          if (failure.empty()) failure = wst.error().message;
          progress_.stop = true;
          return;
        }
        rows_.push_back(std::move(row));
        ++ran_;
      },
      &progress_);
  if (!st && failure.empty()) failure = st.error().message;
  return failure;
}

RunStatus SweepSession::run() {
  const int points = static_cast<int>(spec_.points.size()),
            runs = static_cast<int>(spec_.runs.size());
  int64_t todo = 0;
  for (int p = 0; p < points; ++p)
    for (int r = 0; r < runs; ++r)
      for (int k = 0; k < spec_.base.cases; ++k) todo += pending(p, r, k);
  const bool fresh = !path_exists(episodes_);
  auto f = LineAppender::open(episodes_.string());
  if (!f) return failed(f.error().message);
  if (fresh)
    if (Status st = f->append(sweep_episode_header() + "\n"); !st)
      return failed(st.error().message);
  hooks_.say(a_.file + ": " + std::to_string(points) + " grid points x " + std::to_string(runs) +
             " runs x " + std::to_string(spec_.base.cases) + " cases; shard " + shard_ + ": " +
             std::to_string(todo) + " episodes to run, " + std::to_string(done_.size()) +
             " already in " + episodes_.string());
  std::string failure;
  {
    auto watching = hooks_.watching(progress_, todo, "episodes");
    for (int p = 0; p < points && failure.empty() && !progress_.stop; ++p) {
      const auto t0 = std::chrono::steady_clock::now();
      for (int r = 0; r < runs && failure.empty() && !progress_.stop; ++r) {
        // the traced episodes first (they keep every state), then the others
        for (const bool traced : {true, false})
          if (failure.empty() && !progress_.stop) failure = run_cases_of(p, r, traced, *f);
      }
      wall_[p] += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      // the rows of a finished point made durable before the manifest counts them
      if (Status st = f->sync(); !st && failure.empty()) failure = st.error().message;
      if (!progress_.stop) write_manifest("running");
    }
  }
  (void)f->sync();  // what was appended, made durable whatever stops the session
  if (!failure.empty()) {
    write_manifest("failed");
    return failed(failure + "; " + std::to_string(rows_.size()) + " finished episodes kept in " +
                  episodes_.string() + "; run the same command again to continue");
  }
  if (progress_.stop) {
    write_manifest("interrupted");
    return {kInterrupted, "interrupted; " + std::to_string(rows_.size()) +
                              " finished episodes kept in " + episodes_.string() +
                              "; run the same command again to continue"};
  }
  return {};
}

RunStatus SweepSession::finish(std::string& report, Table* episodes) {
  const fs::path summary = out_ / "summary.csv";
  std::string err;
  const std::string rows = episodes_text(spec_, rows_);
  if (episodes) {
    std::istringstream in(rows);
    auto t = csv_table(in, episodes_.string());
    if (!t) return failed(t.error().message);
    *episodes = std::move(*t);
  }
  if (!write_atomic(episodes_, rows, err) ||
      !write_atomic(summary, sweep_summary(spec_, rows_), err) ||
      !write_atomic(out_ / "summary.md", sweep_summary_markdown(spec_, rows_), err))
    return failed(err);
  // videos of the traced episodes that have none yet (also those traced by an earlier session)
  if (spec_.trace_video) {
    std::error_code vec;
    fs::create_directories(out_ / "videos", vec);
    for (const SweepRow& row : rows_) {
      if (!spec_.traced(row.point, row.case_index)) continue;
      const std::string name = trace_name(spec_, row.point, row.run, row.case_index);
      const fs::path video = out_ / "videos" / (fs::path(name).stem().string() + ".mp4");
      if (path_exists(video)) continue;
      auto trace = render::read_trace((out_ / "traces" / name).string());
      Status st = trace ? render::write_swarm_video(*trace, video.string(), render::FrameOptions{})
                        : Status(trace.error());
      if (!st) {
        write_manifest("failed");
        return failed(st.error().message);
      }
      hooks_.say("wrote " + video.string());
    }
  }
  write_manifest("finished");
  report = "camx sweep: " + std::to_string(rows_.size()) + " episodes in " + episodes_.string() +
           " (" + std::to_string(ran_) + " run now); summary " + summary.string() + "\n";
  return {};
}

}  // namespace

RunStatus run_sweep(const SweepRequest& a, const RunHooks& hooks, std::string& report,
                    Table* episodes) {
  auto loaded = read_sweep(a.file, true);
  if (!loaded) return bad_input(loaded.error().message);
  SweepSpec spec = std::move(*loaded);
  if (a.threads) spec.base.threads = *a.threads;
  if (a.shards < 1 || a.shard < 1 || a.shard > a.shards) {
    return bad_input("--shard must be i/n with 1 <= i <= n, got " + std::to_string(a.shard) + "/" +
                     std::to_string(a.shards));
  }
  const std::string out_dir = a.out ? *a.out : spec.out;
  if (out_dir.empty())
    return bad_input(a.file + ": no output directory: pass --out DIR or add 'out:' to the file");
  if (auto st = check_scenes(spec, *find_env(spec.env)); !st) return bad_input(st.error().message);
  auto lock = DirLock::acquire(out_dir, "camx sweep");
  if (!lock) return bad_input(lock.error().message);
  SweepSession session(a, spec, hooks, out_dir);
  for (auto step : {&SweepSession::open, &SweepSession::run})
    if (RunStatus st = (session.*step)(); !st.ok()) return st;
  return session.finish(report, episodes);
}

namespace {

// "i/n" of a manifest's shard => {i, n}; {0, 0} when it is not that
std::pair<int, int> shard_of(const std::string& text) {
  int i = 0, n = 0;
  char slash = 0;
  std::istringstream in(text);
  if (!(in >> i >> slash >> n) || slash != '/' || n < 1 || i < 1 || i > n) return {0, 0};
  return {i, n};
}

// what is missing, by shard when every directory is a shard of the same n:
// "shard 2/3 (DIR): 4 of 10 episodes; shard 3/3: no directory given"
std::string missing_by_shard(const SweepSpec& spec, const std::map<int64_t, std::string>& by_job,
                             const std::map<int, std::string>& shard_dirs, int n) {
  if (n < 1) return "";
  std::vector<int64_t> missing(n, 0), total(n, 0);
  for (int64_t j = 0; j < spec.jobs(); ++j) {
    ++total[j % n];
    if (!by_job.count(j)) ++missing[j % n];
  }
  std::string text;
  for (int i = 1; i <= n; ++i) {
    if (missing[i - 1] == 0) continue;
    text += text.empty() ? "" : "; ";
    const auto dir = shard_dirs.find(i);
    text += "shard " + std::to_string(i) + "/" + std::to_string(n);
    text += dir == shard_dirs.end() ? ": no directory given"
                                    : " (" + dir->second + "): " + std::to_string(missing[i - 1]) +
                                          " of " + std::to_string(total[i - 1]) + " episodes";
  }
  return text;
}

}  // namespace

// what a merge gathers from the shard directories
struct MergeState {
  std::map<int, std::string> shard_dirs;
  int shards = 0;  // the n every directory's shard shares; -1 when they differ
  std::optional<SweepSpec> spec;
  std::string hash;
  bool pref = false;  // the shards' candidates (preferred_candidate in their manifests)
  json sessions = json::array();
  std::vector<SweepRow> rows;
  std::map<int64_t, std::string> by_job;
  std::vector<double> wall;
  json models;  // the first directory's models (name => path, fingerprint)
};

// an error when directory d ran a model whose file differs from the first directory's
Status same_models(const std::string& d, const std::string& first, const json& models,
                   const json& ours) {
  if (!models.is_object() || !ours.is_object()) return Ok{};
  for (const auto& [name, m] : ours.items()) {
    if (!models.contains(name) || !m.is_object() || !models[name].is_object()) continue;
    const std::string a = models[name].value("fnv1a64", std::string());
    const std::string b = m.value("fnv1a64", std::string());
    if (!a.empty() && !b.empty() && a != b)
      return Error{d + " holds results of another version of model '" + name + "' (fingerprint " +
                   b + ", " + first + " " + a + ")"};
  }
  return Ok{};
}

// one shard directory's manifest and rows into the merge (first: the first directory, for
// messages); an error when it holds another scenario's or another candidate draw's results, or a
// row that differs from another directory's
Status read_shard_dir(const std::string& d, const std::string& first, MergeState& st) {
  const fs::path dir(d);
  json m;
  try {
    m = json::parse(read_all(dir / "manifest.json"));
  } catch (const json::exception& e) {
    return Error{(dir / "manifest.json").string() + ": missing or not valid JSON (" + e.what() +
                 ")"};
  }
  const std::string h = m.value("/scenario/fnv1a64"_json_pointer, std::string());
  if (!st.spec) {
    auto s = read_sweep((dir / "scenario.yaml").string(), false);
    if (!s) return Error{s.error().message};
    st.spec = std::move(*s);
    st.hash = h;
    st.pref = m.value("preferred_candidate", false);
    st.wall.assign(st.spec->points.size(), 0.0);
    st.models = m.value("models", json::object());
  } else if (h != st.hash) {
    return Error{d + " holds results of another scenario (fingerprint " + h + ", not " + st.hash +
                 ")"};
  } else if (m.value("preferred_candidate", false) != st.pref) {
    return Error{d + " holds results drawn " +
                 (st.pref ? "with uniform candidates only" : "with the preferred candidate") +
                 ", " + first + " " + (st.pref ? "with the preferred candidate" : "without it")};
  }
  if (Status s = same_models(d, first, st.models, m.value("models", json::object())); !s) return s;
  const auto [shard, n] = shard_of(m.value("shard", std::string("1/1")));
  st.shards = (st.shards == 0 || st.shards == n) && n > 0 ? n : -1;
  st.shard_dirs[shard] = d;
  for (const auto& s : m.value("sessions", json::array())) {
    json t = s;
    t["from"] = d;
    t["shard"] = m.value("shard", std::string("1/1"));
    st.sessions.push_back(t);
  }
  for (const auto& p : m.value("points", json::array())) {
    const int i = p.value("point", -1);
    if (i >= 0 && i < static_cast<int>(st.wall.size())) st.wall[i] += p.value("wall_s", 0.0);
  }
  auto got = read_rows(*st.spec, dir / "episodes.csv", false);
  if (!got) return Error{got.error().message};
  for (SweepRow& r : *got) {
    const int64_t j = sweep_job(*st.spec, r.point, r.run, r.case_index);
    auto it = st.by_job.find(j);
    if (it != st.by_job.end()) {
      if (it->second != r.line)
        return Error{d +
                     ": a row differs from another directory's row of the same episode: " + r.line};
      continue;
    }
    st.by_job[j] = r.line;
    st.rows.push_back(std::move(r));
  }

  return Ok{};
}

RunStatus merge_sweeps(const std::vector<std::string>& dirs, const std::string& out_dir,
                       bool complete, std::string& report) {
  if (dirs.empty()) return bad_input("usage: camx merge DIR... --out DIR");
  MergeState st;
  for (const std::string& d : dirs)
    if (Status s = read_shard_dir(d, dirs[0], st); !s) return bad_input(s.error().message);
  const std::optional<SweepSpec>& spec = st.spec;
  const std::string& hash = st.hash;
  const std::vector<SweepRow>& rows = st.rows;
  const int64_t missing = spec->jobs() - static_cast<int64_t>(rows.size());
  std::string missing_text;
  if (missing > 0) {
    const std::string where = missing_by_shard(*spec, st.by_job, st.shard_dirs, st.shards);
    missing_text = std::to_string(missing) + " of " + std::to_string(spec->jobs()) +
                   " episodes are still missing" + (where.empty() ? "" : " (" + where + ")");
    if (complete)
      return failed("nothing written to " + out_dir + ": " + missing_text +
                    "; run the missing shards again (they resume), then merge");
  }
  const fs::path out(out_dir);
  auto lock = DirLock::acquire(out_dir, "camx merge");
  if (!lock) return bad_input(lock.error().message);
  std::error_code ec;
  std::string err;
  json models = json::object();
  for (const SweepModel& m : spec->models) {
    models[m.name] = {{"path", m.path}};
    if (st.models.contains(m.name) && st.models[m.name].is_object() &&
        st.models[m.name].contains("fnv1a64"))
      models[m.name]["fnv1a64"] = st.models[m.name]["fnv1a64"];
  }
  json manifest = {{"camx_version", CAMX_VERSION},
                   {"git_revision", git_revision()},
                   {"scenario", {{"fnv1a64", hash}}},
                   {"models", models},
                   {"machine", machine()},
                   {"shard", "1/1"},
                   {"merged_from", dirs},
                   {"episodes_total", spec->jobs()},
                   {"episodes_done", static_cast<int64_t>(rows.size())},
                   {"sessions", st.sessions}};
  if (st.pref) manifest["preferred_candidate"] = true;
  manifest["points"] = json::array();
  for (size_t p = 0; p < spec->points.size(); ++p)
    manifest["points"].push_back(point_json(*spec, static_cast<int>(p), st.wall[p]));
  if (ec || !write_atomic(out / "episodes.csv", episodes_text(*spec, rows), err) ||
      !write_atomic(out / "summary.csv", sweep_summary(*spec, rows), err) ||
      !write_atomic(out / "summary.md", sweep_summary_markdown(*spec, rows), err) ||
      !write_atomic(out / "scenario.yaml", read_all(fs::path(dirs[0]) / "scenario.yaml"), err) ||
      !write_atomic(out / "manifest.json", manifest.dump(2) + "\n", err))
    return failed(err.empty() ? "cannot create " + out_dir : err);
  report = "camx merge: " + std::to_string(rows.size()) + " episodes from " +
           std::to_string(dirs.size()) + " directories into " + out_dir;
  if (missing > 0) report += "; " + missing_text;
  report += "\n";
  return {};
}

}  // namespace camx::run
