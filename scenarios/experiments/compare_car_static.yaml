# camx's Car model against the reference one (needs ../shared next to the repository): the
# static setting, 3 agents on 4x4 maps with at least 0, 5, 10, 15, 20 obstacles, 100 cases each.
#   build/camx sweep scenarios/experiments/compare_car_static.yaml
env: car
setting: static
methods: [cam]
models:
  camx: ../models/car.safetensors
  reference: ../../../shared/reference/models/car_v125.safetensors
grid:
  obstacles: [0, 5, 10, 15, 20]
cases: 100
seed: 0
max_steps: 512
candidates: 2000
out: runs/compare_car_static
