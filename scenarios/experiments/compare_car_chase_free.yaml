# camx's Car model against the reference one in the chasing game (needs ../shared next to the
# repository): 64 cars on 8 x 8, no obstacles (--density 0);
# with and without decomposition, 100 cases, 256 steps; the first 5 cases of each run traced
# (scripts/chase_dangers.py DIR reads where their dangers come from).
#   build/camx sweep scenarios/experiments/compare_car_chase_free.yaml
env: car
setting: chase
methods: [cam, cam-nodecomp]
models:
  camx: ../models/car.safetensors
  reference: ../../../shared/reference/models/car_v125.safetensors
grid:
  agents: [64]
  density: [0]
cases: 100
seed: 0
max_steps: 256
candidates: 2000
out: runs/compare_car_chase_free
traces:
  cases: [0, 1, 2, 3, 4]
