# The paper's mixed setting for the Dubins car: 64 agents on a 32x32 map, obstacle density 1.
env: car
setting: mixed
agents: 64
cases: 100
seed: 0
method: cam
candidates: 2000
max_steps: 512
model: ../models/car.safetensors
out: runs/car_mixed_64
video: runs/car_mixed_64/case0.mp4   # one case drawn top-down (H.264 MP4)
video_case: 0
