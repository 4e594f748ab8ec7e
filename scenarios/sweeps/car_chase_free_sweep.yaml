# The chasing game for the car without obstacles (density 0), camx's navigation model, with and
# without decomposition, 100 cases per point, 256 steps.
#   build/camx sweep scenarios/sweeps/car_chase_free_sweep.yaml
env: car
setting: chase
methods: [cam, cam-nodecomp]
model: ../models/car.safetensors
grid:
  agents: [16, 64, 256]
  density: [0]
cases: 100
seed: 0
max_steps: 256
candidates: 2000
out: runs/car_chase_free_sweep
