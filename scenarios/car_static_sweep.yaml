# The paper's Car static sweep: 3 agents on a 4x4 map with at least 0, 5, 10, 15, 20 obstacles,
# 100 cases per point, CAM, the potential-field baseline and greedy.
#   build/camx sweep scenarios/car_static_sweep.yaml
# ddpg: the DDPG-GNN baseline trained by camx (README, "Learned baselines"); MACBF-GNN is not
# shipped yet.
env: car
setting: static
methods: [cam, potential-field, greedy, ddpg]
models: {cam: models/car.safetensors, ddpg: models/car_ddpg.safetensors}
grid:
  obstacles: [0, 5, 10, 15, 20]
cases: 100
seed: 0
max_steps: 512
candidates: 2000
out: runs/car_static_sweep
