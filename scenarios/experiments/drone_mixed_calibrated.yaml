# The drone CAM at its calibrated threshold (0.05, docs/guide/calibration.md) in the mixed
# setting, 1 to 512 agents, 100 cases per point: the Environments page's drone table, whose
# earlier column was measured at the model's threshold before calibration, 0.02
# (`--threshold 0.02`).
#   build/camx sweep scenarios/experiments/drone_mixed_calibrated.yaml
env: drone
setting: mixed
methods: [cam]
model: ../models/drone.safetensors
grid:
  agents: [1, 3, 8, 16, 32, 64, 128, 256, 512]
cases: 100
seed: 0
max_steps: 512
candidates: 2000
out: runs/drone_mixed_calibrated
