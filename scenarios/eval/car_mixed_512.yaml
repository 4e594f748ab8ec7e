# The paper's largest mixed setting for the Dubins car: 512 agents on a 32x32 map, density 1.
env: car
setting: mixed
agents: 512
cases: 10
seed: 0
method: cam
candidates: 2000
max_steps: 512
model: ../models/car.safetensors
out: runs/car_mixed_512
video: runs/car_mixed_512/case0.mp4
