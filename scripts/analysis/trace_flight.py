#!/usr/bin/python3
"""Where the agents of traced episodes go: for each trace (a sweep's `traces:` or `camx eval
--video`, format camx-trace-1), the agents' distance to their goals, how many are outside the
map, and how many ride a clip of the state (a velocity or angle at its bound), at a few steps.

    PYTHONPATH=build/python /usr/bin/python3 scripts/analysis/trace_flight.py \
        TRACE.json [TRACE.json ...] [--steps 0,10,40,100,-1] \
        [--clips vx:1,vy:1,vz:1,roll:1.5707,pitch:1.5707]

A state variable counts as at its clip when its magnitude is within 1e-3 of the bound given
(`--clips NAME:BOUND`, names from the trace's env: camx.env_spec(env)["state_names"]; the
default is the drone's velocity clip 1 and angle clip pi/2).
"""
import argparse
import json

import numpy as np

import camx

DRONE_CLIPS = "vx:1,vy:1,vz:1,roll:1.5707,pitch:1.5707"


def flight(t, steps, clips):
    """A trace (its JSON object) at the given steps (negative: from the end; steps past its end
    are left out) => [(step, mean goal distance, least goal distance, agents outside the map,
    {clip name: agents at it})]."""
    states = np.asarray(t["states"], dtype=float)  # (T, N, S)
    goals = np.asarray(t["goals"], dtype=float)
    P, size = int(t["pos_dim"]), float(t["map_size"])
    names = list(camx.env_spec(t["env"])["state_names"])
    for name, _ in clips:
        if name not in names:
            raise SystemExit(f"--clips: env {t['env']} has no state '{name}' (its states: "
                             f"{', '.join(names)})")
    rows = []
    for k in steps:
        k = k if k >= 0 else len(states) + k
        if not 0 <= k < len(states):
            continue
        s = states[k]
        dist = np.linalg.norm(s[:, :P] - goals, axis=1)
        outside = int(np.sum(np.any((s[:, :2] < 0) | (s[:, :2] > size), axis=1)))
        at = {name: int(np.sum(np.abs(np.abs(s[:, names.index(name)]) - bound) < 1e-3))
              for name, bound in clips}
        rows.append((k, float(dist.mean()), float(dist.min()), outside, at))
    return rows


def summarise(path, steps, clips):
    t = json.load(open(path))
    print(f"{path}: {t['env']} {t['setting']}, {t['method']}, case seed {t['case_seed']}, "
          f"{t['agents']} agents, map {float(t['map_size']):g}; safety {t['safety_rate']:.4f}, "
          f"success {t['success_rate']:.3f}")
    for k, mean, least, outside, at in flight(t, steps, clips):
        clipped = ", ".join(f"{name} {n}" for name, n in at.items())
        print(f"  step {k}: goal distance mean {mean:.2f} (min {least:.2f}); "
              f"{outside} outside the map; at their clip: {clipped}")


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("traces", nargs="+")
    p.add_argument("--steps", default="0,10,40,100,-1")
    p.add_argument("--clips", default=DRONE_CLIPS)
    a = p.parse_args()
    steps = [int(v) for v in a.steps.split(",")]
    clips = []
    for item in a.clips.split(","):
        name, _, bound = item.partition(":")
        clips.append((name, float(bound)))
    for path in a.traces:
        summarise(path, steps, clips)


if __name__ == "__main__":
    main()
