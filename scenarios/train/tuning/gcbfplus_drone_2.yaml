# Tuning run 2 of GCBF+ for the drone (docs/guide/tuning.md): run 1 lost the goals from the first
# validation on (success 0.13-0.18, unsafe 0.12-0.17; greedy, its nominal controller: success
# 1.00, unsafe 0.12), so the policy is pulled 10 times harder to the CBF-QP action (3e-3; the
# paper's drone: 1e-3).
env: drone
method: gcbfplus
seed: 0
setting: static
agents: 8
episodes: 250
max_steps: 256
updates: 4
batch: 128
buffer: 100000
lr: 3.0e-5
weight_decay: 1.0e-3
clip: 2.0
horizon: 8
action_coef: 3.0e-3
h_dot_coef: 0.01
validate_every: 50
validation_scenes: 50
validation_setting: static
validation_agents: 8
select: safety+success
plateau_patience: 4
plateau_factor: 0.5
min_lr: 3.0e-6
