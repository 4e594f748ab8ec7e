# The paper's mixed setting for the drone with camx's drone model, 100 cases per point.
#   build/camx sweep scenarios/sweeps/drone_mixed_sweep.yaml
# ddpg, macbf, gcbfplus: the DDPG-GNN, MACBF-GNN and GCBF+ baselines trained by camx (README, "Learned
# baselines").
env: drone
setting: mixed
methods: [cam, cam-nodecomp, ddpg, macbf, gcbfplus, greedy, potential-field, orca]
models: {cam: ../models/drone.safetensors, ddpg: ../models/drone_ddpg.safetensors, macbf: ../models/drone_macbf.safetensors, gcbfplus: ../models/drone_gcbfplus.safetensors}
grid:
  agents: [1, 3, 8, 16, 32, 64, 128, 256, 512]
cases: 100
seed: 0
max_steps: 512
candidates: 2000
out: runs/drone_mixed_sweep
