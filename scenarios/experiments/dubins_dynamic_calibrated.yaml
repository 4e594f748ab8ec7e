# The dynamic Dubins CAM at its calibrated threshold (0.1, docs/guide/calibration.md), with and
# without decomposition, in the dynamic setting (N agents on a floor(sqrt(16 N)) map at obstacle
# density 10), 1 to 256 agents, 100 cases per point: the CAM rows of the dubins dynamic figure
# (docs/measurements/2026-12-16-paper-figures.md), drawn at 0.05 before 2026-12-24.
#   build/camx sweep scenarios/experiments/dubins_dynamic_calibrated.yaml
env: dubins
setting: dynamic
methods: [cam, cam-nodecomp]
model: ../models/dubins.safetensors
grid:
  agents: [1, 3, 8, 16, 32, 64, 128, 256]
cases: 100
seed: 0
max_steps: 512
candidates: 2000
out: runs/dubins_dynamic_calibrated
