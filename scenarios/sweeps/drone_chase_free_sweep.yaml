# The chasing game for the drone without obstacles (density 0), camx's navigation model, with and
# without decomposition, 100 cases per point, 256 steps.
#   build/camx sweep scenarios/sweeps/drone_chase_free_sweep.yaml
env: drone
setting: chase
methods: [cam, cam-nodecomp]
model: ../models/drone.safetensors
grid:
  agents: [16, 64, 256]
  density: [0]
cases: 100
seed: 0
max_steps: 256
candidates: 2000
out: runs/drone_chase_free_sweep
