#!/usr/bin/python3
"""The agents that never reach their goals in a setting, and what holds them, over episodes driven
by a CAM (the engine's choice, as `camx eval` makes it at the same case seeds).

    PYTHONPATH=build/python /usr/bin/python3 scripts/analysis/unreached_goals.py \
        [--env car] [--model scenarios/models/car.safetensors] [--threshold T] \
        [--setting mixed] [--agents 512] [--cases 5] [--seed 0] [--max-steps 512]

Per episode: its steps (the step limit means some agent was never at its goal with all the
others) and every agent never at its goal: its distance to the goal at the end and at its
closest, how far it moved over the last 100 steps (a car that circles on the spot moves little),
the nearest agent (distance, and whether that agent is at its own goal) and the nearest
obstacle, and the share of 201 candidates (evenly spaced for one action dimension) its composed
phi admits at the end.
"""
import argparse
import os
import tempfile

import numpy as np

import camx


def episode(model, env, seed, keys, threshold):
    w = camx.World(env, seed=seed, **keys)
    n, dims = w.state.shape[0], w.goal.shape[1]  # position dimensions
    ever = np.zeros(n, bool)
    path = []
    steps = 0
    while True:
        _, terminated, truncated, info = w.step(w.policy_actions(model))
        steps += 1
        at_goal = np.asarray(info["at_goal"]).astype(bool)
        ever |= at_goal
        path.append(w.state[:, :dims].copy())
        if terminated or truncated:
            break
    path = np.array(path)
    rows = []
    # one action dimension: 201 evenly spaced; more: 201 uniform draws of the action box
    if model.action_dim == 1:
        candidates = np.linspace(-1.0, 1.0, 201, dtype=np.float32)[:, None]
    else:
        candidates = np.random.default_rng(0).uniform(-1.0, 1.0, (201, model.action_dim))
        candidates = candidates.astype(np.float32)
    phi = w.phi(model, candidates) if (~ever).any() else None
    pos, goal = w.state[:, :dims], w.goal
    for i in np.where(~ever)[0]:
        to_goal = np.linalg.norm(path[:, i] - goal[i], axis=1)
        others = np.delete(np.arange(n), i)
        d_agents = np.linalg.norm(pos[others] - pos[i], axis=1)
        j = others[np.argmin(d_agents)]
        d_obstacle = (np.linalg.norm(w.obstacles - pos[i, :2], axis=1).min()  # obstacles: x, y
                      if len(w.obstacles) else float("inf"))
        moved = np.linalg.norm(path[-1, i] - path[max(0, len(path) - 100), i])
        rows.append((int(i), to_goal[-1], to_goal.min(), moved, d_agents.min(), bool(at_goal[j]),
                     d_obstacle, float((phi[i] > threshold).mean())))
    return steps, n, rows


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--env", default="car")
    p.add_argument("--model", default="scenarios/models/car.safetensors")
    p.add_argument("--threshold", type=float, default=None)
    p.add_argument("--setting", default="mixed")
    p.add_argument("--agents", type=int, default=512)
    p.add_argument("--cases", type=int, default=5)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--max-steps", type=int, default=512)
    a = p.parse_args()
    model = camx.load_model(a.model)
    threshold = model.threshold_in(a.setting) if a.threshold is None else a.threshold
    keys = {"setting": a.setting, "agents": a.agents, "max_steps": a.max_steps}
    scratch = tempfile.TemporaryDirectory()
    if a.threshold is not None:
        # the policy reads the threshold from the model: write a copy that carries this one
        path = os.path.join(scratch.name, "model.safetensors")
        model = camx.save_model(path, model.parameters(), a.env, threshold=threshold)
    limit = unreached = agents = 0
    for k in range(a.cases):
        steps, n, rows = episode(model, a.env, a.seed + k, keys, threshold)
        agents += n
        unreached += len(rows)
        limit += steps >= a.max_steps
        print(f"case seed {a.seed + k}: {steps} steps, {len(rows)} of {n} agents never at their goal")
        for i, end, closest, moved, d_agent, parked, d_obstacle, admissible in rows:
            print(f"  agent {i}: goal {end:.2f} away at the end ({closest:.2f} at its closest), "
                  f"moved {moved:.2f} over the last 100 steps, nearest agent {d_agent:.2f}"
                  f" ({'at its goal' if parked else 'moving'}), nearest obstacle {d_obstacle:.2f}, "
                  f"admissible {admissible:.2f} of the candidates")
    print(f"{limit} of {a.cases} episodes at the step limit; {unreached} of {agents} agents "
          f"({unreached / max(agents, 1):.4f}) never at their goal")


if __name__ == "__main__":
    main()
