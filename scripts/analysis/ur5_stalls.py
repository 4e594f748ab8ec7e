#!/usr/bin/python3
"""The UR5 arms that never reach their goals or come into danger, by base, and what holds a
stalled arm, over episodes driven by a CAM (the engine's choice, as `camx eval --env ur5` makes
it at the same case seeds).

    PYTHONPATH=build/python /usr/bin/python3 scripts/analysis/ur5_stalls.py \
        [--model scenarios/models/ur5.safetensors] [--threshold T] [--agents 3] [--cases 100] \
        [--seed 0] [--urdf PATH] [--details 3] [--preferred-candidate true|false]

Prints, per subset of bases (2 and 3 arms are random subsets of the four), its number of cases,
their mean and median steps against the fewest any policy needs (the straight-line bound: the
steps after which straight steps of every arm, each joint by at most 0.1, leave the slowest arm
within the goal distance), and, per base, how many of them end with that arm never at its goal
and how many put it in danger. For the first `--details` stalled arms it replays the case to the
step before the end and gives the arm's joint distance to its goal; the phi, on each subgraph
(one other arm), of the clipped straight step a = clip((q_goal - q) / 0.1, -1, 1); the best
composed phi among 20000 uniform candidates that bring the arm within the goal distance; and
whether the straight step, taken with every other arm still, touches anything and reaches the
goal.
"""
import argparse
import os
import tempfile
from collections import Counter

import numpy as np

import camx

STEP = 0.1  # q += 0.1 a


def bases(w):
    """The base index (0..3) of each arm of the world, from the one-hot blocks of its edges."""
    g = w.graph()
    attr, offset = np.asarray(g["edge_attr"]), np.asarray(g["edge_offset"])
    return [int(np.argmax(attr[offset[i], 9:13])) for i in range(len(offset) - 1)]


def run(model, seed, keys, steps=None, candidates=None):
    """Steps case `seed` with the engine's choice (`candidates` per arm, the setting's when None):
    to its end, or `steps` steps when given.
    => (world, steps taken, ended, ever at goal (N,), ever in danger (N,))"""
    w = camx.World("ur5", seed=seed, **keys)
    n = w.state.shape[0]
    reached, danger = np.zeros(n, bool), np.zeros(n, bool)
    t, ended = 0, False
    while not ended and (steps is None or t < steps):
        _, terminated, truncated, info = w.step(w.policy_actions(model, candidates=candidates))
        reached |= np.asarray(info["at_goal"]).astype(bool)
        danger |= np.asarray(info["danger"]).astype(bool)
        t += 1
        ended = terminated or truncated
    return w, t, ended, reached, danger


def straight_bound(q, goal, goal_dist):
    """The fewest steps q += 0.1 a (|a| <= 1 per joint) after which every arm of q (N, 5) is within
    goal_dist of its goal (N, 5): each joint's gap closes by at most 0.1 a step."""
    gap = np.abs(np.asarray(goal, float) - np.asarray(q, float))
    k = 0
    while np.any(np.linalg.norm(np.maximum(gap - STEP * k, 0.0), axis=1) >= goal_dist):
        k += 1
    return k


def stall(model, w, k, goal_dist, rng):
    """What holds arm k of world w at its present state (the world is stepped once)."""
    q, goal = np.array(w.state), np.array(w.goal)
    n = q.shape[0]
    straight = np.clip((goal[k] - q[k]) / STEP, -1.0, 1.0).astype(np.float32)
    g = w.graph()
    offset = np.asarray(g["edge_offset"])
    edges = np.asarray(g["edge_attr"])[offset[k]:offset[k + 1]]
    types = np.asarray(g["edge_type"])[offset[k]:offset[k + 1]]
    senders = [int(np.argmax(e[0:4])) for e in edges]
    # each edge its own graph: the subgraphs of the decomposition (one other arm each)
    per = model.phi(edges, types, straight[None], offsets=np.arange(len(edges) + 1))[:, 0]
    candidates = rng.uniform(-1.0, 1.0, (20000, q.shape[1])).astype(np.float32)
    reach = np.linalg.norm(q[k] + STEP * candidates - goal[k], axis=1) < goal_dist
    actions = np.zeros((n, len(candidates), q.shape[1]), np.float32)
    actions[k] = candidates
    best = float(w.phi(model, actions)[k][reach].max()) if reach.any() else None
    step = np.zeros((n, q.shape[1]), np.float32)
    step[k] = straight
    _, _, _, info = w.step(step)
    return {"distance": float(np.linalg.norm(q[k] - goal[k])), "q": q[k], "goal": goal[k],
            "senders": senders,
            "straight_phi": per, "reaching": int(reach.sum()), "best_reaching_phi": best,
            "straight_touches": bool(np.asarray(info["danger"]).any()),
            "straight_reaches": bool(np.asarray(info["at_goal"])[k])}


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--model", default="scenarios/models/ur5.safetensors")
    p.add_argument("--threshold", type=float, default=None)
    p.add_argument("--agents", type=int, default=3)
    p.add_argument("--cases", type=int, default=100)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--urdf", default=None)
    p.add_argument("--details", type=int, default=3)
    p.add_argument("--preferred-candidate", choices=["true", "false"], default=None,
                   help="the straight step as the last candidate (default: the env's, true)")
    a = p.parse_args()
    model = camx.load_model(a.model)
    scratch = tempfile.TemporaryDirectory()
    if a.threshold is not None:
        # the policy reads the threshold from the model: write a copy that carries this one
        path = os.path.join(scratch.name, "model.safetensors")
        model = camx.save_model(path, model.parameters(), "ur5", threshold=a.threshold)
    keys = {"agents": a.agents}
    if a.urdf:
        keys["urdf"] = a.urdf
    if a.preferred_candidate is not None:
        keys["preferred_candidate"] = a.preferred_candidate == "true"
    goal_dist = camx.env_spec("ur5")["goal_dist"]
    cases, missed, danger = Counter(), Counter(), Counter()
    steps_of, bound_of = {}, {}
    stalled = []
    for s in range(a.seed, a.seed + a.cases):
        w0 = camx.World("ur5", seed=s, **keys)
        bound = straight_bound(w0.state, w0.goal, goal_dist)
        w, steps, _, reached, hit = run(model, s, keys)
        b = bases(w)
        subset = tuple(sorted(b))
        cases[subset] += 1
        steps_of.setdefault(subset, []).append(steps)
        bound_of[subset] = bound
        for i in range(len(b)):
            missed[(subset, b[i])] += not reached[i]
            danger[(subset, b[i])] += bool(hit[i])
            if not reached[i]:
                stalled.append((s, i, steps))
    for subset in sorted(cases):
        arms = ", ".join(f"arm {j}: missed {missed[(subset, j)]}, danger {danger[(subset, j)]}"
                         for j in subset)
        st = np.array(steps_of[subset])
        print(f"bases {subset}: {cases[subset]} cases, steps mean {st.mean():.1f} median "
              f"{np.median(st):.0f} (straight-line bound {bound_of[subset]}); {arms}")
    print(f"{len(stalled)} arms of {a.agents * a.cases} never at their goal")
    rng = np.random.default_rng(0)
    for s, i, steps in stalled[:a.details]:
        w, _, _, _, _ = run(model, s, keys, steps - 1)
        b = bases(w)
        r = stall(model, w, i, goal_dist, rng)
        phis = ", ".join(f"with arm {b_j} {v:.3f}" for b_j, v in zip(r["senders"], r["straight_phi"]))
        best = "none" if r["best_reaching_phi"] is None else f"{r['best_reaching_phi']:.3f}"
        print(f"case seed {s}, arm {b[i]} at step {steps - 1}: goal {r['distance']:.3f} away "
              f"(q {np.round(r['q'], 2)}, goal {np.round(r['goal'], 2)}); "
              f"straight step phi {phis}; {r['reaching']} of 20000 candidates reach the goal, the "
              f"best composed phi among them {best}; the straight step "
              f"{'touches' if r['straight_touches'] else 'touches nothing'} and "
              f"{'reaches' if r['straight_reaches'] else 'does not reach'} the goal")


if __name__ == "__main__":
    main()
