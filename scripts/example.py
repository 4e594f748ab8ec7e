#!/usr/bin/python3
"""camx from Python: load a CAM, run 8 parallel episodes of 16 cars, read the results.

usage (from the source directory): PYTHONPATH=build/python /usr/bin/python3 scripts/example.py
"""
import numpy as np

import camx

model = camx.load_model("scenarios/models/car.safetensors")
print(model, "threshold", model.threshold)

envs = camx.VectorEnv("car", 8, setting="mixed", agents=16, max_steps=256)
obs, info = envs.reset(seed=0)  # episode b runs case seed b, as `camx eval --seed 0`
print("graph of the first step:", obs["edge_attr"].shape, "edges,", obs["state"].shape, "states")

done = np.zeros(envs.num_envs, bool)
while not done.all():
    actions = envs.policy_actions(model)  # the CAM's choice; any (8, 16, 1) array in [-1, 1]
    phi = envs.phi(model, actions[:, :, None, :])  # (8, 16, 1): the chosen actions' scores
    obs, rewards, terminated, truncated, info = envs.step(actions)
    for b in np.flatnonzero((terminated | truncated) & ~done):
        print(f"episode {b}: {info['step'][b]} steps, safety {info['episode_safety_rate'][b]:.4f}, "
              f"reward {info['episode_reward'][b]:.3f}, success {info['episode_success_rate'][b]:.3f}")
    done |= terminated | truncated

# the same episodes through the engine's evaluation (the numbers of camx eval's episodes.csv)
results = camx.evaluate(env="car", setting="mixed", agents=16, cases=8, max_steps=256,
                        model="scenarios/models/car.safetensors")
print("evaluate(): safety", results["safety_rate"].round(4), "reward", results["reward"].round(3))
