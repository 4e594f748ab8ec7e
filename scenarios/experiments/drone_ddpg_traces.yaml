# Where the drone's DDPG-GNN actor flies: two episodes of the training distribution (3 drones,
# case seeds 0 and 1) with every state written, read by scripts/analysis/trace_flight.py
# (docs/measurements/tuning.md). Pass another model with `models:` to look at a tuning run's.
#   build/camx sweep scenarios/experiments/drone_ddpg_traces.yaml
#   PYTHONPATH=build/python /usr/bin/python3 scripts/analysis/trace_flight.py \
#       runs/drone_ddpg_traces/traces/*.json
env: drone
setting: train
methods: [ddpg, potential-field]
models: {ddpg: ../models/drone_ddpg.safetensors}
grid:
  agents: [3]
cases: 2
seed: 0
max_steps: 256
traces:
  cases: [0, 1]
out: runs/drone_ddpg_traces
