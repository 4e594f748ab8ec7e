# The UR5 evaluation of SPEC section 6 with camx's UR5 model: 2, 3 (random subsets of the arms)
# and 4 arms from the fixed test starts to the fixed goals, 100 cases each, 256 steps, 20000
# candidates (as the reference; the last one each arm's straight step to its goal, the ur5's
# preferred candidate), the built-in primitive description.
#   build/camx sweep scenarios/sweeps/ur5_sweep.yaml
env: ur5
setting: ur5
methods: [cam, cam-nodecomp, greedy]
model: ../models/ur5.safetensors
grid:
  agents: [2, 3, 4]
cases: 100
seed: 0
max_steps: 256
candidates: 20000
out: runs/ur5_sweep
traces:
  cases: [0]
  agents: [4]
  video: true
