# The paper's Car mixed sweep: 1 to 512 agents on a 32x32 map at obstacle density 1, 100 cases
# per point, CAM with and without decomposition and the greedy baseline.
#   build/camx sweep scenarios/car_mixed_sweep.yaml
# ddpg: the DDPG-GNN baseline trained by camx (README, "Learned baselines"); MACBF-GNN is not
# shipped yet.
env: car
setting: mixed
methods: [cam, cam-nodecomp, greedy, ddpg]
models: {cam: models/car.safetensors, ddpg: models/car_ddpg.safetensors}
grid:
  agents: [1, 3, 8, 16, 32, 64, 128, 256, 512]
cases: 100
seed: 0
max_steps: 512
candidates: 2000
out: runs/car_mixed_sweep
