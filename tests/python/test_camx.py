# The Python module against the command line and the engine: phi on the golden scenes, an
# evaluation's numbers equal to episodes.csv, the vector env reproducing `camx eval` and
# deterministic for any thread count, bad arguments raising with the command line's messages,
# and, with torch, a PyTorch CAM fed camx's graphs reproducing camx's phi.
import csv
import json
import os
import signal
import subprocess
import threading
from pathlib import Path

import numpy as np
import pytest

import camx

SOURCE = Path(os.environ.get("CAMX_SOURCE_DIR", Path(__file__).resolve().parents[2]))
SHARED = Path(os.environ.get("CAMX_SHARED_DIR", SOURCE.parent / "shared"))
BINARY = os.environ.get("CAMX_BINARY", str(SOURCE / "build" / "camx"))
MODEL = SOURCE / "scenarios" / "models" / "car.safetensors"
REFERENCE = SHARED / "reference" / "models" / "car_v125.safetensors"
GOLDEN = SHARED / "reference" / "golden" / "car_v125_phi.json"

try:
    import torch
except ImportError:  # the torch tests skip
    torch = None


def cli(*args, cwd=None):
    return subprocess.run([BINARY, *map(str, args)], capture_output=True, text=True, cwd=cwd)


def read_csv(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def fmt6(x):
    return "%.6f" % x


def car_model():
    return camx.load_model(MODEL)


# ---- models ----

def test_model_loads_with_its_metadata_and_parameters():
    m = car_model()
    assert m.kind == "cam" and m.env == "car"
    assert (m.hidden, m.layers, m.edge_dim, m.action_dim) == (128, 3, 9, 1)
    assert m.metadata["env"] == "car"
    p = m.parameters()
    assert len(p) == 48 and p["field.0.weight"].shape == (128, 129)
    assert p["embed.0.weight"].dtype == np.float32


@pytest.mark.skipif(not GOLDEN.exists(), reason="needs ../shared/reference (golden phi)")
def test_phi_reproduces_the_golden_scenes():
    m = camx.load_model(REFERENCE)
    golden = json.loads(GOLDEN.read_text())
    actions = np.array(golden["actions"], np.float32).reshape(-1, 1)
    checked = 0
    for scene in golden["scenes"]:
        state = np.array(scene["agents"], np.float32)
        obstacles = np.array(scene["obstacles"], np.float32).reshape(-1, 2)
        w = camx.World.from_arrays("car", state, obstacles=obstacles)
        g = w.graph()
        assert int((g["edge_type"] == 0).sum()) == scene["a2a_edges"], scene["name"]
        assert int((g["edge_type"] == 1).sum()) == scene["o2a_edges"], scene["name"]
        phi = m.phi(g["edge_attr"], g["edge_type"], actions, offsets=g["edge_offset"])
        want = np.array(scene["phi"], np.float32)
        np.testing.assert_allclose(phi, want, atol=2e-5, rtol=0, err_msg=scene["name"])
        # the policy's path (one subgraph of every edge) gives the same numbers
        np.testing.assert_array_equal(w.phi(m, actions, method="cam-nodecomp"), phi)
        checked += phi.size
    assert checked == 32 * (1 + 3 + 1 + 8 + 8 + 32)


def test_composed_phi_is_the_min_over_subgraphs_and_below_the_full_graphs():
    m = car_model()
    w = camx.World("car", seed=4, setting="mixed", agents=32)
    actions = np.linspace(-1, 1, 9, dtype=np.float32).reshape(-1, 1)
    full = w.phi(m, actions, method="cam-nodecomp")
    composed = w.phi(m, actions, method="cam")
    assert composed.shape == full.shape == (32, 9)
    g = w.graph()
    single = m.phi(g["edge_attr"], g["edge_type"], actions, offsets=g["edge_offset"])
    np.testing.assert_array_equal(full, single)
    # an agent without edges has one empty subgraph: both are the same number
    lonely = np.diff(g["edge_offset"]) == 0
    np.testing.assert_array_equal(composed[lonely], full[lonely])
    assert not np.array_equal(composed, full)


def test_a_model_calibrated_per_task_names_each_settings_threshold():
    m = car_model()
    assert m.setting_thresholds["chase"] == pytest.approx(0.1)
    assert m.threshold_in("chase") == pytest.approx(0.1)
    assert m.threshold_in("mixed") == pytest.approx(0.02)
    assert m.threshold_in("nowhere") == pytest.approx(m.threshold)  # the default
    # evaluate runs the chase at the chase's threshold, the same episodes as asking for it
    keys = dict(env="car", setting="chase", agents=8, cases=2, max_steps=40)
    own = camx.evaluate(model=str(MODEL), **keys)
    asked = camx.evaluate(model=str(MODEL), threshold=0.1, **keys)
    other = camx.evaluate(model=str(MODEL), threshold=0.02, **keys)
    np.testing.assert_array_equal(own["reward"], asked["reward"])
    assert not np.array_equal(own["reward"], other["reward"])


def test_save_model_round_trips_and_names_bad_keys(tmp_path):
    m = car_model()
    p = m.parameters()
    out = tmp_path / "copy.safetensors"
    saved = camx.save_model(out, p, env="car", threshold=m.threshold)
    again = camx.load_model(out)
    for k, v in again.parameters().items():
        np.testing.assert_array_equal(v, p[k])
    assert again.threshold == pytest.approx(m.threshold) and saved.env == "car"
    bad = dict(p)
    bad["field.0.weight"] = bad["field.0.weight"][:, :100]
    with pytest.raises(ValueError, match="field.0"):
        camx.save_model(tmp_path / "bad.safetensors", bad, env="car")
    del bad["field.0.weight"]
    with pytest.raises(ValueError, match="field.0.weight"):
        camx.save_model(tmp_path / "bad.safetensors", bad, env="car")
    with pytest.raises(ValueError, match="drone"):
        camx.save_model(tmp_path / "bad.safetensors", p, env="drone")
    assert not (tmp_path / "bad.safetensors").exists()


# ---- runs ----

def test_evaluate_gives_the_command_lines_episodes_csv(tmp_path):
    args = dict(env="car", setting="mixed", agents=16, cases=3, max_steps=60, seed=5)
    r = cli("eval", *sum((["--" + k.replace("_", "-"), v] for k, v in args.items()), []),
            "--model", MODEL, "--out", tmp_path, "--quiet")
    assert r.returncode == 0, r.stderr
    rows = read_csv(tmp_path / "episodes.csv")
    got = camx.evaluate(model=str(MODEL), **args)
    assert len(rows) == len(got["reward"]) == 3
    for k, row in enumerate(rows):
        for col, text in row.items():
            if col == "wall_time_s":
                continue
            v = got[col][k]
            assert (fmt6(v) if isinstance(v, (float, np.floating)) else str(v)) == text, col


def test_evaluate_reads_a_scenario_file_and_writes_only_when_asked(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    scenario = tmp_path / "s.yaml"
    scenario.write_text(f"env: car\nsetting: mixed\nagents: 4\ncases: 2\nmax_steps: 20\n"
                        f"model: {MODEL}\n")
    got = camx.evaluate(scenario, cases=3)  # keywords override the file's keys
    assert len(got["case_seed"]) == 3 and list(got["case_seed"]) == [0, 1, 2]
    assert not (tmp_path / "runs").exists()
    camx.evaluate(scenario, out=tmp_path / "o")
    assert len(read_csv(tmp_path / "o" / "episodes.csv")) == 2


def test_evaluate_runs_the_single_agent_worlds(tmp_path):
    got = camx.evaluate(env="point", cases=2, threads=1, model=str(SOURCE / "scenarios" / "models" / "point.safetensors"))
    assert len(next(iter(got.values()))) == 2


def test_sweep_gives_the_command_lines_rows(tmp_path):
    sweep = tmp_path / "s.yaml"
    sweep.write_text(f"env: car\nsetting: mixed\nmethods: [cam, greedy]\nmodels: {{cam: {MODEL}}}\n"
                     f"grid:\n  agents: [2, 4]\ncases: 2\nmax_steps: 20\nout: {tmp_path}/a\n")
    r = cli("sweep", sweep, "--quiet")
    assert r.returncode == 0, r.stderr
    calls = []
    got = camx.sweep(sweep, out=tmp_path / "b", progress=lambda d, t: calls.append((d, t)))
    rows = read_csv(tmp_path / "a" / "episodes.csv")
    assert len(rows) == len(got["reward"]) == 8
    for k, row in enumerate(rows):
        assert fmt6(got["reward"][k]) == row["reward"] and got["method"][k] == row["method"]
    assert calls and all(t > 0 for _, t in calls)


def test_a_progress_callback_that_raises_stops_the_run():
    seen = []

    def stop(done, total):
        seen.append(done)
        raise KeyboardInterrupt

    # 400 long episodes would take minutes; the run stops at the first report
    with pytest.raises(KeyboardInterrupt):
        camx.evaluate(env="car", setting="mixed", agents=64, cases=400, model=str(MODEL),
                      progress=stop)
    assert len(seen) == 1


def test_ctrl_c_stops_a_long_call():
    timer = threading.Timer(0.5, lambda: os.kill(os.getpid(), signal.SIGINT))
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        camx.evaluate(env="car", setting="mixed", agents=64, cases=400, model=str(MODEL))
    timer.join()


# ---- errors: the command line's messages ----

def test_bad_arguments_raise_with_the_command_lines_message(tmp_path):
    r = cli("eval", tmp_path / "nope.yaml")
    assert r.returncode == 2
    with pytest.raises(FileNotFoundError) as e:
        camx.evaluate(tmp_path / "nope.yaml")
    assert str(e.value) in r.stderr
    r = cli("eval", "--env", "car", "--agents", "-3")
    with pytest.raises(ValueError) as e:
        camx.evaluate(env="car", agents=-3)
    assert str(e.value) in r.stderr
    with pytest.raises(ValueError, match="unknown key 'agentz' .*'agents'"):
        camx.evaluate(agentz=3)
    with pytest.raises(ValueError, match="'agents' must be an integer"):
        camx.evaluate(agents="3")
    with pytest.raises(ValueError, match="unknown env|world"):
        camx.VectorEnv("boat", 2)
    with pytest.raises(FileNotFoundError, match="(?i)no such file"):
        camx.load_model(tmp_path / "none.safetensors")
    with pytest.raises(ValueError, match="single-agent world"):
        camx.World("point")
    # arguments of the module's own: named, not pybind's list of signatures
    for bad in (0, 10**9):
        with pytest.raises(ValueError, match=rf"num_envs must be in \[1, 1000000\], got {bad}"):
            camx.VectorEnv("car", bad)
    for bad in (-1, 2**64, 1.5, "0", True):
        with pytest.raises(ValueError, match=r"seed must be an integer in \[0, 2\^64\)"):
            camx.World("car", seed=bad, agents=2)
    with pytest.raises(ValueError, match="seed must be"):
        camx.World("car", agents=2).reset(seed=-5)
    with pytest.raises(ValueError, match="seed must be"):
        camx.VectorEnv("car", 2, agents=2).reset(seed=-5)
    with pytest.raises(ValueError, match="seed must be"):
        camx.World.from_arrays("car", np.zeros((2, 3), dtype=np.float32), seed=-1)
    assert camx.World("car", seed=2**64 - 1, agents=2).case_seed == 2**64 - 1
    with pytest.raises(ValueError, match="'preferred_candidate' must be True or False, not int"):
        camx.World("ur5", agents=2, preferred_candidate=1)
    with pytest.raises(ValueError, match="the dubins env has no preferred action"):
        camx.World("dubins", agents=2, preferred_candidate=True)


def test_the_arms_preferred_action_is_a_candidate_unless_switched_off():
    # greedy takes the lowest-cost candidate: the straight step to the goal when it is one
    w = camx.World("ur5", agents=2)
    straight = np.clip((w.goal - w.state) / 0.1, -1, 1)
    assert np.allclose(w.policy_actions(None, method="greedy"), straight, atol=1e-6)
    u = camx.World("ur5", agents=2, preferred_candidate=False)
    assert not np.allclose(u.policy_actions(None, method="greedy"), straight, atol=1e-3)


def test_a_cam_is_refused_for_a_lone_arm_whose_graph_is_empty():
    # the cubes are not in the arms' graph: one arm has no edge, so phi cannot see its joints
    model = camx.load_model(SOURCE / "scenarios" / "models" / "ur5.safetensors")
    w = camx.World("ur5", agents=1)
    assert len(np.asarray(w.graph()["edge_attr"])) == 0
    for call in (lambda: w.policy_actions(model), lambda: w.phi(model, np.zeros((3, 5), np.float32)),
                 lambda: w.policy_actions(model, method="cam-nodecomp")):
        with pytest.raises(ValueError, match="a CAM needs at least 2 agents in the ur5 env, got 1"):
            call()
    assert w.policy_actions(None, method="greedy").shape == (1, 5)
    two = camx.World("ur5", agents=2)
    assert two.policy_actions(model).shape == (2, 5)


def test_bad_actions_raise_naming_what_was_expected():
    v = camx.VectorEnv("car", 2, agents=3)
    with pytest.raises(ValueError, match="before reset"):
        v.step(np.zeros((2, 3, 1), np.float32))
    v.reset(seed=1)
    with pytest.raises(ValueError, match=r"shape \(2, 3\), expected \(2, 3, 1\)"):
        v.step(np.zeros((2, 3), np.float32))
    a = np.zeros((2, 3, 1), np.float32)
    a[1, 2, 0] = np.nan
    with pytest.raises(ValueError, match="element 5 .* in \\[-1, 1\\]"):
        v.step(a)
    a[1, 2, 0] = 1.5
    with pytest.raises(ValueError, match="in \\[-1, 1\\]"):
        v.step(a)
    with pytest.raises(ValueError, match="needs a CAM model"):
        v.policy_actions(None, method="cam")
    w = camx.World("car", setting="mixed", agents=3, max_steps=2)
    w.step(np.zeros((3, 1), np.float32))
    _, _, truncated, _ = w.step(np.zeros((3, 1), np.float32))
    assert truncated
    with pytest.raises(ValueError, match="ended"):
        w.step(np.zeros((3, 1), np.float32))


# ---- the vector env ----

def run_policy(v, model, seed):
    """steps every slot's first episode with the engine's choice; its info at the end"""
    obs, info = v.reset(seed=seed)
    B = v.num_envs
    ended = np.zeros(B, bool)
    final = {k: np.full(B, np.nan) for k in ("episode_safety_rate", "episode_reward",
                                             "episode_success_rate")}
    steps = np.zeros(B, int)
    total = info["reward"].mean(axis=1).astype(np.float64)
    while not ended.all():
        obs, reward, term, trunc, info = v.step(v.policy_actions(model))
        live = ~ended & ~info["restarted"]
        total[live] += reward[live].mean(axis=1)
        for b in np.flatnonzero(live & (term | trunc)):
            for k in final:
                final[k][b] = info[k][b]
            steps[b] = info["step"][b]
            ended[b] = True
    return final, steps, total


def test_vector_env_with_the_engines_choice_reproduces_camx_eval():
    m = car_model()
    v = camx.VectorEnv("car", 3, setting="mixed", agents=16, max_steps=60)
    final, steps, total = run_policy(v, m, seed=5)
    ev = camx.evaluate(env="car", setting="mixed", agents=16, cases=3, max_steps=60, seed=5,
                       model=str(MODEL))
    np.testing.assert_array_equal(steps, ev["steps"])
    np.testing.assert_array_equal(final["episode_safety_rate"], ev["safety_rate"])
    np.testing.assert_array_equal(final["episode_reward"], ev["reward"])
    np.testing.assert_array_equal(final["episode_success_rate"], ev["success_rate"])
    np.testing.assert_allclose(total, ev["reward"], atol=1e-4)


def test_per_agent_rewards_add_up_to_the_episode_reward():
    v = camx.VectorEnv("car", 2, setting="mixed", agents=8, max_steps=40)
    obs, info = v.reset(seed=2)
    total = info["reward"].mean(axis=1).astype(np.float64)
    rng = np.random.default_rng(0)
    for _ in range(40):
        obs, reward, term, trunc, info = v.step(rng.uniform(-1, 1, (2, 8, 1)).astype(np.float32))
        total += reward.mean(axis=1)
    assert trunc.all()
    np.testing.assert_allclose(total, info["episode_reward"], atol=1e-4)


def test_vector_env_is_deterministic_for_any_thread_count():
    runs = []
    for threads in (1, 2):
        v = camx.VectorEnv("drone", 5, setting="mixed", agents=12, max_steps=15, threads=threads)
        obs, _ = v.reset(seed=11)
        rng = np.random.default_rng(3)
        trail = []
        for _ in range(25):  # past the step limit: the slots restart
            obs, reward, term, trunc, info = v.step(
                rng.uniform(-1, 1, (5, 12, 4)).astype(np.float32))
            trail.append((obs, reward, term, trunc, info["case_seed"]))
        runs.append(trail)
    for a, b in zip(*runs):
        for k in a[0]:
            np.testing.assert_array_equal(a[0][k], b[0][k])
        for x, y in zip(a[1:], b[1:]):
            np.testing.assert_array_equal(x, y)
    # next-step autoreset: the slot after its 15th step starts case seed + B
    assert list(runs[0][15][4]) == [16, 17, 18, 19, 20]


def test_observations_are_the_engines_graphs():
    v = camx.VectorEnv("car", 2, setting="mixed", agents=20)
    obs, info = v.reset(seed=7)
    N = 20
    for b in range(2):
        w = camx.World("car", seed=int(info["case_seed"][b]), setting="mixed", agents=N)
        np.testing.assert_array_equal(obs["state"][b], w.state)
        g = w.graph()
        lo, hi = obs["edge_offset"][b * N], obs["edge_offset"][(b + 1) * N]
        np.testing.assert_array_equal(obs["edge_attr"][lo:hi], g["edge_attr"])
        np.testing.assert_array_equal(obs["edge_index"][1, lo:hi] - b * N, g["edge_index"][1])
    # the car's features (SPEC section 5) from the state, independently: neighbour minus ego
    obstacle, offset = v.obstacles()
    s, o = obs["state"][0], obstacle[: offset[1]]
    for e in range(obs["edge_offset"][N]):
        i = obs["edge_index"][1, e]
        j = obs["edge_index"][0, e]
        f = obs["edge_attr"][e]
        if obs["edge_type"][e] == 0:
            d = s[j, :2] - s[i, :2]
            want = [1, 0, 0, np.sin(s[j, 2]), np.cos(s[j, 2]), np.sin(s[i, 2]), np.cos(s[i, 2]), *d]
        else:
            d = o[j] - s[i, :2]
            want = [0, 1, 0, np.sin(s[i, 2]), np.cos(s[i, 2]), *d, 0, 0]
        assert np.hypot(*d) < 1.5
        np.testing.assert_allclose(f, want, atol=1e-5)


def test_held_observations_are_never_overwritten():
    v = camx.VectorEnv("car", 3, setting="mixed", agents=10)
    first, _ = v.reset(seed=0)
    kept = {k: a.copy() for k, a in first.items()}
    edges = first["edge_attr"]  # a part alone keeps its array
    for _ in range(4):
        obs, *_ = v.step(np.full((3, 10, 1), 0.3, np.float32))
    for k, a in first.items():
        np.testing.assert_array_equal(a, kept[k])
    np.testing.assert_array_equal(edges, kept["edge_attr"])
    assert obs["edge_index"].flags.c_contiguous and obs["edge_attr"].flags.c_contiguous
    assert not np.array_equal(obs["state"], kept["state"])


def test_world_views_are_live_and_outlive_a_reset():
    w = camx.World("car", seed=1, setting="mixed", agents=4)
    view = w.state
    assert not view.flags.writeable and view.base is not None
    before = view.copy()
    w.step(np.full((4, 1), 0.5, np.float32))
    assert not np.array_equal(view, before)  # the same memory, stepped
    w.reset(seed=2)
    assert view.shape == (4, 3)  # still readable: the old episode is kept alive by the view
    assert not np.array_equal(view, w.state)


# ---- PyTorch ----

def torch_cam(params, hidden, layers):
    """the CAM network of SPEC section 2 in PyTorch, one graph = one subgraph"""
    P = {k: torch.tensor(v) for k, v in params.items()}

    def mlp(prefix, x):
        x = torch.relu(x @ P[prefix + ".0.weight"].T + P[prefix + ".0.bias"])
        return x @ P[prefix + ".2.weight"].T + P[prefix + ".2.bias"]

    def phi(edge_attr, edge_type, actions):
        m = mlp("embed", torch.tensor([[1.0, 0.0, 0.0]]))[0]
        n = mlp("edge_embed", torch.tensor(edge_attr))
        t = torch.tensor(edge_type)
        for k in range(layers):
            msg = mlp(f"convs.{k}.convs.agent__a_near_a__agent.fx", n)
            # per type the max over its edges, the zero vector for a type without edges
            agg = [msg[t == ty].max(dim=0).values if (t == ty).any() else torch.zeros(hidden)
                   for ty in (0, 1)]
            m = m + torch.maximum(*agg)
            n = n + mlp(f"edge_mlps.{k}", torch.cat([n, m.expand(len(n), hidden)], dim=1))
        a = torch.tensor(actions)
        return mlp("field", torch.cat([m.expand(len(a), hidden), a], dim=1))[:, 0]

    return phi


def assert_torch_phi(model, net, world, actions, atol):
    """camx's phi of every agent's graph equals the torch network's on the same arrays"""
    g = world.graph()
    phi = model.phi(g["edge_attr"], g["edge_type"], actions, offsets=g["edge_offset"])
    off = g["edge_offset"]
    assert phi.shape == (world.num_agents, len(actions))
    with torch.no_grad():
        for i in range(world.num_agents):
            edges = slice(off[i], off[i + 1])
            want = net(g["edge_attr"][edges], g["edge_type"][edges], actions)
            np.testing.assert_allclose(phi[i], want.numpy(), atol=atol, rtol=0)


@pytest.mark.skipif(torch is None, reason="needs torch in /usr/bin/python3 (python3-torch)")
def test_a_pytorch_cam_fed_camx_graphs_reproduces_camx_phi():
    m = car_model()
    net = torch_cam(m.parameters(), m.hidden, m.layers)
    actions = np.linspace(-1, 1, 7, dtype=np.float32).reshape(-1, 1)
    assert_torch_phi(m, net, camx.World("car", seed=3, setting="mixed", agents=24), actions, 2e-5)


@pytest.mark.skipif(torch is None or not REFERENCE.with_suffix(".pt").exists(),
                    reason="needs torch (python3-torch) and ../shared/reference (car_v125.pt)")
def test_the_reference_pt_file_converts_as_the_refusal_says(tmp_path):
    pt = REFERENCE.with_suffix(".pt")
    with pytest.raises(ValueError, match="a zip archive, as torch.save writes"):
        camx.load_model(pt)
    ref = camx.load_model(REFERENCE)
    out = tmp_path / "car_v125.safetensors"
    m = camx.save_model(out, torch.load(pt, map_location="cpu"), "car", threshold=ref.threshold)
    w = camx.World("car", seed=1, setting="mixed", agents=16)
    actions = np.linspace(-1, 1, 9, dtype=np.float32).reshape(-1, 1)
    np.testing.assert_array_equal(w.phi(m, actions), w.phi(ref, actions))


@pytest.mark.skipif(torch is None, reason="needs torch in /usr/bin/python3 (python3-torch)")
def test_a_model_written_from_torch_tensors_loads_and_evaluates(tmp_path):
    torch.manual_seed(0)
    H, E, A, K = 16, 9, 1, 2

    def lin(i, o):
        layer = torch.nn.Linear(i, o)
        return layer.weight.detach(), layer.bias.detach()

    params = {}

    def mlp(prefix, i, h, o):
        params[prefix + ".0.weight"], params[prefix + ".0.bias"] = lin(i, h)
        params[prefix + ".2.weight"], params[prefix + ".2.bias"] = lin(h, o)

    mlp("embed", 3, H, H)
    mlp("edge_embed", E, H, H)
    for k in range(K):
        mlp(f"convs.{k}.convs.agent__a_near_a__agent.fx", H, H, H)
        for s in ("weight", "bias"):
            for j in (0, 2):
                params[f"convs.{k}.convs.obstacle__o_near_a__agent.fx.{j}.{s}"] = \
                    params[f"convs.{k}.convs.agent__a_near_a__agent.fx.{j}.{s}"]
        mlp(f"edge_mlps.{k}", 2 * H, H, H)
    mlp("field", H + A, H, 1)
    path = tmp_path / "torch_cam.safetensors"
    camx.save_model(path, params, env="car", threshold=0.0)  # torch tensors as they are
    m = camx.load_model(path)
    assert (m.hidden, m.layers) == (H, K)
    net = torch_cam({k: v.numpy() for k, v in params.items()}, H, K)
    actions = np.array([[-0.5], [0.0], [0.7]], np.float32)
    assert_torch_phi(m, net, camx.World("car", seed=9, setting="mixed", agents=6), actions, 1e-5)
    got = camx.evaluate(env="car", setting="mixed", agents=4, cases=2, max_steps=10,
                        model=str(path))
    assert len(got["reward"]) == 2 and np.isfinite(got["reward"]).all()
