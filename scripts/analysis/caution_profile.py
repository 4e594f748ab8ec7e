#!/usr/bin/python3
"""How close a Car CAM lets its neighbours come: the share of candidate turns its phi admits on a
small subgraph around the ego (at the origin, heading 0; SPEC section 5's features), over random
bearings and neighbour headings, for three subgraphs:

- agent: one neighbour agent at distance d;
- obstacle: one obstacle at distance d;
- pocket: a neighbour agent at distance d and an obstacle at distance --pocket-obstacle on the
  other side (bearing opposite, +- 0.5 rad): the gap a car must cross to pass between a car that
  circles at its goal and an obstacle.

    PYTHONPATH=build/python /usr/bin/python3 scripts/analysis/caution_profile.py MODEL [MODEL ...] \
        [--threshold T] [--graphs 2000] [--distances 0.35,0.4,0.45,0.5] [--pocket-obstacle 0.4]
"""
import argparse

import numpy as np

import camx


def agent_edges(d, bearing, heading):
    e = np.zeros((len(bearing), 9), np.float32)  # [1,0,0, sin th_j, cos th_j, sin th_i, cos th_i, dx, dy]
    e[:, 0], e[:, 3], e[:, 4], e[:, 6] = 1, np.sin(heading), np.cos(heading), 1
    e[:, 7], e[:, 8] = d * np.cos(bearing), d * np.sin(bearing)
    return e


def obstacle_edges(d, bearing):
    e = np.zeros((len(bearing), 9), np.float32)  # [0,1,0, sin th_i, cos th_i, dx, dy, 0, 0]
    e[:, 1], e[:, 4] = 1, 1
    e[:, 5], e[:, 6] = d * np.cos(bearing), d * np.sin(bearing)
    return e


def admissible_share(model, threshold, kind, d, pocket_d, graphs, rng):
    bearing = rng.uniform(-np.pi, np.pi, graphs)
    heading = rng.uniform(-np.pi, np.pi, graphs)
    if kind == "agent":
        edges, types, per = agent_edges(d, bearing, heading), np.zeros(graphs, np.int64), 1
    elif kind == "obstacle":
        edges, types, per = obstacle_edges(d, bearing), np.ones(graphs, np.int64), 1
    else:
        across = bearing + np.pi + rng.uniform(-0.5, 0.5, graphs)
        edges = np.empty((2 * graphs, 9), np.float32)
        edges[0::2], edges[1::2] = agent_edges(d, bearing, heading), obstacle_edges(pocket_d, across)
        types, per = np.tile(np.array([0, 1], np.int64), graphs), 2
    actions = np.linspace(-1.0, 1.0, 201, dtype=np.float32)[:, None]
    phi = model.phi(edges, types, actions, offsets=np.arange(0, per * graphs + 1, per))
    return float((phi > threshold).mean())


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("models", nargs="+")
    p.add_argument("--threshold", type=float, default=None)
    p.add_argument("--setting", default="mixed", help="whose threshold (default: mixed)")
    p.add_argument("--graphs", type=int, default=2000)
    p.add_argument("--distances", default="0.35,0.4,0.45,0.5")
    p.add_argument("--pocket-obstacle", type=float, default=0.4)
    a = p.parse_args()
    distances = [float(x) for x in a.distances.split(",")]
    print("| model | threshold | subgraph | " + " | ".join(f"d = {d:g}" for d in distances) + " |")
    print("|---|---|---|" + "---|" * len(distances))
    for path in a.models:
        m = camx.load_model(path)
        if m.env != "car":
            raise SystemExit(f"{path}: a {m.env} model; this profile is the car's")
        t = m.threshold_in(a.setting) if a.threshold is None else a.threshold
        rng = np.random.default_rng(0)
        for kind in ("agent", "obstacle", "pocket"):
            cells = [admissible_share(m, t, kind, d, a.pocket_obstacle, a.graphs, rng)
                     for d in distances]
            what = f"pocket (obstacle at {a.pocket_obstacle:g})" if kind == "pocket" else kind
            print(f"| {path} | {t:g} | {what} | " + " | ".join(f"{c:.2f}" for c in cells) + " |")


if __name__ == "__main__":
    main()
