# camx's Car model against the reference one (needs ../shared next to the repository): the
# mixed setting at 64, 256 and 512 agents, 100 cases each, decomposition on, 2000 candidates.
#   build/camx sweep scenarios/experiments/compare_car_mixed.yaml
env: car
setting: mixed
methods: [cam]
models:
  camx: ../models/car.safetensors
  reference: ../../../shared/reference/models/car_v125.safetensors
grid:
  agents: [64, 256, 512]
cases: 100
seed: 0
max_steps: 512
candidates: 2000
out: runs/compare_car_mixed
