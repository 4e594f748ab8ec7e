# Tuning run 1 of GCBF+ for the drone (docs/guide/tuning.md): the settings the car's and the
# dynamic Dubins car's runs arrived at (look-ahead 8, action weight 3e-4, AdamW), on the drone's
# static scenes with 8 agents.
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
action_coef: 3.0e-4
h_dot_coef: 0.01
validate_every: 50
validation_scenes: 50
validation_setting: static
validation_agents: 8
select: safety+success
plateau_patience: 4
plateau_factor: 0.5
min_lr: 3.0e-6
