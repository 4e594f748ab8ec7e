# The paper's static setting for the dubins with camx's dubins model, 100 cases per point.
#   build/camx sweep scenarios/sweeps/dubins_static_sweep.yaml
# ddpg, macbf, gcbfplus: the DDPG-GNN, MACBF-GNN and GCBF+ baselines trained by camx (README, "Learned
# baselines").
env: dubins
setting: static
methods: [cam, cam-nodecomp, ddpg, macbf, gcbfplus, greedy, potential-field, orca]
models: {cam: ../models/dubins.safetensors, ddpg: ../models/dubins_ddpg.safetensors, macbf: ../models/dubins_macbf.safetensors, gcbfplus: ../models/dubins_gcbfplus.safetensors}
grid:
  obstacles: [0, 5, 10, 15, 20]
cases: 100
seed: 0
max_steps: 512
candidates: 2000
# admissible: phi above the model's calibrated threshold, 0.1 (docs/guide/calibration.md; these
# files said threshold: 0.05 until 2026-12-24)
out: runs/dubins_static_sweep
