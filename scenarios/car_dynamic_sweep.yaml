# The paper's Car dynamic sweep: N agents on a floor(sqrt(16 N)) map at obstacle density 10
# (saturated), 100 cases per point, CAM, the potential-field baseline and greedy.
#   build/camx sweep scenarios/car_dynamic_sweep.yaml
# ddpg: the DDPG-GNN baseline trained by camx (README, "Learned baselines"); MACBF-GNN is not
# shipped yet.
env: car
setting: dynamic
methods: [cam, potential-field, greedy, ddpg]
models: {cam: models/car.safetensors, ddpg: models/car_ddpg.safetensors}
grid:
  agents: [1, 3, 8, 16, 32, 64, 128, 256]
cases: 100
seed: 0
max_steps: 512
candidates: 2000
out: runs/car_dynamic_sweep
