# The Car dynamic setting to 65,536 agents: N agents on a floor(sqrt(16 N)) map at obstacle
# density 10, CAM with decomposition, greedy and the potential-field baseline, 2 cases per
# point (about an hour on a 2-core machine; the 65,536-agent scene holds 912,366 obstacles).
#   build/camx sweep scenarios/sweeps/car_dynamic_scale_sweep.yaml
env: car
setting: dynamic
methods: [cam, greedy, potential-field]
model: ../models/car.safetensors
grid:
  agents: [512, 2048, 8192, 32768, 65536]
cases: 2
seed: 0
max_steps: 512
candidates: 2000
out: runs/car_dynamic_scale_sweep
