# The paper's static setting for the drone with camx's drone model, 100 cases per point.
#   build/camx sweep scenarios/sweeps/drone_static_sweep.yaml
# ddpg, macbf, gcbfplus: the DDPG-GNN, MACBF-GNN and GCBF+ baselines trained by camx (README, "Learned
# baselines").
env: drone
setting: static
methods: [cam, cam-nodecomp, ddpg, macbf, gcbfplus, greedy, potential-field, orca]
models: {cam: ../models/drone.safetensors, ddpg: ../models/drone_ddpg.safetensors, macbf: ../models/drone_macbf.safetensors, gcbfplus: ../models/drone_gcbfplus.safetensors}
grid:
  obstacles: [0, 5, 10, 15, 20]
cases: 100
seed: 0
max_steps: 512
candidates: 2000
out: runs/drone_static_sweep
