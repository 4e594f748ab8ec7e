# ORCA beside every other method on the car env's mixed setting: 16, 64 and 256 agents, 20
# cases each (case seeds 0..19), 2000 candidates, the shipped models.
#   build/camx sweep scenarios/experiments/orca_car_mixed.yaml
env: car
setting: mixed
methods: [cam, orca, potential-field, greedy, ddpg, macbf]
models: {cam: ../models/car.safetensors, ddpg: ../models/car_ddpg.safetensors, macbf: ../models/car_macbf.safetensors}
grid:
  agents: [16, 64, 256]
cases: 20
seed: 0
max_steps: 512
candidates: 2000
out: runs/orca_car_mixed
