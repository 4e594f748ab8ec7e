# The dynamic Dubins CAM at its calibrated threshold (0.1, docs/guide/calibration.md) in the
# mixed setting, 1 to 256 agents, 100 cases per point: the Environments page's dubins table, whose
# earlier column was measured at 0.05 (`--threshold 0.05`). 512 agents:
#   build/camx eval --env dubins --setting mixed --agents 512 --cases 10
#   build/camx sweep scenarios/experiments/dubins_mixed_calibrated.yaml
env: dubins
setting: mixed
methods: [cam]
model: ../models/dubins.safetensors
grid:
  agents: [1, 3, 8, 16, 32, 64, 128, 256]
cases: 100
seed: 0
max_steps: 512
candidates: 2000
out: runs/dubins_mixed_calibrated
