# CAM and GCBF+ side by side in the Car dynamic setting at 1,024 agents and beyond: N agents on
# a floor(sqrt(16 N)) map at obstacle density 10 (the density of car_dynamic_scale_sweep.yaml),
# camx's Car CAM with decomposition at its navigation threshold, camx's GCBF+ Car model and
# greedy (the nominal controller GCBF+ corrects),
# 100 cases at 1,024 agents (about 35 minutes on a 2-core machine; the larger swarms are
# car_dynamic_gcbfplus_scale_large_sweep.yaml).
#   build/camx sweep scenarios/sweeps/car_dynamic_gcbfplus_scale_sweep.yaml
env: car
setting: dynamic
methods: [cam, gcbfplus, greedy]
models: {cam: ../models/car.safetensors, gcbfplus: ../models/car_gcbfplus.safetensors}
grid:
  agents: [1024]
cases: 100
seed: 0
max_steps: 512
candidates: 2000
out: runs/car_dynamic_gcbfplus_scale_sweep
