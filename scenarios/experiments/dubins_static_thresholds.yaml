# The dynamic Dubins CAM before and after its calibration, side by side: the static setting, 3
# agents on 4 x 4, 0 to 20 obstacles, decomposition on and off, case seeds 0..99. "dubins" is the
# file's calibrated threshold (0.1); 0.05 is the threshold the dubins sweep files gave until
# 2026-12-24, 0.02 the model file's before its calibration (docs/guide/calibration.md).
#   build/camx sweep scenarios/experiments/dubins_static_thresholds.yaml
env: dubins
setting: static
methods: [cam, cam-nodecomp]
models:
  dubins: ../models/dubins.safetensors
  dubins-0.05: {path: ../models/dubins.safetensors, threshold: 0.05}
  dubins-0.02: {path: ../models/dubins.safetensors, threshold: 0.02}
grid:
  obstacles: [0, 5, 10, 15, 20]
cases: 100
seed: 0
max_steps: 512
candidates: 2000
out: runs/dubins_static_thresholds
