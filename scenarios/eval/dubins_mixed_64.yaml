# The mixed setting for the dubins: 64 agents on a 32x32 map, obstacle density 1.
env: dubins
setting: mixed
agents: 64
cases: 100
seed: 0
method: cam
candidates: 2000
# admissible: phi above the model's calibrated threshold, 0.1 (docs/guide/calibration.md; these
# files said threshold: 0.05 until 2026-12-24)
max_steps: 512
model: ../models/dubins.safetensors
out: runs/dubins_mixed_64
