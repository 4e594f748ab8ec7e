# Tuning run 7 of GCBF+ for the Dubins car (docs/guide/tuning.md): run 5's config, trained with
# the paper's optimiser, AdamW (decoupled weight decay), instead of Adam with the decay added to
# the gradient, which walked the weights without gradient to 0.
env: car
method: gcbfplus
seed: 0
setting: static
agents: 8
episodes: 300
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
