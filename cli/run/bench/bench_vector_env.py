#!/usr/bin/python3
"""The Python vector env's cost over the engine's own stepping, measured in one run.

usage: PYTHONPATH=build/python /usr/bin/python3 cli/run/bench/bench_vector_env.py [ENV] [B] [N] [STEPS]
Steps B episodes of N agents (default car, 64 x 64) with a fixed action array: once through
VectorEnv.step (actions from numpy, observations, rewards and flags back as numpy arrays) and
once in C++ alone (VectorEnv.step_native: the same stepping, graphs and checks, nothing
returned), alternating rounds; prints the median ratio.
"""
import statistics
import sys
import time

import numpy as np

import camx

env = sys.argv[1] if len(sys.argv) > 1 else "car"
B = int(sys.argv[2]) if len(sys.argv) > 2 else 64
N = int(sys.argv[3]) if len(sys.argv) > 3 else 64
steps = int(sys.argv[4]) if len(sys.argv) > 4 else 50

v = camx.VectorEnv(env, B, agents=N, setting="mixed")
A = v.spec["action_dim"]
actions = np.random.default_rng(0).uniform(-1, 1, (B, N, A)).astype(np.float32)
ratios, py_ms, native_ms = [], [], []
for round_ in range(7):
    v.reset(seed=round_)
    native = v.step_native(actions, steps) / steps
    v.reset(seed=round_)
    t0 = time.perf_counter()
    for _ in range(steps):
        obs, reward, terminated, truncated, info = v.step(actions)
    python = (time.perf_counter() - t0) / steps
    ratios.append(python / native)
    py_ms.append(1e3 * python)
    native_ms.append(1e3 * native)
edges = obs["edge_attr"].shape[0]
print(f"{env}, {B} episodes x {N} agents ({edges} edges per step): engine "
      f"{statistics.median(native_ms):.2f} ms per step, Python vector env "
      f"{statistics.median(py_ms):.2f} ms per step; ratio {statistics.median(ratios):.3f} "
      f"(median of 7 rounds of {steps} steps; rounds {min(ratios):.3f} .. {max(ratios):.3f})")
