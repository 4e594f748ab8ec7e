# CAM and GCBF+ side by side in the drone dynamic setting at 1,024 and 2,048 agents: N agents on
# a floor(sqrt(16 N)) map at obstacle density 10, camx's drone CAM with decomposition at its
# calibrated threshold, camx's GCBF+ drone model and greedy (the nominal controller GCBF+
# corrects), 2 cases per point (about 20 minutes on one thread).
#   build/camx sweep scenarios/sweeps/drone_dynamic_gcbfplus_scale_sweep.yaml
env: drone
setting: dynamic
methods: [cam, gcbfplus, greedy]
models: {cam: ../models/drone.safetensors, gcbfplus: ../models/drone_gcbfplus.safetensors}
grid:
  agents: [1024, 2048]
cases: 2
seed: 0
max_steps: 512
candidates: 2000
out: runs/drone_dynamic_gcbfplus_scale_sweep
