#!/usr/bin/env python3
"""Where the dangers of chasing-game episodes come from, read from a sweep's traces.

usage: scripts/analysis/chase_dangers.py SWEEP_DIR [SWEEP_DIR ...]

For every trace (DIR/traces/*.json, format camx-trace-1, setting chase) and every agent in
danger at a state t >= 1, the nearest hazard is classified: another agent (its target i - 1,
its chaser i + 1, or any other) or an obstacle. Also reported: how far the agent was from its
target, and how long its runs of consecutive danger states last.
"""
import glob
import json
import math
import os
import sys
from collections import Counter


def analyse(path):
    t = json.load(open(path))
    n, states = t["agents"], t["states"]
    obstacles = t["obstacles"]
    counts = Counter()
    runs = []
    run = [0] * n
    near_target = 0
    total = 0
    for k in range(1, len(states)):
        s = states[k]
        for i in range(n):
            if not t["danger"][k][i]:
                if run[i]:
                    runs.append(run[i])
                run[i] = 0
                continue
            run[i] += 1
            total += 1
            x, y = s[i][0], s[i][1]
            best, kind = 1e9, "?"
            for j in range(n):
                if j == i:
                    continue
                d = math.hypot(s[j][0] - x, s[j][1] - y)
                if d < best:
                    best = d
                    kind = "target" if j == (i - 1) % n else "chaser" if j == (i + 1) % n else "agent"
            for o in obstacles:
                d = math.hypot(o[0] - x, o[1] - y)
                if d < best:
                    best, kind = d, "obstacle"
            counts[kind] += 1
            tgt = s[(i - 1) % n]
            if math.hypot(tgt[0] - x, tgt[1] - y) < 0.6:
                near_target += 1
    runs += [r for r in run if r]
    return t, counts, total, near_target, runs


def main():
    for d in sys.argv[1:]:
        files = sorted(glob.glob(os.path.join(d, "traces", "*.json")))
        groups = {}
        for f in files:
            t, counts, total, near, runs = analyse(f)
            key = (t.get("method", "?"), t.get("model", ""))
            g = groups.setdefault(key, [Counter(), 0, 0, [], 0, 0])
            g[0].update(counts)
            g[1] += total
            g[2] += near
            g[3] += runs
            g[4] += 1
            g[5] += len(t["obstacles"])
        for (method, model), (counts, total, near, runs, eps, obst) in sorted(groups.items()):
            share = ", ".join(f"{k} {100.0 * v / max(total, 1):.1f}%" for k, v in counts.most_common())
            mean_run = sum(runs) / max(len(runs), 1)
            long_runs = sum(1 for r in runs if r > 20)
            print(f"{d}: {method} {model}: {eps} episodes, {obst / max(eps, 1):.0f} obstacles, "
                  f"{total} danger agent-states ({total / max(eps, 1):.0f} per episode): {share}; "
                  f"within 0.6 of the target {100.0 * near / max(total, 1):.1f}%; "
                  f"runs mean {mean_run:.1f} states, {long_runs} longer than 20")


if __name__ == "__main__":
    main()
