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

#include "cli/run/output.h"
#include "cli/run/sweep_file.h"
#include "core/cam_model.h"
#include "core/engine.h"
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
  if (!fs::exists(path)) return rows;
  std::string text = read_all(path);
  if (!text.empty() && text.back() != '\n') {
    const size_t keep = text.rfind('\n') == std::string::npos ? 0 : text.rfind('\n') + 1;
    if (repair) {
      std::error_code ec;
      fs::resize_file(path, keep, ec);
      if (ec) return Error{path.string() + ": cannot cut its torn last line: " + ec.message()};
      if (hooks)
        hooks->warn(path.string() +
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
  name << 'p' << point << '-' << method_name(r.method) << (r.model.empty() ? "" : "-") << r.model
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
  info.method = method_name(r.method);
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

RunStatus run_sweep(const SweepRequest& a, const RunHooks& hooks, std::string& report) {
  auto loaded = read_sweep(a.file, true);
  if (!loaded) return bad_input(loaded.error().message);
  SweepSpec spec = std::move(*loaded);
  if (a.threads) spec.base.threads = *a.threads;
  if (a.shards < 1 || a.shard < 1 || a.shard > a.shards) {
    return bad_input("--shard must be i/n with 1 <= i <= n, got " + std::to_string(a.shard) +
                            "/" + std::to_string(a.shards));
  }
  const std::string out_dir = a.out ? *a.out : spec.out;
  if (out_dir.empty())
    return bad_input(a.file + ": no output directory: pass --out DIR or add 'out:' to the file");
  const Env& env = *find_env(spec.env);
  if (auto st = check_scenes(spec, env); !st) return bad_input(st.error().message);

  const fs::path out(out_dir), episodes = out / "episodes.csv", summary = out / "summary.csv",
                               manifest_path = out / "manifest.json",
                               scenario_copy = out / "scenario.yaml";
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec)
    return bad_input("cannot create the output directory " + out_dir + ": " + ec.message());
  const std::string hash = file_fingerprint(a.file);
  const std::string shard = std::to_string(a.shard) + "/" + std::to_string(a.shards);
  json manifest = json::object();
  if (fs::exists(manifest_path)) {
    try {
      manifest = json::parse(read_all(manifest_path));
    } catch (const json::exception& e) {
      return bad_input(manifest_path.string() + ": not valid JSON (" + e.what() + ")");
    }
    const std::string old_hash = manifest.value("/scenario/fnv1a64"_json_pointer, std::string());
    const std::string old_shard = manifest.value("shard", std::string("1/1"));
    if (old_hash != hash || old_shard != shard) {
      const std::string why =
          old_hash != hash ? "results of another version of the scenario file (fingerprint " +
                                 old_hash + ", now " + hash + ")"
                           : "results of shard " + old_shard + ", not " + shard;
      if (!a.force)
        return bad_input(out_dir + " holds " + why + "; pass --force to move them aside and start over");
      const fs::path aside = out / ("replaced-" + utc_now());
      fs::create_directories(aside, ec);
      for (const fs::path& p :
           {episodes, summary, out / "summary.md", manifest_path, scenario_copy}) {
        if (fs::exists(p)) fs::rename(p, aside / p.filename(), ec);
      }
      if (ec)
        return bad_input("cannot move the old results into " + aside.string() + ": " + ec.message());
      hooks.warn("moved the old results into " + aside.string());
      manifest = json::object();
    }
  } else if (fs::exists(episodes)) {
    return bad_input(episodes.string() +
                   " exists without a manifest.json; refusing to mix results (move it away)");
  }
  auto old_rows = read_rows(spec, episodes, true, &hooks);
  if (!old_rows) return bad_input(old_rows.error().message);
  std::vector<SweepRow> rows = std::move(*old_rows);
  std::set<int64_t> done;
  for (const SweepRow& r : rows) done.insert(sweep_job(spec, r.point, r.run, r.case_index));

  // the manifest: what ran, where, from what
  std::vector<double> wall(spec.points.size(), 0.0);
  if (manifest.contains("points")) {
    for (const auto& p : manifest["points"]) {
      const int i = p.value("point", -1);
      if (i >= 0 && i < static_cast<int>(wall.size())) wall[i] = p.value("wall_s", 0.0);
    }
  }
  json models = json::object();
  for (const SweepModel& m : spec.models)
    models[m.name] = {{"path", m.path}, {"fnv1a64", file_fingerprint(m.path)}};
  json sessions = manifest.value("sessions", json::array());
  json session = {
      {"start", utc_now()}, {"threads", spec.base.threads}, {"episodes_run", 0}, {"status", "running"}};
  auto write_manifest = [&](int64_t run_now, const std::string& status) {
    json m = {{"camx_version", CAMX_VERSION},
              {"git_revision", git_revision()},
              {"scenario",
               {{"path", fs::absolute(a.file).lexically_normal().string()}, {"fnv1a64", hash}}},
              {"models", models},
              {"machine", machine()},
              {"threads", spec.base.threads},
              {"shard", shard},
              {"episodes_total", spec.jobs()},
              {"episodes_done", static_cast<int64_t>(rows.size())}};
    json s = session;
    s["end"] = utc_now();
    s["episodes_run"] = run_now;
    s["status"] = status;
    json all = sessions;
    all.push_back(s);
    m["sessions"] = all;
    double total = 0;
    m["points"] = json::array();
    for (size_t p = 0; p < spec.points.size(); ++p) {
      m["points"].push_back(point_json(spec, static_cast<int>(p), wall[p]));
      total += wall[p];
    }
    m["wall_s"] = total;
    std::string err;
    if (!write_atomic(manifest_path, m.dump(2) + "\n", err)) hooks.warn(err);
  };
  {
    std::string err;
    if (!write_atomic(scenario_copy, read_all(a.file), err)) return bad_input(err);
  }
  write_manifest(0, "running");

  // this shard's missing episodes
  auto pending = [&](int p, int r, int k) {
    const int64_t j = sweep_job(spec, p, r, k);
    return j % a.shards == a.shard - 1 && !done.count(j);
  };
  int64_t todo = 0;
  for (int p = 0; p < static_cast<int>(spec.points.size()); ++p) {
    for (int r = 0; r < static_cast<int>(spec.runs.size()); ++r) {
      for (int k = 0; k < spec.base.cases; ++k) todo += pending(p, r, k);
    }
  }
  const bool fresh = !fs::exists(episodes);
  FILE* f = std::fopen(episodes.c_str(), "a");
  if (!f) return bad_input("cannot append to " + episodes.string());
  if (fresh) {
    std::fputs((sweep_episode_header() + "\n").c_str(), f);
    std::fflush(f);
  }
  hooks.say(a.file + ": " + std::to_string(spec.points.size()) + " grid points x " +
            std::to_string(spec.runs.size()) + " runs x " + std::to_string(spec.base.cases) +
            " cases; shard " + shard + ": " + std::to_string(todo) + " episodes to run, " +
            std::to_string(done.size()) + " already in " + episodes.string());

  EngineProgress own;
  EngineProgress& progress = hooks.progress ? *hooks.progress : own;
  std::string failure;
  int64_t ran = 0;
  {
    auto watching = hooks.watching(progress, todo, "episodes");
    for (int p = 0; p < static_cast<int>(spec.points.size()) && failure.empty() && !progress.stop;
         ++p) {
      const auto t0 = std::chrono::steady_clock::now();
      for (int r = 0; r < static_cast<int>(spec.runs.size()) && failure.empty() && !progress.stop;
           ++r) {
        const SweepRun& run = spec.runs[r];
        const CamModel* model = nullptr;
        for (const SweepModel& m : spec.models) {
          if (m.name == run.model) model = m.model.get();
        }
        // the traced episodes first (they keep every state), then the others
        for (const bool traced : {true, false}) {
          std::vector<uint64_t> seeds;
          std::vector<int> case_of;
          for (int k = 0; k < spec.base.cases; ++k) {
            if (pending(p, r, k) && spec.traced(p, k) == traced) {
              seeds.push_back(spec.base.seed + k);
              case_of.push_back(k);
            }
          }
          if (seeds.empty() || progress.stop || !failure.empty()) continue;
          EvalConfig cfg = spec.config(p, r);
          cfg.record = traced;
          auto st = run_cases(
              env, model, cfg, seeds,
              [&](size_t i, const EpisodeResult& res) {
                if (res.trace) {
                  // the trace before the row: a row on disk always has its trace
                  std::error_code tec;
                  fs::create_directories(out / "traces", tec);
                  std::string terr;
                  if (!write_atomic(out / "traces" / trace_name(spec, p, r, case_of[i]),
                                    sweep_trace_json(spec, p, r, case_of[i], res), terr)) {
                    if (failure.empty()) failure = terr;
                    progress.stop = true;
                    return;
                  }
                }
                SweepRow row{p, r, case_of[i],
                             sweep_episode_row(spec, p, r, case_of[i], res.case_seed, res.obstacles,
                                               res.steps, res.metrics)};
                // one complete row per write, flushed: a kill leaves at most one torn line
                const std::string text = row.line + "\n";
                std::fwrite(text.data(), 1, text.size(), f);
                std::fflush(f);
                rows.push_back(std::move(row));
                ++ran;
              },
              &progress);
          if (!st) failure = st.error().message;
        }
      }
      wall[p] += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (!progress.stop) write_manifest(ran, "running");
    }
  }
  const bool write_error = std::ferror(f) != 0;
  std::fclose(f);
  if (write_error) failure = episodes.string() + ": write failed";
  if (!failure.empty()) {
    write_manifest(ran, "failed");
    return failed(failure);
  }
  if (progress.stop && failure.empty()) {
    write_manifest(ran, "interrupted");
    return {kInterrupted, "interrupted; " + std::to_string(rows.size()) +
                              " finished episodes kept in " + episodes.string() +
                              "; run the same command again to continue"};
  }
  std::string err;
  if (!write_atomic(episodes, episodes_text(spec, rows), err) ||
      !write_atomic(summary, sweep_summary(spec, rows), err) ||
      !write_atomic(out / "summary.md", sweep_summary_markdown(spec, rows), err))
    return failed(err);
  // videos of the traced episodes that have none yet (also those traced by an earlier session)
  if (spec.trace_video) {
    std::error_code vec;
    fs::create_directories(out / "videos", vec);
    for (const SweepRow& row : rows) {
      if (!spec.traced(row.point, row.case_index)) continue;
      const std::string name = trace_name(spec, row.point, row.run, row.case_index);
      const fs::path video = out / "videos" / (fs::path(name).stem().string() + ".mp4");
      if (fs::exists(video)) continue;
      auto trace = render::read_trace((out / "traces" / name).string());
      Status st = trace ? render::write_swarm_video(*trace, video.string(), render::FrameOptions{})
                        : Status(trace.error());
      if (!st) {
        write_manifest(ran, "failed");
        return failed(st.error().message);
      }
      hooks.say("wrote " + video.string());
    }
  }
  write_manifest(ran, "finished");
  report = "camx sweep: " + std::to_string(rows.size()) + " episodes in " + episodes.string() +
           " (" + std::to_string(ran) + " run now); summary " + summary.string() + "\n";
  return {};
}

RunStatus merge_sweeps(const std::vector<std::string>& dirs, const std::string& out_dir,
                       std::string& report) {
  if (dirs.empty()) return bad_input("usage: camx merge DIR... --out DIR");
  std::optional<SweepSpec> spec;
  std::string hash;
  json sessions = json::array();
  std::vector<SweepRow> rows;
  std::map<int64_t, std::string> by_job;
  std::vector<double> wall;
  for (const std::string& d : dirs) {
    const fs::path dir(d);
    json m;
    try {
      m = json::parse(read_all(dir / "manifest.json"));
    } catch (const json::exception& e) {
      return bad_input((dir / "manifest.json").string() + ": missing or not valid JSON (" +
                              e.what() + ")");
    }
    const std::string h = m.value("/scenario/fnv1a64"_json_pointer, std::string());
    if (!spec) {
      auto s = read_sweep((dir / "scenario.yaml").string(), false);
      if (!s) return bad_input(s.error().message);
      spec = std::move(*s);
      hash = h;
      wall.assign(spec->points.size(), 0.0);
    } else if (h != hash) {
      return bad_input(d + " holds results of another scenario (fingerprint " + h + ", not " +
                              hash + ")");
    }
    for (const auto& s : m.value("sessions", json::array())) {
      json t = s;
      t["from"] = d;
      t["shard"] = m.value("shard", std::string("1/1"));
      sessions.push_back(t);
    }
    for (const auto& p : m.value("points", json::array())) {
      const int i = p.value("point", -1);
      if (i >= 0 && i < static_cast<int>(wall.size())) wall[i] += p.value("wall_s", 0.0);
    }
    auto got = read_rows(*spec, dir / "episodes.csv", false);
    if (!got) return bad_input(got.error().message);
    for (SweepRow& r : *got) {
      const int64_t j = sweep_job(*spec, r.point, r.run, r.case_index);
      auto it = by_job.find(j);
      if (it != by_job.end()) {
        if (it->second != r.line)
          return bad_input(d + ": a row differs from another directory's row of the same episode: " + r.line);
        continue;
      }
      by_job[j] = r.line;
      rows.push_back(std::move(r));
    }
  }
  const fs::path out(out_dir);
  std::error_code ec;
  fs::create_directories(out, ec);
  std::string err;
  json models = json::object();
  for (const SweepModel& m : spec->models) models[m.name] = {{"path", m.path}};
  json manifest = {{"camx_version", CAMX_VERSION},
                   {"git_revision", git_revision()},
                   {"scenario", {{"fnv1a64", hash}}},
                   {"models", models},
                   {"machine", machine()},
                   {"shard", "1/1"},
                   {"merged_from", dirs},
                   {"episodes_total", spec->jobs()},
                   {"episodes_done", static_cast<int64_t>(rows.size())},
                   {"sessions", sessions}};
  manifest["points"] = json::array();
  for (size_t p = 0; p < spec->points.size(); ++p)
    manifest["points"].push_back(point_json(*spec, static_cast<int>(p), wall[p]));
  if (ec || !write_atomic(out / "episodes.csv", episodes_text(*spec, rows), err) ||
      !write_atomic(out / "summary.csv", sweep_summary(*spec, rows), err) ||
      !write_atomic(out / "summary.md", sweep_summary_markdown(*spec, rows), err) ||
      !write_atomic(out / "scenario.yaml", read_all(fs::path(dirs[0]) / "scenario.yaml"), err) ||
      !write_atomic(out / "manifest.json", manifest.dump(2) + "\n", err))
    return failed(err.empty() ? "cannot create " + out_dir : err);
  const int64_t missing = spec->jobs() - static_cast<int64_t>(rows.size());
  report = "camx merge: " + std::to_string(rows.size()) + " episodes from " +
           std::to_string(dirs.size()) + " directories into " + out_dir;
  if (missing > 0)
    report += "; " + std::to_string(missing) + " of " + std::to_string(spec->jobs()) +
              " episodes are still missing";
  report += "\n";
  return {};
}

}  // namespace camx::run
