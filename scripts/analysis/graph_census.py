#!/usr/bin/python3
"""What the agents' graphs hold in a setting: the share of agent-states whose egocentric graph has
no obstacle edge, agent edges but no obstacle edge, and more than 2 agent edges (more than a
training graph of 3 agents shows), over episodes driven by a CAM.

    PYTHONPATH=build/python /usr/bin/python3 scripts/analysis/graph_census.py \
        [--env car] [--model scenarios/models/car.safetensors] [--setting train] \
        [--agents N] [--cases 100] [--max-steps 256] [--density D]
"""
import argparse
import sys

import camx


def census(env, model, setting, cases, max_steps, agents=None, density=None):
    keys = {"setting": setting, "max_steps": max_steps}
    if agents is not None:
        keys["agents"] = agents
    if density is not None:
        keys["density"] = density
    states = no_obstacle = agents_only = crowded = 0
    for seed in range(cases):
        w = camx.World(env, seed=seed, **keys)
        for _ in range(max_steps):
            g = w.graph()
            off, kind = g["edge_offset"], g["edge_type"]
            for i in range(len(off) - 1):
                k = kind[off[i]:off[i + 1]]
                n_agent, n_obstacle = int((k == 0).sum()), int((k == 1).sum())
                states += 1
                no_obstacle += n_obstacle == 0
                agents_only += n_obstacle == 0 and n_agent > 0
                crowded += n_agent > 2
            _, terminated, truncated, _ = w.step(w.policy_actions(model))
            if terminated or truncated:
                break
    return states, no_obstacle, agents_only, crowded


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--env", default="car")
    p.add_argument("--model", default="scenarios/models/car.safetensors")
    p.add_argument("--setting", default="train")
    p.add_argument("--agents", type=int)
    p.add_argument("--density", type=float)
    p.add_argument("--cases", type=int, default=100)
    p.add_argument("--max-steps", type=int, default=256)
    a = p.parse_args()
    try:
        model = camx.load_model(a.model)
        s, free, only, crowded = census(a.env, model, a.setting, a.cases, a.max_steps,
                                        a.agents, a.density)
    except (ValueError, OSError) as e:
        sys.exit(f"graph_census: {e}")
    print(f"{a.env} {a.setting}, {a.cases} cases: {s} agent-states; no obstacle edge "
          f"{free / s:.4f}, agent edges but no obstacle edge {only / s:.4f}, "
          f"more than 2 agent edges {crowded / s:.4f}")


if __name__ == "__main__":
    main()
