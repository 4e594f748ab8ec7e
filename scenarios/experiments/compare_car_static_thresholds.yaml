# camx's Car model and the reference one at several admissibility thresholds (needs ../shared
# next to the repository): the static setting, 3 cars on 4 x 4, at least 0 to 20 obstacles;
# decomposition on, case seeds 0..99. Each model entry is (file, threshold); "own" is the file's
# threshold (0.02 for both in this setting). See docs/measurements/2026-12-18-chase-thresholds.md.
#   build/camx sweep scenarios/experiments/compare_car_static_thresholds.yaml
env: car
setting: static
methods: [cam]
models:
  camx: ../models/car.safetensors
  camx-0.05: {path: ../models/car.safetensors, threshold: 0.05}
  camx-0.07: {path: ../models/car.safetensors, threshold: 0.07}
  reference: ../../../shared/reference/models/car_v125.safetensors
  reference-0.05: {path: ../../../shared/reference/models/car_v125.safetensors, threshold: 0.05}
grid:
  obstacles: [0, 5, 10, 15, 20]
cases: 100
seed: 0
max_steps: 512
candidates: 2000
out: runs/compare_car_static_thresholds
