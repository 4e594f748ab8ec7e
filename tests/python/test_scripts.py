"""The analysis scripts under scripts/ agree with the engine they read."""
import importlib.util
import os
from pathlib import Path

import numpy as np

import camx

SOURCE = Path(os.environ.get("CAMX_SOURCE_DIR", Path(__file__).resolve().parents[2]))
MODEL = SOURCE / "scenarios" / "models" / "car.safetensors"


def script(name):
    spec = importlib.util.spec_from_file_location(name, SOURCE / "scripts" / "analysis" / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_unreached_goals_counts_the_cars_evaluate_misses():
    unreached = script("unreached_goals")
    model = camx.load_model(MODEL)
    keys = dict(setting="mixed", agents=16, max_steps=40)
    got = camx.evaluate(model=str(MODEL), env="car", cases=3, seed=5, **keys)
    missed = 0
    for k in range(3):
        steps, n, rows = unreached.episode(model, "car", 5 + k, keys,
                                            model.threshold_in("mixed"))
        assert n == 16
        assert steps == got["steps"][k]
        assert len(rows) == round(n * (1 - got["success_rate"][k]))
        missed += len(rows)
        for row in rows:
            assert row[1] > 0.45 and row[2] > 0.45  # never within the goal distance
            assert 0.0 <= row[7] <= 1.0
    assert missed > 0  # 40 steps are too few for some cars: the rows are not all empty


def test_caution_profile_builds_the_engines_features():
    # the profile's hand-made subgraphs score as the engine's graph of the same scene does
    profile = script("caution_profile")
    model = camx.load_model(MODEL)
    rng = np.random.default_rng(3)
    actions = np.linspace(-1.0, 1.0, 9, dtype=np.float32)[:, None]
    for _ in range(5):
        d, bearing, heading = rng.uniform(0.3, 1.2), rng.uniform(-np.pi, np.pi), rng.uniform(-np.pi, np.pi)
        do, across = rng.uniform(0.3, 1.2), rng.uniform(-np.pi, np.pi)
        state = np.array([[5.0, 5.0, 0.0],
                          [5.0 + d * np.cos(bearing), 5.0 + d * np.sin(bearing), heading]], np.float32)
        obstacle = np.array([[5.0 + do * np.cos(across), 5.0 + do * np.sin(across)]], np.float32)
        w = camx.World.from_arrays("car", state, goal=state[:, :2] + 3.0, obstacles=obstacle,
                                   map_size=10.0)
        engine = w.phi(model, actions, method="cam-nodecomp")[0]
        edges = np.concatenate([profile.agent_edges(d, np.array([bearing]), np.array([heading])),
                                profile.obstacle_edges(do, np.array([across]))])
        mine = model.phi(edges, np.array([0, 1], np.int64), actions, offsets=np.array([0, 2]))[0]
        np.testing.assert_allclose(mine, engine, atol=2e-5)


def test_caution_profile_shares_follow_the_threshold():
    profile = script("caution_profile")
    model = camx.load_model(MODEL)
    rng = np.random.default_rng(0)
    for kind in ("agent", "obstacle", "pocket"):
        assert profile.admissible_share(model, -1e9, kind, 0.4, 0.4, 50, rng) == 1.0
        assert profile.admissible_share(model, 1e9, kind, 0.4, 0.4, 50, rng) == 0.0
        t = model.threshold_in("mixed")
        near = profile.admissible_share(model, t, kind, 0.31, 0.4, 200, rng)
        far = profile.admissible_share(model, t, kind, 1.4, 0.4, 200, rng)
        assert near < far


UR5_MODEL = SOURCE / "scenarios" / "models" / "ur5.safetensors"
# SPEC section 5: the fixed test starts of the four bases
UR5_STARTS = np.array([[-1.1779, -0.3414, 0.5745, 0.4970, 0.0223],
                       [-1.2718, -1.8337, -2.3275, -2.3395, -1.1448],
                       [-0.8823, -1.5144, 1.8158, -0.9697, 0.5592],
                       [-2.5443, -2.2023, -0.3280, -1.3407, 0.2624]], np.float32)


def test_ur5_stalls_names_each_arms_base():
    stalls = script("ur5_stalls")
    assert stalls.bases(camx.World("ur5", seed=0, agents=4)) == [0, 1, 2, 3]
    seen = set()
    for seed in range(12):
        for n in (2, 3):
            w = camx.World("ur5", seed=seed, agents=n)
            b = stalls.bases(w)
            assert len(set(b)) == n
            np.testing.assert_allclose(w.state, UR5_STARTS[b], atol=1e-4)
            seen.add(tuple(sorted(b)))
    assert len(seen) > 4  # random subsets, not one fixed choice


def test_ur5_stalls_runs_the_episodes_evaluate_runs():
    stalls = script("ur5_stalls")
    model = camx.load_model(UR5_MODEL)
    keys = dict(agents=3, max_steps=30)
    got = camx.evaluate(model=str(UR5_MODEL), env="ur5", cases=4, seed=2, candidates=500, **keys)
    for k in range(4):
        w, steps, ended, reached, _ = stalls.run(model, 2 + k, keys, candidates=500)
        assert ended and steps == got["steps"][k]
        assert reached.sum() == round(3 * got["success_rate"][k])


def test_ur5_stalls_probe_composes_the_engines_phi():
    # the per-subgraph phi of the straight step has the engine's composed phi as its min, and the
    # probe's step reaches the goal exactly when the arm ends within the goal distance
    stalls = script("ur5_stalls")
    model = camx.load_model(UR5_MODEL)
    goal_dist = camx.env_spec("ur5")["goal_dist"]
    for seed, k, steps in ((0, 2, 10), (1, 0, 3), (3, 1, 20)):
        w, _, _, _, _ = stalls.run(model, seed, dict(agents=3), steps, candidates=500)
        q, goal = np.array(w.state), np.array(w.goal)
        straight = np.zeros((3, 1, 5), np.float32)
        straight[k, 0] = np.clip((goal[k] - q[k]) / stalls.STEP, -1.0, 1.0)
        composed = w.phi(model, straight)[k, 0]
        r = stalls.stall(model, w, k, goal_dist, np.random.default_rng(0))
        assert len(r["senders"]) == 2 and stalls.bases(w)[k] not in r["senders"]
        np.testing.assert_allclose(r["straight_phi"].min(), composed, atol=2e-5)
        after = np.linalg.norm(np.array(w.state)[k] - goal[k])
        assert r["straight_reaches"] == (after < goal_dist)


def test_trace_flight_counts_agents_off_the_map_and_at_their_clips():
    tf = script("trace_flight")
    # two drones, three states: drone 1 leaves the 3 x 3 map and rides the velocity and roll clips
    still = [1.0, 1.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
    away = [[1.0, 1.0, 1.0, 0.5, 0.0, 0.0, 0.3, 0.0, 0.0],
            [2.5, 3.2, 1.0, 1.0, -1.0, 0.2, -1.5707964, 0.0, 0.0],
            [2.5, 4.2, 1.0, 1.0, -1.0, 1.0, 1.5707964, 1.5707964, 0.0]]
    t = {"env": "drone", "pos_dim": 3, "map_size": 3.0, "goals": [[1, 1, 2], [1, 1, 1]],
         "states": [[still, away[k]] for k in range(3)]}
    clips = [("vx", 1.0), ("vz", 1.0), ("roll", 1.5707), ("pitch", 1.5707)]
    rows = tf.flight(t, [0, 1, -1, 7], clips)
    assert [r[0] for r in rows] == [0, 1, 2]  # step 7 is past the end; -1 is the last
    assert [r[3] for r in rows] == [0, 1, 1]
    assert rows[0][4] == {"vx": 0, "vz": 0, "roll": 0, "pitch": 0}
    assert rows[1][4] == {"vx": 1, "vz": 0, "roll": 1, "pitch": 0}
    assert rows[2][4] == {"vx": 1, "vz": 1, "roll": 1, "pitch": 1}
    np.testing.assert_allclose(rows[0][1:3], [0.5, 0.0], atol=1e-6)
    np.testing.assert_allclose(rows[2][2], 1.0, atol=1e-6)  # drone 0, one below its goal


def test_ur5_stalls_straight_line_bound_is_the_fewest_steps_to_every_goal():
    stalls = script("ur5_stalls")
    q = np.zeros((2, 5))
    goal = np.zeros((2, 5))
    assert stalls.straight_bound(q, goal, 0.3) == 0
    goal[0, 0] = 0.5  # 0.5 -> 0.4 -> 0.3 (not yet within 0.3) -> 0.2
    assert stalls.straight_bound(q, goal, 0.3) == 3
    goal[1, :2] = 0.25  # |(0.25, 0.25)| = 0.354, then |(0.15, 0.15)| = 0.212: the slowest counts
    assert stalls.straight_bound(q, goal, 0.3) == 3
    goal[0, 0] = 0.0
    assert stalls.straight_bound(q, goal, 0.3) == 1
    # the fixed starts and goals: every arm needs some steps, and no episode is shorter
    w = camx.World("ur5", seed=0, agents=4)
    bound = stalls.straight_bound(w.state, w.goal, camx.env_spec("ur5")["goal_dist"])
    assert 15 < bound < 40
    got = camx.evaluate(model=str(UR5_MODEL), env="ur5", cases=2, seed=0, agents=4, candidates=500)
    assert min(got["steps"]) >= bound
