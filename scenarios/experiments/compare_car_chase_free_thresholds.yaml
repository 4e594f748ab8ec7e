# camx's Car model and the reference one at several admissibility thresholds (needs ../shared
# next to the repository): the chasing game, 64 cars on 8 x 8, no obstacles;
# decomposition on, case seeds 0..9. Each model entry is (file, threshold); "own" is the file's
# threshold (0.02 for the reference); camx's is given as 0.02, its former single threshold (its file
# plays the chase at 0.1: docs/guide/calibration.md). See docs/measurements/2026-12-18-chase-thresholds.md.
#   build/camx sweep scenarios/experiments/compare_car_chase_free_thresholds.yaml
env: car
setting: chase
methods: [cam]
models:
  camx: {path: ../models/car.safetensors, threshold: 0.02}
  camx-0.05: {path: ../models/car.safetensors, threshold: 0.05}
  camx-0.07: {path: ../models/car.safetensors, threshold: 0.07}
  reference: ../../../shared/reference/models/car_v125.safetensors
  reference-0.05: {path: ../../../shared/reference/models/car_v125.safetensors, threshold: 0.05}
grid:
  agents: [64]
  density: [0]
cases: 10
seed: 0
max_steps: 256
candidates: 2000
out: runs/compare_car_chase_free_thresholds
