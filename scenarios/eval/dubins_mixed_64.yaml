# The mixed setting for the dubins: 64 agents on a 32x32 map, obstacle density 1.
env: dubins
setting: mixed
agents: 64
cases: 100
seed: 0
method: cam
candidates: 2000
# admissible: phi > 0.05 (the model file says 0.02, its training validation's threshold; see the
# README's Environments section)
threshold: 0.05
max_steps: 512
model: ../models/dubins.safetensors
out: runs/dubins_mixed_64
