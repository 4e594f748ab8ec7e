# Tuning run 4 of GCBF+ for the dynamic Dubins car (docs/guide/tuning.md): run 3 (AdamW) with the
# policy pulled 10 times harder to the CBF-QP action (action weight 3e-3 instead of 3e-4), the
# change that made the drone's GCBF+ improve steadily (drone run 2). Run 3's validations swung
# between every goal and losing a quarter of them within 50-episode spans.
env: dubins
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
