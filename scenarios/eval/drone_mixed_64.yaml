# The mixed setting for the drone: 64 agents on a 32x32 map, obstacle density 1.
env: drone
setting: mixed
agents: 64
cases: 100
seed: 0
method: cam
candidates: 2000
max_steps: 512
model: ../models/drone.safetensors
out: runs/drone_mixed_64
