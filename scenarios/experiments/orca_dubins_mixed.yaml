# ORCA beside every other method on the dubins env's mixed setting: 16, 64 and 256 agents, 20
# cases each (case seeds 0..19), 2000 candidates, the shipped models.
#   build/camx sweep scenarios/experiments/orca_dubins_mixed.yaml
env: dubins
setting: mixed
methods: [cam, orca, potential-field, greedy, ddpg, macbf]
models: {cam: ../models/dubins.safetensors, ddpg: ../models/dubins_ddpg.safetensors, macbf: ../models/dubins_macbf.safetensors}
grid:
  agents: [16, 64, 256]
cases: 20
seed: 0
max_steps: 512
candidates: 2000
out: runs/orca_dubins_mixed
